// The command line as a user meets it: exit codes, messages naming file, line
// and key, nothing written on bad input, output files of a run, resume.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "io/checkpoint.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args) {
  const std::string cmd = std::string(HIBMPM_EXE) + " " + args + " 2>&1";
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

// A short periodic-channel run: small grid, few steps.
const std::string kShortChannel =
    "--set grid.nodes=[4,4,17] --set time.max_steps=6 --set output.field_every=3 --set output.checkpoint_every=2 "
    "--set solver.max_pseudo_iterations=60";

}  // namespace

TEST(Cli, CheckPrintsTheResolvedCase) {
  const Result r = run("check " + shipped("demo.toml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[solver]"), std::string::npos);
  EXPECT_NE(r.output.find("beta = 2.0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[boundary.zmax]\nkind = \"moving_wall\""), std::string::npos) << r.output;
}

TEST(Cli, MisspelledKeyExits2NamingKeyAndLine) {
  // demo.toml with a misspelled key added right after fluid.viscosity.
  std::ifstream in(shipped("demo.toml"));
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
  const Result r = run("check " + shipped("demo.toml").string() + " --set solver.cfl=-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--set solver.cfl=-1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("out of range"), std::string::npos) << r.output;
  const Result t = run("check " + shipped("demo.toml").string() + " --set grid.nodes=big");
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.output.find("not a valid TOML value for 'grid.nodes'"), std::string::npos) << t.output;
}

TEST(Cli, UnknownOptionAndMissingFileExit2) {
  EXPECT_EQ(run("run --frobnicate").code, 2);
  EXPECT_EQ(run("check /nonexistent/case.toml").code, 2);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("--help").code, 0);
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
  const Result r = run("run " + shipped("demo.toml").string() + " --out " + out.string() +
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
  r = run("run " + c + " --quiet --out " + part.string() + " " + kShortChannel + " --set time.max_steps=3");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("run --resume " + part.string() + " --quiet --set time.max_steps=6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto a = hibmpm::read_checkpoint(full / "checkpoint.bin");
  const auto b = hibmpm::read_checkpoint(part / "checkpoint.bin");
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  for (const char* name : {"q.p", "q.u", "q.v", "q.w", "qnm1.u"})
    EXPECT_EQ(a.array(name, full), b.array(name, part)) << name;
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
  const std::vector<std::string> args = {HIBMPM_EXE, "run", c, "--quiet", "--out", dir.string(),
                                         "--set", "grid.nodes=[4,4,17]", "--set", "output.checkpoint_every=0",
                                         "--set", "solver.max_pseudo_iterations=60"};
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  // Interrupt once the run is stepping (its series has rows).
  for (int wait = 0; wait < 300 && count_lines(dir / "series.csv") < 3; ++wait)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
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
