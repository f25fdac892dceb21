#include "coupling/mpm_body_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solid/surface.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace {
constexpr double kVolumeTolerance = 1e-10;  // relative error of the enclosed volume
constexpr int kVolumeIterations = 12;

// The loads of body k in the stacked vector w start at 3 * (vertices of the bodies before k).
std::size_t load_offset(const std::vector<FreeMpmBody>& bodies, std::size_t k) {
  std::size_t at = 0;
  for (std::size_t j = 0; j < k; ++j) at += 3 * bodies[j].vertex_count();
  return at;
}

// A triangle whose normal turns against a vertex normal (area-weighted, of the triangles around
// the vertex) has folded over: the surface no longer bounds a region, the IB cannot classify it.
bool folded(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  std::vector<Vec3> vn(x.size(), Vec3::Zero());
  for (const Tri& t : tris) {
    const Vec3 a = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
    for (int c = 0; c < 3; ++c) vn[t[c]] += a;
  }
  for (const Tri& t : tris) {
    const Vec3 a = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
    for (int c = 0; c < 3; ++c)
      if (!(a.dot(vn[t[c]]) > 0.0)) return true;
  }
  return false;
}
}  // namespace

double FreeMpmBody::target_volume(double t) const {
  const double s = 1.0 + (stretch - 1.0) * ramp.fraction(t);
  return volume * s * s * s;
}

SurfaceMesh FreeMpmBody::surface() const {
  const std::vector<Vec3>& x = solid.points().x;
  return SurfaceMesh{std::vector<Vec3>(x.begin() + std::ptrdiff_t(first_vertex), x.end()), triangles()};
}

MpmBodyCoupling::MpmBodyCoupling(ImmersedBodies& ib, std::vector<FreeMpmBody> bodies, const CouplingOptions& opt,
                                 MembraneLoad load)
    : ib_(ib), bodies_(std::move(bodies)), pressure_(bodies_.size(), 0.0), load_source_(load), step_(opt) {
  std::size_t n = 0;
  for (FreeMpmBody& m : bodies_) {
    if (m.ib_index < 0 || m.ib_index >= ib_.count())
      throw std::invalid_argument("MpmBodyCoupling: body index outside the immersed bodies");
    if (m.is_membrane() ? m.first_vertex != 0
                        : m.surface_triangles.empty() || m.first_vertex >= m.solid.points().size())
      throw std::invalid_argument("MpmBodyCoupling: a volumetric solid needs its surface points and triangles");
    if (!(m.volume > 0.0)) m.volume = enclosed_volume(m.surface().vertices, m.triangles());
    n += 3 * m.vertex_count();
  }
  load_.assign(n, 0.0);
}

// A volumetric solid moves under its vertex loads alone. A membrane's volume V(Pi) of the moved
// surface is monotonic in Pi: secant iterations from the last step's Pi, the first increment from
// the linear response of the lumped vertex masses (dV/dPi = sum |a_v|^2 dt^2 / (2 m_v), a_v the
// vertex's area vector).
std::vector<FreeMpmBody> MpmBodyCoupling::advance(const std::vector<double>& w, double t, double dt,
                                                  std::vector<double>& pressure) {
  std::vector<FreeMpmBody> moved;
  moved.reserve(bodies_.size());
  pressure = pressure_;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const FreeMpmBody& base = bodies_[k];
    const std::size_t np = base.solid.points().size(), at = load_offset(bodies_, k);
    std::vector<Vec3> f(np, Vec3::Zero());
    for (std::size_t v = 0; v < base.vertex_count(); ++v)
      f[base.first_vertex + v] = Vec3(w[at + 3 * v], w[at + 3 * v + 1], w[at + 3 * v + 2]);
    auto run = [&](double pi) {
      FreeMpmBody m = base;
      m.solid.points().f_ext = f;
      m.solid.set_pressure(pi);
      m.solid.advance(dt);
      return m;
    };
    double p0 = pressure[k];
    FreeMpmBody m0 = run(p0);
    if (base.is_membrane()) {
      auto volume_of = [](const FreeMpmBody& m) { return enclosed_volume(m.solid.points().x, m.triangles()); };
      const double target = base.target_volume(t + dt);
      double e0 = volume_of(m0) - target;
      if (std::abs(e0) > kVolumeTolerance * target) {
        std::vector<Vec3> area(np, Vec3::Zero());
        add_pressure_forces(base.solid.points().x, base.triangles(), 1.0, area);
        double slope = 0.0;
        for (std::size_t p = 0; p < np; ++p)
          slope += area[p].squaredNorm() * dt * dt / (2.0 * base.solid.points().m[p]);
        double p1 = p0 - e0 / slope;
        for (int it = 1; it < kVolumeIterations; ++it) {
          FreeMpmBody m1 = run(p1);
          const double e1 = volume_of(m1) - target;
          if (std::abs(e1) <= kVolumeTolerance * target || e1 == e0) {
            m0 = std::move(m1), p0 = p1;
            break;
          }
          const double p2 = p1 - e1 * (p1 - p0) / (e1 - e0);
          p0 = p1, e0 = e1, m0 = std::move(m1);
          p1 = p2;
        }
      }
      if (!std::isfinite(p0) || !std::isfinite(volume_of(m0)))
        throw NumericalError("membrane: the volume constraint did not converge (non-finite pressure or volume)");
    }
    const SurfaceMesh now = m0.surface();
    for (const Vec3& x : now.vertices)
      if (!x.allFinite()) throw NumericalError("MPM body: a surface point is not finite (the solid blew up)");
    if (folded(now.vertices, now.triangles))
      throw NumericalError(
          "MPM body: the surface folded over (a triangle turned against its neighbours); the coupling is "
          "unstable at this time step and solid mass (docs/fsi.md, \"Membranes\" and \"Soft solids\")");
    pressure[k] = p0;
    moved.push_back(std::move(m0));
  }
  return moved;
}

// The IB pressure condition takes each vertex's acceleration over the step.
void MpmBodyCoupling::place(const std::vector<FreeMpmBody>& moved, double dt) {
  for (std::size_t k = 0; k < moved.size(); ++k) {
    const FreeMpmBody& now = moved[k];
    const MaterialPoints& before = bodies_[k].solid.points();
    const std::size_t first = now.first_vertex, nv = now.vertex_count();
    VertexMotion m;
    m.velocity.assign(now.solid.points().v.begin() + std::ptrdiff_t(first), now.solid.points().v.end());
    m.acceleration.assign(nv, Vec3::Zero());
    if (dt > 0.0)
      for (std::size_t v = 0; v < nv; ++v) m.acceleration[v] = (m.velocity[v] - before.v[first + v]) / dt;
    ib_.drive(now.ib_index, now.surface(), m);
  }
}

void MpmBodyCoupling::place_bodies() {
  place(bodies_, 0.0);
}

void MpmBodyCoupling::set_velocity(int k, const std::function<Vec3(const Vec3&)>& u) {
  MaterialPoints& p = bodies_.at(std::size_t(k)).solid.points();
  for (std::size_t i = 0; i < p.size(); ++i) p.v[i] = u(p.x[i]);
}

std::vector<double> MpmBodyCoupling::fluid_loads(const FluidSolver& solver) {
  std::size_t at = 0;
  for (const FreeMpmBody& m : bodies_) {
    const SurfaceMesh& s = ib_.surfaces()[m.ib_index];
    if (load_source_ == MembraneLoad::balance) {
      const std::vector<Vec3> f = ib_.balance_vertex_loads(solver, m.ib_index);
      for (std::size_t v = 0; v < f.size(); ++v)
        for (int d = 0; d < 3; ++d) load_[at + 3 * v + d] = f[v][d];
      at += 3 * s.vertices.size();
      continue;
    }
    const SurfaceTraction t = ib_.traction(solver, m.ib_index);
    for (std::size_t e = at; e < at + 3 * s.vertices.size(); ++e) load_[e] = 0.0;
    for (std::size_t tri = 0; tri < s.triangles.size(); ++tri) {
      const Vec3 f = t.traction[tri] * (triangle_area(s.vertices, s.triangles[tri]) / 3.0);
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) load_[at + 3 * std::size_t(s.triangles[tri][c]) + d] += f[d];
    }
    at += 3 * s.vertices.size();
  }
  return load_;
}

// A membrane in equilibrium under its interior pressure carries little fluid load: the pressure's
// own vertex loads set the scale; a solid settling at its terminal speed carries its net weight.
double MpmBodyCoupling::load_scale() const {
  double sum = 0.0;
  for (std::size_t k = 0; k < trial_.size(); ++k) {
    const MaterialPoints& p = trial_[k].solid.points();
    if (trial_[k].is_membrane()) {
      std::vector<Vec3> f(p.size(), Vec3::Zero());
      add_pressure_forces(p.x, trial_[k].triangles(), trial_pressure_[k], f);
      for (const Vec3& v : f) sum += v.squaredNorm();
    }
    const double weight = total_mass(p) * trial_[k].solid.params().gravity.norm();
    sum += weight * weight;
  }
  return std::sqrt(sum);
}

CouplingReport MpmBodyCoupling::step(FluidSolver& solver, double dt) {
  const std::vector<double> level_n = save();
  try {
    const std::vector<double> loads_n = load_;
    const double t = solver.time();
    double growth = 0.0;
    for (const FreeMpmBody& m : bodies_)
      if (m.is_membrane()) growth += (m.target_volume(t + dt) - m.target_volume(t)) / dt;
    solver.params().ib_volume_growth = growth;
    PartitionedStep::Structure s;
    s.trial = [&](const std::vector<double>& w, double h) {
      trial_ = advance(w, t, h, trial_pressure_);
      place(trial_, h);
    };
    s.load = [&](const FluidSolver& f) { return fluid_loads(f); };
    s.scale = [&] { return load_scale(); };
    const CouplingReport rep = step_.run(solver, ib_, dt, loads_n, previous_, s);
    bodies_ = std::move(trial_);
    pressure_ = trial_pressure_;
    previous_ = loads_n;
    return rep;
  } catch (const StepInterrupted&) {
    restore(level_n);
    throw;
  }
}

double MpmBodyCoupling::pressure_jump(int k) const {
  const FreeMpmBody& m = bodies_.at(k);
  if (!m.is_membrane()) return 0.0;
  std::vector<Vec3> area(m.solid.points().size(), Vec3::Zero());
  add_pressure_forces(m.solid.points().x, m.triangles(), 1.0, area);
  const std::size_t at = load_offset(bodies_, std::size_t(k));
  double fa = 0.0, aa = 0.0;
  for (std::size_t v = 0; v < area.size(); ++v) {
    fa += Vec3(load_[at + 3 * v], load_[at + 3 * v + 1], load_[at + 3 * v + 2]).dot(area[v]);
    aa += area[v].squaredNorm();
  }
  return pressure_.at(k) + fa / aa;
}

namespace {
// What a restart needs of a body's points: positions and velocities, and for a volumetric solid
// the deformation gradients and stresses its next step starts from (and APIC's matrices).
template <class Points, class Visit>
void for_each_state(Points& p, bool membrane, Visit&& visit) {
  for (auto* v : {&p.x, &p.v})
    for (auto& x : *v) visit(x.data(), 3);
  if (membrane) return;
  for (auto* v : {&p.F, &p.sigma, &p.B})
    for (auto& x : *v) visit(x.data(), 9);
}
}  // namespace

std::vector<double> MpmBodyCoupling::save() const {
  std::vector<double> d;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    d.push_back(pressure_[k]);
    for_each_state(bodies_[k].solid.points(), bodies_[k].is_membrane(),
                   [&](const double* x, int n) { d.insert(d.end(), x, x + n); });
  }
  d.insert(d.end(), load_.begin(), load_.end());
  d.insert(d.end(), previous_.begin(), previous_.end());
  d.push_back(step_.relaxation());
  return d;
}

bool MpmBodyCoupling::restore(const std::vector<double>& d) {
  std::size_t state = 0;
  for (const FreeMpmBody& m : bodies_) {
    ++state;
    for_each_state(m.solid.points(), m.is_membrane(), [&](const double*, int n) { state += std::size_t(n); });
  }
  const std::size_t n = load_.size();
  if (d.size() != state + n + 1 && d.size() != state + 2 * n + 1) return false;
  std::size_t at = 0;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    pressure_[k] = d[at++];
    for_each_state(bodies_[k].solid.points(), bodies_[k].is_membrane(), [&](double* x, int c) {
      std::copy(d.begin() + std::ptrdiff_t(at), d.begin() + std::ptrdiff_t(at + std::size_t(c)), x);
      at += std::size_t(c);
    });
  }
  load_.assign(d.begin() + std::ptrdiff_t(state), d.begin() + std::ptrdiff_t(state + n));
  previous_.assign(d.begin() + std::ptrdiff_t(state + n), d.end() - 1);
  step_.set_relaxation(d.back());
  place_bodies();
  return true;
}

}  // namespace hibmpm
