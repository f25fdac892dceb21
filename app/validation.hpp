#pragma once
// Registered validation cases for `hibmpm validate`. Each case runs its
// computation and returns result rows; pass/fail is decided here from value
// and bound, never written by the case.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <mpi.h>

#include "util/json.hpp"

namespace hibmpm {

enum class ValidationMode { quick, full };

struct ValidationRow {
  std::string metric;
  double value = 0.0;
  std::optional<double> reference;
  std::optional<double> bound;  // nullopt = reported only
  enum class Sense { at_most, at_least } sense = Sense::at_most;
  std::string grid;
  bool pass() const;
};

struct ValidationContext {
  ValidationMode mode;
  std::filesystem::path dir;  // the case's own folder for CSV/PNG
  MPI_Comm comm;
};

struct ValidationResult {
  std::vector<ValidationRow> rows;
  std::vector<std::filesystem::path> plots;  // PNGs to show in report.md, relative to the output folder
  std::string notes;                         // one paragraph for report.md
};

struct ValidationCase {
  std::string name;
  std::string description;
  std::function<ValidationResult(const ValidationContext&)> run;
};

/// Static registration: `static const bool r = register_validation({...});` in the case's file.
bool register_validation(ValidationCase c);
const std::vector<ValidationCase>& validation_cases();

/// Runs the selected cases (all when `names` is empty) and writes results.json and report.md.
int run_validation(const std::vector<std::string>& names, ValidationMode mode, const std::filesystem::path& out,
                   MPI_Comm comm);

/// A folder of the shared reference data (../shared/reference/<name> next to
/// the source tree, or $HIBMPM_SHARED_DIR/reference/<name>).
std::filesystem::path shared_reference(const std::string& name);

/// The named columns of a CSV file with a header row ('#' lines are comments; rows too short
/// for a column are skipped). Throws std::runtime_error naming the file and what is missing.
std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& path,
                                                  const std::vector<std::string>& names);

/// A shipped case of cases/ run through `hibmpm run` into ctx.dir / subdir with `overrides`
/// (section.key=value): its wall time, and the message if it ended in a NumericalError (the
/// series written up to then is still there).
struct ShippedRun {
  std::filesystem::path dir;
  double wall_seconds = 0.0;
  std::string failure;
};
ShippedRun run_shipped_case(const ValidationContext& ctx, const std::string& case_file_name,
                            const std::vector<std::string>& overrides, const std::string& subdir = "run");

/// Runs a plotting script from tools/ with Debian's python (it has matplotlib).
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace hibmpm
