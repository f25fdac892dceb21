#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "util/atomic_file.hpp"
#include "util/checksum.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace {
constexpr char kMagic[8] = {'H', 'I', 'B', 'M', 'P', 'M', 'C', 'K'};
constexpr std::uint32_t kVersion = 1;

template <class T>
void put(std::string& buf, const T& v) {
  buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

class Reader {
 public:
  Reader(const std::string& buf, const std::filesystem::path& file) : buf_(buf), file_(file) {}
  template <class T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string bytes(std::size_t n) {
    need(n);
    std::string s = buf_.substr(pos_, n);
    pos_ += n;
    return s;
  }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > buf_.size())
      throw InputError(fmt::format("checkpoint '{}' is truncated (needs more than its {} bytes)", file_.string(),
                                   buf_.size()));
  }
  const std::string& buf_;
  const std::filesystem::path& file_;
  std::size_t pos_ = 0;
};
}  // namespace

const std::vector<double>& Checkpoint::array(const std::string& name, const std::filesystem::path& from) const {
  for (const auto& [n, v] : arrays)
    if (n == name) return v;
  throw InputError(fmt::format("checkpoint '{}' has no array '{}': it was written by a different case or version",
                               from.string(), name));
}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  std::string buf(kMagic, sizeof(kMagic));
  put(buf, kVersion);
  put(buf, c.time);
  put(buf, static_cast<std::int64_t>(c.step));
  put(buf, static_cast<std::uint32_t>(c.arrays.size()));
  for (const auto& [name, values] : c.arrays) {
    put(buf, static_cast<std::uint32_t>(name.size()));
    buf += name;
    put(buf, static_cast<std::uint64_t>(values.size()));
    if (!values.empty())  // an empty vector's data() may be null
      buf.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  }
  put(buf, fnv1a64(buf.data(), buf.size()));
  AtomicFile out(file);
  out.stream().write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out.commit();
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open checkpoint '{}'", file.string()));
  const std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < sizeof(kMagic) + sizeof(std::uint64_t) || std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0)
    throw InputError(fmt::format("'{}' is not a hibmpm checkpoint (bad magic or too short)", file.string()));
  const std::size_t body = buf.size() - sizeof(std::uint64_t);
  std::uint64_t stored;
  std::memcpy(&stored, buf.data() + body, sizeof(stored));
  if (stored != fnv1a64(buf.data(), body))
    throw InputError(fmt::format("checkpoint '{}' is corrupt or truncated (checksum mismatch); resume from an "
                                 "earlier copy or restart the run",
                                 file.string()));
  const std::string payload = buf.substr(0, body);
  Reader r(payload, file);
  r.bytes(sizeof(kMagic));
  if (const auto v = r.get<std::uint32_t>(); v != kVersion)
    throw InputError(fmt::format("checkpoint '{}' has format version {}, this build reads {}", file.string(), v,
                                 kVersion));
  Checkpoint c;
  c.time = r.get<double>();
  c.step = r.get<std::int64_t>();
  const auto count = r.get<std::uint32_t>();
  for (std::uint32_t a = 0; a < count; ++a) {
    std::string name = r.bytes(r.get<std::uint32_t>());
    const auto n = r.get<std::uint64_t>();
    const std::string raw = r.bytes(n * sizeof(double));
    std::vector<double> values(n);
    if (n > 0) std::memcpy(values.data(), raw.data(), raw.size());
    c.add(std::move(name), std::move(values));
  }
  return c;
}

}  // namespace hibmpm
