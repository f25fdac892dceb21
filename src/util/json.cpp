#include "util/json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace hibmpm {

Json& Json::operator[](const std::string& key) {
  auto* obj = std::get_if<Object>(&v_);
  if (!obj) throw std::logic_error("Json::operator[] on a non-object");
  for (auto& [k, v] : *obj)
    if (k == key) return v;
  obj->emplace_back(key, Json());
  return obj->back().second;
}

void Json::push_back(Json v) {
  auto* arr = std::get_if<Array>(&v_);
  if (!arr) throw std::logic_error("Json::push_back on a non-array");
  arr->push_back(std::move(v));
}

static void escape_into(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        else
          out += c;
    }
  }
  out += '"';
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  // Built by append: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  auto newline = [indent](int level) {
    std::string s;
    if (indent > 0) s.append(1, '\n').append(static_cast<size_t>(indent * level), ' ');
    return s;
  };
  const std::string pad = newline(depth + 1), close = newline(depth);
  const char* sep = indent > 0 ? ": " : ":";
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>) {
          out += "null";
        } else if constexpr (std::is_same_v<T, bool>) {
          out += x ? "true" : "false";
        } else if constexpr (std::is_same_v<T, double>) {
          if (!std::isfinite(x))
            out += "null";
          else if (x == std::floor(x) && std::fabs(x) < 1e15)
            out += fmt::format("{}", static_cast<long long>(x));
          else
            out += fmt::format("{:.17g}", x);
        } else if constexpr (std::is_same_v<T, std::string>) {
          escape_into(out, x);
        } else if constexpr (std::is_same_v<T, Array>) {
          if (x.empty()) { out += "[]"; return; }
          out += '[';
          for (size_t i = 0; i < x.size(); ++i) {
            if (i) out += ',';
            out += pad;
            x[i].dump_to(out, indent, depth + 1);
          }
          out += close + ']';
        } else {
          if (x.empty()) { out += "{}"; return; }
          out += '{';
          for (size_t i = 0; i < x.size(); ++i) {
            if (i) out += ',';
            out += pad;
            escape_into(out, x[i].first);
            out += sep;
            x[i].second.dump_to(out, indent, depth + 1);
          }
          out += close + '}';
        }
      },
      v_);
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

}  // namespace hibmpm
