#include "grid/plot3d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "util/atomic_file.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace {

using Dims = std::array<long long, 3>;

// More nodes than fit a 32-bit PETSc index cannot be one block of a grid we
// solve on; a header asking for more is corrupt, not merely large.
constexpr long long kMaxNodes = std::numeric_limits<std::int32_t>::max();
constexpr const char* kDimName[3] = {"ni", "nj", "nk"};
constexpr const char* kCoordName[3] = {"x", "y", "z"};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(fmt::format("Plot3D grid file '{}': {}", path.string(), what));
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!in || ec) fail(path, "cannot open the file for reading (expected an existing, readable grid file)");
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) fail(path, "reading the file failed");
  if (bytes.empty()) fail(path, "the file is empty (expected a header ni nj nk followed by all x, y and z)");
  return bytes;
}

long long node_count(const Dims& d) {
  return d[0] * d[1] * d[2];
}

bool plausible(const Dims& d) {
  for (long long v : d)
    if (v < 1 || v > kMaxNodes) return false;
  // Two factors below 2^31 cannot overflow, and neither can the third once
  // their product is known to be below 2^31 as well.
  return d[0] * d[1] <= kMaxNodes && node_count(d) <= kMaxNodes;
}

std::string dims_text(const Dims& d) {
  return fmt::format("{} x {} x {}", d[0], d[1], d[2]);
}

void check_dimensions(const std::filesystem::path& path, const Dims& d) {
  for (int c = 0; c < 3; ++c)
    if (d[c] <= 0)
      fail(path, fmt::format("non-positive dimension {} = {} in the header {} (expected positive node counts)",
                             kDimName[c], d[c], dims_text(d)));
  if (!plausible(d))
    fail(path, fmt::format("implausibly large dimensions {} in the header (more than {} nodes); the header is "
                           "corrupt or the file is not a Plot3D grid",
                           dims_text(d), kMaxNodes));
  for (int c = 0; c < 3; ++c)
    if (d[c] < 2)
      fail(path, fmt::format("dimension {} = {} is smaller than 2 (expected a 3-D grid with at least 2 nodes per "
                             "direction)",
                             kDimName[c], d[c]));
}

void check_finite(const Plot3DGrid& g) {
  const std::vector<double>* coords[3] = {&g.x, &g.y, &g.z};
  for (int c = 0; c < 3; ++c) {
    const auto& v = *coords[c];
    const auto bad = std::find_if(v.begin(), v.end(), [](double a) { return !std::isfinite(a); });
    if (bad == v.end()) continue;
    const auto o = static_cast<long long>(bad - v.begin());
    const long long i = o % g.n[0], j = o / g.n[0] % g.n[1], k = o / (1LL * g.n[0] * g.n[1]);
    fail(g.source, fmt::format("non-finite {} coordinate ({}) at node (i, j, k) = ({}, {}, {}) (expected finite "
                               "numbers)",
                               kCoordName[c], *bad, i, j, k));
  }
}

// ---------------------------------------------------------------- ASCII ----

// Text is recognised by its bytes: binary headers always contain bytes
// outside printable ASCII (the zero bytes of small integers).
bool looks_like_text(const std::string& bytes) {
  return std::all_of(bytes.begin(), bytes.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return (u >= 0x20 && u < 0x7f) || (u >= '\t' && u <= '\r');
  });
}

bool is_space(char ch) {
  return ch == ' ' || (ch >= '\t' && ch <= '\r');
}

// Whitespace-separated tokens with the line number of each, for messages.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  /// The next token, empty at the end of the text.
  std::string_view next() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  int line() const { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// The optional block count stands alone on the first line; "ni nj nk" do not.
bool first_line_is_block_count(std::string_view text) {
  Tokens t(text);
  t.next();
  const int line = t.line();
  return t.next().empty() || t.line() != line;
}

long long parse_integer(const std::filesystem::path& path, std::string_view tok, int line, const char* what) {
  if (tok.empty()) fail(path, fmt::format("truncated: the file ends before the {}", what));
  long long v = 0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || end != tok.data() + tok.size())
    fail(path, fmt::format("'{}' on line {} is not an integer (expected the {})", tok, line, what));
  return v;
}

bool parse_real(std::string_view tok, double& v) {
  // from_chars accepts neither a leading '+' nor Fortran's D exponent.
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  std::string fortran;
  if (tok.find_first_of("dD") != std::string_view::npos) {
    fortran.assign(tok);
    std::replace_if(
        fortran.begin(), fortran.end(), [](char ch) { return ch == 'd' || ch == 'D'; }, 'e');
    tok = fortran;
  }
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc() && end == tok.data() + tok.size();
}

Plot3DGrid parse_ascii(const std::filesystem::path& path, const std::string& text, bool block_count) {
  Tokens t(text);
  if (block_count) {
    const std::string_view tok = t.next();
    const long long blocks = parse_integer(path, tok, t.line(), "block count");
    if (blocks > 1)
      fail(path, fmt::format("the file holds {} blocks; only single-block grids are supported (expected block "
                             "count 1)",
                             blocks));
    if (blocks < 1) fail(path, fmt::format("block count {} on line {} (expected 1)", blocks, t.line()));
  }
  Dims d{};
  for (int c = 0; c < 3; ++c) {
    const std::string_view tok = t.next();
    d[c] = parse_integer(path, tok, t.line(), "header ni nj nk");
  }
  check_dimensions(path, d);

  // Count first, so that a corrupt header allocates nothing for nodes the
  // file cannot hold.
  const auto n = static_cast<std::size_t>(node_count(d));
  std::size_t values = 0;
  for (Tokens rest = t; !rest.next().empty();) ++values;
  if (values < 3 * n) fail(path, fmt::format("truncated: expected {} coordinate values, found {}", 3 * n, values));
  if (values > 3 * n)
    fail(path, fmt::format("header dimensions {} do not match the data size: found {} values after the header, "
                           "expected {}",
                           dims_text(d), values, 3 * n));

  Plot3DGrid g;
  g.n = {int(d[0]), int(d[1]), int(d[2])};
  g.source = path.string();
  std::vector<double>* coords[3] = {&g.x, &g.y, &g.z};
  for (auto* c : coords) c->resize(n);
  for (std::size_t v = 0; v < 3 * n; ++v) {
    const std::string_view tok = t.next();
    if (!parse_real(tok, (*coords[v / n])[v % n]))
      fail(path, fmt::format("'{}' on line {} is not a number (expected coordinate values)", tok, t.line()));
  }
  return g;
}

// --------------------------------------------------------------- binary ----

template <class U>
U byteswap(U u) {
  U r = 0;
  for (std::size_t b = 0; b < sizeof(U); ++b) {
    r = static_cast<U>((r << 8) | (u & 0xffu));
    u = static_cast<U>(u >> 8);
  }
  return r;
}

bool host_order(ByteOrder o) {
  return (o == ByteOrder::little) == (std::endian::native == std::endian::little);
}

template <class U>
U load(const char* p, ByteOrder order) {
  U u;
  std::memcpy(&u, p, sizeof u);
  return host_order(order) ? u : byteswap(u);
}

// One interpretation of a binary file and how well it fits.
struct Probe {
  // none: the bytes do not have this layout's structure; header: the header
  // reads (its dimensions may still be bad); sized: the header is good but
  // the data size is wrong; exact: everything fits.
  enum class Fit { none, header, sized, exact };
  Fit fit = Fit::none;
  Plot3DFormat format;
  Dims dims{};
  long long blocks = 1;
  std::size_t data_offset = 0;
  std::string problem;  // why the fit is not exact
};

class BinaryView {
 public:
  BinaryView(const std::string& bytes, ByteOrder order) : b_(bytes), order_(order) {}
  bool has(std::size_t off, long long len) const {
    return len >= 0 && off <= b_.size() && b_.size() - off >= std::size_t(len);
  }
  std::int32_t i32(std::size_t off) const {
    return std::bit_cast<std::int32_t>(load<std::uint32_t>(b_.data() + off, order_));
  }
  Dims dims(std::size_t off) const { return {i32(off), i32(off + 4), i32(off + 8)}; }
  /// A record of `len` payload bytes at `off`, framed by equal 4-byte markers.
  bool record(std::size_t off, long long len) const {
    return has(off, len + 8) && i32(off) == len && i32(off + 4 + std::size_t(len)) == len;
  }

 private:
  const std::string& b_;
  ByteOrder order_;
};

std::string size_choices(long long values) {
  return fmt::format("{} bytes for float32 or {} for float64", 4 * values, 8 * values);
}

// In the layouts probed, real_bytes 0 stands for either precision.
Probe probe_records(const std::string& bytes, const Plot3DFormat& layout) {
  const BinaryView b(bytes, layout.byte_order);
  const int real_bytes = layout.real_bytes;
  Probe p;
  p.format = layout;
  std::size_t off = 0;
  if (layout.block_count) {
    if (!b.record(0, 4)) {
      p.problem = "the file does not start with a 4-byte block-count record";
      return p;
    }
    p.blocks = b.i32(4);
    off = 12;
    if (p.blocks < 1) {
      p.problem = fmt::format("the block count is {} (expected 1)", p.blocks);
      return p;
    }
  }
  if (!b.record(off, 12 * p.blocks)) {
    p.problem = fmt::format("no {}-byte dimension record at byte {}", 12 * p.blocks, off);
    return p;
  }
  p.dims = b.dims(off + 4);  // the first block's dimensions
  off += 8 + 12 * std::size_t(p.blocks);
  p.fit = Probe::Fit::header;
  if (p.blocks != 1 || !plausible(p.dims)) return p;

  p.fit = Probe::Fit::sized;
  const long long values = 3 * node_count(p.dims);
  if (!b.has(off, 4)) {
    p.problem = fmt::format("truncated: expected {} coordinate values, found 0", values);
    return p;
  }
  const long long len = b.i32(off);
  const int r = real_bytes != 0 ? real_bytes : len == 4 * values ? 4 : len == 8 * values ? 8 : 0;
  if (r == 0 || len != r * values) {
    p.problem = fmt::format(
        "header dimensions {} do not match the data size: the coordinate record holds {} bytes (expected {})",
        dims_text(p.dims), len, real_bytes != 0 ? fmt::format("{}", r * values) : size_choices(values));
    return p;
  }
  p.format.real_bytes = r;
  p.data_offset = off + 4;
  const std::size_t end = p.data_offset + std::size_t(len) + 4;  // past the trailing marker
  if (bytes.size() < end) {
    const std::size_t found = std::min<std::size_t>(bytes.size() - p.data_offset, std::size_t(len)) / r;
    p.problem = fmt::format("truncated: expected {} coordinate values, found {}", values, found);
  } else if (b.i32(end - 4) != len) {
    p.problem = fmt::format("the coordinate record's trailing marker is {} (expected {}, equal to its leading one)",
                            b.i32(end - 4), len);
  } else if (bytes.size() > end) {
    p.problem = fmt::format(
        "header dimensions {} do not match the data size: {} bytes follow the coordinate record (expected the "
        "file to end there)",
        dims_text(p.dims), bytes.size() - end);
  } else {
    p.fit = Probe::Fit::exact;
  }
  return p;
}

Probe probe_stream(const std::string& bytes, const Plot3DFormat& layout) {
  const BinaryView b(bytes, layout.byte_order);
  const int real_bytes = layout.real_bytes;
  Probe p;
  p.format = layout;
  const std::size_t off = layout.block_count ? 4 : 0;
  if (!b.has(0, off + 12)) {
    p.problem = fmt::format("the file is too short ({} bytes) for a header", bytes.size());
    return p;
  }
  // Without markers a multi-block header cannot be told from a corrupt one.
  if (layout.block_count && b.i32(0) != 1) {
    p.problem = fmt::format("the block count is {} (expected 1)", b.i32(0));
    return p;
  }
  p.dims = b.dims(off);
  p.fit = Probe::Fit::header;
  if (!plausible(p.dims)) return p;

  p.fit = Probe::Fit::sized;
  p.data_offset = off + 12;
  const long long values = 3 * node_count(p.dims);
  const auto data = static_cast<long long>(bytes.size() - p.data_offset);
  const int r = real_bytes != 0 ? real_bytes : data == 4 * values ? 4 : data == 8 * values ? 8 : 0;
  if (r != 0 && data == r * values) {
    p.format.real_bytes = r;
    p.fit = Probe::Fit::exact;
  } else if (data < (r != 0 ? r : 4) * values) {
    p.problem = r != 0 ? fmt::format("truncated: expected {} coordinate values, found {}", values, data / r)
                       : fmt::format("truncated: expected {} coordinate values ({}), found {} bytes", values,
                                     size_choices(values), data);
  } else {
    p.problem = fmt::format("header dimensions {} do not match the data size: {} bytes follow the header (expected {})",
                            dims_text(p.dims), data, r != 0 ? fmt::format("{}", r * values) : size_choices(values));
  }
  return p;
}

Probe probe(const std::string& bytes, const Plot3DFormat& layout) {
  return layout.encoding == Plot3DEncoding::fortran_records ? probe_records(bytes, layout)
                                                            : probe_stream(bytes, layout);
}

// How strongly the bytes support a probe. Matching record markers are strong
// evidence even when the dimensions inside are bad; a raw stream has no
// markers, so short of an exact size match its header is only three
// plausible integers, and it is not believed at all when they are not.
int rank(const Probe& p) {
  using Fit = Probe::Fit;
  if (p.fit == Fit::exact) return 4;
  if (p.format.encoding == Plot3DEncoding::fortran_records)
    return p.fit == Fit::sized ? 3 : p.fit == Fit::header ? 2 : 0;
  return p.fit == Fit::sized ? 1 : 0;
}

// The best-fitting binary layout; ties go to the more structured layout.
Probe detect_binary(const std::string& bytes) {
  Probe best;
  for (auto enc : {Plot3DEncoding::fortran_records, Plot3DEncoding::raw_stream})
    for (bool count : {true, false})
      for (auto order : {ByteOrder::little, ByteOrder::big}) {
        Probe p = probe(bytes, {enc, order, 0, count});
        if (rank(p) > rank(best)) best = std::move(p);
      }
  return best;
}

// Throws unless the probe fits exactly, with the most specific diagnosis.
void require_fit(const std::filesystem::path& path, const Probe& p, bool detected) {
  if (rank(p) == 0 && detected)
    fail(path,
         "unrecognised layout: the bytes are neither text nor a single-block Plot3D grid as Fortran records "
         "or raw stream (little or big endian, float32 or float64, with or without block count)");
  if (p.fit == Probe::Fit::none)
    fail(path, fmt::format("does not fit the requested layout ({}): {}", describe(p.format), p.problem));
  if (p.blocks != 1)
    fail(path, fmt::format("the file holds {} blocks; only single-block grids are supported (expected block count 1)",
                           p.blocks));
  check_dimensions(path, p.dims);
  if (p.fit != Probe::Fit::exact) fail(path, p.problem);
}

Plot3DGrid decode_binary(const std::filesystem::path& path, const std::string& bytes, const Probe& p) {
  Plot3DGrid g;
  g.n = {int(p.dims[0]), int(p.dims[1]), int(p.dims[2])};
  g.source = path.string();
  const auto n = static_cast<std::size_t>(node_count(p.dims));
  const ByteOrder order = p.format.byte_order;
  const int r = p.format.real_bytes;
  const char* at = bytes.data() + p.data_offset;
  std::vector<double>* coords[3] = {&g.x, &g.y, &g.z};
  for (auto* c : coords) {
    c->resize(n);
    for (std::size_t o = 0; o < n; ++o, at += r)
      (*c)[o] = r == 4 ? double(std::bit_cast<float>(load<std::uint32_t>(at, order)))
                       : std::bit_cast<double>(load<std::uint64_t>(at, order));
  }
  return g;
}

Plot3DFormat detect(const std::filesystem::path& path, const std::string& bytes) {
  if (looks_like_text(bytes)) return {Plot3DEncoding::ascii, ByteOrder::little, 8, first_line_is_block_count(bytes)};
  const Probe p = detect_binary(bytes);
  require_fit(path, p, true);
  return p.format;
}

// ---------------------------------------------------------------- write ----

class BinaryWriter {
 public:
  BinaryWriter(ByteOrder order, int real_bytes) : order_(order), real_bytes_(real_bytes) {}
  void i32(std::int32_t v) { put(std::bit_cast<std::uint32_t>(v)); }
  void real(double v) {
    if (real_bytes_ == 4)
      put(std::bit_cast<std::uint32_t>(static_cast<float>(v)));
    else
      put(std::bit_cast<std::uint64_t>(v));
  }
  std::string& bytes() { return out_; }

 private:
  template <class U>
  void put(U u) {
    if (!host_order(order_)) u = byteswap(u);
    char buf[sizeof u];
    std::memcpy(buf, &u, sizeof u);
    out_.append(buf, sizeof u);
  }
  ByteOrder order_;
  int real_bytes_;
  std::string out_;
};

std::string encode_ascii(const Plot3DGrid& g, bool block_count) {
  fmt::memory_buffer out;
  if (block_count) fmt::format_to(std::back_inserter(out), "1\n");
  fmt::format_to(std::back_inserter(out), "{} {} {}\n", g.n[0], g.n[1], g.n[2]);
  constexpr std::size_t kPerLine = 4;
  for (const auto* c : {&g.x, &g.y, &g.z})
    for (std::size_t o = 0; o < c->size(); ++o)
      fmt::format_to(std::back_inserter(out), "{}{}", (*c)[o],
                     (o + 1) % kPerLine == 0 || o + 1 == c->size() ? '\n' : ' ');
  return fmt::to_string(out);
}

std::string encode_binary(const Plot3DGrid& g, const Plot3DFormat& f) {
  const bool records = f.encoding == Plot3DEncoding::fortran_records;
  const long long values = 3LL * g.n[0] * g.n[1] * g.n[2];
  if (records && values * f.real_bytes > std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument(
        "write_plot3d: the grid is too large for 4-byte Fortran record markers; write a "
        "raw stream instead");
  BinaryWriter w(f.byte_order, f.real_bytes);
  auto marker = [&](long long len) {
    if (records) w.i32(static_cast<std::int32_t>(len));
  };
  if (f.block_count) {
    marker(4);
    w.i32(1);
    marker(4);
  }
  marker(12);
  for (int d = 0; d < 3; ++d) w.i32(g.n[d]);
  marker(12);
  marker(values * f.real_bytes);
  for (const auto* c : {&g.x, &g.y, &g.z})
    for (double v : *c) w.real(v);
  marker(values * f.real_bytes);
  return std::move(w.bytes());
}

// A grid assembled by the caller, not read: a mismatch is a programming error.
void require_consistent(const Plot3DGrid& g, const char* caller) {
  const bool positive = g.n[0] > 0 && g.n[1] > 0 && g.n[2] > 0;
  const auto n = static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2];
  if (!positive || g.x.size() != n || g.y.size() != n || g.z.size() != n)
    throw std::invalid_argument(fmt::format("{}: the coordinate arrays do not hold ni*nj*nk values", caller));
}

// Seam test in a periodic direction d: does the last plane repeat the first
// one shifted by the period? Nodes count as coincident within a tenth of the
// local spacing, far above float32 round-off and far below the one-spacing
// gap left by a file that does not repeat the seam.
bool seam_repeated(const Plot3DGrid& g, int d, const Vec3& shift) {
  const int m = (d + 1) % 3, n = (d + 2) % 3;
  long long matches = 0;
  const long long total = 1LL * g.n[m] * g.n[n];
  for (int b = 0; b < g.n[n]; ++b)
    for (int a = 0; a < g.n[m]; ++a) {
      Int3 first{}, second{}, last{};
      first[m] = second[m] = last[m] = a;
      first[n] = second[n] = last[n] = b;
      second[d] = 1;
      last[d] = g.n[d] - 1;
      const Vec3 x0 = g.node(first[0], first[1], first[2]);
      const double spacing = (g.node(second[0], second[1], second[2]) - x0).norm();
      if ((g.node(last[0], last[1], last[2]) - (x0 + shift)).norm() <= 0.1 * spacing) ++matches;
    }
  if (matches != 0 && matches != total)
    fail(g.source, fmt::format("periodic direction {}: {} of the {} nodes of the last plane repeat the first plane "
                               "shifted by ({}, {}, {}), the others do not (expected all or none: check the period "
                               "shift)",
                               "ijk"[d], matches, total, shift[0], shift[1], shift[2]));
  return matches == total;
}

}  // namespace

std::string describe(const Plot3DFormat& f) {
  const char* count = f.block_count ? "with block count" : "without block count";
  if (f.encoding == Plot3DEncoding::ascii) return fmt::format("ASCII, {}", count);
  return fmt::format("{}, {}-endian, float{}, {}",
                     f.encoding == Plot3DEncoding::fortran_records ? "Fortran records" : "raw stream",
                     f.byte_order == ByteOrder::little ? "little" : "big", 8 * f.real_bytes, count);
}

Plot3DFormat detect_plot3d_format(const std::filesystem::path& path) {
  return detect(path, read_bytes(path));
}

Plot3DGrid read_plot3d(const std::filesystem::path& path, std::optional<Plot3DFormat> format) {
  const std::string bytes = read_bytes(path);
  const Plot3DFormat f = format ? *format : detect(path, bytes);
  Plot3DGrid g;
  if (f.encoding == Plot3DEncoding::ascii) {
    g = parse_ascii(path, bytes, f.block_count);
  } else {
    if (f.real_bytes != 4 && f.real_bytes != 8) throw std::invalid_argument("read_plot3d: real_bytes must be 4 or 8");
    const Probe p = probe(bytes, f);
    require_fit(path, p, false);
    g = decode_binary(path, bytes, p);
  }
  check_finite(g);
  return g;
}

void write_plot3d(const std::filesystem::path& path, const Plot3DGrid& grid, const Plot3DFormat& format) {
  require_consistent(grid, "write_plot3d");
  if (format.encoding != Plot3DEncoding::ascii && format.real_bytes != 4 && format.real_bytes != 8)
    throw std::invalid_argument("write_plot3d: real_bytes must be 4 or 8");
  const bool text = format.encoding == Plot3DEncoding::ascii;
  AtomicFile file(path, !text);
  file.stream() << (text ? encode_ascii(grid, format.block_count) : encode_binary(grid, format));
  file.commit();
}

GridRecipe plot3d_recipe(Plot3DGrid grid, const std::array<bool, 3>& periodic,
                         const std::array<Vec3, 3>& period_shift) {
  require_consistent(grid, "plot3d_recipe");
  GridRecipe r;
  r.layout.n = grid.n;
  r.layout.periodic = periodic;
  r.layout.period_shift = period_shift;
  for (int d = 0; d < 3; ++d) {
    if (periodic[d] && seam_repeated(grid, d, period_shift[d])) --r.layout.n[d];
    if (r.layout.n[d] < 2)
      fail(grid.source,
           fmt::format("direction {} keeps {} node(s) (expected at least 2 per direction)", "ijk"[d], r.layout.n[d]));
  }
  auto data = std::make_shared<const Plot3DGrid>(std::move(grid));
  r.map = [data](int i, int j, int k) { return data->node(i, j, k); };
  return r;
}

}  // namespace hibmpm
