#include "util/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <stdexcept>

namespace hibmpm {

AtomicFile::AtomicFile(std::filesystem::path target, bool binary)
    : target_(std::move(target)),
      temp_(target_.parent_path() /
            fmt::format(".{}.tmp{}", target_.filename().string(), static_cast<long>(::getpid()))) {
  out_.open(temp_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw std::runtime_error(fmt::format("cannot open '{}' for writing", temp_.string()));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail())
    throw std::runtime_error(fmt::format("writing '{}' failed (disk full or I/O error)", target_.string()));
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", temp_.string(), target_.string(), ec.message()));
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& target, const std::string& text) {
  AtomicFile f(target, false);
  f.stream() << text;
  f.commit();
}

}  // namespace hibmpm
