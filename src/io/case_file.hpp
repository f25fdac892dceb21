#pragma once
// Loading a case file: TOML parse, --set overrides, validation of every key
// against the schema (io/case_schema.hpp) and filling in defaults. Any
// problem is an InputError naming the file, line and key; nothing is run.
#include <filesystem>
#include <string>
#include <vector>

#include <toml.hpp>

#include "grid/index.hpp"

namespace hibmpm {

class CaseFile {
 public:
  /// Parses and validates; `overrides` are "section.key=value" strings (--set).
  static CaseFile load(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

  const std::filesystem::path& file() const { return file_; }
  /// Folder that relative paths in the case (meshes, grids) are resolved against.
  std::filesystem::path base_dir() const { return file_.parent_path(); }

  /// Typed access by concrete dotted path, e.g. "grid.nodes", "body[0].material.c1".
  bool has(const std::string& path) const;
  const toml::value& node(const std::string& path) const;
  double number(const std::string& path) const;
  long long integer(const std::string& path) const;
  std::string string(const std::string& path) const;
  bool boolean(const std::string& path) const;
  Vec3 vec3(const std::string& path) const;
  Int3 int3(const std::string& path) const;
  std::vector<std::string> strings(const std::string& path) const;
  std::vector<long long> integers(const std::string& path) const;
  /// Number of elements of an array of tables ("body", "monitor", "boundary.xmin.patch").
  std::size_t count(const std::string& path) const;

  /// "file:line: " (or "--set k=v: ") locating where a value came from.
  std::string where(const std::string& path) const;

  /// The whole case with defaults filled in, as TOML in schema order.
  std::string resolved() const;

 private:
  std::filesystem::path file_;
  toml::value root_;
};

/// Formats the source location of a TOML value: "file:line: ".
std::string describe_location(const toml::value& v);

}  // namespace hibmpm
