// Plot3D grid files: round trips in every layout, files written by a Fortran
// compiler, each kind of bad file, and grids built from a file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "grid/metrics.hpp"
#include "grid/plot3d.hpp"
#include "util/errors.hpp"

namespace hibmpm {
namespace {

namespace fs = std::filesystem;
using Enc = Plot3DEncoding;

fs::path scratch(const std::string& name) {
  const char* env = std::getenv("HIBMPM_TEST_TMP");
  const fs::path dir = fs::path(env ? env : fs::temp_directory_path().string()) / "plot3d";
  fs::create_directories(dir);
  return dir / name;
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Overwrites the little-endian int32 at byte `off`.
void put_i32(std::string& bytes, std::size_t off, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int b = 0; b < 4; ++b) bytes[off + b] = static_cast<char>((u >> (8 * b)) & 0xffu);
}

std::string i32_le(std::int32_t v) {
  std::string s(4, '\0');
  put_i32(s, 0, v);
  return s;
}

// Coordinates with full double mantissas, so float32 storage visibly rounds.
Plot3DGrid sample_grid(const Int3& n = {5, 4, 3}) {
  Plot3DGrid g;
  g.n = n;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        g.x.push_back(0.1 * i + 0.01 * std::sin(j + 2.0 * k));
        g.y.push_back(-0.3 * j + 0.02 * std::cos(i * k + 1.0));
        g.z.push_back(1e3 + 0.7 * k + 1e-3 * std::sin(i + j + 0.5));
      }
  return g;
}

std::string format_name(const Plot3DFormat& f) {
  std::string s = f.encoding == Enc::ascii ? "ascii" : f.encoding == Enc::fortran_records ? "records" : "stream";
  if (f.encoding != Enc::ascii)
    s += std::string(f.byte_order == ByteOrder::little ? "_le" : "_be") + (f.real_bytes == 4 ? "_f32" : "_f64");
  return s + (f.block_count ? "_count" : "");
}

std::vector<Plot3DFormat> all_formats() {
  std::vector<Plot3DFormat> out{{Enc::ascii, ByteOrder::little, 8, true}, {Enc::ascii, ByteOrder::little, 8, false}};
  for (Enc e : {Enc::fortran_records, Enc::raw_stream})
    for (ByteOrder o : {ByteOrder::little, ByteOrder::big})
      for (int r : {4, 8})
        for (bool c : {true, false}) out.push_back({e, o, r, c});
  return out;
}

class RoundTrip : public ::testing::TestWithParam<Plot3DFormat> {};

TEST_P(RoundTrip, ReproducesCoordinates) {
  const Plot3DFormat f = GetParam();
  const fs::path p = scratch("roundtrip_" + format_name(f) + ".x");
  const Plot3DGrid g = sample_grid();
  write_plot3d(p, g, f);
  EXPECT_EQ(detect_plot3d_format(p), f) << describe(detect_plot3d_format(p));
  for (const auto& read : {read_plot3d(p), read_plot3d(p, f)}) {
    EXPECT_EQ(read.n, g.n);
    EXPECT_EQ(read.source, p.string());
    // float32 rounds to nearest: relative error at most 2^-24; ASCII
    // (shortest round-trip text) and float64 are exact.
    const double tol = f.encoding != Enc::ascii && f.real_bytes == 4 ? std::ldexp(1.0, -24) : 0.0;
    for (std::size_t o = 0; o < g.x.size(); ++o) {
      EXPECT_LE(std::abs(read.x[o] - g.x[o]), tol * std::abs(g.x[o])) << o;
      EXPECT_LE(std::abs(read.y[o] - g.y[o]), tol * std::abs(g.y[o])) << o;
      EXPECT_LE(std::abs(read.z[o] - g.z[o]), tol * std::abs(g.z[o])) << o;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Plot3D, RoundTrip, ::testing::ValuesIn(all_formats()),
                         [](const auto& info) { return format_name(info.param); });

// Files written by gfortran (tests/grid/data/make_fixtures.f90).
TEST(Plot3D, ReadsFilesWrittenByFortran) {
  struct Fixture {
    const char* file;
    Plot3DFormat format;
  };
  const Fixture fixtures[] = {
      {"fortran_records_le_f64_count.x", {Enc::fortran_records, ByteOrder::little, 8, true}},
      {"fortran_records_be_f32.x", {Enc::fortran_records, ByteOrder::big, 4, false}},
      {"fortran_stream_be_f64_count.x", {Enc::raw_stream, ByteOrder::big, 8, true}},
      {"fortran_ascii_d_exponent.x", {Enc::ascii, ByteOrder::little, 8, false}},
  };
  for (const auto& fx : fixtures) {
    const fs::path p = fs::path(HIBMPM_GRID_TEST_DATA) / fx.file;
    EXPECT_EQ(detect_plot3d_format(p), fx.format) << fx.file << ": " << describe(detect_plot3d_format(p));
    const Plot3DGrid g = read_plot3d(p);
    ASSERT_EQ(g.n, (Int3{2, 3, 2})) << fx.file;
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 2; ++i) {
          // The fixture values are exact binary fractions: tolerance 0.
          const Vec3 expected(1.0 + i + j / 4.0, 2.0 * j - k / 8.0, k / 2.0 + i / 16.0);
          EXPECT_EQ(g.node(i, j, k), expected) << fx.file << " node " << i << " " << j << " " << k;
        }
  }
}

// ---- bad files: InputError naming the file and the problem ----

void expect_input_error(const fs::path& p, const std::string& phrase, std::optional<Plot3DFormat> f = {}) {
  try {
    read_plot3d(p, f);
    ADD_FAILURE() << p << " was accepted; expected an error containing '" << phrase << "'";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p.string()), std::string::npos) << m;
    EXPECT_NE(m.find(phrase), std::string::npos) << "expected '" << phrase << "' in: " << m;
  }
}

const Plot3DFormat kRecordsF64{Enc::fortran_records, ByteOrder::little, 8, true};
const Plot3DFormat kStreamF64{Enc::raw_stream, ByteOrder::little, 8, false};

// A good file of the sample grid in format f, as bytes.
std::string good_bytes(const Plot3DFormat& f, const std::string& name) {
  const fs::path p = scratch(name);
  write_plot3d(p, sample_grid(), f);
  return read_bytes(p);
}

TEST(Plot3DBadFile, Empty) {
  const fs::path p = scratch("empty.x");
  write_bytes(p, "");
  expect_input_error(p, "the file is empty");
}

TEST(Plot3DBadFile, Missing) {
  expect_input_error(scratch("does_not_exist.x"), "cannot open the file");
}

TEST(Plot3DBadFile, AsciiTruncated) {
  std::string text = good_bytes({Enc::ascii, ByteOrder::little, 8, true}, "ascii_good.x");
  text.erase(text.find_last_of(" \n", text.find_last_not_of(" \n")) + 1);  // drop the last value
  const fs::path p = scratch("ascii_truncated.x");
  write_bytes(p, text);
  expect_input_error(p, "truncated: expected 180 coordinate values, found 179");
}

TEST(Plot3DBadFile, AsciiTooManyValues) {
  const fs::path p = scratch("ascii_extra.x");
  write_bytes(p, good_bytes({Enc::ascii, ByteOrder::little, 8, true}, "ascii_good.x") + "0.5\n");
  expect_input_error(p, "do not match the data size: found 181 values after the header, expected 180");
}

TEST(Plot3DBadFile, AsciiNotANumber) {
  const fs::path p = scratch("ascii_word.x");
  write_bytes(p, "1\n2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 zero 0 0 1 1\n0 0 0 0 1 1 1 1\n");
  expect_input_error(p, "'zero' on line 4 is not a number");
}

TEST(Plot3DBadFile, AsciiHeaderProblems) {
  const struct {
    const char* name;
    const char* text;
    const char* phrase;
  } cases[] = {
      {"ascii_zero_dim.x", "1\n5 0 3\n", "non-positive dimension nj = 0"},
      {"ascii_huge_dims.x", "1\n100000 100000 100000\n0 0 0\n",
       "implausibly large dimensions 100000 x 100000 x 100000"},
      {"ascii_flat.x", "2 2 1\n0 1 0 1  0 0 1 1  0 0 0 0\n", "dimension nk = 1 is smaller than 2"},
      {"ascii_blocks.x", "2\n2 2 2\n2 2 2\n", "the file holds 2 blocks; only single-block grids are supported"},
      {"ascii_real_dim.x", "1\n2.5 2 2\n", "'2.5' on line 2 is not an integer"},
      {"ascii_header_only.x", "1\n", "truncated: the file ends before the header ni nj nk"},
      {"ascii_big_header.x", "1\n1000 1000 1000\n0 1 2\n", "truncated: expected 3000000000 coordinate values, found 3"},
  };
  for (const auto& c : cases) {
    const fs::path p = scratch(c.name);
    write_bytes(p, c.text);
    expect_input_error(p, c.phrase);
  }
}

TEST(Plot3DBadFile, NonFiniteCoordinateNamesTheNode) {
  Plot3DGrid g = sample_grid();
  g.y[g.index(1, 2, 0)] = std::numeric_limits<double>::quiet_NaN();
  const fs::path text = scratch("ascii_nan.x");
  write_plot3d(text, g, {Enc::ascii, ByteOrder::little, 8, true});
  expect_input_error(text, "non-finite y coordinate (nan) at node (i, j, k) = (1, 2, 0)");

  g = sample_grid();
  g.z[g.index(4, 3, 2)] = -std::numeric_limits<double>::infinity();
  const fs::path binary = scratch("records_inf.x");
  write_plot3d(binary, g, kRecordsF64);
  expect_input_error(binary, "non-finite z coordinate (-inf) at node (i, j, k) = (4, 3, 2)");
}

TEST(Plot3DBadFile, BinaryGarbage) {
  std::mt19937 rng(99);
  std::string bytes;
  for (int b = 0; b < 1000; ++b) bytes.push_back(static_cast<char>(rng() & 0xffu));
  const fs::path p = scratch("garbage.x");
  write_bytes(p, bytes);
  expect_input_error(p, "unrecognised layout");
}

// Byte offsets in a little-endian records file with block count: the block
// count record is bytes 0-11, the dimension record 12-31 (ni at 16).
constexpr std::size_t kNiOffset = 16;

TEST(Plot3DBadFile, RecordsTruncated) {
  std::string bytes = good_bytes(kRecordsF64, "records_good.x");
  bytes.resize(bytes.size() - 10);  // the trailing marker and 6 bytes of the last value
  const fs::path p = scratch("records_truncated.x");
  write_bytes(p, bytes);
  expect_input_error(p, "truncated: expected 180 coordinate values, found 179");
}

TEST(Plot3DBadFile, RecordsHeaderProblems) {
  const struct {
    const char* name;
    int dim;
    std::int32_t value;
    const char* phrase;
  } cases[] = {
      {"records_nk4.x", 2, 4, "header dimensions 5 x 4 x 4 do not match the data size"},
      {"records_negative.x", 1, -4, "non-positive dimension nj = -4"},
      {"records_huge.x", 0, 2000000000, "implausibly large dimensions 2000000000 x 4 x 3"},
  };
  for (const auto& c : cases) {
    std::string bytes = good_bytes(kRecordsF64, "records_good.x");
    put_i32(bytes, kNiOffset + 4 * c.dim, c.value);
    const fs::path p = scratch(c.name);
    write_bytes(p, bytes);
    expect_input_error(p, c.phrase);
  }
}

TEST(Plot3DBadFile, RecordsDimensionBelowTwo) {
  const fs::path p = scratch("records_flat.x");
  write_plot3d(p, sample_grid({5, 4, 1}), kRecordsF64);
  expect_input_error(p, "dimension nk = 1 is smaller than 2");
}

TEST(Plot3DBadFile, RecordsMultiBlock) {
  auto record = [](const std::string& payload) {
    return i32_le(std::int32_t(payload.size())) + payload + i32_le(std::int32_t(payload.size()));
  };
  std::string dims;
  for (int v : {2, 2, 2, 3, 2, 2}) dims += i32_le(v);
  const fs::path p = scratch("records_two_blocks.x");
  write_bytes(p, record(i32_le(2)) + record(dims) + record(std::string(3 * 8 * 8, '\0')) +
                     record(std::string(3 * 12 * 8, '\0')));
  expect_input_error(p, "the file holds 2 blocks");
}

TEST(Plot3DBadFile, StreamProblems) {
  std::string bytes = good_bytes(kStreamF64, "stream_good.x");
  const fs::path extra = scratch("stream_extra.x");
  write_bytes(extra, bytes + std::string(8, '\0'));
  expect_input_error(extra,
                     "do not match the data size: 1448 bytes follow the header (expected 720 bytes for "
                     "float32 or 1440 for float64)");

  const fs::path cut = scratch("stream_cut.x");
  write_bytes(cut, bytes.substr(0, bytes.size() - 100));
  expect_input_error(cut, "truncated: expected 180 coordinate values, found 167", kStreamF64);
  write_bytes(cut, bytes.substr(0, 12 + 700));  // less than even float32 data
  expect_input_error(cut,
                     "truncated: expected 180 coordinate values (720 bytes for float32 or 1440 for float64), "
                     "found 700 bytes");

  // Without markers a bad header is only diagnosed when the layout is given.
  put_i32(bytes, 0, 0);
  const fs::path zero = scratch("stream_zero_ni.x");
  write_bytes(zero, bytes);
  expect_input_error(zero, "non-positive dimension ni = 0", kStreamF64);
  expect_input_error(zero, "unrecognised layout");
}

TEST(Plot3DBadFile, WrongRequestedLayout) {
  const fs::path p = scratch("records_le.x");
  write_plot3d(p, sample_grid(), kRecordsF64);
  expect_input_error(p, "does not fit the requested layout (Fortran records, big-endian, float64, with block count)",
                     Plot3DFormat{Enc::fortran_records, ByteOrder::big, 8, true});
}

// ---- grids built from a file ----

// The nodes of a generator's grid as a Plot3D grid; `extra` more planes in
// direction d continue the map (a repeated periodic seam when extra = 1).
Plot3DGrid from_map(const GridRecipe& r, int d = 0, int extra = 0) {
  Plot3DGrid g;
  g.n = r.layout.n;
  g.n[d] += extra;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const Vec3 x = r.map(i, j, k);
        g.x.push_back(x[0]);
        g.y.push_back(x[1]);
        g.z.push_back(x[2]);
      }
  return g;
}

// Same coordinates on ghosts too, so the same metrics: tolerance 0.
void expect_same_grid(const Grid& a, const Grid& b) {
  ASSERT_EQ(a.n(), b.n());
  for (int c = 0; c < 3; ++c)
    for (std::size_t o = 0; o < a.local_size(); ++o)
      ASSERT_EQ(a.coord(c).data()[o], b.coord(c).data()[o]) << c << " " << o;
}

TEST(Plot3DRecipe, BuildsTheGridOfTheFile) {
  const GridRecipe gen = cartesian_grid({7, 6, 5}, Vec3(0, 0, 0), Vec3(1, 2, 3), {false, false, false},
                                        {Stretching{Stretching::Kind::both_ends, 2.0}, Stretching{}, Stretching{}});
  const fs::path p = scratch("recipe.x");
  write_plot3d(p, from_map(gen), kRecordsF64);
  const GridRecipe r = plot3d_recipe(read_plot3d(p), gen.layout.periodic, gen.layout.period_shift);
  const Grid expected(PETSC_COMM_SELF, gen.layout, gen.map), got(PETSC_COMM_SELF, r.layout, r.map);
  expect_same_grid(got, expected);
  EXPECT_LT(Metrics(got).gcl_defect(), 1e-13);
}

TEST(Plot3DRecipe, DropsARepeatedPeriodicSeam) {
  const GridRecipe gen = cartesian_grid({6, 5, 4}, Vec3(0, 0, 0), Vec3(1, 2, 3), {true, false, false});
  const std::array<Vec3, 3> shift{Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero()};
  const Grid expected(PETSC_COMM_SELF, gen.layout, gen.map);
  for (int extra : {1, 0}) {  // seam repeated in the file, and not
    const GridRecipe r = plot3d_recipe(from_map(gen, 0, extra), {true, false, false}, shift);
    EXPECT_EQ(r.layout.n, gen.layout.n) << "extra planes " << extra;
    expect_same_grid(Grid(PETSC_COMM_SELF, r.layout, r.map), expected);
  }
  // Rotational periodicity: the repeated seam coincides with the first plane.
  const GridRecipe ring = annulus_grid({4, 12, 3}, 1.0, 2.0, 0.0, 1.0, false);
  const GridRecipe r = plot3d_recipe(from_map(ring, 1, 1), ring.layout.periodic, ring.layout.period_shift);
  EXPECT_EQ(r.layout.n, ring.layout.n);
  expect_same_grid(Grid(PETSC_COMM_SELF, r.layout, r.map), Grid(PETSC_COMM_SELF, ring.layout, ring.map));
}

TEST(Plot3DRecipe, RejectsAPartlyRepeatedSeam) {
  const GridRecipe gen = cartesian_grid({6, 5, 4}, Vec3(0, 0, 0), Vec3(1, 2, 3), {true, false, false});
  Plot3DGrid g = from_map(gen, 0, 1);
  g.source = "seam.x";
  g.y[g.index(6, 2, 1)] += 0.5;  // one node of the seam plane off its partner
  try {
    plot3d_recipe(g, {true, false, false}, {Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero()});
    ADD_FAILURE() << "a partly repeated seam was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'seam.x': periodic direction i: 19 of the 20 nodes of the last plane"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hibmpm
