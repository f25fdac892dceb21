#include "solid/rigid_body.hpp"

#include <cmath>
#include <stdexcept>

namespace hibmpm {

namespace {
// Inertia about the centre from the second moment C = int x x^T about the origin:
// C_c = C - m c c^T, I = tr(C_c) 1 - C_c.
MassProperties from_moments(double m, const Vec3& first, const Mat3& second) {
  if (!(m > 0.0)) throw std::invalid_argument("mass properties: the body has no positive mass (is the surface closed "
                                              "and outward-oriented?)");
  MassProperties p;
  p.mass = m;
  p.centre = first / m;
  const Mat3 Cc = second - m * p.centre * p.centre.transpose();
  p.inertia = Cc.trace() * Mat3::Identity() - Cc;
  return p;
}

Quat rotation_quaternion(const Vec3& theta) {
  const double a = theta.norm();
  if (a == 0.0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(a, theta / a));
}
}  // namespace

MassProperties solid_mass_properties(const SurfaceMesh& s, double density) {
  // Tetrahedron (0, a, b, c): V = a.(b x c)/6, int x dV = V (a+b+c)/4,
  // int x x^T dV = V/20 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
  double m = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const Tri& t : s.triangles) {
    const Vec3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const double V = density * a.dot(b.cross(c)) / 6.0;
    const Vec3 sum = a + b + c;
    m += V;
    first += V * sum / 4.0;
    second += V / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  return from_moments(m, first, second);
}

MassProperties shell_mass_properties(const SurfaceMesh& s, double areal_density) {
  // Triangle of area A: int x dA = A (a+b+c)/3, int x x^T dA = A/12 (a a^T + b b^T + c c^T + s s^T).
  double m = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const Tri& t : s.triangles) {
    const Vec3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const double A = areal_density * 0.5 * (b - a).cross(c - a).norm();
    const Vec3 sum = a + b + c;
    m += A;
    first += A * sum / 3.0;
    second += A / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  return from_moments(m, first, second);
}

Wrench resultant(const std::vector<Vec3>& x, const std::vector<Vec3>& f, const Vec3& about) {
  Wrench w;
  for (std::size_t i = 0; i < x.size(); ++i) {
    w.force += f[i];
    w.torque += (x[i] - about).cross(f[i]);
  }
  return w;
}

RigidBody::RigidBody(const SurfaceMesh& surface, const MassProperties& props, RigidBodyMotion motion)
    : tris_(surface.triangles), m_(props.mass), Ib_(props.inertia), motion_(motion), xc_(props.centre) {
  if (!(m_ > 0.0)) throw std::invalid_argument("RigidBody: mass must be positive");
  Ib_inv_ = Ib_.inverse();
  rb_.reserve(surface.vertices.size());
  for (const Vec3& x : surface.vertices) rb_.push_back(x - xc_);
}

void RigidBody::set_velocity(const Vec3& v, const Vec3& omega) {
  vc_ = v;
  L_ = inertia() * omega;
}

Mat3 RigidBody::inertia() const {
  const Mat3 R = rotation();
  return R * Ib_ * R.transpose();
}

Vec3 RigidBody::omega_of(const Quat& q, const Vec3& L) const {
  const Mat3 R = q.toRotationMatrix();
  return R * (Ib_inv_ * (R.transpose() * L));
}

double RigidBody::kinetic_energy() const { return 0.5 * m_ * vc_.squaredNorm() + 0.5 * angular_velocity().dot(L_); }

void RigidBody::step(double dt, const std::vector<Vec3>& node_forces) {
  if (node_forces.size() != rb_.size())
    throw std::invalid_argument("RigidBody::step: one force per surface node is needed");
  step(dt, resultant(node_positions(), node_forces, xc_));
}

void RigidBody::step(double dt, const Wrench& external) {
  t_ += dt;
  if (motion_ == RigidBodyMotion::fixed) return;
  if (motion_ == RigidBodyMotion::prescribed) {
    Vec3 v = vc_, omega = angular_velocity();
    if (prescription_) prescription_(t_, v, omega);
    const Vec3 omega_old = angular_velocity();
    xc_ += 0.5 * dt * (vc_ + v);
    vc_ = v;
    // Rotate by the mean angular velocity of the step; L follows from the new orientation.
    q_ = (rotation_quaternion(0.5 * dt * (omega_old + omega)) * q_).normalized();
    L_ = inertia() * omega;
    return;
  }
  const Vec3 F = external.force + m_ * gravity_;
  const Vec3 v_new = vc_ + dt * F / m_;
  xc_ += 0.5 * dt * (vc_ + v_new);
  vc_ = v_new;
  const Vec3 L_old = L_;
  L_ += dt * external.torque;
  rotate(dt, L_old, L_);
}

// Implicit midpoint on the orientation: q^{n+1} = rot(dt omega_mid) q^n with omega_mid = omega(q_mid, L_mid),
// q_mid = rot(dt omega_mid / 2) q^n (rot(theta): rotation by |theta| about theta); a few fixed-point
// sweeps, each gaining a factor dt |omega|.
void RigidBody::rotate(double dt, const Vec3& L_old, const Vec3& L_new) {
  const Vec3 L_mid = 0.5 * (L_old + L_new);
  Vec3 w = omega_of(q_, L_mid);
  for (int it = 0; it < 4; ++it) {
    const Quat q_mid = (rotation_quaternion(0.5 * dt * w) * q_).normalized();
    w = omega_of(q_mid, L_mid);
  }
  q_ = (rotation_quaternion(dt * w) * q_).normalized();
}

std::vector<Vec3> RigidBody::node_positions() const {
  const Mat3 R = rotation();
  std::vector<Vec3> x(rb_.size());
  for (std::size_t i = 0; i < rb_.size(); ++i) x[i] = xc_ + R * rb_[i];
  return x;
}

std::vector<Vec3> RigidBody::node_velocities() const {
  const Mat3 R = rotation();
  const Vec3 w = angular_velocity();
  std::vector<Vec3> v(rb_.size());
  for (std::size_t i = 0; i < rb_.size(); ++i) v[i] = vc_ + w.cross(R * rb_[i]);
  return v;
}

}  // namespace hibmpm
