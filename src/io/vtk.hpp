#pragma once
// ParaView-readable output: VTK XML files with raw binary appended data
// (UInt64 block headers, little-endian Float64 values), and the .pvd
// collection that strings the output steps of a run into a time series.
//
// Every file is written to a temporary name and renamed when complete, so a
// run interrupted at any moment leaves only whole files behind.
#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "grid/grid.hpp"

namespace hibmpm {

/// Nodal fields of a Grid for one output step, by array name.
using ScalarFields = std::map<std::string, std::reference_wrapper<const Field>>;
/// Vector fields as their three Cartesian components, by array name.
using VectorFields = std::map<std::string, std::array<std::reference_wrapper<const Field>, 3>>;

/// Writes the fields of a Grid as a partitioned VTK StructuredGrid: each rank
/// writes the piece `<dir>/<stem>_<step:06d>_r<rank>.vts` and rank 0 the index
/// `<dir>/<stem>_<step:06d>.pvts`. A piece holds the rank's owned nodes plus
/// the first node layer of its high neighbours, so that adjacent pieces share
/// a layer and ParaView shows no gaps; the seam of a periodic direction is not
/// closed (its last cell layer would need node N = node 0 shifted by the period).
class StructuredWriter {
 public:
  /// Collective over grid.comm(): creates `dir` and gathers the piece extents.
  StructuredWriter(const Grid& grid, std::filesystem::path dir, std::string stem);

  /// Collective. Writes output step `step` and returns the .pvts path on every
  /// rank; if any rank fails, every rank throws. The fields must live on this
  /// writer's grid and have current ghost values (Field::exchange after the
  /// last update), because the shared layer is read from the ghost layer.
  std::filesystem::path write(int step, const ScalarFields& scalars, const VectorFields& vectors = {}) const;

 private:
  /// The arrays of one output step in file order: scalars, then vectors.
  struct Array {
    const std::string* name;
    std::array<const Field*, 3> components;
    int count;
  };
  std::vector<Array> arrays_of(const ScalarFields& scalars, const VectorFields& vectors) const;
  void write_piece(const std::filesystem::path& path, const std::vector<Array>& arrays) const;
  void write_index(const std::filesystem::path& path, const std::string& piece_prefix,
                   const std::vector<Array>& arrays) const;

  const Grid& grid_;
  std::filesystem::path dir_;
  std::string stem_;
  Box piece_;                // this rank's piece, half-open node range
  std::vector<Box> pieces_;  // every rank's piece, rank order; filled on rank 0 only
};

/// The .pvd collection of a run: (time, dataset file) entries. Rank 0 rewrites
/// `<dir>/<stem>.pvd` after every entry, so the collection on disk always
/// parses and lists only datasets that were completely written. Other ranks
/// do nothing, so the same calls can be made on every rank; errors are thrown
/// on rank 0 only (no per-step synchronisation).
class TimeSeries {
 public:
  /// Creates `dir` and writes an empty collection, replacing a stale one from
  /// an earlier run that would list files about to be overwritten.
  TimeSeries(MPI_Comm comm, std::filesystem::path dir, const std::string& stem);

  /// Records `file` (a path to an existing dataset, e.g. returned by
  /// StructuredWriter::write) at `time`; stored relative to the .pvd's
  /// directory so that the output directory can be moved as a whole.
  void add(double time, const std::filesystem::path& file);

  const std::filesystem::path& path() const { return path_; }

 private:
  struct Entry {
    double time;
    std::string file;
  };
  void rewrite() const;

  bool writer_;
  std::filesystem::path dir_;
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

/// A named data array of `components` values per point or cell, interleaved.
struct DataArrayView {
  std::span<const double> values;
  int components = 1;
};
using DataArrays = std::map<std::string, DataArrayView>;

/// Writes a triangulated surface as VTK PolyData (.vtp). Serial: the caller
/// decides which rank writes. Throws std::invalid_argument for a vertex index
/// out of range or an array whose size is not components * (points or triangles).
void write_vtp(const std::filesystem::path& path, const std::vector<Vec3>& points,
               const std::vector<std::array<int, 3>>& triangles, const DataArrays& point_data = {},
               const DataArrays& cell_data = {});

/// Writes points (e.g. material points) as a VTK UnstructuredGrid (.vtu) of
/// one VTK_VERTEX cell per point, so ParaView draws them without a filter. Serial.
void write_vtu_points(const std::filesystem::path& path, const std::vector<Vec3>& points,
                      const DataArrays& point_data = {});

}  // namespace hibmpm
