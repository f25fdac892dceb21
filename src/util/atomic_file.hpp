#pragma once
// Output files appear complete or not at all: data go to a temporary name and
// are renamed over the final name only after a successful flush.
#include <filesystem>
#include <fstream>
#include <string>

namespace hibmpm {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target, bool binary = true);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary file if commit() was not reached

  std::ofstream& stream() { return out_; }
  /// Flushes, checks the stream and renames; throws OutputError (file and reason) on any failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes a whole text file atomically.
void write_file_atomic(const std::filesystem::path& target, const std::string& text);

}  // namespace hibmpm
