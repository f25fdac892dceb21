#pragma once
// Time series of scalar monitors (forces, body velocities, residuals) as CSV:
// one header row `time,<column>,...` and one row per append, flushed at once
// so that an interrupted run keeps every row it computed.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <mpi.h>

namespace hibmpm {

class CsvSeries {
 public:
  /// Starts a new series at `path`, replacing any file there. `columns` are the
  /// names after the leading `time` column; they must be unique, non-empty and
  /// free of commas, quotes and line breaks (std::invalid_argument otherwise).
  /// Only rank 0 of `comm` touches the file; the header is written
  /// collectively, so a failure there throws on every rank.
  CsvSeries(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns);

  /// Continues the series at `path` after a restart at `t_resume`: keeps the
  /// rows with time <= t_resume, drops later ones (the run recomputes them) and
  /// a torn last row, and rewrites the file atomically. A missing file starts a
  /// new series. Collective like the constructor; throws InputError on every
  /// rank if the file's header differs from `columns` or a complete row is
  /// malformed (wrong field count, unreadable time).
  static CsvSeries resume(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns, double t_resume);

  /// Appends the row (time, values...): shortest round-trip decimal form,
  /// non-finite values as nan, inf, -inf. Throws std::invalid_argument on every
  /// rank if values.size() != columns().size(); an I/O error on rank 0 (disk
  /// full) takes the partial row back off and throws OutputError on every rank
  /// (one small reduction per row). Collective.
  void append(double time, const std::vector<double>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  /// Validates the columns; on rank 0 replaces the file by `header` + `rows` and opens it for appending.
  CsvSeries(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns, const std::string& rows);

  MPI_Comm comm_;
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::ofstream out_;  // open on rank 0 only
};

}  // namespace hibmpm
