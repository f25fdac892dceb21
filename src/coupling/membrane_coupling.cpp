#include "coupling/membrane_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solid/surface.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace {
constexpr double kVolumeTolerance = 1e-10;  // relative error of the enclosed volume
constexpr int kVolumeIterations = 12;

double volume_of(const MpmSolver& m) {
  return enclosed_volume(m.points().x, m.triangles());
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

double FreeMembrane::target_volume(double t) const {
  const double s = ramp_time > 0.0 ? 1.0 + (stretch - 1.0) * std::min(1.0, t / ramp_time) : stretch;
  return volume * s * s * s;
}

MembraneCoupling::MembraneCoupling(ImmersedBodies& ib, std::vector<FreeMembrane> membranes, const CouplingOptions& opt,
                                   MembraneLoad load)
    : ib_(ib), membranes_(std::move(membranes)), pressure_(membranes_.size(), 0.0), load_source_(load), step_(opt) {
  std::size_t n = 0;
  for (FreeMembrane& m : membranes_) {
    if (m.ib_index < 0 || m.ib_index >= ib_.count())
      throw std::invalid_argument("MembraneCoupling: membrane index outside the immersed bodies");
    if (!m.solid.is_membrane()) throw std::invalid_argument("MembraneCoupling: the solid must be a membrane");
    if (!(m.volume > 0.0)) m.volume = volume_of(m.solid);
    n += 3 * m.solid.points().size();
  }
  load_.assign(n, 0.0);
}

// The volume V(Pi) of the moved surface is monotonic in Pi: secant iterations from the last
// step's Pi, the first increment from the linear response of the lumped vertex masses
// (dV/dPi = sum |a_v|^2 dt^2 / (2 m_v), a_v the vertex's area vector).
std::vector<FreeMembrane> MembraneCoupling::advance(const std::vector<double>& w, double t, double dt,
                                                    std::vector<double>& pressure) {
  std::vector<FreeMembrane> moved;
  moved.reserve(membranes_.size());
  pressure = pressure_;
  std::size_t at = 0;
  for (std::size_t k = 0; k < membranes_.size(); ++k) {
    const FreeMembrane& base = membranes_[k];
    const std::size_t np = base.solid.points().size();
    std::vector<Vec3> f(np);
    for (std::size_t p = 0; p < np; ++p) f[p] = Vec3(w[at + 3 * p], w[at + 3 * p + 1], w[at + 3 * p + 2]);
    at += 3 * np;
    auto run = [&](double pi) {
      FreeMembrane m = base;
      m.solid.points().f_ext = f;
      m.solid.set_pressure(pi);
      m.solid.advance(dt);
      return m;
    };
    const double target = base.target_volume(t + dt);
    double p0 = pressure[k];
    FreeMembrane m0 = run(p0);
    double e0 = volume_of(m0.solid) - target;
    if (std::abs(e0) > kVolumeTolerance * target) {
      std::vector<Vec3> area(np, Vec3::Zero());
      add_pressure_forces(base.solid.points().x, base.solid.triangles(), 1.0, area);
      double slope = 0.0;
      for (std::size_t p = 0; p < np; ++p) slope += area[p].squaredNorm() * dt * dt / (2.0 * base.solid.points().m[p]);
      double p1 = p0 - e0 / slope;
      for (int it = 1; it < kVolumeIterations; ++it) {
        FreeMembrane m1 = run(p1);
        const double e1 = volume_of(m1.solid) - target;
        if (std::abs(e1) <= kVolumeTolerance * target || e1 == e0) {
          m0 = std::move(m1), p0 = p1;
          break;
        }
        const double p2 = p1 - e1 * (p1 - p0) / (e1 - e0);
        p0 = p1, e0 = e1, m0 = std::move(m1);
        p1 = p2;
      }
    }
    if (!std::isfinite(p0) || !std::isfinite(volume_of(m0.solid)))
      throw NumericalError("membrane: the volume constraint did not converge (non-finite pressure or volume)");
    if (folded(m0.solid.points().x, m0.solid.triangles()))
      throw NumericalError(
          "membrane: the surface folded over (a triangle turned against its neighbours); the coupling is "
          "unstable at this time step and membrane mass (docs/fsi.md, \"Membranes\")");
    pressure[k] = p0;
    moved.push_back(std::move(m0));
  }
  return moved;
}

// The IB pressure condition takes each vertex's acceleration over the step.
void MembraneCoupling::place(const std::vector<FreeMembrane>& moved, double dt) {
  for (std::size_t k = 0; k < moved.size(); ++k) {
    const MaterialPoints& now = moved[k].solid.points();
    const MaterialPoints& before = membranes_[k].solid.points();
    VertexMotion m;
    m.velocity = now.v;
    m.acceleration.assign(now.size(), Vec3::Zero());
    if (dt > 0.0)
      for (std::size_t p = 0; p < now.size(); ++p) m.acceleration[p] = (now.v[p] - before.v[p]) / dt;
    ib_.drive(moved[k].ib_index, SurfaceMesh{now.x, moved[k].solid.triangles()}, m);
  }
}

void MembraneCoupling::place_membranes() {
  place(membranes_, 0.0);
}

std::vector<double> MembraneCoupling::fluid_loads(const FluidSolver& solver) {
  std::size_t at = 0;
  for (const FreeMembrane& m : membranes_) {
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

CouplingReport MembraneCoupling::step(FluidSolver& solver, double dt) {
  const std::vector<double> level_n = save();
  try {
    const std::vector<double> w_n = load_;
    const double t = solver.time();
    double growth = 0.0;
    for (const FreeMembrane& m : membranes_) growth += (m.target_volume(t + dt) - m.target_volume(t)) / dt;
    solver.params().ib_volume_growth = growth;
    PartitionedStep::Structure s;
    s.trial = [&](const std::vector<double>& w, double h) {
      trial_ = advance(w, t, h, trial_pressure_);
      place(trial_, h);
    };
    s.load = [&](const FluidSolver& f) { return fluid_loads(f); };
    // A membrane in equilibrium under its interior pressure carries little fluid load: the
    // pressure's own vertex loads set the scale.
    s.scale = [&] {
      double sum = 0.0;
      for (std::size_t k = 0; k < trial_.size(); ++k) {
        std::vector<Vec3> f(trial_[k].solid.points().size(), Vec3::Zero());
        add_pressure_forces(trial_[k].solid.points().x, trial_[k].solid.triangles(), trial_pressure_[k], f);
        for (const Vec3& v : f) sum += v.squaredNorm();
      }
      return std::sqrt(sum);
    };
    const CouplingReport rep = step_.run(solver, ib_, dt, w_n, previous_, s);
    membranes_ = std::move(trial_);
    pressure_ = trial_pressure_;
    previous_ = w_n;
    return rep;
  } catch (const StepInterrupted&) {
    restore(level_n);
    throw;
  }
}

double MembraneCoupling::pressure_jump(int k) const {
  const FreeMembrane& m = membranes_.at(k);
  std::vector<Vec3> area(m.solid.points().size(), Vec3::Zero());
  add_pressure_forces(m.solid.points().x, m.solid.triangles(), 1.0, area);
  std::size_t at = 0;
  for (int j = 0; j < k; ++j) at += 3 * membranes_[j].solid.points().size();
  double fa = 0.0, aa = 0.0;
  for (std::size_t v = 0; v < area.size(); ++v) {
    fa += Vec3(load_[at + 3 * v], load_[at + 3 * v + 1], load_[at + 3 * v + 2]).dot(area[v]);
    aa += area[v].squaredNorm();
  }
  return pressure_.at(k) + fa / aa;
}

std::vector<double> MembraneCoupling::save() const {
  std::vector<double> d;
  for (std::size_t k = 0; k < membranes_.size(); ++k) {
    d.push_back(pressure_[k]);
    const MaterialPoints& p = membranes_[k].solid.points();
    for (const std::vector<Vec3>* v : {&p.x, &p.v})
      for (const Vec3& x : *v) d.insert(d.end(), x.data(), x.data() + 3);
  }
  d.insert(d.end(), load_.begin(), load_.end());
  d.insert(d.end(), previous_.begin(), previous_.end());
  return d;
}

bool MembraneCoupling::restore(const std::vector<double>& d) {
  std::size_t state = 0;
  for (const FreeMembrane& m : membranes_) state += 1 + 6 * m.solid.points().size();
  const std::size_t n = load_.size();
  if (d.size() != state + n && d.size() != state + 2 * n) return false;
  std::size_t at = 0;
  for (std::size_t k = 0; k < membranes_.size(); ++k) {
    pressure_[k] = d[at++];
    MaterialPoints& p = membranes_[k].solid.points();
    for (std::vector<Vec3>* v : {&p.x, &p.v})
      for (Vec3& x : *v) x = Vec3(d[at], d[at + 1], d[at + 2]), at += 3;
  }
  load_.assign(d.begin() + std::ptrdiff_t(state), d.begin() + std::ptrdiff_t(state + n));
  previous_.assign(d.begin() + std::ptrdiff_t(state + n), d.end());
  place_membranes();
  return true;
}

}  // namespace hibmpm
