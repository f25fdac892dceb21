#pragma once
// Plot3D whole-grid files (single block, 3-D, no IBLANK): the usual exchange
// format of structured-grid generators. The file holds the node counts
// ni nj nk, then all x, all y and all z in natural order (i fastest), either
// as text or as binary Fortran sequential records or a raw byte stream.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "grid/generators.hpp"

namespace hibmpm {

struct Plot3DGrid {
  Int3 n{0, 0, 0};
  std::vector<double> x, y, z;  // ni*nj*nk values each, natural order
  std::string source;           // file the grid was read from, named in messages

  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i; }
  Vec3 node(int i, int j, int k) const {
    const auto o = index(i, j, k);
    return {x[o], y[o], z[o]};
  }
};

enum class Plot3DEncoding { ascii, fortran_records, raw_stream };
enum class ByteOrder { little, big };

struct Plot3DFormat {
  Plot3DEncoding encoding = Plot3DEncoding::ascii;
  ByteOrder byte_order = ByteOrder::little;  // binary only; integers and markers too
  int real_bytes = 8;                        // binary only: 4 (float32) or 8 (float64)
  bool block_count = true;                   // leading number-of-blocks entry ("1")
  bool operator==(const Plot3DFormat&) const = default;
};

/// "Fortran records, big-endian, float32, with block count" and the like.
std::string describe(const Plot3DFormat& format);

/// The layout of a binary or text Plot3D grid file, found by checking record
/// markers and header sizes against the file length. Throws InputError naming
/// the file when no layout fits, with the most specific diagnosis available.
Plot3DFormat detect_plot3d_format(const std::filesystem::path& path);

/// Reads a single-block grid; without a format the layout is detected.
/// Throws InputError (file name, what is wrong, what is expected) on an empty
/// or truncated file, an unrecognised layout, more than one block, header
/// dimensions that are non-positive, implausibly large, smaller than 2 or not
/// matching the data size, and on a NaN or Inf coordinate.
Plot3DGrid read_plot3d(const std::filesystem::path& path, std::optional<Plot3DFormat> format = std::nullopt);

/// Writes the grid atomically. ASCII values are written in shortest
/// round-trip form, so an ASCII or float64 round trip is exact.
void write_plot3d(const std::filesystem::path& path, const Plot3DGrid& grid, const Plot3DFormat& format);

/// Layout and coordinate map of a Grid with the nodes of `grid`. In a periodic
/// direction the node of index N is x(0) + period_shift (node-based
/// periodicity, see generators.hpp); if the file repeats the seam, i.e. its
/// last plane is the first plane plus the shift, that plane is dropped.
/// Throws InputError when only part of the last plane repeats the first or a
/// direction keeps fewer than 2 nodes.
GridRecipe plot3d_recipe(Plot3DGrid grid, const std::array<bool, 3>& periodic, const std::array<Vec3, 3>& period_shift);

}  // namespace hibmpm
