// Writes VTK files of small grids, a surface and a point cloud, then reads them
// back with VTK's own readers (read_vtk.py) and checks names, sizes,
// connectivity and every value against the analytic function it came from.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "grid/generators.hpp"
#include "io/vtk.hpp"
#include "util/atomic_file.hpp"
#include "util/json.hpp"

namespace hibmpm {
namespace {

MPI_Comm world() {
  return PETSC_COMM_WORLD;
}
bool is_root() {
  return mpi_rank(world()) == 0;
}

/// a0 + ax*x + ay*y + az*z: every value is a function of its point, so a value
/// written at the wrong point or a misplaced point shows as a mismatch.
using Linear = std::array<double, 4>;
double eval(const Linear& a, const Vec3& x) {
  return a[0] + a[1] * x[0] + a[2] * x[1] + a[3] * x[2];
}

Json linear_spec(const std::vector<Linear>& components) {
  Json rows = Json::array();
  for (const Linear& a : components) {
    Json row = Json::array();
    for (const double c : a) row.push_back(c);
    rows.push_back(std::move(row));
  }
  Json spec = Json::object();
  spec["components"] = static_cast<int>(components.size());
  spec["linear"] = std::move(rows);
  return spec;
}

/// Exact values; JSON has no NaN or infinity, so those travel as strings.
Json values_spec(const std::vector<double>& values, int components) {
  Json list = Json::array();
  for (const double v : values)
    list.push_back(std::isnan(v) ? Json("nan") : std::isinf(v) ? Json(v > 0 ? "inf" : "-inf") : Json(v));
  Json spec = Json::object();
  spec["components"] = components;
  spec["values"] = std::move(list);
  return spec;
}

/// Values of `components` linear functions at `points`, interleaved.
std::vector<double> sample(const std::vector<Linear>& components, const std::vector<Vec3>& points) {
  std::vector<double> v;
  for (const Vec3& x : points)
    for (const Linear& a : components) v.push_back(eval(a, x));
  return v;
}

std::filesystem::path scratch_dir(const std::string& name) {
  return hibmpm::testing::scratch_dir("io_" + name, world());
}

/// Runs read_vtk.py on `data` on rank 0; returns its exit status on every rank.
int read_back(const std::filesystem::path& data, const Json& expect) {
  int status = 0;
  if (is_root()) {
    const std::filesystem::path expect_path = data.string() + ".expect.json";
    write_file_atomic(expect_path, expect.dump());
    const std::string command = fmt::format("'{}' '{}' '{}' '{}'", HIBMPM_VTK_PYTHON, HIBMPM_READ_VTK_SCRIPT,
                                            data.string(), expect_path.string());
    status = std::system(command.c_str());
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, world());
  return status;
}

/// Sets the owned values and exchanges: the layer each piece shares with its
/// high neighbour must come from that neighbour through the ghost layer.
void fill(Field& f, const Linear& a) {
  const Grid& g = f.grid();
  for_each(g.owned(), [&](int i, int j, int k) { f(i, j, k) = eval(a, g.x(i, j, k)); });
  f.exchange();
}

/// Writes two steps of a scalar and a vector field on a Cartesian grid split
/// along `split` when parallel, checking the .pvd and every dataset after each.
void round_trip(const std::string& name, const Int3& n, const std::array<bool, 3>& periodic,
                const std::array<Stretching, 3>& stretch, int split) {
  const std::filesystem::path dir = scratch_dir(name);
  GridRecipe recipe = cartesian_grid(n, Vec3(-1.0, 0.0, 0.5), Vec3(1.0, 1.5, 1.25), periodic, stretch);
  recipe.layout.ranks = {1, 1, 1};
  recipe.layout.ranks[split] = mpi_size(world());
  const Grid grid(world(), recipe.layout, recipe.map);
  Field p(grid, "p"), u(grid, "u"), v(grid, "v"), w(grid, "w");

  Json axes = Json::array();
  for (int d = 0; d < 3; ++d) {
    Json axis = Json::array();
    for (int m = 0; m < n[d]; ++m) {
      Int3 ijk{0, 0, 0};
      ijk[d] = m;
      axis.push_back(recipe.map(ijk[0], ijk[1], ijk[2])[d]);
    }
    axes.push_back(std::move(axis));
  }

  const StructuredWriter writer(grid, dir, "flow");
  TimeSeries series(world(), dir, "flow");
  Json expect = Json::object();
  expect["times"] = Json::array();
  expect["files"] = Json::array();
  expect["datasets"] = Json::array();
  EXPECT_EQ(read_back(series.path(), expect), 0) << "empty collection";

  const double times[] = {0.0, 0.125};
  for (int step = 0; step < 2; ++step) {
    const Linear pressure{0.5 + step, 1.0, 2.0, 3.0};
    const std::vector<Linear> velocity{{double(step), 0, 1, 0}, {0, 0, 0, 1}, {0, 1, 0, 0}};  // (y + step, z, x)
    fill(p, pressure);
    fill(u, velocity[0]);
    fill(v, velocity[1]);
    fill(w, velocity[2]);
    const std::filesystem::path pvts = writer.write(step, {{"p", p}}, {{"velocity", {u, v, w}}});
    series.add(times[step], pvts);

    Json dataset = Json::object();
    dataset["points"] = n[0] * n[1] * n[2];
    dataset["cells"] = (n[0] - 1) * (n[1] - 1) * (n[2] - 1);
    dataset["dimensions"] = Json::Array{n[0], n[1], n[2]};
    dataset["axes"] = axes;
    dataset["pieces"] = mpi_size(world());
    dataset["point_data"] = Json::object();
    dataset["point_data"]["p"] = linear_spec({pressure});
    dataset["point_data"]["velocity"] = linear_spec(velocity);
    expect["times"].push_back(times[step]);
    expect["files"].push_back(pvts.filename().string());
    expect["datasets"].push_back(std::move(dataset));
    EXPECT_EQ(read_back(series.path(), expect), 0) << "after step " << step;
  }
}

TEST(StructuredWriter, StretchedGridRoundTrip) {
  std::array<Stretching, 3> stretch{};
  stretch[1] = {Stretching::Kind::both_ends, 1.5};
  round_trip("stretched", {9, 7, 5}, {false, false, false}, stretch, 1);
}

TEST(StructuredWriter, PeriodicAxisRoundTrip) {
  round_trip("periodic", {8, 5, 4}, {true, false, false}, {}, 0);
}

TEST(StructuredWriter, RejectsFieldOfAnotherGrid) {
  const GridRecipe recipe = cartesian_grid({4, 4, 4}, Vec3::Zero(), Vec3::Ones(), {false, false, false});
  const Grid a(world(), recipe.layout, recipe.map), b(world(), recipe.layout, recipe.map);
  const Field f(b, "f");
  const StructuredWriter writer(a, scratch_dir("foreign"), "x");
  EXPECT_THROW(writer.write(0, {{"f", f}}), std::invalid_argument);
}

TEST(StructuredWriter, UnusableDirectoryThrowsOnEveryRank) {
  const std::filesystem::path dir = scratch_dir("unusable");
  if (is_root()) write_file_atomic(dir / "file", "a file where the output directory should go\n");
  MPI_Barrier(world());
  const GridRecipe recipe = cartesian_grid({4, 4, 4}, Vec3::Zero(), Vec3::Ones(), {false, false, false});
  const Grid grid(world(), recipe.layout, recipe.map);
  // Rank 0 alone creates the directory; the others must fail too instead of
  // going on to a later collective without it.
  EXPECT_THROW(StructuredWriter(grid, dir / "file" / "fields", "x"), std::runtime_error);
}

/// Regular octahedron around (1, 2, 3), triangles oriented outward.
struct Octahedron {
  std::vector<Vec3> points{{2, 2, 3}, {0, 2, 3}, {1, 3, 3}, {1, 1, 3}, {1, 2, 4}, {1, 2, 2}};
  std::vector<std::array<int, 3>> triangles{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                            {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  std::vector<Vec3> centroids() const {
    std::vector<Vec3> c;
    for (const auto& t : triangles) c.push_back((points[t[0]] + points[t[1]] + points[t[2]]) / 3.0);
    return c;
  }
};

TEST(VtkSurface, OctahedronRoundTrip) {
  const std::filesystem::path dir = scratch_dir("surface");
  if (!is_root()) return;
  const Octahedron o;
  const Linear temperature{300.0, 1.0, -2.0, 0.5};
  const std::vector<Linear> traction{{0, 1, 0, 0}, {1, 0, 1, 0}, {-1, 0, 0, 2}};
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> flag{0, nan, inf, -inf, 1, 2, 3, 4};
  const std::vector<double> t_values = sample({temperature}, o.points);
  const std::vector<double> traction_values = sample(traction, o.centroids());
  const std::filesystem::path path = dir / "sphere.vtp";
  write_vtp(path, o.points, o.triangles, {{"temperature", {t_values, 1}}},
            {{"traction", {traction_values, 3}}, {"flag", {flag, 1}}});

  Json expect = Json::object();
  expect["points"] = 6;
  expect["cells"] = 8;
  expect["cell_type"] = 5;  // VTK_TRIANGLE
  expect["connectivity"] = Json::array();
  for (const auto& t : o.triangles) expect["connectivity"].push_back(Json::Array{t[0], t[1], t[2]});
  expect["point_data"] = Json::object();
  expect["point_data"]["temperature"] = linear_spec({temperature});
  expect["cell_data"] = Json::object();
  expect["cell_data"]["traction"] = linear_spec(traction);
  expect["cell_data"]["flag"] = values_spec(flag, 1);
  EXPECT_EQ(read_back(path, expect), 0);
}

TEST(VtkSurface, RejectsBadInput) {
  const Octahedron o;
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "never_written.vtp";
  const std::vector<double> short_array(5, 0.0);
  EXPECT_THROW(write_vtp(path, o.points, {{0, 1, 6}}), std::invalid_argument);
  EXPECT_THROW(write_vtp(path, o.points, o.triangles, {{"t", {short_array, 1}}}), std::invalid_argument);
  EXPECT_THROW(write_vtp(path, o.points, o.triangles, {}, {{"c", {short_array, 1}}}), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(VtkPoints, RoundTripWithNonFiniteValues) {
  const std::filesystem::path dir = scratch_dir("points");
  if (!is_root()) return;
  std::vector<Vec3> points;
  for (int m = 0; m < 11; ++m) points.emplace_back(0.1 * m, std::sin(m), 1.0 / (m + 1));
  const Linear mass{1.0, 0.0, 0.5, -0.25};
  // A symmetric stress tensor as six components (xx, yy, zz, xy, yz, xz).
  const std::vector<Linear> stress{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}, {2, 1, 1, 0}, {-1, 0, 1, 1}};
  std::vector<double> damage(points.size(), 0.25);
  damage[3] = std::numeric_limits<double>::quiet_NaN();
  damage[7] = -std::numeric_limits<double>::infinity();
  const std::vector<double> mass_values = sample({mass}, points), stress_values = sample(stress, points);
  const std::filesystem::path path = dir / "particles.vtu";
  write_vtu_points(path, points, {{"mass", {mass_values, 1}}, {"stress", {stress_values, 6}}, {"damage", {damage, 1}}});

  Json expect = Json::object();
  expect["points"] = static_cast<int>(points.size());
  expect["cells"] = static_cast<int>(points.size());
  expect["cell_type"] = 1;  // VTK_VERTEX
  expect["connectivity"] = Json::array();
  for (int m = 0; m < static_cast<int>(points.size()); ++m) expect["connectivity"].push_back(Json::Array{m});
  expect["point_data"] = Json::object();
  expect["point_data"]["mass"] = linear_spec({mass});
  expect["point_data"]["stress"] = linear_spec(stress);
  expect["point_data"]["damage"] = values_spec(damage, 1);
  EXPECT_EQ(read_back(path, expect), 0);
}

}  // namespace
}  // namespace hibmpm
