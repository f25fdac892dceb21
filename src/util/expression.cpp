#include "util/expression.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

namespace hibmpm {

struct Expression::Node {
  enum class Op { constant, variable, add, sub, mul, div, pow, neg, call1, call2 } op = Op::constant;
  double value = 0.0;
  double (*f1)(double) = nullptr;
  double (*f2)(double, double) = nullptr;
  std::shared_ptr<const Node> a, b;

  double eval(double t) const {
    switch (op) {
      case Op::constant: return value;
      case Op::variable: return t;
      case Op::add: return a->eval(t) + b->eval(t);
      case Op::sub: return a->eval(t) - b->eval(t);
      case Op::mul: return a->eval(t) * b->eval(t);
      case Op::div: return a->eval(t) / b->eval(t);
      case Op::pow: return std::pow(a->eval(t), b->eval(t));
      case Op::neg: return -a->eval(t);
      case Op::call1: return f1(a->eval(t));
      case Op::call2: return f2(a->eval(t), b->eval(t));
    }
    return 0.0;
  }
};

namespace {

using NodePtr = std::shared_ptr<const Expression::Node>;
using Op = Expression::Node::Op;

NodePtr make(Op op, NodePtr a = nullptr, NodePtr b = nullptr) {
  auto n = std::make_shared<Expression::Node>();
  n->op = op;
  n->a = std::move(a);
  n->b = std::move(b);
  return n;
}

NodePtr constant(double v) {
  auto n = std::make_shared<Expression::Node>();
  n->value = v;
  return n;
}

// f1 for one argument, f2 for two.
struct Function {
  const char* name;
  double (*f1)(double);
  double (*f2)(double, double);
};
const Function kFunctions[] = {
    {"sin", [](double x) { return std::sin(x); }, nullptr},
    {"cos", [](double x) { return std::cos(x); }, nullptr},
    {"tan", [](double x) { return std::tan(x); }, nullptr},
    {"asin", [](double x) { return std::asin(x); }, nullptr},
    {"acos", [](double x) { return std::acos(x); }, nullptr},
    {"atan", [](double x) { return std::atan(x); }, nullptr},
    {"exp", [](double x) { return std::exp(x); }, nullptr},
    {"log", [](double x) { return std::log(x); }, nullptr},
    {"sqrt", [](double x) { return std::sqrt(x); }, nullptr},
    {"abs", [](double x) { return std::fabs(x); }, nullptr},
    {"tanh", [](double x) { return std::tanh(x); }, nullptr},
    {"sinh", [](double x) { return std::sinh(x); }, nullptr},
    {"cosh", [](double x) { return std::cosh(x); }, nullptr},
    {"floor", [](double x) { return std::floor(x); }, nullptr},
    {"min", nullptr, [](double x, double y) { return std::fmin(x, y); }},
    {"max", nullptr, [](double x, double y) { return std::fmax(x, y); }},
    {"atan2", nullptr, [](double x, double y) { return std::atan2(x, y); }},
};

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s) {}

  NodePtr parse() {
    NodePtr e = expr();
    skip();
    if (pos_ < s_.size()) fail(std::string("unexpected '") + s_[pos_] + "'");
    return e;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ExpressionError(what + " at column " + std::to_string(pos_ + 1), pos_);
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) return ++pos_, true;
    return false;
  }
  void expect(char c) {
    if (!accept(c)) fail(std::string("expected '") + c + "'");
  }

  NodePtr expr() {
    NodePtr l = term();
    for (;;) {
      if (accept('+'))
        l = make(Op::add, l, term());
      else if (accept('-'))
        l = make(Op::sub, l, term());
      else
        return l;
    }
  }
  NodePtr term() {
    NodePtr l = unary();
    for (;;) {
      if (accept('*'))
        l = make(Op::mul, l, unary());
      else if (accept('/'))
        l = make(Op::div, l, unary());
      else
        return l;
    }
  }
  NodePtr unary() {
    if (accept('-')) return make(Op::neg, unary());
    if (accept('+')) return unary();
    return power();
  }
  NodePtr power() {
    NodePtr base = atom();
    if (accept('^')) return make(Op::pow, base, unary());
    return base;
  }
  NodePtr atom() {
    skip();
    if (pos_ >= s_.size()) fail("expected a number, 't', a function or '('");
    if (accept('(')) {
      NodePtr e = expr();
      expect(')');
      return e;
    }
    const char c = s_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin) fail("malformed number");
      pos_ += std::size_t(end - begin);
      return constant(v);
    }
    if (!std::isalpha(static_cast<unsigned char>(c))) fail(std::string("unexpected '") + c + "'");
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
    const std::string name = s_.substr(start, pos_ - start);
    if (name == "t") return make(Op::variable);
    if (name == "pi") return constant(std::numbers::pi);
    if (name == "e") return constant(std::numbers::e);
    for (const auto& f : kFunctions)
      if (name == f.name) {
        expect('(');
        auto n = std::make_shared<Expression::Node>();
        n->op = f.f1 ? Op::call1 : Op::call2;
        n->f1 = f.f1;
        n->f2 = f.f2;
        n->a = expr();
        if (f.f2) {
          expect(',');
          n->b = expr();
        }
        expect(')');
        return n;
      }
    pos_ = start;
    fail("unknown name '" + name +
         "' (the variable is t; constants pi, e; functions sin, cos, tan, asin, acos, "
         "atan, atan2, exp, log, sqrt, abs, tanh, sinh, cosh, floor, min, max)");
  }

  const std::string& s_;
  std::size_t pos_ = 0;
};

}  // namespace

Expression Expression::parse(const std::string& text) {
  Expression e;
  e.text_ = text;
  e.root_ = Parser(text).parse();
  return e;
}

double Expression::operator()(double t) const {
  return root_->eval(t);
}

}  // namespace hibmpm
