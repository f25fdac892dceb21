// The command line as a user meets it: exit codes, messages naming file, line
// and key, nothing written on bad input, output files of a run, resume.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <chrono>
#include <thread>

#include "io/checkpoint.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

// hibmpm with `args`, on `ranks` MPI ranks (1: without mpiexec).
Result run(const std::string& args, int ranks = 1) {
  const std::string launcher =
      ranks > 1 ? std::string(HIBMPM_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks) + " " : "";
  const std::string cmd = launcher + HIBMPM_EXE + " " + args + " 2>&1";
  Result r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path scratch() {
  const char* tmp = std::getenv("HIBMPM_TEST_TMP");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / "cli";
  fs::create_directories(dir);
  return dir;
}

fs::path shipped(const std::string& name) { return fs::path(HIBMPM_SOURCE_DIR) / "cases" / name; }

int count_lines(const fs::path& p) {
  std::ifstream in(p);
  std::string l;
  int n = 0;
  while (std::getline(in, l)) ++n;
  return n;
}

std::string slurp(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

// Starts hibmpm with `args` (under mpiexec for ranks > 1), sends SIGINT to it (or to mpiexec,
// which forwards it) once `ready()` holds (polled for at most 30 s) and returns the exit code
// (-1 if it did not exit normally) and the output.
Result interrupt_when(const std::vector<std::string>& args, const std::function<bool()>& ready, int ranks = 1) {
  const fs::path log = scratch() / ("interrupt_" + std::to_string(getpid()) + ".log");
  const pid_t pid = fork();
  if (pid < 0) return {-1, "fork failed"};
  if (pid == 0) {
    std::vector<std::string> full;
    if (ranks > 1) full = {HIBMPM_MPIEXEC, "--oversubscribe", "-np", std::to_string(ranks)};
    full.push_back(HIBMPM_EXE);
    full.insert(full.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : full) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (FILE* f = std::freopen(log.c_str(), "w", stdout)) dup2(fileno(f), STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  for (int wait = 0; wait < 300 && !ready(); ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(log)};
}

// The settling cases run unsmoothed at CFL 2.8, which needs about d/h 5 or more: on the
// coarse test grids (d/h 2-3) their multigrid iteration diverges or stalls, and the smoothed
// scheme converges (docs/performance.md, "Residual smoothing in the settling cases").
const std::string kSmoothed = " --set solver.residual_smoothing=true --set solver.cfl=4.0";

// A short periodic-channel run: small grid, few steps.
const std::string kShortChannel =
    "--set grid.nodes=[4,4,17] --set time.max_steps=6 --set output.field_every=3 --set output.checkpoint_every=2 "
    "--set solver.max_pseudo_iterations=60";

// Runs `run_args` (case and options) to 3 steps in `part`, resumes it to 6 steps, and expects
// the state to equal `full`'s (the same run to 6 steps without a stop) bit for bit.
void expect_resume_matches(const std::string& run_args, const fs::path& full, const fs::path& part) {
  Result r = run("run " + run_args + " --quiet --out " + part.string() + " --set time.max_steps=3");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("run --resume " + part.string() + " --quiet --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto a = hibmpm::read_checkpoint(full / "checkpoint.bin");
  const auto b = hibmpm::read_checkpoint(part / "checkpoint.bin");
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  for (const char* name : {"q.p", "q.u", "q.v", "q.w", "qnm1.u"})
    EXPECT_EQ(a.array(name, full), b.array(name, part)) << name;
}

}  // namespace

TEST(Cli, CheckPrintsTheResolvedCase) {
  const Result r = run("check " + shipped("lid_cavity.toml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[solver]"), std::string::npos);
  EXPECT_NE(r.output.find("beta = 2.0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[boundary.zmax]\nkind = \"moving_wall\""), std::string::npos) << r.output;
}

// Every shipped case passes `check` (its keys, values, meshes and bodies).
TEST(Cli, EveryShippedCasePassesCheck) {
  int checked = 0;
  for (const auto& e : fs::directory_iterator(shipped(""))) {
    if (e.path().extension() != ".toml") continue;
    const Result r = run("check " + e.path().string());
    EXPECT_EQ(r.code, 0) << e.path() << "\n" << r.output;
    ++checked;
  }
  EXPECT_GE(checked, 13);
}

TEST(Cli, MisspelledKeyExits2NamingKeyAndLine) {
  // lid_cavity.toml with a misspelled key added right after fluid.viscosity.
  std::ifstream in(shipped("lid_cavity.toml"));
  std::string text, line;
  int lineno = 0, typo_line = 0;
  while (std::getline(in, line)) {
    text += line + "\n";
    ++lineno;
    if (line.rfind("viscosity =", 0) == 0) {
      text += "viscosty = 1.0\n";
      typo_line = ++lineno;
    }
  }
  ASSERT_GT(typo_line, 0);
  const fs::path p = scratch() / "typo.toml";
  std::ofstream(p) << text;
  const Result r = run("check " + p.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("typo.toml:" + std::to_string(typo_line) + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown key 'fluid.viscosty'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'fluid.viscosity'"), std::string::npos) << r.output;
}

TEST(Cli, BadSetValueExits2) {
  const Result r = run("check " + shipped("lid_cavity.toml").string() + " --set solver.cfl=-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--set solver.cfl=-1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("out of range"), std::string::npos) << r.output;
  const Result t = run("check " + shipped("lid_cavity.toml").string() + " --set grid.nodes=big");
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.output.find("not a valid TOML value for 'grid.nodes'"), std::string::npos) << t.output;
}

TEST(Cli, UnknownOptionAndMissingFileExit2) {
  EXPECT_EQ(run("run --frobnicate").code, 2);
  EXPECT_EQ(run("check /nonexistent/case.toml").code, 2);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("--help").code, 0);
  const Result b = run("bench no_such_probe");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.output.find("no probe named 'no_such_probe' (probes: grid"), std::string::npos) << b.output;
}

TEST(Cli, BadInputWritesNothing) {
  const fs::path out = scratch() / "never";
  fs::remove_all(out);
  const Result r = run("run " + shipped("channel.toml").string() + " --out " + out.string() + " --set fluid.density=0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// A pseudo step far beyond stability: the blow-up is caught within the first
// physical step and reported with where, how, and what to change (exit 3).
TEST(Cli, BlowUpExits3WithLocationAndAdvice) {
  const fs::path out = scratch() / "blowup";
  fs::remove_all(out);
  const Result r = run("run " + shipped("lid_cavity.toml").string() + " --out " + out.string() +
                       " --quiet --set solver.cfl=50 --set solver.vnn=50 --set solver.residual_smoothing=false "
                       "--set solver.multigrid_levels=1");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("residual blow-up"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("worst node"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Advice: lower cfl (now 50)"), std::string::npos) << r.output;
}

TEST(Cli, UnwritableOutputFolderExits2) {
  const Result r = run("run " + shipped("channel.toml").string() + " --out /proc/hibmpm-forbidden --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/proc/hibmpm-forbidden"), std::string::npos) << r.output;
}

TEST(Cli, RunWritesFieldsSeriesSummaryAndResumesBitIdentically) {
  const fs::path full = scratch() / "channel_full", part = scratch() / "channel_part";
  fs::remove_all(full);
  fs::remove_all(part);
  const std::string c = shipped("channel.toml").string();
  Result r = run("run " + c + " --quiet --out " + full.string() + " " + kShortChannel);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"case.toml", "fields.pvd", "series.csv", "summary.json", "checkpoint.bin"})
    EXPECT_TRUE(fs::exists(full / f)) << f;
  EXPECT_TRUE(fs::exists(full / "fields" / "fields_000003.pvts"));
  EXPECT_EQ(count_lines(full / "series.csv"), 1 + 6);

  // Stop after 3 steps, then resume to 6: the state must equal the uninterrupted run bit for bit.
  expect_resume_matches(c + " " + kShortChannel, full, part);
  EXPECT_EQ(count_lines(part / "series.csv"), 1 + 6);
}

TEST(Cli, CorruptCheckpointIsRefused) {
  const fs::path dir = scratch() / "channel_corrupt";
  fs::remove_all(dir);
  Result r = run("run " + shipped("channel.toml").string() + " --quiet --out " + dir.string() + " " + kShortChannel +
                 " --set time.max_steps=2");
  ASSERT_EQ(r.code, 0) << r.output;
  fs::resize_file(dir / "checkpoint.bin", fs::file_size(dir / "checkpoint.bin") / 2);
  r = run("run --resume " + dir.string() + " --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("checksum mismatch"), std::string::npos) << r.output;
}

TEST(Cli, SigintWritesCheckpointExits130AndResumes) {
  const fs::path dir = scratch() / "channel_sigint", ref = scratch() / "channel_sigint_ref";
  fs::remove_all(dir);
  fs::remove_all(ref);
  const std::string c = shipped("channel.toml").string();
  // Interrupt once the run is stepping (its series has rows).
  const Result stop = interrupt_when({"run", c, "--quiet", "--out", dir.string(), "--set", "grid.nodes=[4,4,17]",
                                      "--set", "output.checkpoint_every=0", "--set", "solver.max_pseudo_iterations=60"},
                                     [&] { return count_lines(dir / "series.csv") >= 3; });
  EXPECT_EQ(stop.code, 130) << stop.output;
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  const long long stopped = hibmpm::read_checkpoint(dir / "checkpoint.bin").step;
  EXPECT_GT(stopped, 0);

  const std::string target = std::to_string(stopped + 2);
  Result r = run("run --resume " + dir.string() + " --quiet --set time.max_steps=" + target);
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("run " + c + " --quiet --out " + ref.string() +
          " --set grid.nodes=[4,4,17] --set output.checkpoint_every=0 --set solver.max_pseudo_iterations=60 "
          "--set time.max_steps=" + target);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto a = hibmpm::read_checkpoint(dir / "checkpoint.bin");
  const auto b = hibmpm::read_checkpoint(ref / "checkpoint.bin");
  EXPECT_EQ(a.step, stopped + 2);
  for (const char* name : {"q.p", "q.u", "q.w"}) EXPECT_EQ(a.array(name, dir), b.array(name, ref)) << name;
}

// A stop request does not wait for the end of a step that may take minutes: the step is
// abandoned part way through its pseudo iterations (fluid alone) or its coupling
// sub-iterations (settling sphere), and the checkpoint written is byte for byte the one of
// the last completed step, so the resume of the uninterrupted run (tested above) applies.
TEST(Cli, StopRequestAbandonsALongStepAndKeepsTheLastStepsCheckpoint) {
  // Tolerances no iterate meets and budgets no run exhausts: only the signal ends the step.
  const std::vector<std::string> endless = {
      "--set", "solver.rel_tol=1e-300",           "--set", "solver.abs_tol=1e-300",
      "--set", "solver.div_tol=1e-300",           "--set", "coupling.tolerance=1e-300",
      "--set", "coupling.max_iterations=1000000", "--set", "time.max_steps=9"};
  struct Variant {
    const char* name;
    std::string case_file, sets, budget;
    int ranks;
  };
  for (const Variant& v :
       {Variant{"channel", shipped("channel.toml").string(), "--set grid.nodes=[4,4,17]", "100000000", 1},
        Variant{"sphere", shipped("tencate_E4.toml").string(),
                "--set grid.nodes=[13,13,25] --set body[0].triangles=320" + kSmoothed, "40", 1},
        Variant{"sphere_2_ranks", shipped("tencate_E4.toml").string(),
                "--set grid.nodes=[13,13,25] --set body[0].triangles=320" + kSmoothed, "40", 2}}) {
    SCOPED_TRACE(v.name);
    const fs::path dir = scratch() / (std::string("abandon_") + v.name);
    fs::remove_all(dir);
    Result r = run("run " + v.case_file + " --quiet --out " + dir.string() + " " + v.sets +
                       " --set output.checkpoint_every=0 --set solver.max_pseudo_iterations=60 --set time.max_steps=2",
                   v.ranks);
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string before = slurp(dir / "checkpoint.bin");
    const int rows = count_lines(dir / "series.csv");
    std::vector<std::string> args = {"run", "--resume", dir.string(), "--set",
                                     "solver.max_pseudo_iterations=" + v.budget};
    args.insert(args.end(), endless.begin(), endless.end());
    // Long enough for the sphere's step to be several sub-iterations in.
    const auto start = std::chrono::steady_clock::now();
    r = interrupt_when(
        args, [&] { return std::chrono::steady_clock::now() - start > std::chrono::seconds(4); }, v.ranks);
    // Under mpiexec the ranks exit 130; Open MPI's mpiexec, signalled itself, exits 1.
    if (v.ranks == 1) {
      EXPECT_EQ(r.code, 130) << r.output;
    }
    EXPECT_NE(r.output.find("stopped at step 2"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("step 3 was abandoned after"), std::string::npos) << r.output;
    EXPECT_TRUE(slurp(dir / "checkpoint.bin") == before) << "the checkpoint changed";
    EXPECT_EQ(count_lines(dir / "series.csv"), rows);
  }
}

// Solid-only case (no [grid], no [fluid]): the shipped inflation case, shortened, writes the
// surface series, the material points, series.csv with pressure and stretch, and summary.json.
TEST(Cli, SolidOnlyInflationRunWritesSurfacesPointsSeriesSummary) {
  const fs::path dir = scratch() / "inflation";
  fs::remove_all(dir);
  const Result r = run("run " + shipped("inflating_sphere.toml").string() + " --quiet --out " + dir.string() +
                       " --set time.end=2.0 --set body[0].load.ramp_time=2.0 --set body[0].triangles=320"
                       " --set output.field_every=20");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"case.toml", "series.csv", "summary.json", "surface.pvd", "points.pvd",
                        "surfaces/balloon_000000.vtp", "points/balloon_000040.vtu"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(count_lines(dir / "series.csv"), 1 + 40);
  std::ifstream in(dir / "series.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("balloon.pressure"), std::string::npos) << header;
  EXPECT_NE(header.find("balloon.stretch"), std::string::npos) << header;
  std::stringstream summary;
  summary << std::ifstream(dir / "summary.json").rdbuf();
  EXPECT_NE(summary.str().find("\"solid-only\""), std::string::npos) << summary.str();
}

TEST(Cli, SolidOnlyBadInputExits2NamingKey) {
  const std::string c = shipped("inflating_sphere.toml").string();
  const fs::path out = scratch() / "inflation-bad";
  fs::remove_all(out);
  Result r = run("run " + c + " --out " + out.string() + " --set body[0].material.thickness=0.0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("body[0].material.thickness"), std::string::npos) << r.output;
  r = run("run " + c + " --out " + out.string() + " --set body[0].model=\"rigid\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("body[0].model"), std::string::npos) << r.output;
  r = run("run " + c + " --out " + out.string() + " --set fluid.density=1.0 --set fluid.viscosity=1.0");  // [fluid] without [grid]
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("[grid] and [fluid] go together"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

namespace {

// Column `name` of the CSV at `path`, one value per row.
std::vector<double> csv_column(const fs::path& path, const std::string& name) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::stringstream head(line);
  int index = -1;
  for (int c = 0; std::getline(head, cell, ','); ++c)
    if (cell == name) index = c;
  std::vector<double> values;
  if (index < 0) return values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (int c = 0; std::getline(row, cell, ','); ++c)
      if (c == index) values.push_back(std::stod(cell));
  }
  return values;
}

// VTK's own reader on an output file (tests/io/read_vtk.py); 0 when it matches `expect`.
int read_back(const fs::path& data, const std::string& expect) {
  const fs::path json = data.string() + ".expect.json";
  std::ofstream(json) << expect;
  const std::string cmd = "/usr/bin/python3 " + (fs::path(HIBMPM_SOURCE_DIR) / "tests/io/read_vtk.py").string() + " " +
                          data.string() + " " + json.string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// tools/<script> with `args`; 0 when it exited with 0 and wrote a non-empty `png`.
int plot_tool(const std::string& script, const std::string& args, const fs::path& png) {
  fs::remove(png);
  const std::string cmd = "/usr/bin/python3 " + (fs::path(HIBMPM_SOURCE_DIR) / "tools" / script).string() + " " + args;
  const int status = std::system(cmd.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return fs::exists(png) && fs::file_size(png) > 0 ? 0 : 1;
}

// tools/plot_shapes.py on a run's surface.pvd (as the validation rows call it).
int plot_shapes(const fs::path& run_dir, const fs::path& png, const std::string& options) {
  return plot_tool("plot_shapes.py", png.string() + " sections " + (run_dir / "surface.pvd").string() + " " + options,
                   png);
}

// pseudo_history.csv of the unsteady run in `dir` against its series.csv: per step as many
// fluid solves as coupling iterations (one without a coupling), each with its iterates 0 .. N in
// order, and the N of all of them adding up to the step's pseudo_iterations; the first solve of a
// step tested `first_solve_factor` times looser than the others.
void expect_pseudo_history_matches_series(const fs::path& dir, double first_solve_factor = 1.0) {
  const fs::path h = dir / "pseudo_history.csv", series = dir / "series.csv";
  const auto step = csv_column(h, "step"), solve = csv_column(h, "solve"), it = csv_column(h, "iteration");
  const auto factor = csv_column(h, "tolerance_factor");
  ASSERT_EQ(factor.size(), step.size());
  const auto steps = csv_column(series, "step"), total = csv_column(series, "pseudo_iterations");
  auto solves = csv_column(series, "coupling_iterations");
  if (solves.empty()) solves.assign(steps.size(), 1.0);
  ASSERT_FALSE(step.empty());
  ASSERT_EQ(solve.size(), step.size());
  std::size_t row = 0;
  for (std::size_t n = 0; n < steps.size(); ++n) {
    double sum = 0.0;
    int count = 0;
    for (; row < step.size() && step[row] == steps[n]; ++row) {
      if (it[row] == 0.0) {
        EXPECT_EQ(solve[row], double(count)) << "step " << steps[n];
        ++count;
      } else {
        EXPECT_EQ(it[row], it[row - 1] + 1.0) << "row " << row;
        EXPECT_EQ(solve[row], solve[row - 1]) << "row " << row;
      }
      EXPECT_EQ(factor[row], solve[row] == 0.0 ? first_solve_factor : 1.0) << "row " << row;
      if (row + 1 == step.size() || it[row + 1] == 0.0) sum += it[row];  // a solve's last iterate
    }
    EXPECT_EQ(count, int(solves[n])) << "step " << steps[n];
    EXPECT_EQ(sum, total[n]) << "step " << steps[n];
  }
  EXPECT_EQ(row, step.size());
}

// coupling_history.csv of the strongly coupled run in `dir` against its series.csv: per step one
// row per fluid solve, numbered from 0, their pseudo iterations adding up to the step's; every row
// but the last above the coupling tolerance and relaxed by Aitken's factor; the last one is the
// step's coupling_change, below the tolerance and marked converged (1), or with
// coupling.fluid_limited a later solve of no pseudo iteration (2), which no solve of the step
// before it was.
void expect_coupling_history_matches_series(const fs::path& dir, double tolerance, bool fluid_limited = false) {
  const fs::path h = dir / "coupling_history.csv", series = dir / "series.csv";
  const auto step = csv_column(h, "step"), sub = csv_column(h, "sub_iteration"),
             it = csv_column(h, "pseudo_iterations");
  const auto change = csv_column(h, "interface_change"), omega = csv_column(h, "relaxation");
  const auto converged = csv_column(h, "converged"), rel = csv_column(h, "residual_rel");
  const auto steps = csv_column(series, "step"), total = csv_column(series, "pseudo_iterations");
  const auto solves = csv_column(series, "coupling_iterations"), last = csv_column(series, "coupling_change");
  ASSERT_FALSE(step.empty());
  std::size_t row = 0;
  for (std::size_t n = 0; n < steps.size(); ++n) {
    const std::size_t first = row;
    double sum = 0.0;
    for (; row < step.size() && step[row] == steps[n]; ++row) {
      EXPECT_EQ(sub[row], double(row - first)) << "row " << row;
      EXPECT_GE(rel[row], 0.0) << "row " << row;
      sum += it[row];
    }
    ASSERT_GT(row, first) << "step " << steps[n];
    EXPECT_EQ(double(row - first), solves[n]) << "step " << steps[n];
    EXPECT_EQ(sum, total[n]) << "step " << steps[n];
    EXPECT_EQ(change[row - 1], last[n]) << "step " << steps[n];
    EXPECT_EQ(omega[row - 1], 0.0) << "step " << steps[n];
    if (converged[row - 1] == 2.0) {
      EXPECT_TRUE(fluid_limited) << "step " << steps[n];
      EXPECT_GT(row - 1, first) << "step " << steps[n];
      EXPECT_EQ(it[row - 1], 0.0) << "step " << steps[n];
      EXPECT_GT(change[row - 1], tolerance) << "step " << steps[n];
    } else {
      EXPECT_EQ(converged[row - 1], 1.0) << "step " << steps[n];
      EXPECT_LE(change[row - 1], tolerance) << "step " << steps[n];
    }
    for (std::size_t k = first; k + 1 < row; ++k) {
      EXPECT_GT(change[k], tolerance) << "row " << k;
      EXPECT_NE(omega[k], 0.0) << "row " << k;
      EXPECT_EQ(converged[k], 0.0) << "row " << k;
      if (fluid_limited && k > first) {
        EXPECT_GT(it[k], 0.0) << "row " << k;
      }
    }
  }
  EXPECT_EQ(row, step.size());
}

// A 320-triangle sphere surface with every array the run writes, all finite.
const char* const kSurfaceArrays = R"({"points": 162, "cells": 320,
    "point_data": {"velocity": {"components": 3}},
    "cell_data": {"pressure": {"components": 1}, "traction": {"components": 3}, "shear": {"components": 3}}})";

// The shipped ten Cate sphere settling on a coarse grid, with outputs and checkpoints every 3 steps.
const std::string kCoarseSettling =
    " --set grid.nodes=[13,13,25] --set body[0].triangles=320 --set output.field_every=3"
    " --set output.checkpoint_every=3 --set solver.max_pseudo_iterations=60" +
    kSmoothed;

const std::string kCoarseSphere =
    "--set grid.nodes=[33,25,25] --set grid.stretch_strength=[8.0,8.0,8.0] --set body[0].triangles=320";

}  // namespace

// The shipped fixed-sphere case, coarse and short: the body's force and torque in series.csv,
// its surface at the first and the final output, the converged field written at the end, all
// readable by VTK.
TEST(Cli, FixedSphereRunWritesForcesSurfacesAndTheFinalField) {
  const fs::path dir = scratch() / "sphere_flow";
  fs::remove_all(dir);
  const Result r = run("run " + shipped("sphere_flow.toml").string() + " --quiet --out " + dir.string() + " " +
                       kCoarseSphere + " --set solver.max_pseudo_iterations=100");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f :
       {"surface.pvd", "surfaces/sphere_000000.vtp", "surfaces/sphere_000100.vtp", "fields/fields_000100.pvts"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto fx = csv_column(dir / "series.csv", "sphere.fx"), fy = csv_column(dir / "series.csv", "sphere.fy");
  ASSERT_EQ(fx.size(), 2u);
  EXPECT_GT(fx.back(), 0.0);                          // drag along the stream
  EXPECT_LT(std::fabs(fy.back()), 1e-6 * fx.back());  // symmetric flow: no side force
  EXPECT_EQ(csv_column(dir / "series.csv", "sphere.tz").size(), 2u);
  const std::string summary = slurp(dir / "summary.json");
  EXPECT_NE(summary.find("\"immersed_boundary\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"force_N\""), std::string::npos) << summary;
  EXPECT_EQ(read_back(dir / "surfaces/sphere_000100.vtp", kSurfaceArrays), 0);
  EXPECT_EQ(read_back(dir / "fields/fields_000100.pvts",
                      R"({"points": 20625, "cells": 18432, "dimensions": [33, 25, 25],
                          "point_data": {"pressure": {"components": 1}, "velocity": {"components": 3}}})"),
            0);
}

// A sphere on a time-function motion: its reference point in series.csv follows
// x(t) = X sin(omega t) (the integral of the prescribed velocity), its surfaces move, and a run
// stopped and resumed ends bit-identical to the uninterrupted one.
TEST(Cli, PrescribedMotionFollowsItsTimeFunctionAndResumesBitIdentically) {
  const fs::path full = scratch() / "oscillating_full", part = scratch() / "oscillating_part";
  fs::remove_all(full);
  fs::remove_all(part);
  const std::string c = shipped("oscillating_sphere.toml").string();
  const std::string opts = " " + kCoarseSphere +
                           " --set grid.nodes=[25,21,21] --set grid.stretch_strength=[4.0,4.0,4.0]"
                           " --set output.field_every=3 --set output.checkpoint_every=3"
                           " --set solver.max_pseudo_iterations=40 --set output.pseudo_history=true";
  Result r = run("run " + c + " --quiet --out " + full.string() + opts + " --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto t = csv_column(full / "series.csv", "time"), x = csv_column(full / "series.csv", "sphere.x");
  const auto vx = csv_column(full / "series.csv", "sphere.vx");
  ASSERT_EQ(x.size(), 6u);
  const double w = 2.0 * std::acos(-1.0);
  for (std::size_t n = 0; n < x.size(); ++n) {
    EXPECT_NEAR(x[n], 0.002 * std::sin(w * t[n]), 1e-12) << n;
    EXPECT_NEAR(vx[n], 0.002 * w * std::cos(w * t[n]), 1e-15) << n;
  }
  EXPECT_TRUE(fs::exists(full / "surfaces/sphere_000006.vtp"));
  EXPECT_EQ(read_back(full / "surfaces/sphere_000006.vtp", kSurfaceArrays), 0);
  expect_pseudo_history_matches_series(full);

  expect_resume_matches(c + opts, full, part);
  EXPECT_EQ(slurp(part / "pseudo_history.csv"), slurp(full / "pseudo_history.csv"));
  EXPECT_EQ(csv_column(part / "series.csv", "sphere.fx"), csv_column(full / "series.csv", "sphere.fx"));
}

// The shipped capsule on a coarse grid (d/h 5, 320 triangles): the membrane coupling runs
// from the case file, the capsule starts to stretch, its volume holds, the surface output
// reads back and plots as sections, and a run stopped at step 3 and resumed matches the
// uninterrupted one bit for bit.
TEST(Cli, CapsuleStretchesInShearAndResumesBitIdentically) {
  const fs::path full = scratch() / "capsule_full", part = scratch() / "capsule_part";
  fs::remove_all(full);
  fs::remove_all(part);
  const std::string c = shipped("capsule_G0.05.toml").string();
  const std::string opts =
      " --set grid.nodes=[20,16,15] --set body[0].triangles=320 --set output.field_every=3"
      " --set output.checkpoint_every=3 --set solver.beta=2500.0";
  const std::string at_rest = opts + " --set body[0].start_with_flow=false";
  Result r = run("run " + c + " --quiet --out " + full.string() + at_rest + " --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto D = csv_column(full / "series.csv", "capsule.D");
  const auto dV = csv_column(full / "series.csv", "capsule.volume_change");
  ASSERT_EQ(D.size(), 6u);
  for (std::size_t n = 2; n < D.size(); ++n) EXPECT_GT(D[n], D[n - 1]) << n;  // stretching
  EXPECT_GT(D.back(), 0.03);  // 0.046 here, 0.041 on the shipped grid at gamma t = 0.3
  for (double v : dV) EXPECT_LT(std::fabs(v), 1e-8);
  EXPECT_EQ(read_back(full / "surfaces/capsule_000006.vtp", kSurfaceArrays), 0);
  EXPECT_EQ(
      plot_shapes(full, full / "profiles.png",
                  "--body capsule --normal z --unit um --time-scale 75 --time-label 'shear rate t' --time-unit ''"),
      0);
  EXPECT_NE(plot_shapes(full, full / "none.png", "--body no_such_body"), 0);
  // Started with the shear's velocity, the membrane need not catch up with the flow first: it
  // deforms faster from the first step.
  const fs::path carried = scratch() / "capsule_carried";
  fs::remove_all(carried);
  r = run("run " + c + " --quiet --out " + carried.string() + opts +
          " --set time.max_steps=2 --set body[0].start_with_flow=true");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto D_carried = csv_column(carried / "series.csv", "capsule.D");
  ASSERT_EQ(D_carried.size(), 2u);
  EXPECT_GT(D_carried[1], 1.5 * D[1]);
  expect_resume_matches(c + at_rest, full, part);
  for (const char* col : {"capsule.D", "capsule.interior_pressure", "capsule.fx"})
    EXPECT_EQ(csv_column(part / "series.csv", col), csv_column(full / "series.csv", col)) << col;
}

// The settling cases run unsmoothed (kSmoothed), which fails on grids much coarser than the
// demo's: the demo's own overrides (scripts/demo.sh) must converge every step with the shipped keys.
TEST(Cli, ShippedSettlingKeysConvergeOnTheDemoGrid) {
  const fs::path out = scratch() / "settling_demo_grid";
  fs::remove_all(out);
  const Result r = run("run " + shipped("tencate_E4.toml").string() + " --quiet --out " + out.string() +
                       " --set grid.nodes=[25,25,69] --set body[0].triangles=1000 --set output.field_every=0"
                       " --set time.max_steps=4");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto vz = csv_column(out / "series.csv", "sphere.vz");
  const auto it = csv_column(out / "series.csv", "coupling_iterations");
  ASSERT_EQ(vz.size(), 4u);
  for (std::size_t n = 0; n < vz.size(); ++n) {
    EXPECT_LT(vz[n], n == 0 ? 0.0 : vz[n - 1]) << n;
    EXPECT_LT(it[n], 20.0) << n;  // a stalled fluid solve keeps the coupling to coupling.max_iterations
  }
  const std::string summary = slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"unconverged_steps\": 0"), std::string::npos) << summary;
}

// On the coarse grid the shipped unsmoothed keys fail (above); the solver redoes that step
// smoothed (solver.smoothing_fallback_cfl) and the run goes on, saying so, and a run resumed
// after the fallback carries it on bit for bit. With the fallback off the same run stops with
// exit 3 or goes on unconverged.
TEST(Cli, UnsmoothedSettlingOnACoarseGridFallsBackToSmoothing) {
  const fs::path full = scratch() / "settling_fallback", part = scratch() / "settling_fallback_part";
  fs::remove_all(full);
  fs::remove_all(part);
  const std::string c = shipped("tencate_E4.toml").string();
  const std::string opts = " --set grid.nodes=[13,13,25] --set body[0].triangles=320 --set output.field_every=0";
  const Result r = run("run " + c + " --quiet --out " + full.string() + opts + " --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("was redone with residual smoothing at CFL 4"), std::string::npos) << r.output;
  const auto vz = csv_column(full / "series.csv", "sphere.vz");
  ASSERT_EQ(vz.size(), 6u);
  for (std::size_t n = 0; n < vz.size(); ++n) EXPECT_LT(vz[n], n == 0 ? 0.0 : vz[n - 1]) << n;
  const std::string summary = slurp(full / "summary.json");
  EXPECT_NE(summary.find("\"smoothing_fallback\": {"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"unconverged_steps\": 0"), std::string::npos) << summary;
  // Step 1 stalls unsmoothed (200 pseudo iterations, the residual rising); the resumed half
  // starts at step 3.
  EXPECT_NE(summary.find("\"step\": 1,"), std::string::npos) << summary;
  expect_resume_matches(c + opts, full, part);
  EXPECT_NE(slurp(part / "summary.json").find("taken before the restart"), std::string::npos);

  const fs::path off = scratch() / "settling_no_fallback";
  fs::remove_all(off);
  const Result unsmoothed = run("run " + c + " --quiet --out " + off.string() + opts +
                                " --set time.max_steps=3 --set solver.smoothing_fallback_cfl=0");
  // Whether the slow divergence reaches the blow-up test within 3 steps depends on the build's
  // floating-point code (Release: exit 3; the sanitizer build: not yet, the run goes on).
  if (unsmoothed.code != 3) {
    ASSERT_EQ(unsmoothed.code, 0) << unsmoothed.output;
    EXPECT_NE(slurp(off / "summary.json").find("\"smoothing_fallback\": null"), std::string::npos);
  }
}

// A rigid sphere released in the ten Cate tank (coarse): it falls, slower than the free fall of
// its net weight, with every strongly coupled step converged, and a resumed run continues bit
// for bit (fluid, body state and force history); on two ranks it follows the same trajectory.
TEST(Cli, RigidSphereSettlesThroughTheCouplingResumesBitIdenticallyAndAgreesOnTwoRanks) {
  const fs::path full = scratch() / "settling_full", part = scratch() / "settling_part";
  fs::remove_all(full);
  fs::remove_all(part);
  const std::string c = shipped("tencate_E4.toml").string();
  const std::string opts = kCoarseSettling + " --set output.pseudo_history=true --set output.coupling_history=true";
  Result r = run("run " + c + " --quiet --out " + full.string() + opts + " --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto t = csv_column(full / "series.csv", "time"), vz = csv_column(full / "series.csv", "sphere.vz");
  const auto it = csv_column(full / "series.csv", "coupling_iterations");
  ASSERT_EQ(vz.size(), 6u);
  const double free_fall = 9.81 * (1.0 - 960.0 / 1120.0);
  for (std::size_t n = 0; n < vz.size(); ++n) {
    EXPECT_LT(vz[n], n == 0 ? 0.0 : vz[n - 1]) << n;  // falls faster and faster
    EXPECT_GT(vz[n], -free_fall * t[n]) << n;
    EXPECT_GE(it[n], 1.0);
    EXPECT_LT(it[n], 20.0) << n;  // converged before coupling.max_iterations
  }
  const std::string summary = slurp(full / "summary.json");
  EXPECT_NE(summary.find("\"unconverged_steps\": 0"), std::string::npos) << summary;
  EXPECT_EQ(read_back(full / "surfaces/sphere_000006.vtp", kSurfaceArrays), 0);
  expect_pseudo_history_matches_series(full, 5.0);           // the case's coupling.first_solve_tolerance_factor
  expect_coupling_history_matches_series(full, 1e-3, true);  // the case sets coupling.fluid_limited
  const fs::path png = full / "convergence.png";
  EXPECT_EQ(plot_tool("plot_pseudo_history.py", (full / "pseudo_history.csv").string() + " " + png.string(), png), 0);

  expect_resume_matches(c + opts, full, part);
  EXPECT_EQ(slurp(part / "pseudo_history.csv"), slurp(full / "pseudo_history.csv"));
  EXPECT_EQ(slurp(part / "coupling_history.csv"), slurp(full / "coupling_history.csv"));
  for (const char* col : {"sphere.z", "sphere.vz", "sphere.fz", "coupling_change"})
    EXPECT_EQ(csv_column(part / "series.csv", col), csv_column(full / "series.csv", col)) << col;
  EXPECT_EQ(hibmpm::read_checkpoint(part / "checkpoint.bin").array("rigid_bodies", part),
            hibmpm::read_checkpoint(full / "checkpoint.bin").array("rigid_bodies", full));

  // Two ranks follow the same trajectory (issue: 1 and 2 ranks agree within 1e-10).
  const fs::path two = scratch() / "settling_two";
  fs::remove_all(two);
  r = run("run " + c + " --quiet --out " + two.string() + opts + " --set time.max_steps=6", 2);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto z1 = csv_column(full / "series.csv", "sphere.z"), z2 = csv_column(two / "series.csv", "sphere.z");
  const auto w2 = csv_column(two / "series.csv", "sphere.vz");
  ASSERT_EQ(z2.size(), z1.size());
  for (std::size_t n = 0; n < z1.size(); ++n) {
    EXPECT_NEAR(z2[n], z1[n], 1e-10 * std::fabs(z1[n])) << n;
    EXPECT_NEAR(w2[n], vz[n], 1e-10 * std::fabs(vz[n])) << n;
  }
  EXPECT_EQ(csv_column(two / "pseudo_history.csv", "iteration"), csv_column(full / "pseudo_history.csv", "iteration"));

  // Without a contact model the run ends cleanly once the body is within coupling.wall_gap grid
  // spacings of the boundary: the lid is 25 mm above the sphere, far more than 1 spacing, far less than 20.
  const fs::path gap = scratch() / "settling_gap";
  fs::remove_all(gap);
  r = run("run " + c + " --quiet --out " + gap.string() + opts + " --set time.max_steps=6 --set coupling.wall_gap=20");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(csv_column(gap / "series.csv", "time").size(), 1u);
  const std::string status = slurp(gap / "summary.json");
  EXPECT_NE(status.find("came within 20 grid spacings (coupling.wall_gap) of the domain boundary"), std::string::npos)
      << status;
  EXPECT_TRUE(fs::exists(gap / "checkpoint.bin"));
}

// A run that dies after its last checkpoint (no stop checkpoint: killed, or a crash) has rows in
// series.csv past it; the resume drops them and recomputes them once. The series' times are in
// seconds, so the cut must be too (it once used the solver's scaled time and kept them).
TEST(Cli, ResumeFromAnEarlierCheckpointRecomputesTheLaterRowsOnce) {
  const fs::path out = scratch() / "resume_earlier";
  fs::remove_all(out);
  const std::string opts = " --quiet --set grid.nodes=[13,13,25] --set body[0].triangles=320" + kSmoothed;
  Result r =
      run("run " + shipped("tencate_E4.toml").string() + " --out " + out.string() + opts + " --set time.max_steps=3");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path saved = scratch() / "resume_earlier_step3.bin";
  fs::copy_file(out / "checkpoint.bin", saved, fs::copy_options::overwrite_existing);
  r = run("run --resume " + out.string() + " --quiet --set time.max_steps=5");
  ASSERT_EQ(r.code, 0) << r.output;
  fs::copy_file(saved, out / "checkpoint.bin", fs::copy_options::overwrite_existing);  // as if it had died
  r = run("run --resume " + out.string() + " --quiet --set time.max_steps=5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(csv_column(out / "series.csv", "step"), (std::vector<double>{1, 2, 3, 4, 5}));
}

// coupling.reuse_relaxation carries Aitken's factor from step to step, so the checkpoint must
// carry it too: a resumed run continues bit for bit, and the steps need fewer fluid solves.
TEST(Cli, ReusedRelaxationFactorResumesBitIdentically) {
  const fs::path full = scratch() / "reuse_full", part = scratch() / "reuse_part", plain = scratch() / "reuse_off";
  for (const fs::path& d : {full, part, plain}) fs::remove_all(d);
  const std::string c = shipped("tencate_E4.toml").string();
  // The case sets both coupling options and the coarse-gap freeze; this compares
  // reuse_relaxation on and off alone. On this 13 x 13 x 25 grid the sphere spans three nodes
  // of the coarse level, and freezing its side gaps costs (41 fluid solves instead of 23 with
  // the carried factor; docs/performance.md).
  const std::string opts =
      kCoarseSettling + " --set coupling.fluid_limited=false --set solver.multigrid_freeze_gaps=false";
  Result r = run("run " + c + " --quiet --out " + full.string() + opts +
                 " --set coupling.reuse_relaxation=true --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_resume_matches(c + opts + " --set coupling.reuse_relaxation=true", full, part);
  EXPECT_EQ(csv_column(part / "series.csv", "coupling_change"), csv_column(full / "series.csv", "coupling_change"));
  EXPECT_EQ(hibmpm::read_checkpoint(part / "checkpoint.bin").array("rigid_bodies", part),
            hibmpm::read_checkpoint(full / "checkpoint.bin").array("rigid_bodies", full));
  r = run("run " + c + " --quiet --out " + plain.string() + opts +
          " --set coupling.reuse_relaxation=false --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  double reused = 0.0, restarted = 0.0;
  for (double v : csv_column(full / "series.csv", "coupling_iterations")) reused += v;
  for (double v : csv_column(plain / "series.csv", "coupling_iterations")) restarted += v;
  std::printf("[ reuse ] fluid solves over 6 steps: %g with the carried factor, %g restarting it\n", reused, restarted);
  EXPECT_LT(reused, restarted);
}

// coupling.fluid_limited: a sub-iteration whose fluid solve needs no pseudo iteration ends the
// step (the fluid cannot resolve a smaller change of the interface); on the coarse settling case
// some steps end so, with fewer fluid solves than without, and summary.json counts them.
TEST(Cli, FluidLimitedStepsEndAtTheFirstSolveOfNoIteration) {
  const fs::path on = scratch() / "fluid_limited_on", off = scratch() / "fluid_limited_off";
  for (const fs::path& d : {on, off}) fs::remove_all(d);
  const std::string c = shipped("tencate_E4.toml").string();
  // The case sets both options; this compares fluid_limited on and off alone.
  const std::string opts = kCoarseSettling +
                           " --set output.coupling_history=true --set time.max_steps=6"
                           " --set coupling.reuse_relaxation=false";
  Result r = run("run " + c + " --quiet --out " + on.string() + opts + " --set coupling.fluid_limited=true");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("run " + c + " --quiet --out " + off.string() + opts + " --set coupling.fluid_limited=false");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_coupling_history_matches_series(on, 1e-3, true);
  expect_coupling_history_matches_series(off, 1e-3);
  int limited = 0;
  for (double v : csv_column(on / "coupling_history.csv", "converged")) limited += v == 2.0;
  EXPECT_GE(limited, 1);
  EXPECT_NE(slurp(on / "summary.json").find("\"fluid_limited_steps\": " + std::to_string(limited)), std::string::npos)
      << slurp(on / "summary.json");
  EXPECT_LT(csv_column(on / "coupling_history.csv", "step").size(),
            csv_column(off / "coupling_history.csv", "step").size());
}

// The shipped soft sphere (a Mooney-Rivlin MPM solid) on a coarse grid: it falls faster every
// step through the strong coupling, keeps its volume, resumes bit for bit, agrees on two ranks,
// and stops cleanly near the boundary like a rigid body. 17 x 17 x 33 nodes, MPM cell 5 mm (with
// FLIP 0.99: 9-14 fluid solves per step; on 13 x 13 x 25 the coupling did not converge in 20).
TEST(Cli, SoftSphereFallsThroughTheCouplingResumesBitIdenticallyAndAgreesOnTwoRanks) {
  const fs::path full = scratch() / "soft_full", part = scratch() / "soft_part", two = scratch() / "soft_two";
  for (const fs::path& d : {full, part, two}) fs::remove_all(d);
  const std::string c = shipped("falling_soft_sphere.toml").string();
  const std::string opts =
      " --set grid.nodes=[17,17,33] --set body[0].triangles=320 --set body[0].mpm.cell_size=0.005"
      " --set output.field_every=3 --set output.checkpoint_every=3 --set solver.max_pseudo_iterations=60"
      " --set output.pseudo_history=true --set output.coupling_history=true" +
      kSmoothed;
  Result r = run("run " + c + " --quiet --out " + full.string() + opts + " --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto vz = csv_column(full / "series.csv", "sphere.vz"),
             dv = csv_column(full / "series.csv", "sphere.volume_change");
  const auto it = csv_column(full / "series.csv", "coupling_iterations");
  ASSERT_EQ(vz.size(), 6u);
  for (std::size_t n = 0; n < vz.size(); ++n) {
    EXPECT_LT(vz[n], n == 0 ? 0.0 : vz[n - 1]) << n;
    EXPECT_LT(std::fabs(dv[n]), 1e-2) << n;  // bulk modulus 100 mu0
    EXPECT_LT(it[n], 20.0) << n;
  }
  EXPECT_NE(slurp(full / "summary.json").find("\"unconverged_steps\": 0"), std::string::npos);
  EXPECT_EQ(read_back(full / "surfaces/sphere_000006.vtp", kSurfaceArrays), 0);
  expect_pseudo_history_matches_series(full);
  expect_coupling_history_matches_series(full, 1e-3);

  expect_resume_matches(c + opts, full, part);
  EXPECT_EQ(slurp(part / "pseudo_history.csv"), slurp(full / "pseudo_history.csv"));
  EXPECT_EQ(slurp(part / "coupling_history.csv"), slurp(full / "coupling_history.csv"));
  for (const char* col : {"sphere.z", "sphere.vz", "sphere.a1", "sphere.volume_change", "coupling_change"})
    EXPECT_EQ(csv_column(part / "series.csv", col), csv_column(full / "series.csv", col)) << col;
  EXPECT_EQ(hibmpm::read_checkpoint(part / "checkpoint.bin").array("rigid_bodies", part),
            hibmpm::read_checkpoint(full / "checkpoint.bin").array("rigid_bodies", full));

  r = run("run " + c + " --quiet --out " + two.string() + opts + " --set time.max_steps=6", 2);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto w2 = csv_column(two / "series.csv", "sphere.vz");
  ASSERT_EQ(w2.size(), vz.size());
  for (std::size_t n = 0; n < vz.size(); ++n) EXPECT_NEAR(w2[n], vz[n], 1e-10 * std::fabs(vz[n])) << n;

  const fs::path gap = scratch() / "soft_gap";
  fs::remove_all(gap);
  r = run("run " + c + " --quiet --out " + gap.string() + opts + " --set time.max_steps=6 --set coupling.wall_gap=20");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(csv_column(gap / "series.csv", "time").size(), 1u);
  EXPECT_NE(slurp(gap / "summary.json").find("came within 20 grid spacings"), std::string::npos);
}

// A free, neutrally buoyant sphere in simple shear at Re = 0.1 spins up to half the shear rate
// (Stokes flow) and stays in place: the coupling's torque is the discrete momentum balance's
// (docs/immersed-boundary.md, "Torque"). Coarse: d/h 6, to t = 1.5 s (the flow has then
// diffused across the gap). Measured: mean Omega_z over the last 0.5 s -0.494 rad/s, every step
// within 2.5 % of -0.5; the shipped 32^3 case gives -0.4957 over t = 2..3 s.
TEST(Cli, FreeSphereInShearSpinsAtHalfTheShearRate) {
  const fs::path dir = scratch() / "sphere_in_shear";
  fs::remove_all(dir);
  const Result r = run("run " + shipped("sphere_in_shear.toml").string() + " --quiet --out " + dir.string() +
                       " --set grid.nodes=[24,25,24] --set body[0].triangles=500 --set time.end=1.5"
                       " --set solver.beta=56 --set output.field_every=30");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path series = dir / "series.csv";
  const auto t = csv_column(series, "time"), wz = csv_column(series, "sphere.wz");
  const auto x = csv_column(series, "sphere.x"), y = csv_column(series, "sphere.y");
  ASSERT_EQ(wz.size(), 30u);
  double sum = 0.0;
  int count = 0;
  for (std::size_t n = 0; n < wz.size(); ++n) {
    EXPECT_NEAR(x[n], 0.02, 1e-9) << n;
    EXPECT_NEAR(y[n], 0.02, 1e-9) << n;
    if (t[n] < 1.0 - 1e-9) continue;
    EXPECT_NEAR(wz[n] / -0.5, 1.0, 0.04) << "t = " << t[n];
    sum += wz[n];
    ++count;
  }
  EXPECT_NEAR(sum / count / -0.5, 1.0, 0.025);
  for (const char* col : {"sphere.wx", "sphere.wy"})
    for (double w : csv_column(series, col)) EXPECT_LT(std::fabs(w), 1e-9) << col;
}

// Sub-cycling off: a time step beyond the solid's stable step is refused before anything is
// written (exit 2, naming both keys and the stable step); one that the body outgrows as it
// speeds up ends the run with exit 3 at that step.
TEST(Cli, SolidStepBeyondItsStableStepWithoutSubcyclingIsRefused) {
  const fs::path out = scratch() / "no_subcycling";
  fs::remove_all(out);
  const std::string c = "run " + shipped("inflating_sphere.toml").string() + " --quiet --out " + out.string() +
                        " --set body[0].mpm.subcycling=false";
  Result r = run(c);
  EXPECT_EQ(r.code, 2) << r.output;
  for (const char* s : {"inflating_sphere.toml:", "'time.dt' = 0.05 s", "body[0].mpm.subcycling", "0.0145"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run(c +
          " --set time.dt=0.0145 --set time.end=0.1 --set body[0].load.ramp_time=0.0"
          " --set body[0].load.pressure=20.0");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("step 2 (t = 0.0145 s)"), std::string::npos) << r.output;
}

// A steady run that meets the absolute residual tolerance (solver.abs_tol) before the relative
// drop stops there as converged (it once appended the same row for ever).
TEST(Cli, SteadyRunStopsAtTheAbsoluteResidualTolerance) {
  const fs::path out = scratch() / "abs_tol";
  fs::remove_all(out);
  const Result r = run("run " + shipped("lid_cavity.toml").string() + " --quiet --out " + out.string() +
                       " --set grid.nodes=[17,17,17] --set solver.abs_tol=1e-3 --set output.pseudo_history=true");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(slurp(out / "summary.json").find("\"status\": \"converged\""), std::string::npos);
  const auto residual = csv_column(out / "series.csv", "residual");
  ASSERT_FALSE(residual.empty());
  EXPECT_LT(residual.back(), 1e-3);
  EXPECT_LE(residual.size(), 4u);  // chunks of 50 pseudo iterations, no repeated rows
  // The steady history counts the run's pseudo iterations, 0 .. N, once each across the chunks.
  const auto it = csv_column(out / "pseudo_history.csv", "pseudo_iteration");
  const auto total = csv_column(out / "series.csv", "pseudo_iteration");
  ASSERT_EQ(it.size(), std::size_t(total.back()) + 1);
  for (std::size_t m = 0; m < it.size(); ++m) EXPECT_EQ(it[m], double(m));
  EXPECT_EQ(csv_column(out / "pseudo_history.csv", "residual").back(), residual.back());
  EXPECT_EQ(csv_column(out / "pseudo_history.csv", "converged").back(), 1.0);
  const fs::path png = out / "convergence.png";
  EXPECT_EQ(plot_tool("plot_pseudo_history.py", (out / "pseudo_history.csv").string() + " " + png.string(), png), 0);
}

// Every body problem a case can have: exit 2 naming the key (and the file where there is one),
// and no output folder.
TEST(Cli, BadBodiesExit2NamingTheKeyAndWriteNothing) {
  const fs::path out = scratch() / "bad_body";
  const fs::path open_stl = scratch() / "open.stl", two = scratch() / "two_spheres.toml";
  std::ofstream(open_stl) << "solid open\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.001 0 0\n"
                             "vertex 0 0.001 0\nendloop\nendfacet\nendsolid open\n";
  {
    std::string s = slurp(shipped("sphere_flow.toml"));
    s += "\n[[body]]\nname = \"second\"\nshape = \"sphere\"\nradius = 0.005\ncenter = [0.008, 0.0, 0.0]\n";
    std::ofstream(two) << s;
  }
  const std::string sphere = shipped("sphere_flow.toml").string(), moving = shipped("oscillating_sphere.toml").string();
  const std::string torus = shipped("torus_flow.toml").string();
  const std::string inflating_fsi = shipped("inflating_sphere_fsi.toml").string();
  const struct {
    std::string args, expect;
  } cases[] = {
      {sphere + " --set body[0].model=\"rigid\"", "body[0].density"},
      {sphere + " --set body[0].model=\"rigid\" --set body[0].density=1100.0", "time.steady"},
      {sphere + " --set body[0].model=\"rigid\" --set body[0].density=1100.0 --set body[0].two_sided=true",
       "body[0].two_sided"},
      {two.string() + " --set body[1].two_sided=true", "all one-sided or all two-sided"},
      {sphere + " --set body[0].model=\"mpm_solid\"", "body[0].density"},
      {sphere + " --set body[0].model=\"mpm_solid\" --set body[0].density=1100.0", "body[0].material.c1"},
      {sphere + " --set body[0].model=\"mpm_solid\" --set body[0].density=1100.0 --set body[0].material.c1=40.0 "
                "--set body[0].two_sided=true",
       "solid inside"},
      {two.string() + " --set body[0].model=\"rigid\" --set body[0].density=1100.0 --set body[1].model=\"mpm_solid\"",
       "one coupling per run"},
      {inflating_fsi + " --set body[0].load.ramp_onset=40.0", "body[0].load.ramp_onset"},
      {sphere + " --set body[0].model=\"membrane\" --set body[0].density=1000.0", "set 'body[0].two_sided' = true"},
      {sphere + " --set body[0].model=\"membrane\" --set body[0].two_sided=true", "body[0].density"},
      {sphere + " --set body[0].load.pressure=10.0", "body[0].load.volume_stretch"},
      {sphere + " --set body[0].load.volume_stretch=1.2 --set body[0].load.ramp_time=1.0", "inflates a membrane"},
      {inflating_fsi + " --set body[0].load.ramp_time=0.0", "body[0].load.ramp_time"},
      {inflating_fsi + " --set body[0].load.volume_stretch=3.2", "enlarge the domain"},
      {shipped("inflating_sphere.toml").string() + " --set body[0].load.volume_stretch=1.2",
       "solid-only run is inflated by"},
      {sphere + " --set fluid.initial=\"wall_shear\"", "fluid.initial"},
      {sphere + " --set body[0].start_with_flow=true", "'body[0]' is \"fixed\""},
      {inflating_fsi + " --set body[0].start_with_flow=true", "needs an initial flow"},
      {sphere + " --set body[0].velocity=[0.01,0.0,0.0]", "use model = \"prescribed\""},
      {sphere + " --set body[0].model=\"prescribed\" --set body[0].velocity=[0.01,0.0,0.0]", "time.steady"},
      {sphere + " --set body[0].center=[0.148,0.0,0.0]", "not inside the domain"},
      {moving + " --set 'body[0].velocity_function=[\"sin(2*pi*x)\",\"\",\"\"]'", "unknown name 'x'"},
      {moving + " --set 'body[0].velocity_function=[\"0.05\",\"\",\"\"]'", "at t = "},
      {torus + " --set body[0].file=\"meshes/missing.stl\"", "does not exist"},
      {torus + " --set body[0].file=\"" + open_stl.string() + "\"", "not closed"},
      {two.string(), "bodies overlap"},
      {sphere + " --set output.coupling_history=true", "output.coupling_history"},
  };
  for (const auto& c : cases) {
    fs::remove_all(out);
    for (const char* cmd : {"check ", "run --out "}) {
      const std::string args = std::string(cmd) + (cmd[0] == 'r' ? out.string() + " " : "") + c.args;
      const Result r = run(args);
      EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
      EXPECT_NE(r.output.find(c.expect), std::string::npos) << args << "\n" << r.output;
    }
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

// Disk full: the output folder on a 512 KiB tmpfs that the run fills. The run stops with
// exit 2 naming the file and the system's reason, on 1 and on 2 ranks (no rank left waiting),
// and what it leaves is complete: series.csv has whole rows only, every dataset fields.pvd
// lists exists, the checkpoint (if one was written) reads back with a valid checksum.
// Mounting needs root; without it the test is skipped.
TEST(Cli, DiskFullExits2NamingTheFileAndLeavesCompleteFiles) {
  const fs::path mnt = scratch() / "full";
  fs::create_directories(mnt);
  if (std::system(("mount -t tmpfs -o size=512k tmpfs " + mnt.string() + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  for (int ranks : {1, 2}) {
    const fs::path out = mnt / ("run" + std::to_string(ranks));
    const Result r = run("run " + shipped("channel.toml").string() + " --quiet --out " + out.string() +
                             " --set grid.nodes=[4,4,17] --set output.field_every=1 --set output.checkpoint_every=1 "
                             "--set solver.max_pseudo_iterations=20 --set time.max_steps=400",
                         ranks);
    EXPECT_EQ(r.code, 2) << ranks << " rank(s)\n" << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(out.string()), std::string::npos) << r.output;  // names the file
    // Whole rows only.
    std::ifstream csv(out / "series.csv");
    std::string line;
    std::getline(csv, line);
    const auto fields = std::count(line.begin(), line.end(), ',');
    int rows = 0;
    while (std::getline(csv, line)) {
      EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << "row " << rows << ": " << line;
      ++rows;
    }
    EXPECT_GT(rows, 0);
    // Every dataset the collection lists is there.
    const std::string pvd = slurp(out / "fields.pvd");
    std::size_t at = 0;
    int listed = 0;
    while ((at = pvd.find("file=\"", at)) != std::string::npos) {
      at += 6;
      const std::string f = pvd.substr(at, pvd.find('"', at) - at);
      EXPECT_TRUE(fs::exists(out / f)) << f;
      ++listed;
    }
    EXPECT_GT(listed, 0);
    if (fs::exists(out / "checkpoint.bin")) {
      EXPECT_NO_THROW(hibmpm::read_checkpoint(out / "checkpoint.bin"));
    }
    fs::remove_all(out);
  }
  EXPECT_EQ(std::system(("umount " + mnt.string()).c_str()), 0);
}
