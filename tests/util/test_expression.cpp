// Time functions of prescribed motions: values, precedence, and errors that name the column.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "util/expression.hpp"

using hibmpm::Expression;
using hibmpm::ExpressionError;

TEST(Expression, EvaluatesArithmeticWithPrecedence) {
  EXPECT_DOUBLE_EQ(Expression::parse("1 + 2*3")(0.0), 7.0);
  EXPECT_DOUBLE_EQ(Expression::parse("(1 + 2)*3")(0.0), 9.0);
  EXPECT_DOUBLE_EQ(Expression::parse("2^3^2")(0.0), 512.0);  // right-associative
  EXPECT_DOUBLE_EQ(Expression::parse("-2^2")(0.0), -4.0);    // unary minus binds looser than ^
  EXPECT_DOUBLE_EQ(Expression::parse("2^-1")(0.0), 0.5);
  EXPECT_DOUBLE_EQ(Expression::parse("8/4/2")(0.0), 1.0);  // left-associative
  EXPECT_DOUBLE_EQ(Expression::parse("1.5e-1 * 2")(0.0), 0.3);
}

TEST(Expression, EvaluatesFunctionsOfTime) {
  const Expression e = Expression::parse("0.1*sin(2*pi*t) + max(t, 0.25) - atan2(1, 1)");
  for (double t : {0.0, 0.1, 0.7})
    EXPECT_NEAR(e(t), 0.1 * std::sin(2 * std::numbers::pi * t) + std::fmax(t, 0.25) - std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(Expression::parse("exp(log(e)) + sqrt(abs(-4)) + tanh(0)")(0.0), std::numbers::e + 2.0, 1e-15);
}

TEST(Expression, MalformedInputNamesTheColumn) {
  auto column = [](const std::string& s) {
    try {
      Expression::parse(s);
    } catch (const ExpressionError& e) {
      return int(e.column());
    }
    return -1;
  };
  EXPECT_EQ(column("1 +"), 3);
  EXPECT_EQ(column("sin(t"), 5);
  EXPECT_EQ(column("2 * x"), 4);  // unknown name
  EXPECT_EQ(column("1 2"), 2);    // trailing input
  EXPECT_EQ(column("max(1)"), 5);
  EXPECT_EQ(column(""), 0);
  EXPECT_EQ(column("0.1*sin(2*pi*t)"), -1);
}
