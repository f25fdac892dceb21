#pragma once
// Run state on disk for --resume: time, step and named arrays (fields in
// natural order, solver history, later the bodies), bit-exact doubles with a
// checksum so that a truncated or corrupt file is refused, never half-used.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hibmpm {

struct Checkpoint {
  double time = 0.0;
  long long step = 0;
  std::vector<std::pair<std::string, std::vector<double>>> arrays;

  void add(std::string name, std::vector<double> values) { arrays.emplace_back(std::move(name), std::move(values)); }
  /// Throws InputError naming the checkpoint when the array is absent.
  const std::vector<double>& array(const std::string& name, const std::filesystem::path& from) const;
};

/// Writes atomically (the previous checkpoint stays until the new one is complete).
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c);
/// Reads and verifies; InputError on a missing, truncated or corrupt file.
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace hibmpm
