#pragma once
// Every case-file key, declared once: name, type, unit, default, range and
// meaning. Validation, `hibmpm check`, --set and docs/case-reference.md all
// read this table, so the documentation cannot drift from the code unnoticed.
#include <optional>
#include <string>
#include <vector>

namespace hibmpm {

enum class KeyType { integer, number, string, boolean, number_array, integer_array, string_array };

/// A default that follows another key of the case: `if_true` when the boolean key `on` is true
/// (after its own default is filled in), else `if_false`; both TOML literals.
struct DerivedDefault {
  std::string on;
  std::string if_true;
  std::string if_false;
};

struct KeySpec {
  /// Dotted path; `<face>` stands for any of the six boundary faces and `[]`
  /// for an element of an array of tables, e.g. "boundary.<face>.kind", "body[].radius".
  std::string path;
  KeyType type;
  std::string unit;               // SI unit, "-" when dimensionless
  std::optional<std::string> def;  // default as a TOML literal; nullopt = required or derived
  std::string doc;
  std::optional<double> min{};    // range per element (numbers and integers)
  std::optional<double> max{};
  bool min_exclusive = false;
  std::vector<std::string> choices{};  // allowed strings (string and string_array)
  int length = 0;                      // fixed array length, 0 = any
  std::optional<DerivedDefault> derived{};  // set instead of `def`

  bool required() const { return !def && !derived; }
};

/// A table or array of tables that may appear in a case file.
struct SectionSpec {
  std::string path;  // "grid", "boundary.<face>", "body[]", "body[].material"
  bool required;     // must be present in every case file
  bool array;        // array of tables ([[...]])
  std::string doc;
};

const std::vector<KeySpec>& case_keys();
const std::vector<SectionSpec>& case_sections();
const KeySpec* find_key(const std::string& pattern_path);
const SectionSpec* find_section(const std::string& pattern_path);

/// Face names in index order: ximin, ximax, ... are written xmin, xmax, ...
const std::vector<std::string>& face_names();

std::string type_name(const KeySpec& k);
/// The default as written in `hibmpm keys` ("required" when there is none).
std::string default_text(const KeySpec& k);
/// Markdown table row of one key, as it must appear in docs/case-reference.md.
std::string markdown_row(const KeySpec& k);

/// Levenshtein distance, for "did you mean" suggestions.
int edit_distance(const std::string& a, const std::string& b);

}  // namespace hibmpm
