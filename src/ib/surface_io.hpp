#pragma once
// Import and export of triangulated surfaces: STL (ASCII and binary, detected from the
// content) and Wavefront OBJ. Problems throw InputError naming the file and line.
#include <filesystem>
#include <string>
#include <vector>

#include "ib/surface.hpp"

namespace hibmpm {

/// Where a surface came from, for error messages: the file (or generator) name and, for the
/// line-based formats, the source line of each triangle.
struct SurfaceSource {
  std::string name;
  std::vector<int> triangle_line;  // 1-based, one per triangle; empty when unknown
  /// "triangle 12 (line 40)" (1-based triangle number, as a user counts them).
  std::string triangle_label(int t) const;
};

struct NamedSurface {
  SurfaceMesh mesh;
  SurfaceSource source;
};

/// Reads .stl or .obj (by extension, case-insensitive). STL vertices are welded where their
/// coordinates are bitwise equal; OBJ polygons are split into fans.
NamedSurface read_surface(const std::filesystem::path& path);
NamedSurface read_stl(const std::filesystem::path& path);
NamedSurface read_obj(const std::filesystem::path& path);

/// Shortest round-trip decimal digits: reading it back gives the same doubles.
void write_stl_ascii(const std::filesystem::path& path, const SurfaceMesh& m, const std::string& solid_name = "hibmpm");
/// 32-bit floats as the format prescribes (exact only for float-representable coordinates).
void write_stl_binary(const std::filesystem::path& path, const SurfaceMesh& m);
void write_obj(const std::filesystem::path& path, const SurfaceMesh& m);

}  // namespace hibmpm
