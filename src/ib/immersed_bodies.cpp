#include "ib/immersed_bodies.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "grid/metrics.hpp"
#include "ib/spatial_index.hpp"

namespace hibmpm {

namespace {
// Rotation matrix exp([w]x): Rodrigues' formula.
Eigen::Matrix3d exp_rotation(const Vec3& w) {
  const double a = w.norm();
  return a > 0.0 ? rotation(w, a) : Eigen::Matrix3d::Identity();
}
}  // namespace

PrescribedMotion::PanelEnd PrescribedMotion::advance(const PanelEnd& from, double t0, double t1) const {
  const double h = t1 - t0, m = 0.5 * (t0 + t1);
  // Gauss-Legendre, 3 points: exact for V of degree 5 over the panel.
  const double g = 0.5 * h * std::sqrt(0.6);
  const Vec3 dc = h / 18.0 * (5.0 * velocity_at(m - g) + 8.0 * velocity_at(m) + 5.0 * velocity_at(m + g));
  // Magnus, 4th order with 2 Gauss points: Omega = h/2 (w1 + w2) + sqrt(3) h^2 / 12 (w2 x w1).
  const double s = 0.5 * h / std::sqrt(3.0);
  const Vec3 w1 = angular_velocity_at(m - s), w2 = angular_velocity_at(m + s);
  const Vec3 omega = 0.5 * h * (w1 + w2) + std::sqrt(3.0) * h * h / 12.0 * w2.cross(w1);
  return {from.center + dc, exp_rotation(omega) * from.orientation};
}

const PrescribedMotion::PanelEnd& PrescribedMotion::panel_end(std::size_t k) const {
  if (cache_.empty()) cache_.push_back({center0, Eigen::Matrix3d::Identity()});
  while (cache_.size() <= k) {
    const double t0 = double(cache_.size() - 1) * panel;
    cache_.push_back(advance(cache_.back(), t0, t0 + panel));
  }
  return cache_[k];
}

Vec3 PrescribedMotion::center(double t) const {
  if (!velocity_of_t && !angular_velocity_of_t) return center0 + velocity * t;
  const std::size_t k = std::size_t(std::floor(t / panel + 1e-9));
  const double tk = double(k) * panel;
  return t - tk > 0.0 ? advance(panel_end(k), tk, t).center : panel_end(k).center;
}

Eigen::Matrix3d PrescribedMotion::orientation(double t) const {
  if (!velocity_of_t && !angular_velocity_of_t) return exp_rotation(angular_velocity * t);
  const std::size_t k = std::size_t(std::floor(t / panel + 1e-9));
  const double tk = double(k) * panel;
  return t - tk > 0.0 ? advance(panel_end(k), tk, t).orientation : panel_end(k).orientation;
}

RigidMotion PrescribedMotion::motion(double t) const {
  RigidMotion m;
  m.center = center(t);
  m.velocity = velocity_at(t);
  m.angular_velocity = angular_velocity_at(t);
  // The IB pressure condition needs the acceleration: central differences of the time functions.
  if (velocity_of_t || angular_velocity_of_t) {
    const double eps = 1e-4 * panel;
    m.acceleration = (velocity_at(t + eps) - velocity_at(t - eps)) / (2.0 * eps);
    m.angular_acceleration = (angular_velocity_at(t + eps) - angular_velocity_at(t - eps)) / (2.0 * eps);
  }
  return m;
}

void PrescribedMotion::place(const SurfaceMesh& at_rest, double t, SurfaceMesh& out) const {
  const Eigen::Matrix3d R = orientation(t);
  const Vec3 c = center(t);
  out.triangles = at_rest.triangles;
  out.vertices.resize(at_rest.vertices.size());
  for (std::size_t v = 0; v < at_rest.vertices.size(); ++v) out.vertices[v] = c + R * (at_rest.vertices[v] - center0);
}

double PrescribedMotion::max_speed(const SurfaceMesh& at_rest, double t_end) const {
  double r = 0.0;
  for (const Vec3& x : at_rest.vertices) r = std::max(r, (x - center0).norm());
  double speed = velocity_at(0.0).norm() + angular_velocity_at(0.0).norm() * r;
  if (velocity_of_t || angular_velocity_of_t)
    for (double t = panel; t <= t_end + 0.5 * panel; t += panel)
      speed = std::max(speed, velocity_at(t).norm() + angular_velocity_at(t).norm() * r);
  return speed;
}

ImmersedBodies::ImmersedBodies(const Grid& grid, std::vector<SurfaceMesh> at_rest, std::vector<PrescribedMotion> motion,
                               const ImmersedBodiesOptions& opt)
    : grid_(grid), at_rest_(std::move(at_rest)), prescribed_(std::move(motion)), opt_(opt), classifier_(grid) {
  if (at_rest_.size() != prescribed_.size())
    throw std::invalid_argument("ImmersedBodies: one prescribed motion per body");
  surfaces_.resize(at_rest_.size());
  motions_.resize(at_rest_.size());
  vertex_motion_.resize(at_rest_.size());
  driven_.assign(at_rest_.size(), false);
}

void ImmersedBodies::drive(int body, const SurfaceMesh& surface, const RigidMotion& motion) {
  if (surface.triangles.size() != at_rest_.at(body).triangles.size() ||
      surface.vertices.size() != at_rest_[body].vertices.size())
    throw std::invalid_argument("ImmersedBodies::drive: the surface must keep its connectivity");
  driven_[body] = true;
  surfaces_[body] = surface;
  motions_[body] = motion;
  vertex_motion_[body] = {};
}

void ImmersedBodies::drive(int body, const SurfaceMesh& surface, const VertexMotion& motion) {
  const std::size_t nv = at_rest_.at(body).vertices.size();
  if (motion.velocity.size() != nv || motion.acceleration.size() != nv)
    throw std::invalid_argument("ImmersedBodies::drive: one velocity and acceleration per vertex");
  RigidMotion mean;
  for (std::size_t v = 0; v < nv; ++v) {
    mean.center += surface.vertices.at(v) / double(nv);
    mean.velocity += motion.velocity[v] / double(nv);
    mean.acceleration += motion.acceleration[v] / double(nv);
  }
  drive(body, surface, mean);
  vertex_motion_[body] = motion;
}

void ImmersedBodies::update_again(FluidSolver& solver, double t) {
  classifier_.repeat_last();
  update(solver, t);
}

void ImmersedBodies::update(FluidSolver& solver, double t) {
  const auto t0 = std::chrono::steady_clock::now();
  time_ = t;
  for (std::size_t b = 0; b < at_rest_.size(); ++b) {
    if (driven_[b]) continue;
    prescribed_[b].place(at_rest_[b], t, surfaces_[b]);
    motions_[b] = prescribed_[b].motion(t);
  }
  ClassifyOptions copt;
  copt.search_radius = opt_.search_radius;
  copt.two_sided = opt_.two_sided;
  const IbClassifier::Result cls = classifier_.classify(surfaces_, solver.flags(), copt);
  solver.flags_changed();
  assign_nodes(solver.flags(), cls.ib_nodes);
  recon_ = std::make_shared<IbReconstruction>(grid_, solver.flags(), surfaces_, cls.ib_nodes, opt_.reconstruction);
  recon_->set_kinematics(body_fields(surfaces_, motions_, vertex_motion_));
  recon_->set_viscosity(1.0 / solver.params().reynolds);
  solver.set_immersed_boundary([recon = recon_](FlowState& q) { recon->apply(q); });
  stats_.classification = cls.stats;
  stats_.reconstruction = recon_->stats();
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Each owned IB node carries its body; a solid node belongs to the body whose bounding box holds
// it (the largest winding number where several do).
void ImmersedBodies::assign_nodes(const NodeFlags& flags, const std::vector<IbNode>& ib_nodes) {
  const std::size_t n = surfaces_.size();
  members_.assign(n, {});
  feet_.assign(n, {});
  for (const IbNode& node : ib_nodes) {
    members_[node.body].push_back(node.ijk);
    feet_[node.body].push_back({node.triangle, node.weights});
  }
  std::vector<Aabb> boxes;
  for (const SurfaceMesh& m : surfaces_) boxes.push_back(bounding_box(m.vertices));
  for_each(grid_.owned(), [&](int i, int j, int k) {
    if (flags(i, j, k) != NodeKind::solid) return;
    const Vec3 x = grid_.x(i, j, k);
    int body = -1, holders = 0;
    double best = -1.0;
    for (std::size_t b = 0; b < n; ++b)
      if ((x.array() >= boxes[b].lo.array()).all() && (x.array() <= boxes[b].hi.array()).all())
        ++holders, body = int(b);
    if (holders > 1)
      for (std::size_t b = 0; b < n; ++b) {
        const double w = winding_number(surfaces_[b].vertices, surfaces_[b].triangles, x);
        if (w > best) best = w, body = int(b);
      }
    if (body >= 0) members_[body].push_back({i, j, k}), feet_[body].push_back({-1, {}});
  });
}

// The balance set of a body is its IB and solid nodes. The fluid's force on it is minus the
// net momentum flux out through the set's faces (the faces inside the set cancel), and its torque
// the same with every face flux taken at the face's centre: a node sum r_p x (net flux of p) would
// put each face's flux at a node half a cell off, an error of order h |F| per face that the
// faces of a rotating body do not cancel.
// The viscous flux of the scheme is the Laplacian form mu (S . grad) u (NUMERICS §1.4), the
// stress mu (grad u + grad u^T) without its second part, which sums to zero over a closed surface
// in a divergence-free flow but whose moment does not: it is mu times the integral of u x n over
// the surface (divergence theorem; for a rigid rotation it cancels the Laplacian form's moment
// exactly, as the true stress vanishes). Without it the torque on the inner cylinder of circular
// Couette flow came out 35 % low (tests/ib/test_couette_ib.cpp).
// The set follows the body through the fixed grid, so its contents also gain rho u (V_b . S) per
// face to the fluid (Reynolds transport; S outward, V_b the body's velocity at the face, u the
// face average): without it a sphere translating at Re 20, d/h 8, felt 27 % less drag than the
// same sphere in a stream (tests/ib/test_moving_body_force.cpp).
template <class Exchange>
void ImmersedBodies::for_each_exchange(const FluidSolver& solver, int b, Exchange&& exchange) const {
  const Metrics& m = solver.metrics();
  const NodeFlags& flags = solver.flags();
  const FlowState& q = solver.state();
  const BodyField& velocity = recon_->kinematics().velocity;
  for (std::size_t e = 0; e < members_[b].size(); ++e) {
    const Int3& p = members_[b][e];
    const std::ptrdiff_t o = grid_.offset(p[0], p[1], p[2]);
    const Vec3 xp = grid_.x(p[0], p[1], p[2]);
    for (int l = 0; l < 3; ++l)
      for (int side : {-1, 1}) {
        Int3 nb = p;
        nb[l] += side;
        const std::ptrdiff_t on = grid_.offset(nb[0], nb[1], nb[2]), lower = side > 0 ? o : on;
        const Vec3 xf = 0.5 * (xp + grid_.x(nb[0], nb[1], nb[2]));
        const std::array<double, 4> f = solver.face_flux(l, lower);
        const Vec3 S(side * m.face_area[l][0].data()[lower], side * m.face_area[l][1].data()[lower],
                     side * m.face_area[l][2].data()[lower]);
        const Vec3 u(0.5 * (q[1].data()[o] + q[1].data()[on]), 0.5 * (q[2].data()[o] + q[2].data()[on]),
                     0.5 * (q[3].data()[o] + q[3].data()[on]));
        Vec3 in = -side * Vec3(f[1], f[2], f[3]);  // momentum into the set through this face
        const NodeKind kind = flags(nb[0], nb[1], nb[2]);
        if (kind != NodeKind::ib && kind != NodeKind::solid && kind != NodeKind::exterior)
          in += u * velocity(b, xf).dot(S);
        exchange(e, xf, S, u, in);
      }
  }
}

// A body force that drives the fluid (FluidParams::body_force) also acts on the fluid inside the
// balance set, which no fluid equation carries; the body takes that share, f (V_set - V_body),
// as a wall takes the force on the fluid next to it. In a Stokes array driven by f the balance
// force then equals f times the fluid volume (tests/ib/test_stokes_array.cpp); without it it
// was 9 % short at d/h 8.
std::vector<Wrench> ImmersedBodies::momentum_wrenches(const FluidSolver& solver) const {
  const double inv_re = 1.0 / solver.params().reynolds;
  const Vec3 f = solver.params().body_force;
  const double* volume = solver.metrics().volume.data();
  std::vector<double> sum(6 * surfaces_.size(), 0.0);
  for (std::size_t b = 0; b < surfaces_.size(); ++b) {
    const Vec3 c = motions_[b].center;
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    for_each_exchange(solver, int(b), [&](std::size_t, const Vec3& xf, const Vec3& S, const Vec3& u, const Vec3& in) {
      torque += inv_re * u.cross(S);
      force += in;
      torque += (xf - c).cross(in);
    });
    if (!f.isZero())
      for (const Int3& p : members_[b]) {
        const Vec3 share = volume[grid_.offset(p[0], p[1], p[2])] * f;
        force += share;
        torque += (grid_.x(p[0], p[1], p[2]) - c).cross(share);
      }
    for (int d = 0; d < 3; ++d) {
      sum[6 * b + d] = force[d];
      sum[6 * b + 3 + d] = torque[d];
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), int(sum.size()), MPI_DOUBLE, MPI_SUM, grid_.comm());
  std::vector<Wrench> w(surfaces_.size());
  for (std::size_t b = 0; b < w.size(); ++b) {
    w[b].force = Vec3(sum[6 * b], sum[6 * b + 1], sum[6 * b + 2]);
    w[b].torque = Vec3(sum[6 * b + 3], sum[6 * b + 4], sum[6 * b + 5]);
    if (f.isZero() || opt_.two_sided) continue;  // a membrane encloses fluid, not solid
    const double v = enclosed_volume(surfaces_[b].vertices, surfaces_[b].triangles);
    const Vec3 moment = volume_moment(surfaces_[b].vertices, surfaces_[b].triangles) - v * motions_[b].center;
    w[b].force -= v * f;
    w[b].torque -= moment.cross(f);
  }
  return w;
}

// Each IB node hands what enters it to the vertices of the triangle of its foot point, with the
// foot's barycentric weights; a solid node (whose faces meet the fluid only next to the domain
// boundary) to the closest triangle, looked up here as it is rare.
std::vector<Vec3> ImmersedBodies::balance_vertex_loads(const FluidSolver& solver, int b) const {
  if (!recon_) throw std::logic_error("ImmersedBodies::balance_vertex_loads before the first update");
  const SurfaceMesh& s = surfaces_.at(b);
  std::vector<double> f(3 * s.vertices.size(), 0.0);
  std::unique_ptr<TriangleBins> bins;
  for_each_exchange(solver, b, [&](std::size_t e, const Vec3&, const Vec3&, const Vec3&, const Vec3& in) {
    Foot foot = feet_[b][e];
    if (foot.triangle < 0) {
      if (!bins) bins = std::make_unique<TriangleBins>(s.vertices, s.triangles);
      const Int3& p = members_[b][e];
      const TriangleBins::Closest c = bins->closest_anywhere(grid_.x(p[0], p[1], p[2]));
      foot = {c.triangle, c.at.weights};
    }
    const Tri& t = s.triangles[foot.triangle];
    for (int v = 0; v < 3; ++v)
      for (int d = 0; d < 3; ++d) f[3 * std::size_t(t[v]) + d] += foot.weights[v] * in[d];
  });
  MPI_Allreduce(MPI_IN_PLACE, f.data(), int(f.size()), MPI_DOUBLE, MPI_SUM, grid_.comm());
  std::vector<Vec3> out(s.vertices.size());
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = Vec3(f[3 * v], f[3 * v + 1], f[3 * v + 2]);
  return out;
}

SurfaceTraction ImmersedBodies::traction(const FluidSolver& solver, int body) const {
  if (!recon_) throw std::logic_error("ImmersedBodies::traction before the first update");
  return surface_traction(grid_, solver.flags(), solver.state(), surfaces_.at(body), body, recon_->kinematics(),
                          solver.params().reynolds, motions_.at(body).center, opt_.traction_probe);
}

}  // namespace hibmpm
