// CsvSeries: header, rows, exact round trip of doubles, non-finite values,
// rejected rows and column names, and resuming after a restart. Under mpirun
// every rank makes the calls and rank 0 alone writes, so every rank checks
// the file as rank 0 sees it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "grid/petsc.hpp"
#include "io/csv.hpp"
#include "util/atomic_file.hpp"
#include "util/errors.hpp"

namespace hibmpm {
namespace {

MPI_Comm world() {
  return PETSC_COMM_WORLD;
}
bool is_root() {
  return mpi_rank(world()) == 0;
}

std::filesystem::path scratch_file(const std::string& name) {
  return hibmpm::testing::scratch_dir("csv_" + name, world()) / "series.csv";
}

/// The file as rank 0 sees it, on every rank (only rank 0 writes, so only its view is defined).
std::string text_on_root(const std::filesystem::path& path) {
  std::string text;
  if (is_root()) {
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  unsigned long size = text.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG, 0, world());
  text.resize(size);
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, world());
  return text;
}

/// Puts `text` at `path` on rank 0, as an earlier run would have left it.
void leave_file(const std::filesystem::path& path, const std::string& text) {
  if (is_root()) write_file_atomic(path, text);
  MPI_Barrier(world());
}

const std::vector<std::string> kColumns{"sphere.vz", "sphere.fz"};

TEST(CsvSeries, HeaderAndRows) {
  const auto path = scratch_file("rows");
  CsvSeries series(world(), path, kColumns);
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n") << "header before the first row";
  series.append(0.0, {1.5, -2.0});
  series.append(0.25, {0.1, 1e-300});
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n0,1.5,-2\n0.25,0.1,1e-300\n");
  EXPECT_EQ(series.columns(), kColumns);
}

TEST(CsvSeries, NewSeriesReplacesOldFile) {
  const auto path = scratch_file("replace");
  leave_file(path, "time,old\n1,2\n");
  const CsvSeries series(world(), path, kColumns);
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n");
}

TEST(CsvSeries, PrecisionRoundTrip) {
  const auto path = scratch_file("precision");
  const std::vector<double> values{1.0 / 3.0,
                                   0.1 + 0.2,
                                   -6.02214076e23,
                                   -0.0,
                                   std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::epsilon(),
                                   123456789.123456789};
  std::vector<std::string> columns;
  for (std::size_t c = 0; c < values.size(); ++c) columns.push_back(fmt::format("q{}", c));
  CsvSeries series(world(), path, columns);
  const double time = 2.0 / 7.0;
  series.append(time, values);
  const std::string text = text_on_root(path);
  const std::string row = text.substr(text.find('\n') + 1);
  std::vector<double> parsed;
  const char* p = row.c_str();
  for (;; ++p) {
    char* end = nullptr;
    parsed.push_back(std::strtod(p, &end));
    p = end;
    if (*p != ',') break;
  }
  ASSERT_EQ(*p, '\n') << row;
  ASSERT_EQ(parsed.size(), values.size() + 1) << row;
  EXPECT_EQ(parsed[0], time);
  for (std::size_t c = 0; c < values.size(); ++c) {
    EXPECT_EQ(parsed[c + 1], values[c]) << "column " << c << " in " << row;
    EXPECT_EQ(std::signbit(parsed[c + 1]), std::signbit(values[c])) << "column " << c;
  }
}

TEST(CsvSeries, NonFiniteValues) {
  const auto path = scratch_file("nonfinite");
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CsvSeries series(world(), path, {"a", "b", "c", "d"});
  series.append(1.0, {nan, -nan, inf, -inf});
  EXPECT_EQ(text_on_root(path), "time,a,b,c,d\n1,nan,nan,inf,-inf\n");
}

TEST(CsvSeries, RejectsWrongColumnCount) {
  const auto path = scratch_file("count");
  CsvSeries series(world(), path, kColumns);
  series.append(0.0, {1.0, 2.0});
  EXPECT_THROW(series.append(1.0, {1.0}), std::invalid_argument);
  EXPECT_THROW(series.append(1.0, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n0,1,2\n") << "no partial row";
}

TEST(CsvSeries, RejectsBadColumnNames) {
  const auto path = scratch_file("names");
  for (const std::vector<std::string>& columns :
       std::vector<std::vector<std::string>>{{"a,b"}, {""}, {"a\"b"}, {"a\nb"}, {"a", "a"}, {"time"}}) {
    EXPECT_THROW(CsvSeries(world(), path, columns), std::invalid_argument) << columns.front();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(CsvSeries, ResumeDropsLaterRows) {
  const auto path = scratch_file("resume");
  {
    CsvSeries series(world(), path, kColumns);
    for (int n = 0; n < 5; ++n) series.append(0.1 * n, {double(n), -double(n)});
  }
  CsvSeries resumed = CsvSeries::resume(world(), path, kColumns, 0.2);
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n0,0,-0\n0.1,1,-1\n0.2,2,-2\n")
      << "rows up to t_resume = 0.2 kept (0.1 * 2 == 0.2 exactly)";
  resumed.append(0.25, {7.0, 8.0});
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n0,0,-0\n0.1,1,-1\n0.2,2,-2\n0.25,7,8\n");
}

TEST(CsvSeries, ResumeDropsTornLastRow) {
  const auto path = scratch_file("torn");
  leave_file(path, "time,sphere.vz,sphere.fz\n0,1,2\n0.5,3,4\n0.75,5");
  const CsvSeries resumed = CsvSeries::resume(world(), path, kColumns, 10.0);
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n0,1,2\n0.5,3,4\n");
}

TEST(CsvSeries, ResumeRejectsDifferentHeaderOnEveryRank) {
  const auto path = scratch_file("header");
  const std::string old = "time,sphere.vz\n0,1\n";
  leave_file(path, old);
  EXPECT_THROW(CsvSeries::resume(world(), path, kColumns, 1.0), InputError);
  EXPECT_EQ(text_on_root(path), old) << "a rejected file stays as it was";
}

TEST(CsvSeries, ResumeRejectsMalformedRow) {
  const auto path = scratch_file("malformed");
  leave_file(path, "time,sphere.vz,sphere.fz\n0,1,2\nzero,1,2\n");
  EXPECT_THROW(CsvSeries::resume(world(), path, kColumns, 1.0), InputError);
  leave_file(path, "time,sphere.vz,sphere.fz\n0,1\n");
  EXPECT_THROW(CsvSeries::resume(world(), path, kColumns, 1.0), InputError);
}

TEST(CsvSeries, ResumeWithoutFileStartsNewSeries) {
  const auto path = scratch_file("missing");
  CsvSeries resumed = CsvSeries::resume(world(), path, kColumns, 1.0);
  resumed.append(1.5, {1.0, 2.0});
  EXPECT_EQ(text_on_root(path), "time,sphere.vz,sphere.fz\n1.5,1,2\n");
}

}  // namespace
}  // namespace hibmpm
