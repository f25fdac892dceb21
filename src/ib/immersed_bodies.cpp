#include "ib/immersed_bodies.hpp"

#include <chrono>
#include <stdexcept>

namespace hibmpm {

Eigen::Matrix3d PrescribedMotion::orientation(double t) const {
  const double w = angular_velocity.norm();
  return w > 0.0 ? rotation(angular_velocity, w * t) : Eigen::Matrix3d::Identity();
}

RigidMotion PrescribedMotion::motion(double t) const {
  RigidMotion m;
  m.center = center(t);
  m.velocity = velocity;
  m.angular_velocity = angular_velocity;
  return m;
}

void PrescribedMotion::place(const SurfaceMesh& at_rest, double t, SurfaceMesh& out) const {
  const Eigen::Matrix3d R = orientation(t);
  const Vec3 c = center(t);
  out.triangles = at_rest.triangles;
  out.vertices.resize(at_rest.vertices.size());
  for (std::size_t v = 0; v < at_rest.vertices.size(); ++v) out.vertices[v] = c + R * (at_rest.vertices[v] - center0);
}

double PrescribedMotion::max_speed(const SurfaceMesh& at_rest) const {
  double r = 0.0;
  for (const Vec3& x : at_rest.vertices) r = std::max(r, (x - center0).norm());
  return velocity.norm() + angular_velocity.norm() * r;
}

ImmersedBodies::ImmersedBodies(const Grid& grid, std::vector<SurfaceMesh> at_rest, std::vector<PrescribedMotion> motion,
                               const ImmersedBodiesOptions& opt)
    : grid_(grid), at_rest_(std::move(at_rest)), prescribed_(std::move(motion)), opt_(opt), classifier_(grid) {
  if (at_rest_.size() != prescribed_.size())
    throw std::invalid_argument("ImmersedBodies: one prescribed motion per body");
  surfaces_.resize(at_rest_.size());
  motions_.resize(at_rest_.size());
}

void ImmersedBodies::update(FluidSolver& solver, double t) {
  const auto t0 = std::chrono::steady_clock::now();
  time_ = t;
  for (std::size_t b = 0; b < at_rest_.size(); ++b) {
    prescribed_[b].place(at_rest_[b], t, surfaces_[b]);
    motions_[b] = prescribed_[b].motion(t);
  }
  ClassifyOptions copt;
  copt.search_radius = opt_.search_radius;
  const IbClassifier::Result cls = classifier_.classify(surfaces_, solver.flags(), copt);
  solver.flags_changed();
  recon_ = std::make_shared<IbReconstruction>(grid_, solver.flags(), surfaces_, cls.ib_nodes, opt_.reconstruction);
  recon_->set_kinematics(rigid_fields(motions_));
  solver.set_immersed_boundary([recon = recon_](FlowState& q) { recon->apply(q); });
  stats_.classification = cls.stats;
  stats_.reconstruction = recon_->stats();
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

SurfaceTraction ImmersedBodies::traction(const FluidSolver& solver, int body) const {
  if (!recon_) throw std::logic_error("ImmersedBodies::traction before the first update");
  return surface_traction(grid_, solver.flags(), solver.state(), surfaces_.at(body), body, recon_->kinematics(),
                          solver.params().reynolds, motions_.at(body).center, opt_.traction_probe);
}

}  // namespace hibmpm
