#include "io/case_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "io/case_schema.hpp"
#include "util/errors.hpp"
#include "util/version.hpp"

namespace hibmpm {

namespace {

constexpr const char* kSetPrefix = "--set ";
constexpr const char* kDefaultSource = "<default>";

struct Problem {
  std::string file;
  unsigned line = 0;
  std::string text;
};

std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

// TOML text must be UTF-8 without control characters other than tab, CR and
// LF. Checked before toml11 sees it: its literal-string parser reads past the
// end of the buffer on invalid UTF-8 (found by fuzz/fuzz_case_file).
void check_toml_text(const std::string& text, const std::string& file) {
  int line = 1, column = 1;
  auto fail = [&](const char* what) {
    throw InputError(fmt::format("{}:{}:{}: {}: a case file is UTF-8 text", file, line, column, what));
  };
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
      ++i;
      continue;
    }
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) fail("control character");
      ++i;
    } else {
      const int len = (c & 0xe0) == 0xc0 ? 2 : (c & 0xf0) == 0xe0 ? 3 : (c & 0xf8) == 0xf0 ? 4 : 0;
      if (len == 0 || c == 0xc0 || c == 0xc1 || c > 0xf4 || i + len > text.size()) fail("invalid UTF-8 byte");
      for (int k = 1; k < len; ++k)
        if ((static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) fail("invalid UTF-8 sequence");
      i += std::size_t(len);
    }
    ++column;
  }
}

// Arrays and inline tables nested deeper than this are refused before toml11 sees them: its
// recursive-descent parser overflows the stack on a few hundred thousand '[' (found by
// fuzz/fuzz_case_file). No case key needs more than two levels.
constexpr int kMaxNesting = 32;

void check_toml_nesting(const std::string& text, const std::string& file) {
  enum class In { code, comment, basic, literal, basic_ml, literal_ml } in = In::code;
  int depth = 0, line = 1, column = 1;
  auto triple = [&](std::size_t i, char q) {
    return i + 2 < text.size() && text[i] == q && text[i + 1] == q && text[i + 2] == q;
  };
  // An escape skips the next character (a line-ending backslash still ends the line).
  auto escaped = [&](std::size_t i) { return text[i] == '\\' && i + 1 < text.size() && text[i + 1] != '\n'; };
  for (std::size_t i = 0; i < text.size(); ++i, ++column) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      column = 0;
      if (in == In::comment || in == In::basic || in == In::literal) in = In::code;  // unterminated: toml11 says
      continue;
    }
    switch (in) {
      case In::comment:
        break;
      case In::basic:
        if (escaped(i)) ++i, ++column;
        else if (c == '"') in = In::code;
        break;
      case In::literal:
        if (c == '\'') in = In::code;
        break;
      case In::basic_ml:
        if (escaped(i)) ++i, ++column;
        else if (triple(i, '"')) in = In::code, i += 2, column += 2;
        break;
      case In::literal_ml:
        if (triple(i, '\'')) in = In::code, i += 2, column += 2;
        break;
      case In::code:
        if (c == '#') {
          in = In::comment;
        } else if (c == '"' || c == '\'') {
          const bool ml = triple(i, c);
          in = c == '"' ? (ml ? In::basic_ml : In::basic) : (ml ? In::literal_ml : In::literal);
          if (ml) i += 2, column += 2;
        } else if (c == '[' || c == '{') {
          if (++depth > kMaxNesting)
            throw InputError(fmt::format("{}:{}:{}: arrays or inline tables nested more than {} deep", file, line,
                                         column, kMaxNesting));
        } else if ((c == ']' || c == '}') && depth > 0) {
          --depth;
        }
        break;
    }
  }
}

// Both checks above, in order.
void check_toml_input(const std::string& text, const std::string& file) {
  check_toml_text(text, file);
  check_toml_nesting(text, file);
}

toml::value parse_literal(const std::string& literal, const std::string& source) {
  check_toml_input(literal, source);
  std::istringstream in("v = " + literal);
  return toml::find(toml::parse(in, source), "v");
}

std::string location_of(const toml::value& v, unsigned* line = nullptr) {
  const auto loc = v.location();
  if (line) *line = static_cast<unsigned>(loc.line());
  return loc.file_name();
}

class Validator {
 public:
  std::vector<Problem> problems;

  void report(const toml::value& at, std::string text) {
    Problem p;
    p.file = location_of(at, &p.line);
    p.text = std::move(text);
    problems.push_back(std::move(p));
  }
  void report_file(const std::string& file, std::string text) { problems.push_back({file, 0, std::move(text)}); }

  // Keys and sub-sections allowed directly under a section pattern.
  static std::vector<std::string> children(const std::string& pattern) {
    std::vector<std::string> out;
    const std::string prefix = pattern.empty() ? "" : pattern + ".";
    auto add = [&](const std::string& full) {
      if (full.rfind(prefix, 0) != 0) return;
      std::string rest = full.substr(prefix.size());
      if (rest.find('.') != std::string::npos) return;
      if (rest.size() > 2 && rest.ends_with("[]")) rest.resize(rest.size() - 2);
      if (rest == "<face>") {
        for (const auto& f : face_names()) out.push_back(f);
        return;
      }
      out.push_back(rest);
    };
    for (const auto& k : case_keys()) add(k.path);
    for (const auto& s : case_sections()) add(s.path);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  static std::string suggestion(const std::string& name, const std::string& pattern) {
    std::string best;
    int best_d = 1 << 20;
    for (const auto& c : children(pattern)) {
      const int d = edit_distance(name, c);
      if (d < best_d) best_d = d, best = c;
    }
    const int limit = std::max<int>(2, int(name.size()) / 3);
    return best_d <= limit ? best : std::string();
  }

  void walk(const toml::value& table, const std::string& concrete, const std::string& pattern) {
    for (const auto& [name, value] : table.as_table()) {
      const std::string child_concrete = join(concrete, name);
      std::string child_pattern = join(pattern, name);
      if (pattern == "boundary" &&
          std::find(face_names().begin(), face_names().end(), name) != face_names().end())
        child_pattern = "boundary.<face>";

      if (const SectionSpec* s = find_section(child_pattern); s && !s->array && value.is_table()) {
        walk(value, child_concrete, child_pattern);
        continue;
      }
      if (const SectionSpec* s = find_section(child_pattern + "[]")) {
        if (!is_array_of_tables(value)) {
          report(value, fmt::format("'{}' must be an array of tables, written [[{}]]", child_concrete,
                                    s->path.substr(0, s->path.size() - 2)));
          continue;
        }
        const auto& arr = value.as_array();
        for (std::size_t i = 0; i < arr.size(); ++i) {
          const std::string elem = fmt::format("{}[{}]", child_concrete, i);
          walk(arr[i], elem, child_pattern + "[]");
          check_required(arr[i], elem, child_pattern + "[]");
        }
        continue;
      }
      const KeySpec* k = find_key(child_pattern);
      if (!k) {
        const std::string hint = suggestion(name, pattern);
        const std::string in = concrete.empty() ? "at the top level" : fmt::format("in [{}]", concrete);
        report(value, fmt::format("unknown key '{}' {}{}", child_concrete, in,
                                  hint.empty() ? std::string("") : fmt::format("; did you mean '{}'?", join(concrete, hint))));
        continue;
      }
      check_value(*k, value, child_concrete);
    }
  }

  static bool is_array_of_tables(const toml::value& v) {
    if (!v.is_array()) return false;
    const auto& a = v.as_array();
    return std::all_of(a.begin(), a.end(), [](const toml::value& e) { return e.is_table(); });
  }

  void check_required(const toml::value& table, const std::string& concrete, const std::string& pattern) {
    for (const auto& k : case_keys()) {
      if (!k.required() || k.path.rfind(pattern + ".", 0) != 0) continue;
      const std::string rest = k.path.substr(pattern.size() + 1);
      if (rest.find('.') != std::string::npos) continue;
      if (!table.contains(rest))
        report(table, fmt::format("missing required key '{}' ({}, {})", join(concrete, rest), type_name(k),
                                  first_sentence(k.doc)));
    }
  }

  static std::string first_sentence(const std::string& s) {
    const auto p = s.find(". ");
    std::string out = p == std::string::npos ? s : s.substr(0, p);
    if (!out.empty() && out.back() == '.') out.pop_back();
    return out;
  }

  void check_value(const KeySpec& k, const toml::value& v, const std::string& path) {
    auto expect = [&](const std::string& what) {
      report(v, fmt::format("'{}' must be {}, got {}", path, what, describe(v)));
    };
    auto scalar_ok = [&](const toml::value& e, KeyType t) {
      switch (t) {
        case KeyType::integer: return e.is_integer();
        case KeyType::number: return e.is_integer() || e.is_floating();
        case KeyType::string: return e.is_string();
        case KeyType::boolean: return e.is_boolean();
        default: return false;
      }
    };
    const auto element_type = [](KeyType t) {
      return t == KeyType::number_array ? KeyType::number
             : t == KeyType::integer_array ? KeyType::integer
             : t == KeyType::string_array ? KeyType::string
                                          : t;
    };
    const bool is_array_type =
        k.type == KeyType::number_array || k.type == KeyType::integer_array || k.type == KeyType::string_array;
    const std::string expected = is_array_type
                                     ? (k.length > 0 ? fmt::format("an array of {} {}s", k.length,
                                                                   type_name(k).substr(0, type_name(k).find('[')))
                                                     : fmt::format("an array of {}s",
                                                                   type_name(k).substr(0, type_name(k).find('['))))
                                     : fmt::format("a{} {}", k.type == KeyType::integer ? "n" : "", type_name(k));
    std::vector<const toml::value*> elems;
    if (is_array_type) {
      if (!v.is_array()) return expect(expected);
      for (const auto& e : v.as_array()) elems.push_back(&e);
      if (k.length > 0 && elems.size() != std::size_t(k.length)) return expect(expected);
    } else {
      elems.push_back(&v);
    }
    for (const toml::value* e : elems)
      if (!scalar_ok(*e, element_type(k.type))) return expect(expected);
    for (const toml::value* e : elems) {
      if (e->is_integer() || e->is_floating()) {
        const double x = e->is_integer() ? double(e->as_integer()) : e->as_floating();
        if (!std::isfinite(x)) return expect("a finite number");
        const bool low = k.min && (k.min_exclusive ? x <= *k.min : x < *k.min);
        const bool high = k.max && x > *k.max;
        if (low || high) {
          std::string range = k.min && k.max ? fmt::format("in [{}, {}]", *k.min, *k.max)
                              : k.min_exclusive ? fmt::format("greater than {}", *k.min)
                                                : fmt::format("at least {}", *k.min);
          return report(v, fmt::format("'{}' = {} is out of range: expected {}", path, x, range));
        }
      }
      if (e->is_string() && !k.choices.empty()) {
        const std::string& s = e->as_string().str;
        if (std::find(k.choices.begin(), k.choices.end(), s) == k.choices.end()) {
          std::string list;
          for (const auto& c : k.choices) list += (list.empty() ? "" : ", ") + c;
          std::string best;
          int best_d = 1 << 20;
          for (const auto& c : k.choices)
            if (int d = edit_distance(s, c); d < best_d) best_d = d, best = c;
          const bool close = best_d <= std::max<int>(2, int(s.size()) / 3);
          return report(v, fmt::format("'{}' = \"{}\" is not one of: {}{}", path, s, list,
                                       close ? fmt::format(" (did you mean \"{}\"?)", best) : std::string("")));
        }
      }
    }
  }

  static std::string describe(const toml::value& v) {
    if (v.is_string()) return fmt::format("the string \"{}\"", v.as_string().str);
    if (v.is_integer()) return fmt::format("the integer {}", v.as_integer());
    if (v.is_floating()) return fmt::format("the number {}", v.as_floating());
    if (v.is_boolean()) return v.as_boolean() ? "true" : "false";
    if (v.is_array()) return fmt::format("an array of {} element(s)", v.as_array().size());
    if (v.is_table()) return "a table";
    return "a date/time";
  }
};

// Splits "body[0].material.c1" into {"body", "[0]", "material", "c1"}.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty()) parts.push_back(cur);
      const auto close = path.find(']', i);
      if (close == std::string::npos) throw InputError(fmt::format("malformed key path '{}'", path));
      parts.push_back(path.substr(i, close - i + 1));
      cur.clear();
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

std::string pattern_of(const std::vector<std::string>& parts) {
  std::string p;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& s = parts[i];
    if (s.front() == '[') {
      p += "[]";
    } else if (i > 0 && parts[i - 1] == "boundary" &&
               std::find(face_names().begin(), face_names().end(), s) != face_names().end()) {
      p += ".<face>";
    } else {
      p = join(p, s);
    }
  }
  return p;
}

void apply_override(toml::value& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected section.key=value", text));
  const std::string path = text.substr(0, eq), literal = text.substr(eq + 1);
  const auto parts = split_path(path);
  const std::string pattern = pattern_of(parts);
  const KeySpec* spec = find_key(pattern);
  if (!spec) {
    std::string best;
    int best_d = 1 << 20;
    for (const auto& k : case_keys())
      if (int d = edit_distance(pattern, k.path); d < best_d) best_d = d, best = k.path;
    throw InputError(fmt::format("--set {}: unknown key '{}'{}", text, path,
                                 best_d <= 3 ? fmt::format("; did you mean '{}'?", best) : std::string("")));
  }
  const std::string source = kSetPrefix + text;
  toml::value value;
  try {
    value = parse_literal(literal, source);
  } catch (const toml::exception&) {
    if (spec->type != KeyType::string)
      throw InputError(fmt::format("--set {}: '{}' is not a valid TOML value for '{}' ({})", text, literal, path,
                                   type_name(*spec)));
    value = parse_literal(toml::format(toml::value(literal)), source);
  }
  toml::value* cur = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& s = parts[i];
    if (s.front() == '[') {
      const std::size_t idx = std::stoul(s.substr(1, s.size() - 2));
      if (!cur->is_array() || idx >= cur->as_array().size())
        throw InputError(fmt::format("--set {}: the case has no element {} of '{}'", text, s, parts[i - 1]));
      cur = &cur->as_array()[idx];
    } else {
      if (!cur->is_table()) throw InputError(fmt::format("--set {}: '{}' is not a table", text, s));
      auto& tbl = cur->as_table();
      if (!tbl.count(s)) {
        if (i + 1 < parts.size() && parts[i + 1].front() == '[')
          throw InputError(fmt::format("--set {}: the case has no [[{}]]", text, s));
        tbl[s] = toml::table{};
      }
      cur = &tbl[s];
    }
  }
  if (!cur->is_table()) throw InputError(fmt::format("--set {}: parent of '{}' is not a table", text, parts.back()));
  cur->as_table()[parts.back()] = value;
}

bool has_required_keys(const std::string& section) {
  for (const auto& k : case_keys())
    if (k.required() && k.path.rfind(section + ".", 0) == 0 &&
        k.path.find('.', section.size() + 1) == std::string::npos)
      return true;
  return false;
}

// Inserts defaults for every key of `pattern` missing from `table`, and
// creates absent optional non-array sub-sections with their defaults.
void fill_defaults(toml::value& table, const std::string& pattern) {
  for (const auto& k : case_keys()) {
    if (!k.def || k.path.rfind(pattern.empty() ? "" : pattern + ".", 0) != 0) continue;
    const std::string rest = pattern.empty() ? k.path : k.path.substr(pattern.size() + 1);
    if (rest.find('.') != std::string::npos) continue;
    if (!table.contains(rest)) table.as_table()[rest] = parse_literal(*k.def, kDefaultSource);
  }
  for (const auto& s : case_sections()) {
    if (s.array) continue;
    const std::string prefix = pattern.empty() ? "" : pattern + ".";
    if (s.path.rfind(prefix, 0) != 0) continue;
    const std::string rest = s.path.substr(prefix.size());
    if (rest.find('.') != std::string::npos) continue;
    if (rest == "<face>") {
      for (const auto& f : face_names()) {
        if (!table.contains(f)) table.as_table()[f] = toml::table{};
        fill_defaults(table.as_table()[f], s.path);
      }
      continue;
    }
    // An absent section with required keys ([grid], [fluid] of a solid-only case) stays absent.
    if (!table.contains(rest) && has_required_keys(s.path)) continue;
    if (!table.contains(rest)) table.as_table()[rest] = toml::table{};
    if (table.as_table()[rest].is_table()) fill_defaults(table.as_table()[rest], s.path);
  }
  for (const auto& s : case_sections()) {
    if (!s.array) continue;
    const std::string prefix = pattern.empty() ? "" : pattern + ".";
    if (s.path.rfind(prefix, 0) != 0) continue;
    std::string rest = s.path.substr(prefix.size());
    rest.resize(rest.size() - 2);
    if (rest.find('.') != std::string::npos || !table.contains(rest)) continue;
    for (auto& e : table.as_table()[rest].as_array()) fill_defaults(e, s.path);
  }
}

// The value at a "section.key" path, or nullptr.
const toml::value* find_value(const toml::value& root, const std::string& path) {
  const std::size_t dot = path.find('.');
  const std::string section = path.substr(0, dot), name = path.substr(dot + 1);
  if (!root.contains(section) || !root.at(section).is_table() || !root.at(section).contains(name)) return nullptr;
  return &root.at(section).at(name);
}

// Fills the keys whose default follows another key (schema `derived`, "section.key" paths
// only), after fill_defaults. One may follow another derived key (solver.cfl follows
// solver.residual_smoothing, which follows time.steady), so a key waits until the one it
// follows is set.
void fill_derived_defaults(toml::value& root) {
  for (bool filled = true; filled;) {
    filled = false;
    for (const auto& k : case_keys()) {
      if (!k.derived || find_value(root, k.path)) continue;
      const std::string section = k.path.substr(0, k.path.find('.'));
      if (!root.contains(section) || !root.at(section).is_table()) continue;
      const toml::value* on = find_value(root, k.derived->on);
      const KeySpec* on_spec = find_key(k.derived->on);
      if (!on && on_spec && on_spec->derived) continue;  // not filled yet
      const bool cond = on && on->is_boolean() && on->as_boolean();
      root.as_table()[section].as_table()[k.path.substr(section.size() + 1)] =
          parse_literal(cond ? k.derived->if_true : k.derived->if_false, kDefaultSource);
      filled = true;
    }
  }
}

std::string format_value(const toml::value& v) {
  if (v.is_floating()) {
    std::string s = fmt::format("{}", v.as_floating());
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
  }
  if (v.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.as_array().size(); ++i) s += (i ? ", " : "") + format_value(v.as_array()[i]);
    return s + "]";
  }
  if (v.is_string()) return toml::format(toml::value(v.as_string().str));
  return toml::format(v);
}

void print_table(std::string& out, const toml::value& table, const std::string& concrete, const std::string& pattern,
                 bool array_element) {
  std::string body;
  for (const auto& k : case_keys()) {
    if (k.path.rfind(pattern + ".", 0) != 0) continue;
    const std::string rest = k.path.substr(pattern.size() + 1);
    if (rest.find('.') != std::string::npos || !table.contains(rest)) continue;
    body += fmt::format("{} = {}\n", rest, format_value(table.at(rest)));
  }
  const std::string header = array_element ? fmt::format("[[{}]]", concrete) : fmt::format("[{}]", concrete);
  if (!body.empty() || array_element) out += fmt::format("\n{}\n{}", header, body);
  for (const auto& s : case_sections()) {
    if (s.path.rfind(pattern + ".", 0) != 0) continue;
    std::string rest = s.path.substr(pattern.size() + 1);
    if (s.array) rest.resize(rest.size() - 2);
    if (rest.find('.') != std::string::npos) continue;
    if (rest == "<face>") {
      for (const auto& f : face_names())
        if (table.contains(f)) print_table(out, table.at(f), concrete + "." + f, s.path, false);
      continue;
    }
    if (!table.contains(rest)) continue;
    if (s.array) {
      for (const auto& e : table.at(rest).as_array()) print_table(out, e, concrete + "." + rest, s.path, true);
    } else {
      print_table(out, table.at(rest), concrete + "." + rest, s.path, false);
    }
  }
}

}  // namespace

std::string describe_location(const toml::value& v) {
  unsigned line = 0;
  const std::string file = location_of(v, &line);
  if (file.rfind(kSetPrefix, 0) == 0) return file + ": ";
  return line > 0 ? fmt::format("{}:{}: ", file, line) : fmt::format("{}: ", file);
}

CaseFile CaseFile::load(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  CaseFile c;
  c.file_ = file;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the case file", file.string()));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  check_toml_input(text, file.string());
  try {
    std::istringstream stream(text);
    c.root_ = toml::parse(stream, file.string());
  } catch (const toml::syntax_error& e) {
    throw InputError(fmt::format("{}: malformed TOML:\n{}", file.string(), e.what()));
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: cannot read the case file: {}", file.string(), e.what()));
  }
  for (const auto& o : overrides) apply_override(c.root_, o);

  Validator val;
  val.walk(c.root_, "", "");
  for (const auto& s : case_sections()) {
    if (s.array || s.path.find('.') != std::string::npos) continue;
    if (!c.root_.contains(s.path)) {
      if (s.required) val.report_file(file.string(), fmt::format("missing required section [{}] ({})", s.path, s.doc));
    } else if (c.root_.at(s.path).is_table()) {
      val.check_required(c.root_.at(s.path), s.path, s.path);  // optional sections too, once given
    }
  }
  if (!val.problems.empty()) {
    std::stable_sort(val.problems.begin(), val.problems.end(),
                     [](const Problem& a, const Problem& b) { return a.line < b.line; });
    std::string msg;
    for (const auto& p : val.problems) {
      const bool set = p.file.rfind(kSetPrefix, 0) == 0;
      msg += set || p.line == 0 ? fmt::format("{}: {}\n", p.file, p.text)
                                : fmt::format("{}:{}: {}\n", p.file, p.line, p.text);
    }
    msg.pop_back();
    throw InputError(msg);
  }
  fill_defaults(c.root_, "");
  fill_derived_defaults(c.root_);
  return c;
}

bool CaseFile::has(const std::string& path) const {
  const toml::value* cur = &root_;
  for (const auto& s : split_path(path)) {
    if (s.front() == '[') {
      const std::size_t idx = std::stoul(s.substr(1, s.size() - 2));
      if (!cur->is_array() || idx >= cur->as_array().size()) return false;
      cur = &cur->as_array()[idx];
    } else {
      if (!cur->is_table() || !cur->contains(s)) return false;
      cur = &cur->at(s);
    }
  }
  return true;
}

const toml::value& CaseFile::node(const std::string& path) const {
  const toml::value* cur = &root_;
  for (const auto& s : split_path(path)) {
    if (s.front() == '[')
      cur = &cur->as_array().at(std::stoul(s.substr(1, s.size() - 2)));
    else
      cur = &cur->at(s);
  }
  return *cur;
}

double CaseFile::number(const std::string& p) const {
  const auto& v = node(p);
  return v.is_integer() ? double(v.as_integer()) : v.as_floating();
}
long long CaseFile::integer(const std::string& p) const { return node(p).as_integer(); }
std::string CaseFile::string(const std::string& p) const { return node(p).as_string().str; }
bool CaseFile::boolean(const std::string& p) const { return node(p).as_boolean(); }
Vec3 CaseFile::vec3(const std::string& p) const {
  const auto& a = node(p).as_array();
  Vec3 out;
  for (int d = 0; d < 3; ++d) out[d] = a.at(d).is_integer() ? double(a.at(d).as_integer()) : a.at(d).as_floating();
  return out;
}
Int3 CaseFile::int3(const std::string& p) const {
  const auto& a = node(p).as_array();
  return {int(a.at(0).as_integer()), int(a.at(1).as_integer()), int(a.at(2).as_integer())};
}
std::vector<std::string> CaseFile::strings(const std::string& p) const {
  std::vector<std::string> out;
  for (const auto& e : node(p).as_array()) out.push_back(e.as_string().str);
  return out;
}
std::vector<long long> CaseFile::integers(const std::string& p) const {
  std::vector<long long> out;
  for (const auto& e : node(p).as_array()) out.push_back(e.as_integer());
  return out;
}
std::size_t CaseFile::count(const std::string& p) const { return has(p) ? node(p).as_array().size() : 0; }
std::string CaseFile::where(const std::string& p) const {
  return has(p) ? describe_location(node(p)) : fmt::format("{}: ", file_.string());
}

std::string CaseFile::resolved() const {
  std::string out = fmt::format("# {} resolved with defaults (hibmpm {})\n", file_.string(), version());
  for (const auto& s : case_sections()) {
    if (s.path.find('.') != std::string::npos) continue;
    if (s.array) {
      const std::string name = s.path.substr(0, s.path.size() - 2);
      if (root_.contains(name))
        for (const auto& e : root_.at(name).as_array()) print_table(out, e, name, s.path, true);
    } else if (root_.contains(s.path)) {
      print_table(out, root_.at(s.path), s.path, s.path, false);
    }
  }
  return out;
}

}  // namespace hibmpm
