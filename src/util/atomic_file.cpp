#include "util/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "util/errors.hpp"

namespace hibmpm {

AtomicFile::AtomicFile(std::filesystem::path target, bool binary)
    : target_(std::move(target)),
      temp_(target_.parent_path() /
            fmt::format(".{}.tmp{}", target_.filename().string(), static_cast<long>(::getpid()))) {
  out_.open(temp_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw OutputError(fmt::format("cannot open '{}' for writing: {}", temp_.string(), std::strerror(errno)));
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
  bool ok = static_cast<bool>(out_);
  const int flush_errno = errno;
  out_.close();
  ok = ok && !out_.fail();
  if (!ok)
    throw OutputError(
        fmt::format("writing '{}' failed: {}", target_.string(), std::strerror(flush_errno ? flush_errno : errno)));
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec)
    throw OutputError(fmt::format("cannot rename '{}' to '{}': {}", temp_.string(), target_.string(), ec.message()));
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& target, const std::string& text) {
  AtomicFile f(target, false);
  f.stream() << text;
  f.commit();
}

}  // namespace hibmpm
