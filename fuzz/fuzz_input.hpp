#pragma once
// Shared by the libFuzzer targets: the readers take paths, so each input is
// written to a per-process file in /dev/shm (or TMPDIR) with the extension
// the reader expects. An InputError is the expected answer to a bad input;
// any other exception escapes and libFuzzer reports it as a crash, because
// the command line would then not give the promised exit code 2.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace hibmpm::fuzz {

inline std::filesystem::path scratch_file(const char* extension) {
  const char* dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::getenv("TMPDIR");
  return std::filesystem::path(dir ? dir : "/tmp") /
         ("hibmpm-fuzz-" + std::to_string(::getpid()) + extension);
}

inline const std::filesystem::path& write_input(const char* extension, const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path = scratch_file(extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace hibmpm::fuzz
