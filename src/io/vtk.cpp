#include "io/vtk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <exception>
#include <ostream>
#include <stdexcept>
#include <string_view>

#include "util/atomic_file.hpp"
#include "util/collective.hpp"

namespace hibmpm {

static_assert(std::endian::native == std::endian::little,
              "the files declare byte_order=\"LittleEndian\" and are written straight from memory");

namespace {

std::string xml_escaped(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void xml_line(std::string& xml, int depth, std::string_view line) {
  xml.append(2 * static_cast<std::size_t>(depth), ' ').append(line).push_back('\n');
}

std::string vtk_file_open(std::string_view type) {
  return fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
      type);
}

template <class T>
void write_raw(std::ostream& out, std::span<const T> values) {
  out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size_bytes()));
}

// The raw appended section of a VTK XML file. The header refers to each array
// by the byte offset of its block from the '_' that opens the section; a block
// is a UInt64 byte count followed by the bytes. Blocks are produced only when
// the section is written, so no second copy of the data is held.
class AppendedData {
 public:
  using Emit = std::function<void(std::ostream&)>;

  /// Queues a block of `bytes` bytes that `emit` writes; returns the <DataArray> element referring to it.
  std::string declare(std::string_view type, std::string_view name, int components, std::uint64_t bytes, Emit emit) {
    std::string tag =
        fmt::format(R"(<DataArray type="{}" Name="{}" NumberOfComponents="{}" format="appended" offset="{}"/>)", type,
                    xml_escaped(name), components, end_);
    end_ += sizeof(std::uint64_t) + bytes;
    blocks_.push_back({bytes, std::move(emit)});
    return tag;
  }

  void write(std::ostream& out) const {
    out << "  <AppendedData encoding=\"raw\">\n   _";
    for (const Block& b : blocks_) {
      write_raw(out, std::span<const std::uint64_t>(&b.bytes, 1));
      const auto start = out.tellp();
      b.emit(out);
      // A wrong count would shift every later block and corrupt the file silently.
      if (out && out.tellp() - start != static_cast<std::streamoff>(b.bytes))
        throw std::logic_error("VTK appended block does not match its declared size");
    }
    out << "\n  </AppendedData>\n";
  }

 private:
  struct Block {
    std::uint64_t bytes;
    Emit emit;
  };
  std::uint64_t end_ = 0;
  std::vector<Block> blocks_;
};

/// Writes a VTK XML file whose dataset element `type` (with attributes `attrs`)
/// holds `body`, followed by the appended data.
void write_vtk_file(const std::filesystem::path& path, std::string_view type, std::string_view attrs,
                    const std::string& body, const AppendedData& data) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << vtk_file_open(type) << fmt::format("  <{}{}>\n", type, attrs) << body << fmt::format("  </{}>\n", type);
  data.write(out);
  out << "</VTKFile>\n";
  file.commit();
}

/// VTK extent "i0 i1 j0 j1 k0 k1": inclusive node ranges.
std::string extent_of(const Box& b) {
  return fmt::format("{} {} {} {} {} {}", b.lo[0], b.hi[0] - 1, b.lo[1], b.hi[1] - 1, b.lo[2], b.hi[2] - 1);
}

constexpr std::uint8_t kVtkVertex = 1;  // VTK cell type of a single point

std::string piece_file(std::string_view prefix, int rank) {
  return fmt::format("{}_r{}.vts", prefix, rank);
}

AppendedData::Emit emit_points(const std::vector<Vec3>& points) {
  return [&points](std::ostream& out) {
    for (const Vec3& p : points) write_raw(out, std::span<const double>(p.data(), 3));
  };
}

/// Int64 values first, first + step, ... (VTK cell connectivity and offsets).
AppendedData::Emit emit_int64_sequence(std::size_t count, std::int64_t first, std::int64_t step) {
  return [=](std::ostream& out) {
    std::vector<std::int64_t> v(count);
    for (std::size_t n = 0; n < count; ++n) v[n] = first + step * static_cast<std::int64_t>(n);
    write_raw(out, std::span<const std::int64_t>(v));
  };
}

void check_arrays(const DataArrays& arrays, std::size_t count, std::string_view per) {
  for (const auto& [name, a] : arrays)
    if (name.empty() || a.components < 1 || a.values.size() != count * static_cast<std::size_t>(a.components))
      throw std::invalid_argument(fmt::format("VTK array '{}': {} values do not make {} components per {} for {} {}s",
                                              name, a.values.size(), a.components, per, count, per));
}

/// Declares `arrays` inside a <PointData> or <CellData> element of `body`.
void declare_arrays(AppendedData& data, std::string& body, std::string_view element, const DataArrays& arrays) {
  xml_line(body, 3, fmt::format("<{}>", element));
  for (const auto& [name, a] : arrays) {
    const std::span<const double> values = a.values;
    xml_line(body, 4, data.declare("Float64", name, a.components, values.size_bytes(), [values](std::ostream& out) {
      write_raw(out, values);
    }));
  }
  xml_line(body, 3, fmt::format("</{}>", element));
}

void declare_points(AppendedData& data, std::string& body, const std::vector<Vec3>& points) {
  xml_line(body, 3, "<Points>");
  xml_line(body, 4, data.declare("Float64", "Points", 3, points.size() * 3 * sizeof(double), emit_points(points)));
  xml_line(body, 3, "</Points>");
}

}  // namespace

// ---------------------------------------------------------------------------
// StructuredWriter

StructuredWriter::StructuredWriter(const Grid& grid, std::filesystem::path dir, std::string stem)
    : grid_(grid), dir_(std::move(dir)), stem_(std::move(stem)), piece_(grid.owned()) {
  for (int d = 0; d < 3; ++d) piece_.hi[d] = std::min(piece_.hi[d] + 1, grid.n()[d]);

  const MPI_Comm comm = grid.comm();
  const int rank = mpi_rank(comm);
  constexpr int kInts = 6;
  const std::array<int, kInts> mine{piece_.lo[0], piece_.lo[1], piece_.lo[2], piece_.hi[0], piece_.hi[1], piece_.hi[2]};
  std::vector<int> all(rank == 0 ? kInts * static_cast<std::size_t>(mpi_size(comm)) : 0);
  MPI_Gather(mine.data(), kInts, MPI_INT, all.data(), kInts, MPI_INT, 0, comm);
  for (std::size_t r = 0; r < all.size(); r += kInts)
    pieces_.push_back({{all[r], all[r + 1], all[r + 2]}, {all[r + 3], all[r + 4], all[r + 5]}});

  run_collectively(comm, [&] {
    if (rank == 0) std::filesystem::create_directories(dir_);
  });
}

std::vector<StructuredWriter::Array> StructuredWriter::arrays_of(const ScalarFields& scalars,
                                                                 const VectorFields& vectors) const {
  std::vector<Array> arrays;
  auto check = [&](const std::string& name, const Field& f) {
    if (&f.grid() != &grid_)
      throw std::invalid_argument(fmt::format("StructuredWriter: field '{}' lives on another grid", name));
  };
  for (const auto& [name, f] : scalars) {
    check(name, f);
    arrays.push_back({&name, {&f.get(), nullptr, nullptr}, 1});
  }
  for (const auto& [name, fs] : vectors) {
    if (scalars.contains(name))
      throw std::invalid_argument(fmt::format("StructuredWriter: '{}' names a scalar and a vector field", name));
    for (const Field& f : fs) check(name, f);
    arrays.push_back({&name, {&fs[0].get(), &fs[1].get(), &fs[2].get()}, 3});
  }
  for (const Array& a : arrays)
    if (a.name->empty()) throw std::invalid_argument("StructuredWriter: empty field name");
  return arrays;
}

std::filesystem::path StructuredWriter::write(int step, const ScalarFields& scalars,
                                              const VectorFields& vectors) const {
  if (step < 0) throw std::invalid_argument("StructuredWriter: negative output step");
  const std::vector<Array> arrays = arrays_of(scalars, vectors);
  const std::string prefix = fmt::format("{}_{:06d}", stem_, step);
  const MPI_Comm comm = grid_.comm();
  const int rank = mpi_rank(comm);
  run_collectively(comm, [&] { write_piece(dir_ / piece_file(prefix, rank), arrays); });
  // The index goes last, so an interruption leaves pieces without an index,
  // never an index naming missing pieces.
  const std::filesystem::path index = dir_ / (prefix + ".pvts");
  run_collectively(comm, [&] {
    if (rank == 0) write_index(index, prefix, arrays);
  });
  return index;
}

void StructuredWriter::write_piece(const std::filesystem::path& path, const std::vector<Array>& arrays) const {
  const auto nodes = static_cast<std::size_t>(piece_.count());
  std::vector<double> buffer;  // one array at a time, reused across arrays
  // Interleaves `count` component fields at the piece's nodes, i fastest (VTK's point order).
  auto emit_fields = [&](std::array<const Field*, 3> components, int count) -> AppendedData::Emit {
    return [this, &buffer, nodes, components, count](std::ostream& out) {
      buffer.resize(nodes * static_cast<std::size_t>(count));
      std::size_t n = 0;
      for_each(piece_, [&](int i, int j, int k) {
        const auto o = grid_.offset(i, j, k);
        for (int c = 0; c < count; ++c) buffer[n++] = components[c]->data()[o];
      });
      write_raw(out, std::span<const double>(buffer));
    };
  };

  AppendedData data;
  std::string body;
  xml_line(body, 2, fmt::format(R"(<Piece Extent="{}">)", extent_of(piece_)));
  xml_line(body, 3, "<PointData>");
  for (const Array& a : arrays)
    xml_line(body, 4,
             data.declare("Float64", *a.name, a.count, nodes * a.count * sizeof(double),
                          emit_fields(a.components, a.count)));
  xml_line(body, 3, "</PointData>");
  xml_line(body, 3, "<Points>");
  xml_line(body, 4,
           data.declare("Float64", "Points", 3, nodes * 3 * sizeof(double),
                        emit_fields({&grid_.coord(0), &grid_.coord(1), &grid_.coord(2)}, 3)));
  xml_line(body, 3, "</Points>");
  xml_line(body, 2, "</Piece>");
  const Box whole{{0, 0, 0}, grid_.n()};
  write_vtk_file(path, "StructuredGrid", fmt::format(R"( WholeExtent="{}")", extent_of(whole)), body, data);
}

void StructuredWriter::write_index(const std::filesystem::path& path, const std::string& piece_prefix,
                                   const std::vector<Array>& arrays) const {
  const Box whole{{0, 0, 0}, grid_.n()};
  std::string xml = vtk_file_open("PStructuredGrid");
  xml_line(xml, 1, fmt::format(R"(<PStructuredGrid WholeExtent="{}" GhostLevel="0">)", extent_of(whole)));
  xml_line(xml, 2, "<PPointData>");
  for (const Array& a : arrays)
    xml_line(xml, 3,
             fmt::format(R"(<PDataArray type="Float64" Name="{}" NumberOfComponents="{}"/>)", xml_escaped(*a.name),
                         a.count));
  xml_line(xml, 2, "</PPointData>");
  xml_line(xml, 2, "<PPoints>");
  xml_line(xml, 3, R"(<PDataArray type="Float64" Name="Points" NumberOfComponents="3"/>)");
  xml_line(xml, 2, "</PPoints>");
  for (std::size_t r = 0; r < pieces_.size(); ++r)
    xml_line(xml, 2,
             fmt::format(R"(<Piece Extent="{}" Source="{}"/>)", extent_of(pieces_[r]),
                         xml_escaped(piece_file(piece_prefix, static_cast<int>(r)))));
  xml_line(xml, 1, "</PStructuredGrid>");
  xml += "</VTKFile>\n";
  write_file_atomic(path, xml);
}

// ---------------------------------------------------------------------------
// TimeSeries

TimeSeries::TimeSeries(MPI_Comm comm, std::filesystem::path dir, const std::string& stem)
    : writer_(mpi_rank(comm) == 0), dir_(std::move(dir)), path_(dir_ / (stem + ".pvd")) {
  if (!writer_) return;
  std::filesystem::create_directories(dir_);
  rewrite();
}

void TimeSeries::add(double time, const std::filesystem::path& file) {
  if (!writer_) return;
  entries_.push_back({time, std::filesystem::proximate(file, dir_).generic_string()});
  rewrite();
}

void TimeSeries::rewrite() const {
  // Version 0.1 as ParaView writes collections itself; the element holds no binary data.
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  xml_line(xml, 1, "<Collection>");
  // Shortest round-trip formatting: ParaView's time values are exactly the run's times.
  for (const Entry& e : entries_)
    xml_line(xml, 2,
             fmt::format(R"(<DataSet timestep="{}" group="" part="0" file="{}"/>)", e.time, xml_escaped(e.file)));
  xml_line(xml, 1, "</Collection>");
  xml += "</VTKFile>\n";
  write_file_atomic(path_, xml);
}

// ---------------------------------------------------------------------------
// Serial surface and point writers

void write_vtp(const std::filesystem::path& path, const std::vector<Vec3>& points,
               const std::vector<std::array<int, 3>>& triangles, const DataArrays& point_data,
               const DataArrays& cell_data) {
  check_arrays(point_data, points.size(), "point");
  check_arrays(cell_data, triangles.size(), "triangle");
  const auto n_points = static_cast<long long>(points.size());
  for (const auto& t : triangles)
    for (const int v : t)
      if (v < 0 || v >= n_points)
        throw std::invalid_argument(fmt::format("write_vtp: vertex index {} outside [0, {})", v, n_points));

  AppendedData data;
  std::string body;
  xml_line(body, 2,
           fmt::format(R"(<Piece NumberOfPoints="{}" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" )"
                       R"(NumberOfPolys="{}">)",
                       points.size(), triangles.size()));
  declare_arrays(data, body, "PointData", point_data);
  declare_arrays(data, body, "CellData", cell_data);
  declare_points(data, body, points);
  xml_line(body, 3, "<Polys>");
  xml_line(body, 4,
           data.declare("Int64", "connectivity", 1, triangles.size() * 3 * sizeof(std::int64_t),
                        [&triangles](std::ostream& out) {
                          std::vector<std::int64_t> v;
                          v.reserve(3 * triangles.size());
                          for (const auto& t : triangles) v.insert(v.end(), t.begin(), t.end());
                          write_raw(out, std::span<const std::int64_t>(v));
                        }));
  xml_line(body, 4,
           data.declare("Int64", "offsets", 1, triangles.size() * sizeof(std::int64_t),
                        emit_int64_sequence(triangles.size(), 3, 3)));
  xml_line(body, 3, "</Polys>");
  xml_line(body, 2, "</Piece>");
  write_vtk_file(path, "PolyData", "", body, data);
}

void write_vtu_points(const std::filesystem::path& path, const std::vector<Vec3>& points,
                      const DataArrays& point_data) {
  check_arrays(point_data, points.size(), "point");
  const std::size_t n = points.size();

  AppendedData data;
  std::string body;
  xml_line(body, 2, fmt::format(R"(<Piece NumberOfPoints="{}" NumberOfCells="{}">)", n, n));
  declare_arrays(data, body, "PointData", point_data);
  declare_points(data, body, points);
  xml_line(body, 3, "<Cells>");
  xml_line(body, 4, data.declare("Int64", "connectivity", 1, n * sizeof(std::int64_t), emit_int64_sequence(n, 0, 1)));
  xml_line(body, 4, data.declare("Int64", "offsets", 1, n * sizeof(std::int64_t), emit_int64_sequence(n, 1, 1)));
  xml_line(body, 4, data.declare("UInt8", "types", 1, n, [n](std::ostream& out) {
    const std::vector<std::uint8_t> types(n, kVtkVertex);
    write_raw(out, std::span<const std::uint8_t>(types));
  }));
  xml_line(body, 3, "</Cells>");
  xml_line(body, 2, "</Piece>");
  write_vtk_file(path, "UnstructuredGrid", "", body, data);
}

}  // namespace hibmpm
