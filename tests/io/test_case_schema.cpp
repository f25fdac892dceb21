// The case-file schema against its documentation and its own defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "io/case_schema.hpp"

using namespace hibmpm;

namespace {
// Rows of docs/case-reference.md that document a key: "| `path` | ...".
std::map<std::string, std::string> documented_rows() {
  std::ifstream in(std::string(HIBMPM_SOURCE_DIR) + "/docs/case-reference.md");
  EXPECT_TRUE(in.good()) << "docs/case-reference.md is missing";
  std::map<std::string, std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const auto end = line.find('`', 3);
    if (end != std::string::npos) rows[line.substr(3, end - 3)] = line;
  }
  return rows;
}
}  // namespace

TEST(CaseSchema, DocumentationMatchesTheDeclaredKeys) {
  const auto rows = documented_rows();
  std::set<std::string> declared;
  for (const auto& k : case_keys()) {
    declared.insert(k.path);
    const auto it = rows.find(k.path);
    ASSERT_NE(it, rows.end()) << "key " << k.path << " is not documented; add this row to docs/case-reference.md:\n"
                              << markdown_row(k);
    EXPECT_EQ(it->second, markdown_row(k)) << "documentation of " << k.path
                                           << " drifted from the code; the row must read:\n"
                                           << markdown_row(k);
  }
  for (const auto& [path, row] : rows) EXPECT_TRUE(declared.count(path)) << "documented key " << path << " does not exist";
}

TEST(CaseSchema, KeysAreUniqueAndBelongToDeclaredSections) {
  std::set<std::string> seen;
  for (const auto& k : case_keys()) {
    EXPECT_TRUE(seen.insert(k.path).second) << "duplicate key " << k.path;
    const auto dot = k.path.rfind('.');
    ASSERT_NE(dot, std::string::npos) << k.path;
    EXPECT_NE(find_section(k.path.substr(0, dot)), nullptr) << "section of " << k.path << " is not declared";
  }
}

TEST(CaseSchema, EditDistanceSuggestsNearMisses) {
  EXPECT_EQ(edit_distance("viscosity", "viscosity"), 0);
  EXPECT_EQ(edit_distance("viscosty", "viscosity"), 1);
  EXPECT_EQ(edit_distance("nodez", "nodes"), 1);
  EXPECT_EQ(edit_distance("", "abc"), 3);
}

TEST(CaseSchema, DerivedDefaultsFollowATopLevelBooleanKey) {
  // fill_derived_defaults handles "section.key" paths and boolean conditions only.
  int derived = 0;
  for (const auto& k : case_keys()) {
    if (!k.derived) continue;
    ++derived;
    EXPECT_FALSE(k.def) << k.path << " has both a default and a derived one";
    EXPECT_EQ(std::count(k.path.begin(), k.path.end(), '.'), 1) << k.path;
    const KeySpec* on = find_key(k.derived->on);
    ASSERT_NE(on, nullptr) << k.path << " follows the unknown key " << k.derived->on;
    EXPECT_EQ(on->type, KeyType::boolean) << k.path << " follows " << k.derived->on;
    EXPECT_EQ(std::count(on->path.begin(), on->path.end(), '.'), 1) << on->path;
  }
  EXPECT_GE(derived, 2);
}
