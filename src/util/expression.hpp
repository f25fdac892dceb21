#pragma once
// Arithmetic expressions of one variable t, for prescribed motions in case files
// ("0.1*sin(2*pi*t)"). Parsed once into a tree, evaluated many times. Grammar:
//   expr := term (('+' | '-') term)*     term := unary (('*' | '/') unary)*
//   unary := ('+' | '-') unary | power   power := atom ('^' unary)?   (right-associative)
//   atom := number | 't' | 'pi' | 'e' | name '(' expr (',' expr)* ')' | '(' expr ')'
// Functions: sin cos tan asin acos atan exp log sqrt abs tanh sinh cosh floor min max atan2.
#include <memory>
#include <stdexcept>
#include <string>

namespace hibmpm {

/// A syntax error: what was expected and at which character (0-based column).
class ExpressionError : public std::invalid_argument {
 public:
  ExpressionError(const std::string& what, std::size_t column) : std::invalid_argument(what), column_(column) {}
  std::size_t column() const { return column_; }

 private:
  std::size_t column_;
};

class Expression {
 public:
  /// Throws ExpressionError for a malformed expression or an unknown name.
  static Expression parse(const std::string& text);
  double operator()(double t) const;
  const std::string& text() const { return text_; }
  struct Node;

 private:
  std::string text_;
  std::shared_ptr<const Node> root_;
};

}  // namespace hibmpm
