// Body surfaces: built-in generators (closed, outward, right volume), rigid transforms, exact
// STL (ASCII, binary) and OBJ round trips, and every check on a small broken file written here.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>

#include "ib/mesh_checks.hpp"
#include "ib/surface_io.hpp"
#include "test_util.hpp"
#include "util/errors.hpp"

namespace hibmpm {
namespace {

constexpr double kPi = std::numbers::pi;

std::filesystem::path scratch() {
  static const std::filesystem::path dir = testing::scratch_dir("ib_surface", MPI_COMM_SELF);
  return dir;
}

// Text or binary content alike: the bytes of `s`, unchanged.
void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

// The InputError message of f(), or "" if it did not throw one.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

NamedSurface named(SurfaceMesh m, std::string name = "generated") {
  return {std::move(m), {std::move(name), {}}};
}

void expect_valid_outward(const SurfaceMesh& m) {
  NamedSurface s = named(m);
  EXPECT_EQ(validate_surface(s), "");  // closed, manifold, no degenerate triangle, already outward
  EXPECT_GT(enclosed_volume(m.vertices, m.triangles), 0.0);
}

TEST(Generators, ClosedOutwardWithTheRightVolume) {
  const SurfaceMesh s = icosphere(7, 0.5, Vec3(0.1, 0.2, 0.3));
  expect_valid_outward(s);
  // Inscribed polyhedron: slightly less than the ball (1.1% for 980 triangles).
  const double ball = 4.0 / 3.0 * kPi * 0.125;
  EXPECT_LT(enclosed_volume(s.vertices, s.triangles), ball);
  EXPECT_GT(enclosed_volume(s.vertices, s.triangles), 0.985 * ball);
  // The paper's resolutions, as the nearest icosphere.
  EXPECT_EQ(sphere_surface(350, 1.0).triangles.size(), 320u);
  EXPECT_EQ(sphere_surface(1000, 1.0).triangles.size(), 980u);
  EXPECT_EQ(sphere_surface(1900, 1.0).triangles.size(), 2000u);
  EXPECT_EQ(sphere_surface(3800, 1.0).triangles.size(), 3920u);

  const SurfaceMesh e = ellipsoid_surface(10, Vec3(0.5, 0.3, 0.2));
  expect_valid_outward(e);
  EXPECT_NEAR(enclosed_volume(e.vertices, e.triangles), 4.0 / 3.0 * kPi * 0.03, 0.01 * 4.0 / 3.0 * kPi * 0.03);

  const SurfaceMesh b = box_surface(Vec3(-1, 0, 0), Vec3(1, 0.5, 0.25), 3);
  expect_valid_outward(b);
  EXPECT_NEAR(enclosed_volume(b.vertices, b.triangles), 0.25, 1e-14);
  EXPECT_EQ(b.triangles.size(), 6u * 2 * 9);

  const SurfaceMesh c = cylinder_surface(0.3, -0.5, 0.5, 64, 4, 3);
  expect_valid_outward(c);
  const double vc = 64 * 0.5 * 0.09 * std::sin(2 * kPi / 64);  // inscribed 64-gon prism
  EXPECT_NEAR(enclosed_volume(c.vertices, c.triangles), vc, 1e-12);

  // thick tube 0.2 .. 0.45, length 1: outer minus inner inscribed 64-gon prism
  const SurfaceMesh tube = tube_surface(0.2, 0.45, -0.5, 0.5, 64, 3, Vec3(0.1, 0, 0));
  expect_valid_outward(tube);
  const double vt = 64 * 0.5 * (0.45 * 0.45 - 0.04) * std::sin(2 * kPi / 64);
  EXPECT_NEAR(enclosed_volume(tube.vertices, tube.triangles), vt, 1e-12);

  const SurfaceMesh t = torus_surface(0.5, 0.2, 48, 24);
  expect_valid_outward(t);
  EXPECT_NEAR(enclosed_volume(t.vertices, t.triangles), 2 * kPi * kPi * 0.5 * 0.04, 0.02 * 2 * kPi * kPi * 0.02);
}

TEST(Transforms, ScaleRotateTranslate) {
  SurfaceMesh m = box_surface(Vec3(0, 0, 0), Vec3(1, 2, 3), 1);
  rotate(m, rotation(Vec3(1, 1, 0), 0.7));
  EXPECT_NEAR(enclosed_volume(m.vertices, m.triangles), 6.0, 1e-12);
  scale(m, Vec3(2, 1, 1));
  EXPECT_NEAR(enclosed_volume(m.vertices, m.triangles), 12.0, 1e-12);
  scale(m, Vec3(-1, 1, 1));  // a reflection keeps the normals outward
  EXPECT_NEAR(enclosed_volume(m.vertices, m.triangles), 12.0, 1e-12);
  const Aabb before = bounding_box(m.vertices);
  translate(m, Vec3(0.5, -1, 2));
  const Aabb after = bounding_box(m.vertices);
  EXPECT_NEAR((after.lo - before.lo - Vec3(0.5, -1, 2)).norm(), 0.0, 1e-14);
  NamedSurface s = named(m);
  EXPECT_EQ(validate_surface(s), "");
}

// Mean curvature per triangle (the curved IB profile's H): 1/R on a sphere, 0 on a box's faces
// (its edges are features, not curvature), 1/(2R) on a cylinder's side, and on a torus the
// principal curvatures' mean at the outer and the inner (saddle) equator.
TEST(Surface, TriangleMeanCurvatureOfSphereBoxCylinderAndTorus) {
  const SurfaceMesh sphere = icosphere(7, 0.3, Vec3(0.1, -0.2, 0.3));
  for (double H : triangle_mean_curvature(sphere)) EXPECT_NEAR(H, 1.0 / 0.3, 0.05 / 0.3);
  for (double H : triangle_mean_curvature(box_surface(Vec3(0, 0, 0), Vec3(1, 2, 3), 3))) EXPECT_EQ(H, 0.0);
  const SurfaceMesh cyl = cylinder_surface(0.5, 0.0, 2.0, 48, 8, 3);
  const std::vector<double> hc = triangle_mean_curvature(cyl);
  int side = 0;
  for (std::size_t t = 0; t < cyl.triangles.size(); ++t) {
    if (std::fabs(triangle_normal(cyl.vertices, cyl.triangles[t])[2]) > 0.5) {
      EXPECT_NEAR(hc[t], 0.0, 1e-12);  // caps
    } else {
      EXPECT_NEAR(hc[t], 1.0 / (2 * 0.5), 0.01);
      ++side;
    }
  }
  EXPECT_EQ(side, 2 * 48 * 8);
  const double R = 1.0, r = 0.4;
  const SurfaceMesh torus = torus_surface(R, r, 96, 48);
  const std::vector<double> ht = triangle_mean_curvature(torus);
  std::size_t outer = 0, inner = 0;
  double r_out = 0.0, r_in = 1e300;
  for (std::size_t t = 0; t < torus.triangles.size(); ++t) {
    const Tri& tr = torus.triangles[t];
    const Vec3 c = (torus.vertices[tr[0]] + torus.vertices[tr[1]] + torus.vertices[tr[2]]) / 3.0;
    const double rho = std::hypot(c[0], c[1]);
    if (rho > r_out) r_out = rho, outer = t;
    if (rho < r_in) r_in = rho, inner = t;
  }
  EXPECT_NEAR(ht[outer], 0.5 * (1 / r + 1 / (R + r)), 0.02 * ht[outer]);
  EXPECT_NEAR(ht[inner], 0.5 * (1 / r - 1 / (R - r)), 0.03 * ht[inner]);
}

// Same triangles with the same corner coordinates, bit for bit.
void expect_same_mesh(const SurfaceMesh& a, const SurfaceMesh& b) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t t = 0; t < a.triangles.size(); ++t)
    for (int v = 0; v < 3; ++v) ASSERT_EQ(a.vertices[a.triangles[t][v]], b.vertices[b.triangles[t][v]]) << t;
}

TEST(SurfaceIo, AsciiStlReadsBackExactly) {
  SurfaceMesh m = icosphere(4, 0.37, Vec3(0.1, -0.2, 1.0 / 3.0));
  rotate(m, rotation(Vec3(0.3, 1, -0.2), 1.1));
  const auto path = scratch() / "sphere_ascii.stl";
  write_stl_ascii(path, m);
  const NamedSurface r = read_surface(path);
  expect_same_mesh(m, r.mesh);
  EXPECT_EQ(r.source.name, path.string());
  EXPECT_EQ(r.source.triangle_line.size(), m.triangles.size());
  EXPECT_EQ(r.source.triangle_line[1], 2 + 7);  // "solid" line, then 7 lines per facet
}

TEST(SurfaceIo, BinaryStlReadsBackExactly) {
  SurfaceMesh m = torus_surface(0.5, 0.2, 16, 8);
  for (Vec3& x : m.vertices)
    for (int d = 0; d < 3; ++d) x[d] = double(float(x[d]));  // the format stores floats
  const auto path = scratch() / "torus_binary.STL";
  write_stl_binary(path, m);
  EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * m.triangles.size());
  const NamedSurface r = read_surface(path);
  expect_same_mesh(m, r.mesh);
  EXPECT_TRUE(r.source.triangle_line.empty());
}

TEST(SurfaceIo, ObjReadsBackExactly) {
  SurfaceMesh m = cylinder_surface(0.3, -0.1, 0.7, 12, 2, 2, Vec3(0.01, 0.02, 0.03));
  const auto path = scratch() / "cylinder.obj";
  write_obj(path, m);
  const NamedSurface r = read_surface(path);
  EXPECT_EQ(r.mesh.vertices, m.vertices);
  EXPECT_EQ(r.mesh.triangles, m.triangles);
}

TEST(SurfaceIo, ObjPolygonsNegativeIndicesAndSlashes) {
  // A unit cube: quads, "v/t/n" and "v//n" references, negative indices, comments.
  const auto path = scratch() / "cube.obj";
  write_text(path,
             "# cube\no cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
             "vn 0 0 1\nvt 0 0\n"
             "f 1 4 3 2\nf 5/1/1 6/1/1 7/1/1 8/1/1\nf 1//1 2//1 6//1 5//1\nf -5 -1 -2 -6  # y = 1 face\n"
             "f 1 5 8 4\nf 2 3 7 6\n");
  NamedSurface r = read_surface(path);
  EXPECT_EQ(r.mesh.triangles.size(), 12u);
  EXPECT_EQ(r.source.triangle_line[6], 16);  // the fourth face
  EXPECT_EQ(validate_surface(r), "");
  EXPECT_NEAR(enclosed_volume(r.mesh.vertices, r.mesh.triangles), 1.0, 1e-15);
}

TEST(SurfaceIo, SyntaxErrorsNameFileAndLine) {
  const auto obj = scratch() / "bad_index.obj";
  write_text(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  std::string msg = input_error([&] { read_surface(obj); });
  EXPECT_NE(msg.find(obj.string() + ":4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vertex 4 does not exist"), std::string::npos) << msg;

  const auto num = scratch() / "bad_number.obj";
  write_text(num, "v 0 0 0\nv 1 0 zero\n");
  msg = input_error([&] { read_surface(num); });
  EXPECT_NE(msg.find(num.string() + ":2:"), std::string::npos) << msg;

  const auto stl = scratch() / "bad.stl";
  write_text(stl,
             "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n  endloop\n"
             " endfacet\nendsolid x\n");
  msg = input_error([&] { read_surface(stl); });
  EXPECT_NE(msg.find(stl.string() + ":6:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 vertices"), std::string::npos) << msg;

  const auto trunc = scratch() / "truncated.stl";
  write_text(trunc, "solid x\n facet normal 0 0 1\n");
  msg = input_error([&] { read_surface(trunc); });
  EXPECT_NE(msg.find("missing 'endsolid'"), std::string::npos) << msg;

  msg = input_error([&] { read_surface(scratch() / "missing.stl"); });
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  const auto other = scratch() / "mesh.ply";
  write_text(other, "ply\n");
  msg = input_error([&] { read_surface(other); });
  EXPECT_NE(msg.find("unknown surface format"), std::string::npos) << msg;
}

// The damaged-file catalogue of docs/robustness.md for STL and OBJ alike: empty, truncated,
// binary garbage, a wrong triangle count in the binary header, NaN or Inf coordinates.
TEST(SurfaceIo, EmptyTruncatedGarbageWrongCountAndNonFiniteFilesAreRefused) {
  auto refused = [](const std::filesystem::path& p) {
    return input_error([&] {
      NamedSurface s = read_surface(p);
      validate_surface(s);
    });
  };
  for (const char* name : {"empty.stl", "empty.obj"}) {
    write_text(scratch() / name, "");
    const std::string msg = refused(scratch() / name);
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
    EXPECT_TRUE(msg.find("no triangles") != std::string::npos || msg.find("not an STL file") != std::string::npos)
        << msg;
  }
  const auto only_vertices = scratch() / "only_vertices.obj";
  write_text(only_vertices, "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_NE(refused(only_vertices).find("the surface has no triangles"), std::string::npos);

  // A valid binary STL, then copies with its tail cut off, with garbage bytes, and with a
  // header that promises one triangle more than the file holds.
  const SurfaceMesh m = icosphere(2, 0.5);
  const auto good = scratch() / "good_binary.stl";
  write_stl_binary(good, m);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto truncated = scratch() / "truncated_binary.stl";
  write_text(truncated, bytes.substr(0, bytes.size() - 17));
  EXPECT_NE(refused(truncated).find("does not match its triangle count"), std::string::npos);

  std::string wrong = bytes;
  const std::uint32_t more = std::uint32_t(m.triangles.size() + 1);
  std::memcpy(wrong.data() + 80, &more, 4);
  const auto wrong_count = scratch() / "wrong_count.stl";
  write_text(wrong_count, wrong);
  const std::string count_msg = refused(wrong_count);
  EXPECT_NE(count_msg.find(wrong_count.string()), std::string::npos) << count_msg;
  EXPECT_NE(count_msg.find("does not match its triangle count"), std::string::npos) << count_msg;

  std::string garbage(4096, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 2654435761u) >> 13);
  for (const char* name : {"garbage.stl", "garbage.obj"}) {
    write_text(scratch() / name, garbage);
    EXPECT_NE(refused(scratch() / name), "") << name;
  }

  std::string nan_binary = bytes;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_binary.data() + 84 + 50 * 3 + 12 + 4, &nan, 4);  // triangle 4, vertex 1, y
  const auto nan_stl = scratch() / "nan_binary.stl";
  write_text(nan_stl, nan_binary);
  EXPECT_NE(refused(nan_stl).find("triangle 4: non-finite vertex coordinate"), std::string::npos);

  for (const char* value : {"nan", "inf", "-Infinity", "1e999"}) {
    const auto ascii = scratch() / "nonfinite.stl";
    write_text(ascii, fmt::format("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 {} 0\n"
                                  "   vertex 0 1 0\n  endloop\n endfacet\nendsolid x\n",
                                  value));
    std::string msg = refused(ascii);
    EXPECT_NE(msg.find(ascii.string() + ":5: '" + value + "' is not a finite number"), std::string::npos) << msg;
    const auto obj = scratch() / "nonfinite.obj";
    write_text(obj, fmt::format("v 0 0 0\nv {} 0 0\nv 0 1 0\nf 1 2 3\n", value));
    msg = refused(obj);
    EXPECT_NE(msg.find(obj.string() + ":2: '" + value + "' is not a finite number"), std::string::npos) << msg;
  }
}

TEST(MeshChecks, OpenBox) {
  SurfaceMesh m = box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  m.triangles.erase(m.triangles.begin() + 5);  // a hole: three boundary edges
  const auto path = scratch() / "open_box.obj";
  write_obj(path, m);
  NamedSurface s = read_surface(path);
  const std::string msg = input_error([&] { validate_surface(s); });
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("not closed: 3 boundary edge"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(line "), std::string::npos) << msg;
}

// Two surfaces as one mesh (b's vertices renumbered after a's), for the checks of a whole file.
SurfaceMesh joined(SurfaceMesh a, const SurfaceMesh& b) {
  const int offset = int(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Tri t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

TEST(MeshChecks, NonManifoldEdge) {
  SurfaceMesh m = box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  // A fin on the edge between the first triangle's first two vertices: three triangles there.
  const Tri t0 = m.triangles[0];
  m.vertices.push_back(Vec3(0.5, 0.5, -1.0));
  m.triangles.push_back({t0[1], t0[0], int(m.vertices.size()) - 1});
  const auto path = scratch() / "fin.stl";
  write_stl_ascii(path, m);
  NamedSurface s = read_surface(path);
  const std::string msg = input_error([&] { validate_surface(s); });
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("non-manifold edge"), std::string::npos) << msg;
  EXPECT_NE(msg.find("shared by 3 triangles"), std::string::npos) << msg;
  EXPECT_NE(msg.find("triangle 13 (line "), std::string::npos) << msg;
}

TEST(MeshChecks, NonManifoldVertex) {
  // Two cubes touching at one corner, written as one STL (the reader welds the common corner):
  // closed, every edge shared by two triangles, nothing crosses, but the corner joins two fans.
  const SurfaceMesh m =
      joined(box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 1), box_surface(Vec3(1, 1, 1), Vec3(2, 2, 2), 1));
  const auto path = scratch() / "touching_cubes.stl";
  write_stl_ascii(path, m);
  NamedSurface s = read_surface(path);
  ASSERT_EQ(s.mesh.vertices.size(), m.vertices.size() - 1);
  const std::string msg = input_error([&] { validate_surface(s); });
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("non-manifold vertex: the triangles around vertex"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(line "), std::string::npos) << msg;
  // One cube alone passes, also with every triangle at a corner inside out (the orientation is
  // repaired after the check, so the fans must not depend on it).
  NamedSurface one{box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 2), {"cube", {}}};
  for (Tri& t : one.mesh.triangles)
    if (t[0] == 0 || t[1] == 0 || t[2] == 0) std::swap(t[1], t[2]);
  EXPECT_NO_THROW(validate_surface(one));
}

TEST(MeshChecks, SelfIntersection) {
  // Two closed cubes crossing each other, written as one surface: closed and manifold, but
  // with no inside. Named by file and both triangles with their lines.
  const SurfaceMesh m = joined(box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 2),
                               box_surface(Vec3(0.37, 0.29, 0.23), Vec3(1.37, 1.29, 1.23), 2));
  const auto path = scratch() / "crossing_cubes.stl";
  write_stl_ascii(path, m);
  NamedSurface s = read_surface(path);
  const std::string msg = input_error([&] { validate_surface(s); });
  EXPECT_NE(msg.find(path.string() + ": the surface intersects itself: triangle "), std::string::npos) << msg;
  EXPECT_NE(msg.find("(line "), std::string::npos) << msg;
  // Touching without crossing and without a common vertex: a small cube laid on a face of the
  // big one (face on face), and one laid along an edge of it (edge on edge).
  for (const auto& [name, lo, hi] : {std::tuple{"face_on_face", Vec3(1, 0.25, 0.25), Vec3(1.5, 0.75, 0.75)},
                                     std::tuple{"edge_on_edge", Vec3(1, 1, 0.2), Vec3(1.5, 1.5, 0.8)}}) {
    const auto file = scratch() / (std::string(name) + ".stl");
    write_stl_ascii(file, joined(box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 1), box_surface(lo, hi, 1)));
    NamedSurface t = read_surface(file);
    const std::string touch = input_error([&] { validate_surface(t); });
    EXPECT_NE(touch.find(file.string() + ": the surface touches itself: triangle "), std::string::npos) << touch;
    EXPECT_NE(touch.find("without a common vertex"), std::string::npos) << touch;
  }
  // Thin and concave closed shapes touch nothing: a plate 1e-4 thick, a torus, a tube.
  for (SurfaceMesh ok : {box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1e-4), 3), torus_surface(1.0, 0.2, 48, 16),
                         tube_surface(0.5, 0.52, 0.0, 1.0, 48, 4)})
    EXPECT_NO_THROW(check_no_self_intersection(ok, SurfaceSource{"ok", {}}));
}

TEST(MeshChecks, DegenerateTriangles) {
  // Collinear vertices (zero area) in an OBJ: named by file, triangle and line.
  const auto path = scratch() / "degenerate.obj";
  write_text(path, "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 4\nf 1 2 3\n");
  NamedSurface s = read_surface(path);
  std::string msg = input_error([&] { validate_surface(s); });
  EXPECT_NE(msg.find(path.string() + ": triangle 2 (line 6) is degenerate (zero area"), std::string::npos) << msg;
  // A repeated vertex.
  const auto rep = scratch() / "repeated.obj";
  write_text(rep, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 2\n");
  NamedSurface r = read_surface(rep);
  msg = input_error([&] { validate_surface(r); });
  EXPECT_NE(msg.find("triangle 2 (line 5) is degenerate (it uses a vertex twice"), std::string::npos) << msg;
}

TEST(MeshChecks, FlippedTrianglesAreFixedAndReported) {
  const SurfaceMesh m = icosphere(4, 0.5);
  SurfaceMesh bad = m;
  for (int t : {3, 100, 250}) std::swap(bad.triangles[t][1], bad.triangles[t][2]);
  const auto path = scratch() / "flipped.stl";
  write_stl_ascii(path, bad);
  NamedSurface s = read_surface(path);
  const std::string report = validate_surface(s);
  EXPECT_NE(report.find(path.string()), std::string::npos) << report;
  EXPECT_NE(report.find("3 of 320 triangles flipped"), std::string::npos) << report;
  EXPECT_NE(report.find("first: triangle 4 (line "), std::string::npos) << report;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    EXPECT_GT(triangle_normal(m.vertices, m.triangles[t]).dot(triangle_normal(s.mesh.vertices, s.mesh.triangles[t])),
              0.999);
  EXPECT_EQ(validate_surface(s), "");  // nothing left to fix

  // Entirely inside out: every triangle flipped, reported as an inverted component.
  SurfaceMesh inv = m;
  for (Tri& t : inv.triangles) std::swap(t[1], t[2]);
  NamedSurface si = named(inv, "inverted.obj");
  const std::string r2 = validate_surface(si);
  EXPECT_NE(r2.find("320 of 320 triangles flipped"), std::string::npos) << r2;
  EXPECT_NE(r2.find("1 of 1 connected component(s) were inside out"), std::string::npos) << r2;
  EXPECT_EQ(si.mesh.triangles, m.triangles);
}

TEST(MeshChecks, BodyOutsideTheDomain) {
  const SurfaceMesh m = icosphere(4, 0.5, Vec3(0.8, 0, 0));
  const SurfaceSource src{"ball.stl", {}};
  EXPECT_NO_THROW(check_inside_domain(m, src, Aabb{Vec3(-2, -1, -1), Vec3(2, 1, 1)}));
  const std::string msg = input_error([&] { check_inside_domain(m, src, Aabb{Vec3(-1, -1, -1), Vec3(1, 1, 1)}); });
  EXPECT_NE(msg.find("ball.stl: the body is not inside the domain"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside the domain's [-1, 1]"), std::string::npos) << msg;
}

TEST(MeshChecks, OverlappingBodies) {
  std::vector<NamedSurface> b = {named(icosphere(4, 0.5, Vec3(0, 0, 0)), "a.stl"),
                                 named(box_surface(Vec3(0.6, -0.3, -0.3), Vec3(1.2, 0.3, 0.3), 2), "b.obj")};
  EXPECT_NO_THROW(check_no_overlap(b));
  b[1] = named(box_surface(Vec3(0.4, -0.3, -0.3), Vec3(1.2, 0.3, 0.3), 2), "b.obj");  // crosses the sphere
  std::string msg = input_error([&] { check_no_overlap(b); });
  EXPECT_NE(msg.find("bodies overlap: triangle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("of a.stl intersects triangle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("of b.obj"), std::string::npos) << msg;
  b[1] = named(box_surface(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.1), 1), "b.obj");  // inside the sphere
  msg = input_error([&] { check_no_overlap(b); });
  EXPECT_NE(msg.find("bodies overlap: b.obj lies inside a.stl"), std::string::npos) << msg;
  // Touching counts as overlapping: a box face through a sphere vertex... here a shared face.
  std::vector<NamedSurface> c = {named(box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1), 1), "c1"),
                                 named(box_surface(Vec3(1, 0, 0), Vec3(2, 1, 1), 1), "c2")};
  msg = input_error([&] { check_no_overlap(c); });
  EXPECT_NE(msg.find("bodies overlap"), std::string::npos) << msg;
}

// The shipped case cases/torus_flow.toml reads cases/meshes/torus.stl: the torus of
// torus_surface(10, 3, 48, 16) in mm, written by write_stl_binary. This test is where it comes
// from (HIBMPM_WRITE_SHIPPED_MESHES=1 rewrites it) and checks the shipped file still is that
// surface: same triangles, vertices within float rounding, closed and outward.
TEST(Surface, ShippedTorusMatchesItsGenerator) {
  const std::filesystem::path file = std::filesystem::path(HIBMPM_SOURCE_DIR) / "cases" / "meshes" / "torus.stl";
  const SurfaceMesh torus = torus_surface(10.0, 3.0, 48, 16);
  if (std::getenv("HIBMPM_WRITE_SHIPPED_MESHES")) write_stl_binary(file, torus);
  NamedSurface s = read_stl(file);
  ASSERT_EQ(s.mesh.triangles.size(), torus.triangles.size());
  ASSERT_EQ(s.mesh.vertices.size(), torus.vertices.size());
  double err = 0.0;
  for (std::size_t t = 0; t < torus.triangles.size(); ++t)
    for (int v = 0; v < 3; ++v)
      err = std::max(err, (s.mesh.vertices[s.mesh.triangles[t][v]] - torus.vertices[torus.triangles[t][v]]).norm());
  EXPECT_LT(err, 1e-5);  // float coordinates of values up to 13
  EXPECT_EQ(validate_surface(s), "");
  // 2 pi^2 R r^2 for the analytic torus; the inscribed polyhedron has the 16-gon's section and
  // the 48-gon's centre line: a factor n sin(2 pi / n) / (2 pi) from each.
  const auto polygon = [](int n) { return n * std::sin(2.0 * kPi / n) / (2.0 * kPi); };
  const double volume = 2.0 * kPi * kPi * 10.0 * 9.0 * polygon(16) * polygon(48);
  EXPECT_NEAR(enclosed_volume(s.mesh.vertices, s.mesh.triangles) / volume, 1.0, 1e-4);
}

}  // namespace
}  // namespace hibmpm
