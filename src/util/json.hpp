#pragma once
// A small JSON value for the files we write (summary.json, results.json, bench
// output). Objects keep insertion order so that files diff cleanly.
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace hibmpm {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() : v_(nullptr) {}
  Json(std::nullptr_t) : v_(nullptr) {}
  Json(bool b) : v_(b) {}
  Json(int x) : v_(static_cast<double>(x)) {}
  Json(long x) : v_(static_cast<double>(x)) {}
  Json(long long x) : v_(static_cast<double>(x)) {}
  Json(unsigned long x) : v_(static_cast<double>(x)) {}
  Json(double x) : v_(x) {}
  Json(const char* s) : v_(std::string(s)) {}
  Json(std::string s) : v_(std::move(s)) {}
  Json(Array a) : v_(std::move(a)) {}
  Json(Object o) : v_(std::move(o)) {}

  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }

  /// Object member access; inserts the key if absent (the value must be an object).
  Json& operator[](const std::string& key);
  /// Appends to an array value.
  void push_back(Json v);

  /// Serialises; non-finite numbers become null (JSON has no NaN).
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;
  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> v_;
};

}  // namespace hibmpm
