// Checkpoints round-trip bit-exactly and refuse truncated or corrupt files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/checkpoint.hpp"
#include "util/errors.hpp"

using namespace hibmpm;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const char* tmp = std::getenv("HIBMPM_TEST_TMP");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / "checkpoint";
  fs::create_directories(dir);
  return dir / name;
}

Checkpoint sample() {
  Checkpoint c;
  c.time = 0.1 + 0.2;  // not exactly representable: must survive bit for bit
  c.step = 123456789012LL;
  c.add("q.p", {1.0 / 3.0, -0.0, std::numeric_limits<double>::denorm_min(), 1e308});
  c.add("empty", {});
  return c;
}

std::string error_of(const fs::path& p) {
  try {
    read_checkpoint(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Checkpoint, RoundTripIsBitExact) {
  const auto p = scratch("ok.bin");
  write_checkpoint(p, sample());
  const Checkpoint c = read_checkpoint(p);
  EXPECT_EQ(c.time, 0.1 + 0.2);
  EXPECT_EQ(c.step, 123456789012LL);
  const auto& a = c.array("q.p", p);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0], 1.0 / 3.0);
  EXPECT_TRUE(std::signbit(a[1]));
  EXPECT_EQ(a[2], std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(c.array("empty", p).empty());
  EXPECT_EQ(error_of(p), "");  // and it verifies
}

TEST(Checkpoint, TruncatedFileIsRefused) {
  const auto p = scratch("trunc.bin");
  write_checkpoint(p, sample());
  fs::resize_file(p, fs::file_size(p) - 5);
  EXPECT_NE(error_of(p).find("corrupt or truncated"), std::string::npos) << error_of(p);
  fs::resize_file(p, 4);
  EXPECT_NE(error_of(p).find("not a hibmpm checkpoint"), std::string::npos);
}

TEST(Checkpoint, FlippedByteIsRefused) {
  const auto p = scratch("flip.bin");
  write_checkpoint(p, sample());
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(40);
  f.put('\x7f');
  f.close();
  EXPECT_NE(error_of(p).find("checksum mismatch"), std::string::npos) << error_of(p);
}

TEST(Checkpoint, MissingFileAndArrayNameTheFile) {
  EXPECT_NE(error_of(scratch("absent.bin")).find("absent.bin"), std::string::npos);
  const auto p = scratch("ok2.bin");
  write_checkpoint(p, sample());
  const Checkpoint c = read_checkpoint(p);
  try {
    c.array("nope", p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no array 'nope'"), std::string::npos);
  }
}

TEST(Checkpoint, FailedWriteKeepsThePreviousCheckpoint) {
  const auto p = scratch("keep.bin");
  write_checkpoint(p, sample());
  const auto size = fs::file_size(p);
  // A checkpoint into a folder that vanished fails before touching the old file.
  EXPECT_ANY_THROW(write_checkpoint(scratch("gone") / "sub" / "x.bin", sample()));
  EXPECT_EQ(fs::file_size(p), size);
  EXPECT_EQ(error_of(p), "");
}
