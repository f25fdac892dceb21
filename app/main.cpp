// hibmpm command line: run, check, validate, bench, keys.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "bench_probes.hpp"
#include "coupling/flow_bodies.hpp"
#include "coupling/simulation.hpp"
#include "grid/petsc.hpp"
#include "grid/threads.hpp"
#include "io/case_config.hpp"
#include "io/case_file.hpp"
#include "io/case_schema.hpp"
#include "util/errors.hpp"
#include "util/json.hpp"
#include "util/signals.hpp"
#include "util/version.hpp"
#include "validation.hpp"

namespace {

using namespace hibmpm;

bool is_root() { return mpi_rank(PETSC_COMM_WORLD) == 0; }

void print_error(const char* kind, const std::string& what) {
  if (is_root()) fmt::print(stderr, "hibmpm: {}: {}\n", kind, what);
}

int cmd_check(const std::string& file, const std::vector<std::string>& sets) {
  const CaseFile cf = CaseFile::load(file, sets);
  const CaseConfig cfg = build_case_config(cf);
  // Bodies are built and checked as a run would (meshes read, inside the domain, no overlap).
  if (!cfg.solid_only && !cfg.bodies.empty()) {
    GridRecipe recipe;
    try {
      recipe = make_grid_recipe(cfg.grid);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}{}", cf.where("grid.type"), e.what()));
    }
    for (const auto& note : case_bodies(cf, cfg, domain_box(recipe)).notes)
      if (is_root()) fmt::print(stderr, "hibmpm: note: {}\n", note);
  }
  if (is_root()) std::cout << cf.resolved();
  return kExitOk;
}

int cmd_keys(bool markdown) {
  if (!is_root()) return kExitOk;
  for (const auto& k : case_keys()) {
    if (markdown)
      std::cout << markdown_row(k) << "\n";
    else
      std::cout << fmt::format("{:<40} {:<10} {:<8} {}\n", k.path, type_name(k), k.unit, default_text(k));
  }
  return kExitOk;
}

int cmd_bench(bool json, const std::vector<std::string>& names) {
  for (const std::string& name : names)
    if (std::none_of(bench_probes().begin(), bench_probes().end(), [&](const auto& p) { return p.name == name; })) {
      std::string known;
      for (const auto& p : bench_probes()) known += (known.empty() ? "" : ", ") + p.name;
      throw InputError(fmt::format("bench: no probe named '{}' (probes: {})", name, known));
    }
  Json out = Json::object();
  for (const auto& p : bench_probes()) {
    if (!names.empty() && std::find(names.begin(), names.end(), p.name) == names.end()) continue;
    if (is_root() && !json) fmt::print(stderr, "bench {}: {}\n", p.name, p.description);
    for (const auto& [key, value] : p.run(PETSC_COMM_WORLD)) {
      out[key] = value;
      if (is_root() && !json) fmt::print("  {:<36} {:.6g}\n", key, value);
    }
  }
  out["ranks"] = mpi_size(PETSC_COMM_WORLD);
  out["threads_per_rank"] = omp_get_max_threads();
  if (is_root() && json) std::cout << out.dump() << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // CLI11 parses before PETSc sees the arguments; PETSc gets only the program name.
  int petsc_argc = 1;
  char** petsc_argv = argv;
  hibmpm::PetscSession petsc(&petsc_argc, &petsc_argv);
  hibmpm::configure_threads(PETSC_COMM_WORLD);

  CLI::App app{"hibmpm: hybrid immersed boundary and material point method for 3D fluid-structure interaction"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(version()) + " (" + git_commit() + ")");

  std::string case_file, out_dir, resume_dir, validate_out = "validation";
  std::vector<std::string> sets, validate_cases;
  bool quiet = false, json = false, markdown = false, full = false;

  auto* run = app.add_subcommand("run", "Run a case");
  run->add_option("case", case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Output folder (default out/<case name>/)");
  run->add_option("--set", sets, "Override a key: section.key=value (repeatable)");
  run->add_option("--resume", resume_dir, "Continue the run whose output folder is DIR from its checkpoint");
  run->add_flag("--quiet", quiet, "No progress output");

  auto* check = app.add_subcommand("check", "Validate a case file and print it with defaults filled in");
  check->add_option("case", case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  check->add_option("--set", sets, "Override a key: section.key=value (repeatable)");

  auto* validate = app.add_subcommand("validate", "Run the registered validation cases");
  validate->add_option("cases", validate_cases, "Cases to run (default: all)");
  bool quick = false;
  auto* quick_flag = validate->add_flag("--quick", quick, "Coarse grids, minutes (default)");
  validate->add_flag("--full", full, "Paper-resolution grids")->excludes(quick_flag);
  validate->add_option("--out", validate_out, "Folder for results.json, report.md and plots");

  auto* bench = app.add_subcommand("bench", "Run the performance probes");
  bench->add_flag("--json", json, "Print the numbers as one JSON object");
  std::vector<std::string> bench_names;
  bench->add_option("probes", bench_names, "Probes to run (default: all)");

  auto* keys = app.add_subcommand("keys", "List every case-file key with type, unit and default");
  keys->add_flag("--markdown", markdown, "As the rows of docs/case-reference.md");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return is_root() ? app.exit(e) : 0;
  } catch (const CLI::CallForVersion& e) {
    return is_root() ? app.exit(e) : 0;
  } catch (const CLI::ParseError& e) {
    if (is_root()) app.exit(e);
    return kExitBadInput;
  }

  try {
    if (*run) {
      if (case_file.empty() == resume_dir.empty())
        throw InputError("run needs either a case file or --resume DIR (not both)");
      install_stop_handlers();
      RunOptions opt{case_file, out_dir, resume_dir, sets, quiet};
      return run_case(opt, PETSC_COMM_WORLD);
    }
    if (*check) return cmd_check(case_file, sets);
    if (*validate) return run_validation(validate_cases, full ? ValidationMode::full : ValidationMode::quick,
                                         validate_out, PETSC_COMM_WORLD);
    if (*bench) return cmd_bench(json, bench_names);
    if (*keys) return cmd_keys(markdown);
  } catch (const InputError& e) {
    print_error("error", e.what());
    return kExitBadInput;
  } catch (const NumericalError& e) {
    print_error("numerical failure", e.what());
    return kExitNumerical;
  } catch (const Interrupted& e) {
    print_error("interrupted", e.what());
    return kExitInterrupted;
  } catch (const std::exception& e) {
    print_error("internal error", e.what());
    return 1;
  }
  return kExitOk;
}
