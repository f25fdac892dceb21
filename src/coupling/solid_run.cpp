#include "coupling/solid_run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "coupling/load_ramp.hpp"
#include "coupling/run_output.hpp"
#include "io/csv.hpp"
#include "io/vtk.hpp"
#include "solid/mpm_solver.hpp"
#include "solid/verification.hpp"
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

// Solid-only run: the case has bodies but no [grid] and no [fluid] (e.g. the inflation test, paper
// §5.1). Each membrane body is an MPM shell under its internal pressure load, ramped over load.ramp_time
// (smoothly over load.ramp_onset, linearly after); one step of time.dt sub-cycles the solid at its stable step. Output:
// series.csv (pressure and stretch per body), surface.pvd with one .vtp per output step, points.pvd with the material
// points as .vtu, summary.json. The solid is replicated on every rank; rank 0 writes.
class SolidRun {
 public:
  SolidRun(const CaseFile& file, CaseConfig cfg, MPI_Comm comm)
      : file_(file), cfg_(std::move(cfg)), comm_(comm), root_(mpi_rank(comm) == 0), out_(cfg_.output.dir) {
    for (std::size_t i = 0; i < cfg_.bodies.size(); ++i) bodies_.push_back(make_body(cfg_.bodies[i]));
    // Without sub-cycling a step beyond the solid's stable step would blow up: refuse it first.
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const double stable = bodies_[i].solver.stable_dt();
      if (!bodies_[i].cfg.subcycling && cfg_.time.dt > stable)
        throw InputError(
            fmt::format("{}'time.dt' = {:.6g} s exceeds the stable step of body[{}] ('{}'), {:.6g} s, and "
                        "'body[{}].mpm.subcycling' is false; set time.dt <= {:.6g} s or turn "
                        "sub-cycling on",
                        file_.where("time.dt"), cfg_.time.dt, i, bodies_[i].cfg.name, stable, i, stable));
    }
    prepare_output_dir(out_, comm_);
    if (root_) write_file_atomic(out_ / kCaseCopyName, file_.resolved());
  }

  int execute(bool quiet) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> columns = {"step", "substeps"};
    for (const auto& b : bodies_)
      for (const char* q : {"pressure", "stretch", "stretch_volume", "kinetic_energy"})
        columns.push_back(fmt::format("{}.{}", b.cfg.name, q));
    CsvSeries series(comm_, out_ / "series.csv", columns);
    TimeSeries surfaces(comm_, out_, "surface"), points(comm_, out_, "points");
    if (root_) fs::create_directories(out_ / "surfaces"), fs::create_directories(out_ / "points");
    const long long total = std::llround(cfg_.time.end / cfg_.time.dt);
    const long long cap = cfg_.time.max_steps > 0 ? std::min(total, cfg_.time.max_steps) : total;
    Progress progress(!quiet && root_, "step");
    write_output(0, 0.0, surfaces, points);
    std::string status = "completed";
    long long step = 0, substeps = 0;
    double t = 0.0;
    while (step < cap) {
      int sub = 0;
      for (auto& b : bodies_) {
        b.solver.set_pressure(pressure_at(b.cfg, t + cfg_.time.dt));  // the load of the step's end
        sub = std::max(sub, b.cfg.subcycling ? b.solver.advance(cfg_.time.dt) : step_unsubcycled(b, step, t));
      }
      ++step;
      substeps += sub;
      t = double(step) * cfg_.time.dt;
      check_finite(step, t);
      if (step % cfg_.output.csv_every == 0) series.append(t, row(step, sub));
      if (cfg_.output.field_every > 0 && step % cfg_.output.field_every == 0) write_output(step, t, surfaces, points);
      progress.update(step, t, double(step) / double(cap),
                      fmt::format("stretch {:.5f}", stretch(bodies_.front())));
      if (stop_requested(comm_)) {
        status = "interrupted";
        break;
      }
    }
    progress.finish();
    if (cfg_.output.field_every == 0 || step % cfg_.output.field_every) write_output(step, t, surfaces, points);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_summary(status, step, substeps, t, wall);
    if (status == "interrupted")
      throw Interrupted(fmt::format("stopped at step {} (t = {:.6g} s); solid-only runs have no checkpoint, so "
                                    "the output so far is final",
                                    step, t));
    if (root_ && !quiet)
      fmt::print(stderr, "{}: {} after {} step(s) ({} solid sub-steps), t = {:.6g} s, wall {}; results in {}\n",
                 cfg_.name, status, step, substeps, t, format_duration(wall), out_.string());
    return kExitOk;
  }

 private:
  struct Body {
    BodyConfig cfg;
    MpmSolver solver;
    SurfaceMesh reference;
    double r0, V0;
  };

  // Icosphere with about body.triangles triangles (20 f^2), the membrane law of the material keys.
  Body make_body(const BodyConfig& b) const {
    const int freq = std::max(1, int(std::lround(std::sqrt(b.triangles / 20.0))));
    SurfaceMesh mesh = icosphere(freq, b.radius, b.center);
    double edge = 0.0;
    for (const Tri& t : mesh.triangles) edge += (mesh.vertices[t[1]] - mesh.vertices[t[0]]).norm();
    edge /= double(mesh.triangles.size());
    MpmParams prm;
    prm.h = b.cell_size > 0.0 ? b.cell_size : edge;
    prm.grid_anchor = b.center;
    prm.flip = b.flip_ratio;
    prm.cfl = b.cfl;
    prm.local_damping = b.damping;
    MembraneLaw law = MembraneMooneyRivlin{b.c1, b.c2, b.thickness};
    if (b.law == "neo_hookean") law = MembraneNeoHookean{b.surface_modulus};
    const MembraneModel model = b.membrane_model == "edge" ? MembraneModel::Edges : MembraneModel::Triangles;
    MpmSolver solver(mesh, law, b.density * b.thickness, model, prm);
    const double V0 = enclosed_volume(mesh.vertices, mesh.triangles);
    return Body{b, std::move(solver), mesh, b.radius, V0};
  }

  // One solid step of time.dt; the stable step shrinks as the body speeds up or its edges
  // shorten, so a step beyond it ends the run (exit 3) before it can blow up.
  int step_unsubcycled(Body& b, long long step, double t) {
    const double stable = b.solver.stable_dt();
    if (cfg_.time.dt > stable)
      throw NumericalError(
          fmt::format("step {} (t = {:.6g} s): 'time.dt' = {:.6g} s exceeds the stable step of body "
                      "'{}', now {:.6g} s, with sub-cycling off; reduce time.dt or set "
                      "body.mpm.subcycling = true",
                      step + 1, t, cfg_.time.dt, b.cfg.name, stable));
    b.solver.step(cfg_.time.dt);
    return 1;
  }

  static double pressure_at(const BodyConfig& b, double t) {
    return b.pressure * LoadRamp{b.ramp_time, b.ramp_onset}.fraction(t);
  }

  static Vec3 centroid(const std::vector<Vec3>& x) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : x) c += p;
    return c / double(x.size());
  }
  /// Mean vertex distance from the centroid over the initial radius.
  static double stretch(const Body& b) {
    const auto& x = b.solver.points().x;
    const Vec3 c = centroid(x);
    double r = 0.0;
    for (const Vec3& p : x) r += (p - c).norm();
    return r / double(x.size()) / b.r0;
  }
  static double volume_stretch(const Body& b) {
    return std::cbrt(enclosed_volume(b.solver.points().x, b.solver.triangles()) / b.V0);
  }

  void check_finite(long long step, double t) const {
    for (const auto& b : bodies_)
      for (const Vec3& x : b.solver.points().x)
        if (!x.allFinite())
          throw NumericalError(fmt::format("body '{}': a material point position is not finite at step {} (t = "
                                           "{:.6g} s); lower body.mpm.cfl or raise body.mpm.damping",
                                           b.cfg.name, step, t));
  }

  std::vector<double> row(long long step, int sub) const {
    std::vector<double> r = {double(step), double(sub)};
    for (const auto& b : bodies_) {
      r.push_back(b.solver.pressure());
      r.push_back(stretch(b));
      r.push_back(volume_stretch(b));
      r.push_back(b.solver.kinetic_energy());
    }
    return r;
  }

  void write_output(long long step, double t, TimeSeries& surfaces, TimeSeries& points) const {
    // A failed write on any rank stops every rank (exit 2), no rank waits in a collective.
    run_collectively(comm_, [&] {
      if (!root_) return;
      for (const auto& b : bodies_) {
        const MaterialPoints& p = b.solver.points();
        std::vector<double> vel(3 * p.size()), disp(3 * p.size());
        for (std::size_t i = 0; i < p.size(); ++i)
          for (int d = 0; d < 3; ++d)
            vel[3 * i + d] = p.v[i][d], disp[3 * i + d] = p.x[i][d] - b.reference.vertices[i][d];
        const DataArrays data = {{"velocity", {vel, 3}}, {"displacement", {disp, 3}}, {"mass", {p.m, 1}}};
        const fs::path vtp = out_ / "surfaces" / fmt::format("{}_{:06d}.vtp", b.cfg.name, step);
        write_vtp(vtp, p.x, b.solver.triangles(), data);
        surfaces.add(t, vtp);
        const fs::path vtu = out_ / "points" / fmt::format("{}_{:06d}.vtu", b.cfg.name, step);
        write_vtu_points(vtu, p.x, data);
        points.add(t, vtu);
      }
    });
  }

  void write_summary(const std::string& status, long long steps, long long substeps, double t, double wall) const {
    // A failed write on any rank stops every rank (exit 2), no rank waits in a collective.
    run_collectively(comm_, [&] {
      if (!root_) return;
      Json s = Json::object();
      s["case"] = cfg_.name;
      s["description"] = cfg_.description;
      s["case_file"] = fs::absolute(file_.file()).string();
      s["hibmpm"] = fmt::format("{} ({})", version(), git_commit());
      s["status"] = status;
      s["mode"] = "solid-only";
      s["ranks"] = mpi_size(comm_);
      s["threads_per_rank"] = omp_get_max_threads();
      s["steps"] = (double)steps;
      s["solid_substeps"] = (double)substeps;
      s["time_s"] = t;
      s["wall_s"] = wall;
      Json bodies = Json::array();
      for (const auto& b : bodies_) {
        Json j = Json::object();
        j["name"] = b.cfg.name;
        j["triangles"] = (double)b.solver.triangles().size();
        j["material_points"] = (double)b.solver.points().size();
        j["pressure_Pa"] = b.solver.pressure();
        const double l = stretch(b);
        j["stretch"] = l;
        j["stretch_volume"] = volume_stretch(b);
        j["kinetic_energy_J"] = b.solver.kinetic_energy();
        if (b.cfg.law == "mooney_rivlin") {  // the analytic thin-sphere pressure at the reached stretch
          j["thin_sphere_pressure_Pa"] =
              balloon_pressure(MembraneMooneyRivlin{b.cfg.c1, b.cfg.c2, b.cfg.thickness}, b.r0, l);
        }
        bodies.push_back(j);
      }
      s["bodies"] = bodies;
      write_file_atomic(out_ / "summary.json", s.dump() + "\n");
    });
  }

  const CaseFile& file_;
  CaseConfig cfg_;
  MPI_Comm comm_;
  bool root_;
  fs::path out_;
  std::vector<Body> bodies_;
};

}  // namespace

int run_solid_case(const CaseFile& file, CaseConfig cfg, MPI_Comm comm, bool quiet) {
  SolidRun run(file, std::move(cfg), comm);
  return run.execute(quiet);
}

}  // namespace hibmpm
