#include "coupling/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "coupling/flow_bodies.hpp"
#include "coupling/run_output.hpp"
#include "coupling/setup.hpp"
#include "coupling/solid_run.hpp"
#include "fluid/solver.hpp"
#include "grid/metrics.hpp"
#include "io/case_config.hpp"
#include "io/case_schema.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/vtk.hpp"
#include "util/atomic_file.hpp"
#include "util/collective.hpp"
#include "util/errors.hpp"
#include "util/json.hpp"
#include "util/progress.hpp"
#include "util/signals.hpp"
#include "util/version.hpp"

namespace hibmpm {

namespace fs = std::filesystem;

namespace {

constexpr const char* kCheckpointName = "checkpoint.bin";
constexpr int kSteadyChunk = 50;  // pseudo iterations between progress/checkpoint/signal checks

BoundaryKind solver_kind(const FaceCondition& c) {
  switch (c.kind) {
    case FaceKind::wall: return BoundaryKind::no_slip;
    case FaceKind::moving_wall: return BoundaryKind::moving_wall;
    case FaceKind::inflow: return c.parabolic ? BoundaryKind::inflow_parabolic : BoundaryKind::inflow_uniform;
    case FaceKind::outflow: return BoundaryKind::outflow;
    case FaceKind::convective: return BoundaryKind::convective_outflow;
    case FaceKind::slip: return BoundaryKind::slip;
    case FaceKind::periodic: return BoundaryKind::periodic;
  }
  return BoundaryKind::no_slip;
}

BoundaryConditions solver_boundaries(const CaseConfig& c, const CaseFile& file, const Scaling& s) {
  BoundaryConditions b;
  for (int f = 0; f < 6; ++f) {
    const FaceConfig& fc = c.faces[f];
    if (!fc.patches.empty())
      throw InputError(fmt::format("{}boundary patches are not supported by the flow solver yet; give '{}' one "
                                   "condition for the whole face",
                                   file.where(fmt::format("boundary.{}.patch", face_names()[f])),
                                   "boundary." + face_names()[f]));
    BoundaryCondition& bc = b.face[f];
    bc.kind = solver_kind(fc.condition);
    bc.velocity = fc.condition.velocity / s.velocity;
    bc.pressure = fc.condition.pressure / s.pressure();
  }
  return b;
}

FluidParams solver_params(const CaseConfig& c, const Scaling& s) {
  FluidParams p;
  p.reynolds = s.reynolds(c.fluid.viscosity);
  p.beta = c.solver.beta;
  p.body_force = c.fluid.body_force * s.length / (s.velocity * s.velocity);
  p.eps4_continuity = c.solver.dissipation;
  p.eps4_momentum = c.solver.momentum_dissipation;
  p.cfl = c.solver.cfl;
  p.vnn = c.solver.vnn;
  p.residual_smoothing = c.solver.residual_smoothing;
  p.smoothing_fallback_cfl = c.solver.smoothing_fallback_cfl;
  p.multigrid_levels = c.solver.multigrid_levels;
  p.multigrid_cycle = c.solver.multigrid_cycle == "w" ? 2 : 1;
  p.multigrid_freeze_gaps = c.solver.multigrid_freeze_gaps;
  p.multigrid_coarsest_iterations = c.solver.multigrid_coarsest_iterations;
  p.multigrid_coarsest_cfl = c.solver.multigrid_coarsest_cfl;
  p.max_pseudo_iterations = c.solver.max_pseudo_iterations;
  p.tol_divergence = c.solver.div_tol;
  p.tol_residual_rel = c.solver.rel_tol;
  p.tol_residual_abs = c.solver.abs_tol;
  p.tol_update = c.solver.update_tol;
  return p;
}

// A monitor samples the node nearest to its position (owned by one rank).
struct Probe {
  std::string name;
  std::vector<int> components;  // 0 = p, 1..3 = u, v, w
  Int3 node{0, 0, 0};
  int owner = 0;
};

std::vector<Probe> locate_probes(const CaseConfig& c, const Grid& si_grid) {
  std::vector<Probe> probes;
  for (const auto& m : c.monitors) {
    double best = std::numeric_limits<double>::max();
    Int3 node{0, 0, 0};
    for_each(si_grid.owned(), [&](int i, int j, int k) {
      const double d = (si_grid.x(i, j, k) - m.position).squaredNorm();
      if (d < best) best = d, node = {i, j, k};
    });
    struct {
      double d;
      int rank;
    } local{best, mpi_rank(si_grid.comm())}, global{};
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE_INT, MPI_MINLOC, si_grid.comm());
    MPI_Bcast(node.data(), 3, MPI_INT, global.rank, si_grid.comm());
    Probe p{m.name, {}, node, global.rank};
    for (const auto& q : m.quantities) p.components.push_back(q == "p" ? 0 : q == "u" ? 1 : q == "v" ? 2 : 3);
    probes.push_back(p);
  }
  return probes;
}

class Run {
 public:
  Run(const RunOptions& opt, MPI_Comm comm) : comm_(comm), root_(mpi_rank(comm) == 0), resume_(!opt.resume_dir.empty()) {
    const fs::path case_path = resume_ ? fs::path(opt.resume_dir) / kCaseCopyName : fs::path(opt.case_file);
    if (resume_ && !fs::exists(case_path))
      throw InputError(fmt::format("--resume {}: no {} there; is it the output folder of a run?", opt.resume_dir,
                                   kCaseCopyName));
    file_ = std::make_unique<CaseFile>(CaseFile::load(case_path, opt.overrides));
    cfg_ = build_case_config(*file_);
    if (resume_) cfg_.output.dir = opt.resume_dir;
    else if (!opt.out_dir.empty()) cfg_.output.dir = opt.out_dir;
    if (cfg_.solid_only)
      throw InputError(
          fmt::format("--resume {}: solid-only runs write no checkpoint and cannot be resumed; run the "
                      "case again",
                      opt.resume_dir));
    out_ = cfg_.output.dir;

    GridRecipe recipe;
    try {
      recipe = make_grid_recipe(cfg_.grid);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}{}", file_->where("grid.type"), e.what()));
    }
    // The scaling needs the domain size and the bodies (checked here, before anything is written).
    const Aabb domain = domain_box(recipe);
    CaseBodies bodies = case_bodies(*file_, cfg_, domain);
    Vec3 extent = domain.hi - domain.lo;
    for (int d = 0; d < 3; ++d)  // a periodic axis spans its whole period, not just the stored nodes
      if (recipe.layout.periodic[d]) extent[d] = std::max(extent[d], recipe.layout.period_shift[d].norm());
    scale_ = choose_scaling(cfg_, extent, bodies.length, bodies.speed);
    try {
      si_grid_ = std::make_unique<Grid>(comm_, recipe.layout, recipe.map);
      GridLayout unit = recipe.layout;
      for (auto& s : unit.period_shift) s /= scale_.length;
      const double L = scale_.length;
      grid_ = std::make_unique<Grid>(comm_, unit, [&](int i, int j, int k) { return Vec3(recipe.map(i, j, k) / L); });
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}{}", file_->where("grid.nodes"), e.what()));
    }
    bodies_ = std::make_unique<FlowBodies>(cfg_, scale_, *grid_, std::move(bodies));
    prepare_output_dir(out_, comm_);
    metrics_ = std::make_unique<Metrics>(*grid_);
    check_cell_volumes();
    FluidParams params = solver_params(cfg_, scale_);
    params.ib_volume_flux_correction = bodies_->volume_flux_correction();
    solver_ = std::make_unique<FluidSolver>(*grid_, *metrics_, params, solver_boundaries(cfg_, *file_, scale_));
    solver_->set_interrupt_check([comm = comm_] { return stop_requested(comm); });
    probes_ = locate_probes(cfg_, *si_grid_);
    if (root_ && !resume_) write_file_atomic(out_ / kCaseCopyName, file_->resolved());
  }

  int execute(bool quiet) {
    const auto t0 = std::chrono::steady_clock::now();
    // Bodies are placed before the initial boundary values (they set the IB nodes).
    if (resume_) {
      restore();
      bodies_->update(*solver_, solver_->time());
    } else {
      bodies_->update(*solver_, solver_->time());
      if (cfg_.fluid.initial_wall_shear) set_wall_shear();
      solver_->initialize();
    }
    bodies_->sample(*solver_);
    // Steady runs count pseudo iterations where unsteady runs count steps.
    std::vector<std::string> columns = {cfg_.time.steady ? "pseudo_iteration" : "step", "pseudo_iterations",
                                        "residual", "divergence"};
    for (const auto& p : probes_)
      for (int c : p.components) columns.push_back(fmt::format("{}.{}", p.name, "puvw"[c]));
    for (const auto& c : bodies_->columns()) columns.push_back(c);
    series_ = std::make_unique<CsvSeries>(resume_ ? CsvSeries::resume(comm_, out_ / "series.csv", columns, sim_time())
                                                  : CsvSeries(comm_, out_ / "series.csv", columns));
    if (cfg_.output.pseudo_history) open_pseudo_history();
    if (cfg_.output.coupling_history) open_coupling_history();
    writer_ = std::make_unique<StructuredWriter>(*si_grid_, out_ / "fields", "fields");
    pvd_ = std::make_unique<TimeSeries>(comm_, out_, "fields");
    if (bodies_->count() > 0) surface_pvd_ = std::make_unique<TimeSeries>(comm_, out_, "surface");
    if (resume_) replay_pvd();
    si_fields_ = std::make_unique<FlowState>(*si_grid_, "si_");

    Progress progress(!quiet && root_, cfg_.time.steady ? "iteration" : "step");
    if (!resume_) write_fields(solver_->step_count());
    StepReport last;
    std::string status = "completed";
    if (cfg_.time.steady) {
      status = run_steady(progress, last);
    } else {
      status = run_unsteady(progress, last);
    }
    progress.finish();
    // The final state is always written; a steady run numbers its outputs by pseudo iteration.
    const long long index = cfg_.time.steady ? total_pseudo_ : solver_->step_count();
    const bool written =
        cfg_.time.steady ? index == 0 : cfg_.output.field_every > 0 && index % cfg_.output.field_every == 0;
    if (status != "interrupted" && !written) write_fields(index);
    save_checkpoint();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_summary(status, last, wall);
    if (status == "interrupted")
      throw Interrupted(
          fmt::format("stopped at step {} (t = {:.6g} s){}; checkpoint written; continue with `hibmpm run --resume {}`",
                      solver_->step_count(), sim_time(),
                      abandoned_ < 0 ? ""
                                     : fmt::format("; step {} was abandoned after {} pseudo iterations",
                                                   solver_->step_count() + 1, abandoned_),
                      out_.string()));
    if (root_ && !quiet)
      fmt::print(stderr, "{}: {} after {}, wall {}; results in {}\n", cfg_.name, status,
                 cfg_.time.steady ? fmt::format("{} pseudo iterations", total_pseudo_)
                                  : fmt::format("{} step(s), t = {:.6g} s", solver_->step_count(), sim_time()),
                 format_duration(wall), out_.string());
    return kExitOk;
  }

 private:
  double sim_time() const { return solver_->time() * scale_.time(); }

  // fluid.initial = "wall_shear": u = U_lo + (U_hi - U_lo) s, s the position between the two
  // moving walls (0 at the low one), the steady flow they drive; pressure 0.
  void set_wall_shear() {
    const int d = cfg_.shear_axis();
    const Vec3 lo = cfg_.faces[2 * d].condition.velocity / scale_.velocity;
    const Vec3 hi = cfg_.faces[2 * d + 1].condition.velocity / scale_.velocity;
    double range[2] = {1e300, 1e300};  // min x_d and min -x_d
    for_each(grid_->owned(), [&](int i, int j, int k) {
      range[0] = std::min(range[0], grid_->x(i, j, k)[d]);
      range[1] = std::min(range[1], -grid_->x(i, j, k)[d]);
    });
    MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_DOUBLE, MPI_MIN, comm_);
    auto shear = [&](const Vec3& x) {
      const double s = (x[d] - range[0]) / (-range[1] - range[0]);
      return Vec3(lo + s * (hi - lo));
    };
    FlowState& q = solver_->state();
    for_each(grid_->owned(), [&](int i, int j, int k) {
      const Vec3 u = shear(grid_->x(i, j, k));
      q.p(i, j, k) = 0.0;
      q.u(i, j, k) = u[0];
      q.v(i, j, k) = u[1];
      q.w(i, j, k) = u[2];
    });
    q.exchange();
    bodies_->start_with_flow(shear);
  }

  // output.pseudo_history: a row per convergence test of every fluid solve. Its time is that of the
  // step being solved, so a resume drops the rows of the steps it recomputes.
  void open_pseudo_history() {
    const std::vector<std::string> columns = {cfg_.time.steady ? "pseudo_iteration" : "step",
                                              "solve",
                                              "iteration",
                                              "residual",
                                              "residual_rel",
                                              "divergence",
                                              "update",
                                              "converged",
                                              "tolerance_factor",
                                              "worst_i",
                                              "worst_j",
                                              "worst_k",
                                              "worst_x",
                                              "worst_y",
                                              "worst_z"};
    const fs::path path = out_ / "pseudo_history.csv";
    history_ = std::make_unique<CsvSeries>(resume_ ? CsvSeries::resume(comm_, path, columns, sim_time())
                                                   : CsvSeries(comm_, path, columns));
    solver_->set_iteration_observer([this](const PseudoIterationRecord& r) {
      const bool steady = cfg_.time.steady;
      // A steady run's chunks each start with the test its previous chunk ended on, and each
      // chunk's test is relative to its own start: the history is relative to the run's.
      if (steady && r.iteration == 0 && total_pseudo_ > 0) return;
      if (steady && history_step_ < 0) history_reference_ = r.residual;
      const double reference = steady ? history_reference_ : r.reference;
      const long long step = steady ? total_pseudo_ + r.iteration : solver_->step_count() + 1;
      if (step != history_step_) {
        history_step_ = step;
        history_solve_ = 0;
      } else if (r.iteration == 0) {
        ++history_solve_;  // a coupling sub-iteration's solve of the same step
      }
      const Vec3 x = r.worst_x * scale_.length;
      // The step's end time as the solver will hold it (the same operations), so that a resume at
      // it keeps the rows of its own step.
      const double t = steady ? sim_time() : (solver_->time() + cfg_.time.dt / scale_.time()) * scale_.time();
      history_->append(
          t, {double(step), double(history_solve_), double(steady ? step : r.iteration), r.residual,
              reference > 0.0 ? r.residual / reference : 0.0, r.divergence, r.update, r.converged ? 1.0 : 0.0,
              r.tolerance_factor, double(r.worst[0]), double(r.worst[1]), double(r.worst[2]), x[0], x[1], x[2]});
    });
  }

  // output.coupling_history: a row per coupling sub-iteration, written after its step (at the
  // step's time, so a resume drops the rows of the steps it recomputes).
  void open_coupling_history() {
    const std::vector<std::string> columns = {
        "step", "sub_iteration", "pseudo_iterations", "residual_rel", "interface_change", "relaxation", "converged"};
    const fs::path path = out_ / "coupling_history.csv";
    coupling_history_ = std::make_unique<CsvSeries>(resume_ ? CsvSeries::resume(comm_, path, columns, sim_time())
                                                            : CsvSeries(comm_, path, columns));
  }

  void append_coupling_history() {
    const CouplingReport& r = bodies_->last_coupling();
    const double step = double(solver_->step_count());
    for (std::size_t k = 0; k < r.sub_iterations.size(); ++k) {
      const CouplingSubIteration& s = r.sub_iterations[k];
      const bool last = k + 1 == r.sub_iterations.size();
      coupling_history_->append(
          sim_time(), {step, double(k), double(s.pseudo_iterations), s.residual_rel, s.interface_change, s.relaxation,
                       !last || !r.converged ? 0.0
                       : r.fluid_limited     ? 2.0
                                             : 1.0});
    }
  }

  // A left-handed or folded grid gives non-positive dual-cell volumes: refuse it.
  void check_cell_volumes() const {
    struct {
      double v;
      int rank;
    } local{std::numeric_limits<double>::max(), mpi_rank(comm_)}, worst{};
    Int3 at{0, 0, 0};
    for_each(grid_->owned(), [&](int i, int j, int k) {
      if (metrics_->volume(i, j, k) < local.v) local.v = metrics_->volume(i, j, k), at = {i, j, k};
    });
    MPI_Allreduce(&local, &worst, 1, MPI_DOUBLE_INT, MPI_MINLOC, comm_);
    MPI_Bcast(at.data(), 3, MPI_INT, worst.rank, comm_);
    if (worst.v <= 0.0)
      throw InputError(fmt::format("{}the grid has a non-positive cell volume at node (i, j, k) = ({}, {}, {}): it "
                                   "is left-handed or folded there (swap two index directions or fix the grid)",
                                   file_->where(cfg_.grid.type == "plot3d" ? "grid.file" : "grid.type"), at[0],
                                   at[1], at[2]));
  }

  std::string run_unsteady(Progress& progress, StepReport& last) {
    const double dt = cfg_.time.dt / scale_.time();
    const long long total = std::llround(cfg_.time.end / cfg_.time.dt);
    const long long cap = cfg_.time.max_steps > 0 ? std::min(total, cfg_.time.max_steps) : total;
    while (solver_->step_count() < cap) {
      try {
        last = bodies_->advance(*solver_, dt);
      } catch (const StepInterrupted& e) {
        abandoned_ = e.pseudo_iterations;
        return "interrupted";
      }
      bodies_->sample(*solver_);
      announce_smoothing_fallback(progress);
      total_pseudo_ += last.pseudo_iterations;
      if (coupling_history_) append_coupling_history();
      after_step(last);
      progress.update(solver_->step_count(), sim_time(), double(solver_->step_count()) / double(cap),
                      fmt::format("res {:.2e}  div {:.1e}  it {}", last.residual, last.divergence,
                                  last.pseudo_iterations));
      if (stop_requested(comm_)) return "interrupted";
      if (!bodies_->stop_reason().empty()) return bodies_->stop_reason();
    }
    return "completed";
  }

  std::string run_steady(Progress& progress, StepReport& last) {
    const int budget = cfg_.solver.max_pseudo_iterations;
    double first = -1.0;
    while (total_pseudo_ < budget) {
      last = solver_->solve_steady(std::min(kSteadyChunk, budget - int(total_pseudo_)), 0.0);
      bodies_->sample(*solver_);
      if (first < 0) first = last.residual0;
      total_pseudo_ += last.pseudo_iterations;
      pseudo_step_ += 1;
      const double drop = first > 0 ? last.residual / first : 0.0;
      series_->append(sim_time(), sample_row(double(total_pseudo_), last));
      const double target = std::log(cfg_.solver.rel_tol), now = drop > 0 ? std::log(drop) : target;
      progress.update(total_pseudo_, sim_time(), std::max(double(total_pseudo_) / budget, now / target),
                      fmt::format("res {:.2e} (drop {:.1e})  div {:.1e}", last.residual, drop, last.divergence));
      // Converged by the relative drop, or by the solver's own test (the absolute residual
      // tolerance solver.abs_tol), which ends a chunk before its first iteration: without this
      // the loop would append the same row for ever.
      if ((drop <= cfg_.solver.rel_tol && last.divergence <= cfg_.solver.div_tol) || last.converged) {
        last.converged = true;
        return "converged";
      }
      if (stop_requested(comm_)) return "interrupted";
    }
    return "not converged within solver.max_pseudo_iterations";
  }

  void announce_smoothing_fallback(Progress& progress) {
    const auto& f = solver_->smoothing_fallback();
    if (!f || fallback_announced_) return;
    fallback_announced_ = true;
    if (root_)
      progress.note(fmt::format(
          "step {} (t = {:.6g} s) was redone with residual smoothing at CFL {} "
          "(solver.smoothing_fallback_cfl), kept from there on; after {} pseudo iterations "
          "the unsmoothed iteration had failed: {}",
          f->step, f->start_time * scale_.time(), cfg_.solver.smoothing_fallback_cfl, f->failed_iterations, f->reason));
  }

  void after_step(const StepReport& r) {
    const long long n = solver_->step_count();
    if (n % cfg_.output.csv_every == 0) series_->append(sim_time(), sample_row(double(n), r));
    if (cfg_.output.field_every > 0 && n % cfg_.output.field_every == 0) write_fields(n);
    if (cfg_.output.checkpoint_every > 0 && n % cfg_.output.checkpoint_every == 0) save_checkpoint();
  }

  std::vector<double> sample_row(double step, const StepReport& r) const {
    std::vector<double> row = {step, double(r.pseudo_iterations), r.residual, r.divergence};
    const FlowState& q = solver_->state();
    for (const auto& p : probes_) {
      for (int c : p.components) {
        double v = 0.0;
        if (mpi_rank(comm_) == p.owner)
          v = q[c](p.node[0], p.node[1], p.node[2]) * (c == 0 ? scale_.pressure() : scale_.velocity);
        MPI_Bcast(&v, 1, MPI_DOUBLE, p.owner, comm_);
        row.push_back(v);
      }
    }
    bodies_->append_values(row);
    return row;
  }

  void write_fields(long long step) {
    // A failed write on any rank stops every rank (exit 2), no rank waits in a collective.
    run_collectively(comm_, [&] {
      const FlowState& q = solver_->state();
      for (int c = 0; c < 4; ++c) {
        const double s = c == 0 ? scale_.pressure() : scale_.velocity;
        const double* src = q[c].data();
        double* dst = (*si_fields_)[c].data();
        for (std::size_t o = 0; o < q[c].size(); ++o) dst[o] = s * src[o];
      }
      si_fields_->exchange();
      const auto file = writer_->write(int(step), {{"pressure", si_fields_->p}},
                                       {{"velocity", {si_fields_->u, si_fields_->v, si_fields_->w}}});
      pvd_->add(sim_time(), file);
      if (surface_pvd_) bodies_->write_surfaces(out_, step, sim_time(), *surface_pvd_);
      outputs_.emplace_back(sim_time(), step);
    });
  }

  // After a resume the .pvd is rebuilt from the outputs recorded in the checkpoint.
  void replay_pvd() {
    for (const auto& [t, n] : outputs_) {
      pvd_->add(t, out_ / "fields" / fmt::format("fields_{:06d}.pvts", n));
      if (surface_pvd_)
        for (const auto& name : bodies_->names()) surface_pvd_->add(t, FlowBodies::surface_file(out_, name, n));
    }
  }

  void save_checkpoint() {
    // A failed write on any rank stops every rank (exit 2), no rank waits in a collective.
    run_collectively(comm_, [&] {
      Checkpoint c;
      c.time = solver_->time();
      c.step = solver_->step_count();
      const FluidHistory h = solver_->history();
      const auto& f = h.smoothing_fallback;
      c.add("history", {h.dt_prev, h.have_nm1 ? 1.0 : 0.0, double(total_pseudo_), double(pseudo_step_),
                        f ? double(f->step) : 0.0, f ? f->start_time : 0.0, f ? double(f->failed_iterations) : 0.0});
      const char* names[4] = {"p", "u", "v", "w"};
      for (int comp = 0; comp < 4; ++comp) {
        c.add(fmt::format("q.{}", names[comp]), solver_->state()[comp].gather());
        c.add(fmt::format("qn.{}", names[comp]), solver_->level_n()[comp].gather());
        c.add(fmt::format("qnm1.{}", names[comp]), solver_->level_nm1()[comp].gather());
      }
      std::vector<double> times, steps;
      for (const auto& [t, n] : outputs_) times.push_back(t), steps.push_back(double(n));
      c.add("output_times", times);
      c.add("output_steps", steps);
      if (bodies_->coupled()) c.add("rigid_bodies", bodies_->checkpoint());
      if (root_) write_checkpoint(out_ / kCheckpointName, c);
    });
  }

  void restore() {
    const fs::path file = out_ / kCheckpointName;
    // Every rank reads the (small to moderate) checkpoint; scatter uses rank 0's copy.
    const Checkpoint c = read_checkpoint(file);
    const auto& h = c.array("history", file);
    if (h.size() < 4) throw InputError(fmt::format("checkpoint '{}' has a malformed history", file.string()));
    FlowState q(*grid_, "r_"), qn(*grid_, "rn_"), qnm1(*grid_, "rnm1_");
    const char* names[4] = {"p", "u", "v", "w"};
    const std::size_t expect = std::size_t(grid_->node_count());
    for (int comp = 0; comp < 4; ++comp) {
      for (auto [prefix, state] : {std::pair{"q", &q}, std::pair{"qn", &qn}, std::pair{"qnm1", &qnm1}}) {
        const auto& a = c.array(fmt::format("{}.{}", prefix, names[comp]), file);
        if (a.size() != expect)
          throw InputError(fmt::format("checkpoint '{}' holds {} nodes but the case's grid has {}", file.string(),
                                       a.size(), expect));
        (*state)[comp].scatter(a);
      }
    }
    std::optional<SmoothingFallback> fallback;  // checkpoints before the fallback existed hold 4 values
    if (h.size() >= 7 && h[4] > 0.0)
      fallback = SmoothingFallback{int(h[4]), h[5], int(h[6]), "taken before the restart from the checkpoint"};
    fallback_announced_ = fallback.has_value();
    solver_->restore(q, qn, qnm1, {h[0], h[1] != 0.0, fallback}, c.time, int(c.step));
    total_pseudo_ = (long long)h[2];
    pseudo_step_ = (long long)h[3];
    const auto& times = c.array("output_times", file);
    const auto& steps = c.array("output_steps", file);
    for (std::size_t o = 0; o < times.size() && o < steps.size(); ++o)
      outputs_.emplace_back(times[o], (long long)steps[o]);
    if (bodies_->coupled()) bodies_->restore(c.array("rigid_bodies", file), file);
  }

  void write_summary(const std::string& status, const StepReport& last, double wall) {
    // A failed write on any rank stops every rank (exit 2), no rank waits in a collective.
    run_collectively(comm_, [&] {
      if (!root_) return;
      Json s = Json::object();
      s["case"] = cfg_.name;
      s["description"] = cfg_.description;
      s["case_file"] = fs::absolute(file_->file()).string();
      s["hibmpm"] = fmt::format("{} ({})", version(), git_commit());
      s["status"] = status;
      Json grid = Json::object();
      grid["type"] = cfg_.grid.type;
      grid["nodes"] = Json::Array{cfg_.grid.nodes[0], cfg_.grid.nodes[1], cfg_.grid.nodes[2]};
      grid["node_count"] = (double)grid_->node_count();
      const Int3 rg = grid_->rank_grid();
      grid["rank_grid"] = Json::Array{rg[0], rg[1], rg[2]};
      // Which specialisation of the flux kernels ran (Metrics::rectilinear, Metrics::uniform).
      grid["metric_kernel"] = metric_kind_name(metric_kind(*metrics_));
      s["grid"] = grid;
      s["ranks"] = mpi_size(comm_);
      s["threads_per_rank"] = omp_get_max_threads();
      Json sc = Json::object();
      sc["length_m"] = scale_.length;
      sc["velocity_m_per_s"] = scale_.velocity;
      sc["density_kg_per_m3"] = scale_.density;
      sc["time_s"] = scale_.time();
      sc["pressure_Pa"] = scale_.pressure();
      sc["reynolds"] = scale_.reynolds(cfg_.fluid.viscosity);
      s["scaling"] = sc;
      s["steady"] = cfg_.time.steady;
      s["steps"] = solver_->step_count();
      s["pseudo_iterations"] = (double)total_pseudo_;
      s["time_s"] = sim_time();
      s["wall_s"] = wall;
      Json m = Json::object();
      m["residual"] = last.residual;
      m["divergence"] = last.divergence;
      m["converged"] = last.converged;
      s["final"] = m;
      if (const auto& f = solver_->smoothing_fallback()) {
        Json fb = Json::object();
        fb["step"] = f->step;
        fb["start_time_s"] = f->start_time * scale_.time();
        fb["failed_pseudo_iterations"] = f->failed_iterations;
        fb["cfl"] = cfg_.solver.smoothing_fallback_cfl;
        fb["reason"] = f->reason;
        s["smoothing_fallback"] = fb;
      } else {
        s["smoothing_fallback"] = Json();
      }
      if (bodies_->count() > 0) s["immersed_boundary"] = bodies_->summary();
      write_file_atomic(out_ / "summary.json", s.dump() + "\n");
    });
  }

  MPI_Comm comm_;
  bool root_, resume_;
  std::unique_ptr<CaseFile> file_;
  CaseConfig cfg_;
  fs::path out_;
  Scaling scale_;
  std::unique_ptr<Grid> si_grid_, grid_;
  std::unique_ptr<Metrics> metrics_;
  std::unique_ptr<FluidSolver> solver_;
  std::vector<Probe> probes_;
  std::unique_ptr<CsvSeries> series_, history_, coupling_history_;
  long long history_step_ = -1;   // step (steady: pseudo iteration) of the last pseudo-history row
  int history_solve_ = 0;         // its fluid solve within the step
  bool fallback_announced_ = false;
  double history_reference_ = 0;  // a steady run's first residual (residual_rel divides by it)
  std::unique_ptr<StructuredWriter> writer_;
  std::unique_ptr<TimeSeries> pvd_, surface_pvd_;
  std::unique_ptr<FlowBodies> bodies_;
  std::unique_ptr<FlowState> si_fields_;
  int abandoned_ = -1;  // pseudo iterations of a step a stop request abandoned (-1: none)
  std::vector<std::pair<double, long long>> outputs_;  // (time in s, step) of every field output
  long long total_pseudo_ = 0, pseudo_step_ = 0;
};

}  // namespace

int run_case(const RunOptions& options, MPI_Comm comm) {
  if (options.resume_dir.empty()) {  // a solid-only case (no [grid], no [fluid]) has its own driver
    const CaseFile file = CaseFile::load(options.case_file, options.overrides);
    CaseConfig cfg = build_case_config(file);
    if (!options.out_dir.empty()) cfg.output.dir = options.out_dir;
    if (cfg.solid_only) return run_solid_case(file, std::move(cfg), comm, options.quiet);
  }
  Run run(options, comm);
  return run.execute(options.quiet);
}

}  // namespace hibmpm
