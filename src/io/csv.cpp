#include "io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <iterator>
#include <stdexcept>
#include <string_view>

#include "grid/petsc.hpp"
#include "util/atomic_file.hpp"
#include "util/collective.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace {

/// The header row; validates the column names.
std::string header_of(const std::vector<std::string>& columns) {
  std::string header = "time";
  for (auto c = columns.begin(); c != columns.end(); ++c) {
    if (c->empty() || c->find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument(
          fmt::format("CSV column name '{}' is empty or holds a comma, quote or line break", *c));
    if (*c == "time" || std::find(columns.begin(), c, *c) != c)
      throw std::invalid_argument(fmt::format("CSV column '{}' appears twice", *c));
    header += ',';
    header += *c;
  }
  header += '\n';
  return header;
}

/// The complete rows of the series at `path` with time <= t_resume, as text.
std::string rows_up_to(const std::filesystem::path& path, const std::string& header, double t_resume) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!std::filesystem::exists(path)) return {};
    throw std::runtime_error(fmt::format("cannot read '{}'", path.string()));
  }
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!text.starts_with(header))
    throw InputError(fmt::format("'{}': header does not match the monitored columns '{}'", path.string(),
                                 std::string_view(header).substr(0, header.size() - 1)));
  const auto fields = std::count(header.begin(), header.end(), ',') + 1;
  std::string kept;
  int line = 2;
  for (std::size_t pos = header.size(), end; pos < text.size(); pos = end + 1, ++line) {
    end = text.find('\n', pos);
    // A row without its line break is the torn last write of an interrupted run.
    if (end == std::string::npos) break;
    const std::string_view row(text.data() + pos, end - pos);
    double time = 0.0;
    const char* row_end = row.data() + row.size();
    const auto [time_end, ec] = std::from_chars(row.data(), row_end, time);
    const bool time_ok = ec == std::errc() && (time_end == row_end || *time_end == ',');
    if (!time_ok || std::count(row.begin(), row.end(), ',') + 1 != fields)
      throw InputError(
          fmt::format("'{}' line {}: expected {} comma-separated numbers, time first", path.string(), line, fields));
    if (time <= t_resume) kept.append(text, pos, end + 1 - pos);
  }
  return kept;
}

void append_number(fmt::memory_buffer& row, double v) {
  // fmt writes a NaN with its sign bit as "-nan"; the sign carries no meaning.
  if (std::isnan(v))
    fmt::format_to(std::back_inserter(row), "nan");
  else
    fmt::format_to(std::back_inserter(row), "{}", v);
}

}  // namespace

CsvSeries::CsvSeries(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns)
    : CsvSeries(comm, std::move(path), std::move(columns), std::string()) {}

CsvSeries::CsvSeries(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns,
                     const std::string& rows)
    : comm_(comm), path_(std::move(path)), columns_(std::move(columns)) {
  const std::string header = header_of(columns_);
  run_collectively(comm, [&] {
    if (mpi_rank(comm) != 0) return;
    write_file_atomic(path_, header + rows);
    out_.open(path_, std::ios::binary | std::ios::app);
    if (!out_)
      throw OutputError(fmt::format("cannot open '{}' for appending: {}", path_.string(), std::strerror(errno)));
  });
}

CsvSeries CsvSeries::resume(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns,
                            double t_resume) {
  const std::string header = header_of(columns);
  std::string rows;
  run_collectively(comm, [&] {
    if (mpi_rank(comm) == 0) rows = rows_up_to(path, header, t_resume);
  });
  return CsvSeries(comm, std::move(path), std::move(columns), rows);
}

void CsvSeries::append(double time, const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument(
        fmt::format("'{}': row of {} values for {} columns", path_.string(), values.size(), columns_.size()));
  run_collectively(comm_, [&] {
    if (!out_.is_open()) return;  // not rank 0
    fmt::memory_buffer row;
    append_number(row, time);
    for (const double v : values) {
      row.push_back(',');
      append_number(row, v);
    }
    row.push_back('\n');
    // The size before the row (every row is flushed, so the file's size is exact; tellp of an
    // append stream is not the end before its first write).
    std::error_code size_error;
    const std::uintmax_t before = std::filesystem::file_size(path_, size_error);
    out_.write(row.data(), static_cast<std::streamsize>(row.size()));
    out_.flush();
    if (out_) return;
    // Take a partly written row back off, so the series holds complete rows only.
    const std::string reason = std::strerror(errno);
    out_.close();
    std::error_code ec;
    if (!size_error) std::filesystem::resize_file(path_, before, ec);
    throw OutputError(fmt::format("writing '{}' failed: {}", path_.string(), reason));
  });
}

}  // namespace hibmpm
