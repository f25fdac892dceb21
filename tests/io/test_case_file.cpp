// Loading, validating and overriding case files: every problem is an
// InputError naming the file, line and key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/case_config.hpp"
#include "io/case_file.hpp"
#include "io/case_schema.hpp"
#include "util/errors.hpp"

using namespace hibmpm;
namespace fs = std::filesystem;

namespace {

const char* kMinimal = R"(# minimal valid case
[case]
name = "t"

[grid]
nodes = [9, 9, 9]

[fluid]
density = 1000.0
viscosity = 1e-3

[time]
dt = 0.1
end = 1.0
)";

fs::path write_case(const std::string& name, const std::string& text) {
  const char* tmp = std::getenv("HIBMPM_TEST_TMP");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / "case_file";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

// The message of the InputError thrown by loading and building the case.
std::string load_error(const fs::path& p, const std::vector<std::string>& sets = {}) {
  try {
    build_case_config(CaseFile::load(p, sets));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string with(const std::string& extra, const std::string& base = kMinimal) { return base + extra; }

}  // namespace

TEST(CaseFile, MinimalCaseGetsDefaults) {
  const auto p = write_case("minimal.toml", kMinimal);
  const CaseFile f = CaseFile::load(p);
  EXPECT_EQ(f.string("grid.type"), "cartesian");
  EXPECT_DOUBLE_EQ(f.number("solver.beta"), 2.0);
  EXPECT_EQ(f.string("boundary.zmax.kind"), "wall");
  const CaseConfig c = build_case_config(f);
  EXPECT_EQ(c.output.dir, fs::path("out") / "t");
  EXPECT_EQ(c.grid.nodes[0], 9);
  for (bool per : c.grid.periodic) EXPECT_FALSE(per);
}

TEST(CaseFile, EveryDefaultIsValid) {
  // Each default literal must itself pass validation: build a case holding all
  // keys of non-array sections at their defaults via --set.
  const auto p = write_case("defaults.toml", kMinimal);
  std::vector<std::string> sets;
  std::vector<std::string> derived_true;  // the other branch of each derived default
  for (const auto& k : case_keys()) {
    if (k.path.find("[]") != std::string::npos || k.path.find("<face>") != std::string::npos) continue;
    if (k.def) sets.push_back(k.path + "=" + *k.def);
    if (k.derived) {
      sets.push_back(k.path + "=" + k.derived->if_false);
      derived_true.push_back(k.path + "=" + k.derived->if_true);
    }
  }
  EXPECT_EQ(load_error(p, sets), "");
  EXPECT_FALSE(derived_true.empty());
  EXPECT_EQ(load_error(p, derived_true), "");
}

TEST(CaseFile, SmoothingAndCflDefaultsFollowTimeSteady) {
  // Steady runs need the residual smoothing (and take CFL 4 with it); unsteady dual-time steps
  // run faster without it, at the four stages' limit 2.8. A given key wins and the CFL follows
  // the smoothing as given.
  const auto p = write_case("derived.toml", kMinimal);
  const auto solver = [&](const std::vector<std::string>& sets) {
    const SolverConfig s = build_case_config(CaseFile::load(p, sets)).solver;
    return std::pair{s.residual_smoothing, s.cfl};
  };
  EXPECT_EQ(solver({}), std::pair(false, 2.8));
  EXPECT_EQ(solver({"time.steady=true"}), std::pair(true, 4.0));
  EXPECT_EQ(solver({"solver.residual_smoothing=true"}), std::pair(true, 4.0));
  EXPECT_EQ(solver({"time.steady=true", "solver.residual_smoothing=false"}), std::pair(false, 2.8));
  EXPECT_EQ(solver({"time.steady=true", "solver.cfl=5.0"}), std::pair(true, 5.0));
  const std::string resolved = CaseFile::load(p).resolved();
  EXPECT_NE(resolved.find("residual_smoothing = false"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("cfl = 2.8"), std::string::npos) << resolved;
}

TEST(CaseFile, UnknownKeyNamesLineAndSuggests) {
  const auto p = write_case("typo.toml", std::string(kMinimal) + "\n[solver]\nbetta = 3.0\n");
  const std::string msg = load_error(p);
  EXPECT_NE(msg.find("typo.toml:17:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'solver.betta'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'solver.beta'"), std::string::npos) << msg;
}

TEST(CaseFile, UnknownSectionAndFaceAreErrors) {
  EXPECT_NE(load_error(write_case("sec.toml", with("\n[solverr]\nbeta = 1.0\n"))).find("did you mean 'solver'"),
            std::string::npos);
  EXPECT_NE(load_error(write_case("face.toml", with("\n[boundary.zmx]\nkind = \"wall\"\n"))).find("boundary.zmax"),
            std::string::npos);
}

TEST(CaseFile, WrongTypeNamesKeyAndExpectation) {
  const std::string msg = load_error(write_case("type.toml", with("\n[output]\nfield_every = \"often\"\n")));
  EXPECT_NE(msg.find("type.toml:17:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'output.field_every' must be an integer"), std::string::npos) << msg;
}

TEST(CaseFile, MissingRequiredKeyAndSection) {
  std::string text = kMinimal;
  text.replace(text.find("viscosity = 1e-3\n"), 17, "");
  EXPECT_NE(load_error(write_case("req.toml", text)).find("missing required key 'fluid.viscosity'"), std::string::npos);
  text = kMinimal;
  text.erase(text.find("[time]"));
  EXPECT_NE(load_error(write_case("sec2.toml", text)).find("missing required section [time]"), std::string::npos);
}

TEST(CaseFile, OutOfRangeValues) {
  for (const auto& [key, value, phrase] :
       std::vector<std::tuple<std::string, std::string, std::string>>{{"fluid.viscosity", "0.0", "greater than 0"},
                                                                      {"fluid.density", "-1.0", "greater than 0"},
                                                                      {"grid.nodes", "[9, 1, 9]", "at least 3"},
                                                                      {"time.dt", "0", "greater than 0"},
                                                                      {"time.end", "-2.0", "greater than 0"}}) {
    const std::string msg = load_error(write_case("range.toml", kMinimal), {key + "=" + value});
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_NE(msg.find(phrase), std::string::npos) << key << ": " << msg;
    EXPECT_NE(msg.find("--set " + key), std::string::npos) << msg;
  }
}

TEST(CaseFile, BadChoiceSuggests) {
  const std::string msg = load_error(write_case("choice.toml", with("\n[boundary.zmax]\nkind = \"moving-wall\"\n")));
  EXPECT_NE(msg.find("did you mean \"moving_wall\""), std::string::npos) << msg;
}

TEST(CaseFile, MalformedToml) {
  const std::string msg = load_error(write_case("broken.toml", "[case\nname = 1\n"));
  EXPECT_NE(msg.find("broken.toml: malformed TOML"), std::string::npos) << msg;
}

// Not UTF-8 text: refused before the TOML parser sees it (toml11 reads past
// its buffer on invalid UTF-8 in a literal string; found by fuzzing, the
// input is kept in tests/fuzz/case_file/).
TEST(CaseFile, NonUtf8AndControlCharactersNameLineAndColumn) {
  const std::string bad_byte = load_error(write_case("latin1.toml", "[case]\nname = 'caf\xe9'\n"));
  EXPECT_NE(bad_byte.find("latin1.toml:2:12: invalid UTF-8"), std::string::npos) << bad_byte;
  const std::string control = load_error(write_case("nul.toml", std::string("[case]\nname = \"a\0b\"\n", 20)));
  EXPECT_NE(control.find("nul.toml:2:10: control character"), std::string::npos) << control;
  const std::string fuzzed = load_error(write_case("fuzzed.toml", "'tit h\x93'tit h"));
  EXPECT_NE(fuzzed.find("fuzzed.toml:1:7: invalid UTF-8"), std::string::npos) << fuzzed;
  // Valid multi-byte text passes this check (and fails later for other reasons only).
  EXPECT_EQ(load_error(write_case("utf8.toml", with("\n[output]\ndir = \"r\xc3\xa9sultats\"\n"))), "");
}

// Deeply nested arrays: refused before toml11's recursive parser overflows the stack (found by
// fuzzing); brackets inside strings and comments do not count.
TEST(CaseFile, DeepNestingNamesLineAndColumn) {
  const std::string deep(200000, '[');
  const std::string msg = load_error(write_case("deep.toml", "[case]\nname = " + deep + "\n"));
  EXPECT_NE(msg.find("deep.toml:2:40: arrays or inline tables nested more than 32 deep"), std::string::npos)
      << msg.substr(0, 200);
  const std::string set = load_error(write_case("set_deep.toml", kMinimal), {"fluid.viscosity=" + deep});
  EXPECT_NE(set.find("nested more than 32 deep"), std::string::npos) << set.substr(0, 200);
  EXPECT_EQ(set.rfind("--set fluid.viscosity=[[[", 0), 0u) << set.substr(0, 200);

  std::string quoted = "# " + deep + "\n" + with("\n[output]\ndir = \"" + std::string(100, '[') + "\\\"\"\n");
  quoted.replace(quoted.find("name = \"t\""), 10, "name = \"t\"\ndescription = '''\n" + std::string(100, '{') + "'''");
  EXPECT_EQ(load_error(write_case("quoted.toml", quoted)), "");
}

// Every input that once crashed the reader is kept under tests/fuzz/ as crash-*: a clean InputError now.
TEST(CaseFile, FuzzRegressionInputsAreRefusedCleanly) {
  const fs::path dir = fs::path(HIBMPM_SOURCE_DIR) / "tests/fuzz/case_file";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("crash-", 0) != 0) continue;  // seeds are valid cases
    ++n;
    EXPECT_NE(load_error(e.path()), "") << e.path();
  }
  EXPECT_GE(n, 2);
}

TEST(CaseFile, SetOverridesWithValidation) {
  const auto p = write_case("set.toml", kMinimal);
  const CaseFile f = CaseFile::load(p, {"grid.nodes=[5, 6, 7]", "case.name=other", "solver.cfl=3"});
  EXPECT_EQ(f.int3("grid.nodes")[1], 6);
  EXPECT_EQ(f.string("case.name"), "other");
  EXPECT_DOUBLE_EQ(f.number("solver.cfl"), 3.0);
  EXPECT_NE(load_error(p, {"solver.cfl=fast"}).find("not a valid TOML value for 'solver.cfl'"), std::string::npos);
  EXPECT_NE(load_error(p, {"solver.cfl=\"fast\""}).find("'solver.cfl' must be a number"), std::string::npos);
  EXPECT_NE(load_error(p, {"solver.cfll=2"}).find("did you mean 'solver.cfl'"), std::string::npos);
  EXPECT_NE(load_error(p, {"grid.nodes=[1,2"}).find("not a valid TOML value"), std::string::npos);
  EXPECT_NE(load_error(p, {"nonsense"}).find("expected section.key=value"), std::string::npos);
}

TEST(CaseFile, PeriodicFacesComeInPairs) {
  const std::string msg = load_error(write_case("per.toml", with("\n[boundary.xmin]\nkind = \"periodic\"\n")));
  EXPECT_NE(msg.find("'boundary.xmin' is periodic but 'boundary.xmax' is not"), std::string::npos) << msg;
  EXPECT_NE(msg.find("per.toml:17:"), std::string::npos) << msg;
}

TEST(CaseFile, ContradictoryBoundaryConditions) {
  EXPECT_NE(load_error(write_case("bc1.toml", with("\n[boundary.zmax]\nkind = \"moving_wall\"\nvelocity = [0.0, 0.0, "
                                                   "1.0]\n")))
                .find("a wall cannot move through itself"),
            std::string::npos);
  EXPECT_NE(load_error(write_case("bc2.toml", with("\n[boundary.xmin]\nkind = \"inflow\"\nvelocity = [-1.0, 0.0, "
                                                   "0.0]\n")))
                .find("does not point into the domain"),
            std::string::npos);
  EXPECT_NE(load_error(write_case("bc3.toml", with("\n[boundary.xmin]\nvelocity = [0.0, 1.0, 0.0]\n")))
                .find("use kind = \"moving_wall\""),
            std::string::npos);
}

TEST(CaseFile, MissingGridFile) {
  const std::string msg =
      load_error(write_case("p3d.toml", kMinimal), {"grid.type=\"plot3d\"", "grid.file=\"nowhere.xyz\""});
  EXPECT_NE(msg.find("nowhere.xyz' does not exist"), std::string::npos) << msg;
}

TEST(CaseFile, BodiesAndMonitorsAreArraysOfTables) {
  const auto p = write_case("body.toml", with(R"(
[[body]]
name = "sphere"
shape = "sphere"
center = [0.5, 0.5, 0.5]

[body.material]
c1 = 40.0

[[monitor]]
name = "probe"
position = [0.1, 0.2, 0.3]
)"));
  const CaseFile f = CaseFile::load(p);
  EXPECT_EQ(f.count("body"), 1u);
  EXPECT_DOUBLE_EQ(f.number("body[0].material.c1"), 40.0);
  EXPECT_EQ(f.string("body[0].material.law"), "mooney_rivlin");  // default filled inside the element
  EXPECT_EQ(f.string("body[0].model"), "fixed");
  const CaseConfig c = build_case_config(f);
  ASSERT_EQ(c.monitors.size(), 1u);
  EXPECT_EQ(c.monitors[0].quantities.size(), 4u);
  EXPECT_NE(load_error(write_case("body2.toml", with("\n[[body]]\nname = \"b\"\n"))).find("missing required key "
                                                                                         "'body[0].shape'"),
            std::string::npos);
  EXPECT_NE(load_error(write_case("body3.toml", with("\n[body]\nname = \"b\"\n"))).find("array of tables"),
            std::string::npos);
}

TEST(CaseFile, ResolvedOutputIsAValidCaseWithTheSameValues) {
  const auto p = write_case("res.toml", with("\n[[monitor]]\nname = \"m\"\nposition = [0.0, 0.0, 0.0]\n"));
  const CaseFile f = CaseFile::load(p);
  const auto again = write_case("res2.toml", f.resolved());
  const CaseFile g = CaseFile::load(again);
  EXPECT_EQ(g.resolved().substr(g.resolved().find('\n')), f.resolved().substr(f.resolved().find('\n')));
  EXPECT_DOUBLE_EQ(g.number("solver.rel_tol"), 1e-3);
}

TEST(CaseFile, ShippedCasesAreValid) {
  for (const auto& entry : fs::directory_iterator(fs::path(HIBMPM_SOURCE_DIR) / "cases")) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_EQ(load_error(entry.path()), "") << entry.path();
  }
}
