#include "coupling/fsi.hpp"

#include <cmath>
#include <stdexcept>

#include "fluid/state.hpp"
#include "util/errors.hpp"

namespace hibmpm {

double AitkenRelaxation::factor(const std::vector<double>& r) {
  if (dynamic_ && !previous_.empty()) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double dr = r[i] - previous_[i];
      num += previous_[i] * dr;
      den += dr * dr;
    }
    if (den > 0.0) omega_ = -omega_ * num / den;
    if (updates_ == 1 && usable(omega_)) carried_ = omega_;
  }
  ++updates_;
  previous_ = r;
  return omega_;
}

struct PartitionedStep::SavedLevels {
  explicit SavedLevels(const Grid& g) : n(g, "fsi_n_"), nm1(g, "fsi_nm1_"), guess(g, "fsi_guess_") {}
  FlowState n, nm1, guess;
};

PartitionedStep::PartitionedStep(const CouplingOptions& opt)
    : opt_(opt), aitken_(opt.initial_relaxation, opt.aitken), quasi_newton_(opt.initial_relaxation) {
  if (!(opt_.tolerance > 0.0) || opt_.max_iterations < 1)
    throw std::invalid_argument("PartitionedStep: tolerance > 0 and max_iterations >= 1 needed");
}

PartitionedStep::~PartitionedStep() = default;

namespace {
double norm(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s);
}
}  // namespace

CouplingReport PartitionedStep::run(FluidSolver& solver, ImmersedBodies& ib, double dt, const std::vector<double>& w_n,
                                    const std::vector<double>& w_nm1, const Structure& s) {
  CouplingReport rep;
  const double t1 = solver.time() + dt;
  std::vector<double> w = w_n;
  if (opt_.scheme == CouplingScheme::explicit_staggered) {
    s.trial(w, dt);
    ib.update(solver, t1);
    rep.fluid = solver.step(dt);
    rep.iterations = 1;
    rep.pseudo_iterations = rep.fluid.pseudo_iterations;
    rep.sub_iterations.push_back({rep.fluid.pseudo_iterations,
                                  rep.fluid.residual0 > 0.0 ? rep.fluid.residual / rep.fluid.residual0 : 0.0, 0.0,
                                  0.0});
    s.load(solver);
    return rep;
  }
  if (opt_.predictor && w_nm1.size() == w_n.size())
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = 2.0 * w_n[i] - w_nm1[i];
  // Level n and n-1 of the fluid, to restart every sub-iteration from (the last iterate is
  // kept as the initial guess of the next: it is closer than the extrapolation from n).
  if (!saved_) saved_ = std::make_unique<SavedLevels>(solver.grid());
  FlowState &qn = saved_->n, &qnm1 = saved_->nm1, &guess = saved_->guess;
  qn.copy_from(solver.level_n());
  qnm1.copy_from(solver.level_nm1());
  const FluidHistory history = solver.history();
  const double t0 = solver.time();
  const int steps0 = solver.step_count();
  const bool extrapolate = solver.params().extrapolate_guess;
  aitken_.restart(opt_.reuse_relaxation);
  quasi_newton_.restart();
  double first_residual = 0.0;  // every sub-iteration's fluid solve ends at the accuracy of the first
  for (int k = 0; k < opt_.max_iterations; ++k) {
    s.trial(w, dt);
    if (k == 0) {
      ib.update(solver, t1);
    } else {
      guess.copy_from(solver.state());
      solver.restore(guess, qn, qnm1, history, t0, steps0);
      solver.params().extrapolate_guess = false;
      ib.update_again(solver, t1);
    }
    const bool loosened = k == 0 && opt_.first_solve_tolerance_factor > 1.0;
    try {
      rep.fluid = solver.step(dt, first_residual, loosened ? opt_.first_solve_tolerance_factor : 1.0);
    } catch (...) {
      solver.params().extrapolate_guess = extrapolate;
      throw;
    }
    solver.params().extrapolate_guess = extrapolate;
    if (k == 0) first_residual = rep.fluid.residual0;
    rep.iterations = k + 1;
    rep.pseudo_iterations += rep.fluid.pseudo_iterations;
    const std::vector<double> w_new = s.load(solver);
    std::vector<double> r(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) r[i] = w_new[i] - w[i];
    const double scale = std::max(norm(w_new), s.scale());
    rep.interface_change = scale > 0.0 ? norm(r) / scale : 0.0;
    CouplingSubIteration& sub = rep.sub_iterations.emplace_back();
    sub.pseudo_iterations = rep.fluid.pseudo_iterations;
    sub.residual_rel = first_residual > 0.0 ? rep.fluid.residual / first_residual : 0.0;
    sub.interface_change = rep.interface_change;
    if (rep.interface_change <= opt_.tolerance && !loosened) break;  // never on a loosened solve
    if (opt_.fluid_limited && k > 0 && rep.fluid.pseudo_iterations == 0) {
      rep.fluid_limited = true;
      break;
    }
    if (k + 1 == opt_.max_iterations) {
      rep.converged = false;
      break;
    }
    if (opt_.quasi_newton) {
      w = quasi_newton_.next(w, w_new);
      continue;
    }
    sub.relaxation = aitken_.factor(r);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] += sub.relaxation * r[i];
  }
  return rep;
}

RigidBodyCoupling::~RigidBodyCoupling() = default;

RigidBodyCoupling::RigidBodyCoupling(ImmersedBodies& ib, std::vector<FreeRigidBody> bodies, const Vec3& gravity,
                                     const CouplingOptions& opt)
    : ib_(ib), bodies_(std::move(bodies)), wrench_(bodies_.size()), gravity_(gravity), step_(opt) {
  for (FreeRigidBody& b : bodies_) {
    if (b.ib_index < 0 || b.ib_index >= ib_.count())
      throw std::invalid_argument("RigidBodyCoupling: body index outside the immersed bodies");
    b.body.set_gravity((1.0 - b.fluid_mass / b.body.mass()) * gravity_);
  }
}

std::vector<double> RigidBodyCoupling::stacked(const std::vector<Wrench>& w) const {
  std::vector<double> x;
  x.reserve(6 * w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    for (int d = 0; d < 3; ++d) x.push_back(w[k].force[d]);
    for (int d = 0; d < 3; ++d) x.push_back(w[k].torque[d] / bodies_[k].size);
  }
  return x;
}

std::vector<RigidBody> RigidBodyCoupling::advance(const std::vector<double>& w, double dt) const {
  std::vector<RigidBody> moved;
  moved.reserve(bodies_.size());
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    moved.push_back(bodies_[k].body);
    Wrench e;
    e.force = Vec3(w[6 * k], w[6 * k + 1], w[6 * k + 2]);
    e.torque = bodies_[k].size * Vec3(w[6 * k + 3], w[6 * k + 4], w[6 * k + 5]);
    moved.back().step(dt, e);
  }
  return moved;
}

// The IB pressure condition takes the body's acceleration over the step.
void RigidBodyCoupling::place(const std::vector<RigidBody>& moved, double dt) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const RigidBody& now = moved[k];
    const RigidBody& before = bodies_[k].body;
    RigidMotion m;
    m.center = now.centre();
    m.velocity = now.velocity();
    m.angular_velocity = now.angular_velocity();
    if (dt > 0.0) {
      m.acceleration = (now.velocity() - before.velocity()) / dt;
      m.angular_acceleration = (now.angular_velocity() - before.angular_velocity()) / dt;
    }
    ib_.drive(bodies_[k].ib_index, SurfaceMesh{now.node_positions(), now.triangles()}, m);
  }
}

void RigidBodyCoupling::place_bodies() {
  std::vector<RigidBody> now;
  for (const FreeRigidBody& b : bodies_) now.push_back(b.body);
  place(now, 0.0);
}

std::vector<double> RigidBodyCoupling::fluid_wrenches(const FluidSolver& solver) {
  const std::vector<Wrench> w = ib_.momentum_wrenches(solver);
  for (std::size_t k = 0; k < bodies_.size(); ++k) wrench_[k] = w.at(bodies_[k].ib_index);
  return stacked(wrench_);
}

double RigidBodyCoupling::weight_scale() const {
  double s = 0.0;
  for (const FreeRigidBody& b : bodies_) s = std::max(s, (b.body.mass() - b.fluid_mass) * gravity_.norm());
  return s;
}

CouplingReport RigidBodyCoupling::step(FluidSolver& solver, double dt) {
  const std::vector<double> level_n = save();
  try {
    const std::vector<double> w_n = stacked(wrench_);
    PartitionedStep::Structure s;
    s.trial = [&](const std::vector<double>& w, double h) {
      trial_ = advance(w, h);
      place(trial_, h);
    };
    s.load = [&](const FluidSolver& f) { return fluid_wrenches(f); };
    s.scale = [this] { return weight_scale(); };
    const CouplingReport rep = step_.run(solver, ib_, dt, w_n, previous_, s);
    // The bodies take the placement the last fluid solve saw; the wrench it returned (within the
    // tolerance of that placement's) starts the next step.
    for (std::size_t k = 0; k < bodies_.size(); ++k) bodies_[k].body = trial_[k];
    previous_ = w_n;
    return rep;
  } catch (const StepInterrupted&) {
    // The fluid went back to level n itself; the bodies and the wrenches (changed by every
    // sub-iteration) go back too, so the checkpoint written now is that of the last step.
    restore(level_n);
    throw;
  }
}

// Per body: t, centre (3), velocity (3), angular momentum (3), orientation (w, x, y, z); then
// the last wrenches and the ones before (6 per body, empty before the second step); last, the
// Aitken factor the next step may start from.
std::vector<double> RigidBodyCoupling::save() const {
  std::vector<double> d;
  for (const FreeRigidBody& b : bodies_) {
    const RigidBodyState s = b.body.state();
    d.push_back(s.time);
    for (const Vec3* v : {&s.centre, &s.velocity, &s.angular_momentum}) d.insert(d.end(), v->data(), v->data() + 3);
    d.insert(d.end(), {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()});
  }
  const std::vector<double> w = stacked(wrench_);
  d.insert(d.end(), w.begin(), w.end());
  d.insert(d.end(), previous_.begin(), previous_.end());
  d.push_back(step_.relaxation());
  return d;
}

bool RigidBodyCoupling::restore(const std::vector<double>& d) {
  const std::size_t n = bodies_.size(), state = 14 * n;
  // The last wrench (for the predictor) and the carried relaxation factor came in later
  // versions; checkpoints without them still resume (no predictor history, the default factor).
  const std::size_t tail = d.size() < state ? 0 : d.size() - state;
  const bool has_relaxation = tail == 6 * n + 1 || tail == 12 * n + 1;
  if (tail != 6 * n && tail != 12 * n && !has_relaxation) return false;
  for (std::size_t k = 0; k < n; ++k) {
    const double* s = d.data() + 14 * k;
    RigidBodyState st;
    st.time = s[0];
    st.centre = Vec3(s[1], s[2], s[3]);
    st.velocity = Vec3(s[4], s[5], s[6]);
    st.angular_momentum = Vec3(s[7], s[8], s[9]);
    st.orientation = Quat(s[10], s[11], s[12], s[13]);
    bodies_[k].body.set_state(st);
    const double* w = d.data() + state + 6 * k;
    wrench_[k].force = Vec3(w[0], w[1], w[2]);
    wrench_[k].torque = bodies_[k].size * Vec3(w[3], w[4], w[5]);
  }
  previous_.assign(d.begin() + std::ptrdiff_t(state + 6 * n), d.end() - (has_relaxation ? 1 : 0));
  if (has_relaxation) step_.set_relaxation(d.back());
  place_bodies();
  return true;
}

}  // namespace hibmpm
