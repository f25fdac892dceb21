#include "ib/surface_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "util/atomic_file.hpp"
#include "util/errors.hpp"

namespace hibmpm {

std::string SurfaceSource::triangle_label(int t) const {
  if (t >= 0 && std::size_t(t) < triangle_line.size())
    return fmt::format("triangle {} (line {})", t + 1, triangle_line[t]);
  return fmt::format("triangle {}", t + 1);
}

namespace {

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open surface file", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Welds vertices whose coordinates are bitwise equal (STL stores each triangle's corners).
class Welder {
 public:
  int add(const Vec3& p, std::vector<Vec3>& out) {
    const std::array<double, 3> key{p.x(), p.y(), p.z()};
    auto [it, inserted] = map_.emplace(key, int(out.size()));
    if (inserted) out.push_back(p);
    return it->second;
  }

 private:
  std::map<std::array<double, 3>, int> map_;
};

std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> t;
  std::istringstream s(line);
  std::string w;
  while (s >> w) t.push_back(w);
  return t;
}

double parse_double(const std::string& s, const std::string& file, int line) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw InputError(fmt::format("{}:{}: '{}' is not a finite number", file, line, s));
  return v;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

NamedSurface parse_stl_binary(const std::string& bytes, const std::string& file) {
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  NamedSurface out;
  out.source.name = file;
  Welder weld;
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + 84 + 50 * std::size_t(t);
    Tri tri{};
    for (int v = 0; v < 3; ++v) {
      float c[3];
      std::memcpy(c, rec + 12 + 12 * v, 12);
      for (int d = 0; d < 3; ++d)
        if (!std::isfinite(c[d]))
          throw InputError(fmt::format("{}: triangle {}: non-finite vertex coordinate", file, t + 1));
      tri[v] = weld.add(Vec3(c[0], c[1], c[2]), out.mesh.vertices);
    }
    out.mesh.triangles.push_back(tri);
  }
  return out;
}

NamedSurface parse_stl_ascii(const std::string& text, const std::string& file) {
  NamedSurface out;
  out.source.name = file;
  Welder weld;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  enum class St { start, solid, facet, loop, endloop, done } st = St::start;
  Tri tri{};
  int nv = 0, facet_line = 0;
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}:{}: {}", file, line, what)); };
  while (std::getline(in, raw)) {
    ++line;
    const auto tok = split_ws(raw);
    if (tok.empty()) continue;
    const std::string key = lower(tok[0]);
    switch (st) {
      case St::start:
        if (key != "solid") fail("expected 'solid'");
        st = St::solid;
        break;
      case St::solid:
        if (key == "endsolid") {
          st = St::done;
        } else if (key == "facet") {
          st = St::facet;
          facet_line = line;
        } else {
          fail(fmt::format("expected 'facet' or 'endsolid', found '{}'", tok[0]));
        }
        break;
      case St::facet:
        if (key != "outer" || tok.size() < 2 || lower(tok[1]) != "loop") fail("expected 'outer loop'");
        st = St::loop;
        nv = 0;
        break;
      case St::loop:
        if (key == "endloop") {
          if (nv != 3) fail(fmt::format("facet has {} vertices, 3 expected", nv));
          st = St::endloop;
          break;
        }
        if (key != "vertex") fail(fmt::format("expected 'vertex', found '{}'", tok[0]));
        if (tok.size() != 4) fail("'vertex' needs three coordinates");
        if (nv == 3) fail("facet has more than 3 vertices");
        tri[nv++] = weld.add(
            Vec3(parse_double(tok[1], file, line), parse_double(tok[2], file, line), parse_double(tok[3], file, line)),
            out.mesh.vertices);
        break;
      case St::endloop:
        if (key != "endfacet") fail("expected 'endfacet'");
        out.mesh.triangles.push_back(tri);
        out.source.triangle_line.push_back(facet_line);
        st = St::solid;
        break;
      case St::done:
        if (key != "solid") fail("text after 'endsolid'");
        st = St::solid;  // several solids in one file: one surface
        break;
    }
  }
  if (st != St::done) throw InputError(fmt::format("{}:{}: unexpected end of file (missing 'endsolid')", file, line));
  return out;
}

}  // namespace

NamedSurface read_stl(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_all(path);
  // Binary if the size matches the triangle count in the header (some binary files start with
  // "solid" too), ASCII if it starts with "solid".
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50 * std::size_t(n)) return parse_stl_binary(bytes, file);
  }
  std::size_t p = 0;
  while (p < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[p]))) ++p;
  if (lower(bytes.substr(p, 5)) == "solid") return parse_stl_ascii(bytes, file);
  throw InputError(fmt::format(
      "{}: not an STL file (binary size {} does not match its triangle count, and it does not start with 'solid')",
      file, bytes.size()));
}

NamedSurface read_obj(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::istringstream in(read_all(path));
  NamedSurface out;
  out.source.name = file;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (const auto hash = raw.find('#'); hash != std::string::npos) raw.resize(hash);
    const auto tok = split_ws(raw);
    if (tok.empty()) continue;
    if (tok[0] == "v") {
      if (tok.size() < 4 || tok.size() > 5)
        throw InputError(fmt::format("{}:{}: 'v' needs three coordinates", file, line));
      out.mesh.vertices.emplace_back(parse_double(tok[1], file, line), parse_double(tok[2], file, line),
                                     parse_double(tok[3], file, line));
    } else if (tok[0] == "f") {
      if (tok.size() < 4) throw InputError(fmt::format("{}:{}: a face needs at least 3 vertices", file, line));
      std::vector<int> idx;
      for (std::size_t n = 1; n < tok.size(); ++n) {
        const std::string first = tok[n].substr(0, tok[n].find('/'));  // v, v/t, v//n, v/t/n
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(first.c_str(), &end, 10);
        if (first.empty() || *end != '\0' || errno == ERANGE || v == 0)
          throw InputError(fmt::format("{}:{}: bad vertex reference '{}'", file, line, tok[n]));
        const long nvert = long(out.mesh.vertices.size());
        const long i = v > 0 ? v - 1 : nvert + v;  // negative: relative to the last vertex
        if (i < 0 || i >= nvert)
          throw InputError(
              fmt::format("{}:{}: vertex {} does not exist ({} vertices defined so far)", file, line, v, nvert));
        idx.push_back(int(i));
      }
      for (std::size_t n = 1; n + 1 < idx.size(); ++n) {
        out.mesh.triangles.push_back({idx[0], idx[n], idx[n + 1]});
        out.source.triangle_line.push_back(line);
      }
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, ...: not geometry of a closed surface, ignored.
  }
  return out;
}

NamedSurface read_surface(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".stl") return read_stl(path);
  if (ext == ".obj") return read_obj(path);
  throw InputError(fmt::format("{}: unknown surface format '{}' (use .stl or .obj)", path.string(), ext));
}

void write_stl_ascii(const std::filesystem::path& path, const SurfaceMesh& m, const std::string& solid_name) {
  std::string s = fmt::format("solid {}\n", solid_name);
  for (const Tri& t : m.triangles) {
    const Vec3 n = triangle_normal(m.vertices, t);
    s += fmt::format("  facet normal {} {} {}\n    outer loop\n", n.x(), n.y(), n.z());
    for (int v : t)
      s += fmt::format("      vertex {} {} {}\n", m.vertices[v].x(), m.vertices[v].y(), m.vertices[v].z());
    s += "    endloop\n  endfacet\n";
  }
  s += fmt::format("endsolid {}\n", solid_name);
  write_file_atomic(path, s);
}

void write_stl_binary(const std::filesystem::path& path, const SurfaceMesh& m) {
  std::string s(84 + 50 * m.triangles.size(), '\0');
  const char header[] = "hibmpm binary STL";
  std::memcpy(s.data(), header, sizeof header - 1);
  const std::uint32_t n = std::uint32_t(m.triangles.size());
  std::memcpy(s.data() + 80, &n, 4);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    char* rec = s.data() + 84 + 50 * t;
    const Vec3 nn = triangle_normal(m.vertices, m.triangles[t]);
    float f[12] = {float(nn.x()), float(nn.y()), float(nn.z())};
    for (int v = 0; v < 3; ++v)
      for (int d = 0; d < 3; ++d) f[3 + 3 * v + d] = float(m.vertices[m.triangles[t][v]][d]);
    std::memcpy(rec, f, 48);
  }
  write_file_atomic(path, s);
}

void write_obj(const std::filesystem::path& path, const SurfaceMesh& m) {
  std::string s = "# hibmpm surface\n";
  for (const Vec3& x : m.vertices) s += fmt::format("v {} {} {}\n", x.x(), x.y(), x.z());
  for (const Tri& t : m.triangles) s += fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  write_file_atomic(path, s);
}

}  // namespace hibmpm
