#include "validation.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "coupling/simulation.hpp"
#include "grid/petsc.hpp"
#include "util/atomic_file.hpp"
#include "util/errors.hpp"
#include "util/version.hpp"

namespace hibmpm {

bool ValidationRow::pass() const {
  if (!bound) return std::isfinite(value);
  return sense == Sense::at_most ? value <= *bound : value >= *bound;
}

namespace {
std::vector<ValidationCase>& registry() {
  static std::vector<ValidationCase> r;
  return r;
}
}  // namespace

bool register_validation(ValidationCase c) {
  registry().push_back(std::move(c));
  return true;
}

const std::vector<ValidationCase>& validation_cases() { return registry(); }

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  std::string cmd = fmt::format("/usr/bin/python3 '{}/tools/{}'", HIBMPM_SOURCE_DIR, script);
  for (const auto& a : args) cmd += fmt::format(" '{}'", a);
  return std::system(cmd.c_str()) == 0;
}

int run_validation(const std::vector<std::string>& names, ValidationMode mode, const std::filesystem::path& out,
                   MPI_Comm comm) {
  std::vector<const ValidationCase*> selected;
  for (const auto& n : names) {
    const ValidationCase* found = nullptr;
    for (const auto& c : validation_cases())
      if (c.name == n) found = &c;
    if (!found) {
      std::string list;
      for (const auto& c : validation_cases()) list += (list.empty() ? "" : ", ") + c.name;
      throw InputError(fmt::format("unknown validation case '{}'; registered: {}", n, list));
    }
    selected.push_back(found);
  }
  if (names.empty())
    for (const auto& c : validation_cases()) selected.push_back(&c);

  const bool root = mpi_rank(comm) == 0;
  std::filesystem::create_directories(out);
  Json results = Json::object();
  results["mode"] = mode == ValidationMode::quick ? "quick" : "full";
  results["commit"] = git_commit();
  results["cases"] = Json::array();
  std::string report = fmt::format("# Validation report ({} mode, commit {})\n\n| case | metric | value | reference "
                                   "| bound | pass | grid | wall (s) |\n|---|---|---|---|---|---|---|---|\n",
                                   mode == ValidationMode::quick ? "quick" : "full", git_commit());
  std::string details;
  int failures = 0;
  for (const ValidationCase* c : selected) {
    const auto dir = out / c->name;
    std::filesystem::create_directories(dir);
    if (root) fmt::print(stderr, "validate {} ...\n", c->name);
    const auto t0 = std::chrono::steady_clock::now();
    ValidationResult r = c->run({mode, dir, comm});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& row : r.rows) {
      const bool ok = row.pass();
      failures += ok ? 0 : 1;
      Json j = Json::object();
      j["case"] = c->name;
      j["metric"] = row.metric;
      j["value"] = row.value;
      j["reference"] = row.reference ? Json(*row.reference) : Json();
      j["bound"] = row.bound ? Json(*row.bound) : Json();
      j["comparison"] = !row.bound ? "reported" : row.sense == ValidationRow::Sense::at_most ? "<=" : ">=";
      j["pass"] = ok;
      j["grid"] = row.grid;
      j["wall_s"] = wall;
      results["cases"].push_back(j);
      report += fmt::format("| {} | {} | {:.4g} | {} | {} | {} | {} | {:.1f} |\n", c->name, row.metric, row.value,
                            row.reference ? fmt::format("{:.4g}", *row.reference) : "-",
                            row.bound ? fmt::format("{} {:.4g}", row.sense == ValidationRow::Sense::at_most ? "≤" : "≥",
                                                    *row.bound)
                                      : "reported",
                            ok ? "yes" : "**NO**", row.grid, wall);
      if (root)
        fmt::print(stderr, "  {:<28} {:<24} {:>12.5g}  {}\n", c->name, row.metric, row.value, ok ? "pass" : "FAIL");
    }
    details += fmt::format("\n## {}\n\n{}\n", c->name, c->description);
    if (!r.notes.empty()) details += "\n" + r.notes + "\n";
    for (const auto& p : r.plots) details += fmt::format("\n![{}]({})\n", p.stem().string(), (c->name / p).string());
  }
  if (root) {
    write_file_atomic(out / "results.json", results.dump() + "\n");
    write_file_atomic(out / "report.md", report + details);
    fmt::print(stderr, "wrote {} and {}: {} row(s) failed\n", (out / "results.json").string(),
               (out / "report.md").string(), failures);
  }
  return failures == 0 ? kExitOk : 1;
}

ShippedRun run_shipped_case(const ValidationContext& ctx, const std::string& case_file_name,
                            const std::vector<std::string>& overrides, const std::string& subdir) {
  ShippedRun r;
  r.dir = ctx.dir / subdir;
  RunOptions opt;
  opt.case_file = (std::filesystem::path(HIBMPM_SOURCE_DIR) / "cases" / case_file_name).string();
  opt.out_dir = r.dir.string();
  opt.quiet = true;
  opt.overrides = overrides;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    run_case(opt, ctx.comm);
  } catch (const NumericalError& err) {
    r.failure = err.what();
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& path,
                                                  const std::vector<std::string>& names) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open {}", path.string()));
  std::vector<int> at;
  std::vector<std::vector<double>> cols(names.size());
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (at.empty()) {
      for (const std::string& n : names) {
        const auto it = std::find(cells.begin(), cells.end(), n);
        if (it == cells.end()) throw std::runtime_error(fmt::format("{}: no column '{}'", path.string(), n));
        at.push_back(int(it - cells.begin()));
      }
      continue;
    }
    if (int(cells.size()) <= *std::max_element(at.begin(), at.end())) continue;
    for (std::size_t c = 0; c < at.size(); ++c) cols[c].push_back(std::stod(cells[at[c]]));
  }
  if (at.empty() || cols[0].empty()) throw std::runtime_error(fmt::format("{}: no data rows", path.string()));
  return cols;
}

std::filesystem::path shared_reference(const std::string& name) {
  if (const char* env = std::getenv("HIBMPM_SHARED_DIR")) return std::filesystem::path(env) / "reference" / name;
  return std::filesystem::path(HIBMPM_SOURCE_DIR) / ".." / "shared" / "reference" / name;
}

}  // namespace hibmpm
