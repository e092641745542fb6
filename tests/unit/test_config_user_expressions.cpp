// Config library: user expressions of named variables, their value and gradient.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "alula/config/error.hpp"
#include "alula/config/user_expressions.hpp"

using alula::config::ConfigError;
using alula::config::Constants;
using alula::config::ExpressionTable;
using alula::config::Where;

// Counts every allocation of the process, to check that eval does not allocate.
namespace {
std::atomic<long> g_allocations{0};
}
// noinline: GCC must not pair the malloc inside with the free inside operator delete
// (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  return operator new(size);
}
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
[[gnu::noinline]] void* operator new[](std::size_t size,
                                       const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

const Where here{"model.json", "/contributions/3/torque"};

template <class F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", "", "");
}

bool contains(const ConfigError& e, const std::string& part) {
  return e.message().find(part) != std::string::npos;
}

// Sample values in [-2, 2] that avoid a grid.
double sample(int k, int j) {
  return -2.0 + 4.0 * std::fmod(0.6180339887 * (k + 1) + 0.4142135624 * j, 1.0);
}

Constants spring_constants() {
  Constants c;
  c.define("k", 120.0, here);
  c.define("c", 0.75, here);
  return c;
}

}  // namespace

TEST(UserExpressions, PitchSpringPolynomial) {
  ExpressionTable table(spring_constants());
  const auto id =
      table.compile("k*theta + c*theta_dot + 0.3*theta^3", {"theta", "theta_dot"}, here);
  EXPECT_EQ(id, 0);
  EXPECT_EQ(table.size(), 1);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const double x[2] = {sample(k, 0), sample(k, 1)};
    double value = 0;
    double g[2] = {0, 0};
    ASSERT_TRUE(table.eval(id, x, &value, g));
    EXPECT_NEAR(value, 120 * x[0] + 0.75 * x[1] + 0.3 * x[0] * x[0] * x[0], 1e-12);
    const double g0 = 120 + 0.9 * x[0] * x[0];
    worst = std::max({worst, std::abs(g[0] - g0) / g0, std::abs(g[1] - 0.75) / 0.75});
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(UserExpressions, HigherDegreePolynomialOfThreeVariables) {
  ExpressionTable table{Constants()};
  const auto id = table.compile("x^5 - 3*x^2*y + y*z^4 - 7", {"x", "y", "z"}, here);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const double x = sample(k, 0), y = sample(k, 1), z = sample(k, 2);
    const double v[3] = {x, y, z};
    double value = 0;
    double g[3];
    ASSERT_TRUE(table.eval(id, v, &value, g));
    EXPECT_NEAR(value, std::pow(x, 5) - 3 * x * x * y + y * std::pow(z, 4) - 7, 1e-12);
    const double exact[3] = {5 * std::pow(x, 4) - 6 * x * y, -3 * x * x + std::pow(z, 4),
                             4 * y * z * z * z};
    // relative to the size of the terms (a partial derivative may cross zero)
    const double scale[3] = {5 * std::pow(x, 4) + 6 * std::abs(x * y) + 1,
                             3 * x * x + std::pow(z, 4) + 1,
                             4 * std::abs(y * z * z * z) + 1};
    for (int j = 0; j < 3; ++j)
      worst = std::max(worst, std::abs(g[j] - exact[j]) / scale[j]);
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(UserExpressions, SinExpMixes) {
  Constants constants;
  constants.define("w", 3.0, here);
  ExpressionTable table(constants);
  const auto a = table.compile("sin(w*x)*exp(-y^2) + x*cos(y)", {"x", "y"}, here);
  const auto b = table.compile("exp(sin(x)*y) - tanh(x*y)/2", {"x", "y"}, here);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const double x = sample(k, 0), y = sample(k, 1);
    const double v[2] = {x, y};
    double value = 0;
    double g[2];
    ASSERT_TRUE(table.eval(a, v, &value, g));
    EXPECT_NEAR(value, std::sin(3 * x) * std::exp(-y * y) + x * std::cos(y), 1e-14);
    worst = std::max(
        worst,
        std::abs(g[0] - (3 * std::cos(3 * x) * std::exp(-y * y) + std::cos(y))) / 4);
    worst = std::max(worst, std::abs(g[1] - (-2 * y * std::sin(3 * x) * std::exp(-y * y) -
                                             x * std::sin(y))) /
                                3);

    ASSERT_TRUE(table.eval(b, v, &value, g));
    const double ex = std::exp(std::sin(x) * y);
    const double s2 = 1 - std::tanh(x * y) * std::tanh(x * y);
    EXPECT_NEAR(value, ex - std::tanh(x * y) / 2, 1e-13 * (ex + 1));
    worst = std::max(worst, std::abs(g[0] - (ex * std::cos(x) * y - s2 * y / 2)) /
                                (ex * std::abs(y) + std::abs(y) + 1));
    worst = std::max(
        worst, std::abs(g[1] - (ex * std::sin(x) - s2 * x / 2)) / (ex + std::abs(x) + 1));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(UserExpressions, VariablesOfLargeAndSmallScale) {
  ExpressionTable table{Constants()};
  const auto large = table.compile("F^2/1e4 + sin(F/1e5)", {"F"}, here);
  const auto small = table.compile("exp(u/1e-4)", {"u"}, here);
  for (const double f : {-3.7e5, 1.0e5, 2.2e6}) {
    double value = 0, g = 0;
    ASSERT_TRUE(table.eval(large, &f, &value, &g));
    const double exact = 2 * f / 1e4 + std::cos(f / 1e5) / 1e5;
    EXPECT_NEAR(g, exact, 1e-10 * std::abs(exact));
  }
  for (const double u : {-3e-4, 0.0, 2e-4}) {
    double value = 0, g = 0;
    ASSERT_TRUE(table.eval(small, &u, &value, &g));
    const double exact = std::exp(u / 1e-4) / 1e-4;
    EXPECT_NEAR(g, exact, 1e-9 * exact);
  }
}

TEST(UserExpressions, UnusedVariableHasExactlyZeroDerivative) {
  ExpressionTable table{Constants()};
  const auto id = table.compile("2*x + sin(x)^2", {"x", "y", "z"}, here);
  EXPECT_TRUE(table.depends_on(id, 0));
  EXPECT_FALSE(table.depends_on(id, 1));
  EXPECT_FALSE(table.depends_on(id, 2));
  EXPECT_FALSE(table.depends_on(id, 3));
  for (int k = 0; k < 20; ++k) {
    const double v[3] = {sample(k, 0), sample(k, 1), sample(k, 2)};
    double value = 0;
    double g[3] = {-1, -1, -1};
    ASSERT_TRUE(table.eval(id, v, &value, g));
    EXPECT_NEAR(g[0], 2 + std::sin(2 * v[0]), 1e-10 * 3);
    EXPECT_EQ(g[1], 0.0);
    EXPECT_EQ(g[2], 0.0);
  }
  // an expression of no variable at all
  const auto constant = table.compile("pi/2", {"a", "b"}, here);
  const double v[2] = {1.0, 2.0};
  double value = 0;
  double g[2] = {-1, -1};
  ASSERT_TRUE(table.eval(constant, v, &value, g));
  EXPECT_DOUBLE_EQ(value, std::acos(0.0));
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], 0.0);
}

TEST(UserExpressions, TAndLambdaAreAllowedAsVariables) {
  ExpressionTable table{Constants()};
  const auto id = table.compile("lambda*t^2", {"t", "lambda"}, here);
  const double v[2] = {2.0, 0.5};
  double value = 0;
  double g[2];
  ASSERT_TRUE(table.eval(id, v, &value, g));
  EXPECT_DOUBLE_EQ(value, 2.0);
  EXPECT_NEAR(g[0], 2.0, 1e-12);
  EXPECT_NEAR(g[1], 4.0, 1e-12);
  // and an expression without variables cannot use them
  const ConfigError e = error_of([&] { table.compile("2*t", {}, here); });
  EXPECT_TRUE(contains(e, "unknown name 't'")) << e.what();
}

TEST(UserExpressions, ValueWithoutGradientAndCache) {
  ExpressionTable table{Constants()};
  const auto id = table.compile("x*y", {"x", "y"}, here);
  double v[2] = {3.0, 4.0};
  double value = 0;
  ASSERT_TRUE(table.eval(id, v, &value, nullptr));
  EXPECT_EQ(value, 12.0);
  double g[2];
  ASSERT_TRUE(table.eval(id, v, &value, g));  // same point, now with the gradient
  EXPECT_NEAR(g[0], 4.0, 1e-12);
  EXPECT_NEAR(g[1], 3.0, 1e-12);
  double again[2];
  ASSERT_TRUE(table.eval(id, v, &value, again));  // cached
  EXPECT_EQ(again[0], g[0]);
  EXPECT_EQ(again[1], g[1]);
  v[1] = -1.0;
  ASSERT_TRUE(table.eval(id, v, &value, g));
  EXPECT_EQ(value, -3.0);
  EXPECT_NEAR(g[0], -1.0, 1e-12);
}

TEST(UserExpressions, NonFiniteResultsGiveFalse) {
  ExpressionTable table{Constants()};
  const auto inverse = table.compile("1/x", {"x"}, here);
  const auto root = table.compile("sqrt(x)", {"x"}, here);
  const auto logarithm = table.compile("log(x) + y", {"x", "y"}, here);
  const double zero = 0.0, minus = -1.0, nan = std::numeric_limits<double>::quiet_NaN();
  double value = 0, g = 0;
  EXPECT_FALSE(table.eval(inverse, &zero, &value, nullptr));
  EXPECT_FALSE(table.eval(root, &minus, &value, &g));
  EXPECT_FALSE(table.eval(inverse, &nan, &value, &g));
  // finite value, infinite or undefined derivative
  EXPECT_TRUE(table.eval(root, &zero, &value, nullptr));
  EXPECT_EQ(value, 0.0);
  EXPECT_FALSE(table.eval(root, &zero, &value, &g));
  const double v[2] = {-2.0, 1.0};
  double g2[2];
  EXPECT_FALSE(table.eval(logarithm, v, &value, g2));
  // unknown id, no value
  const double one = 1.0;
  EXPECT_FALSE(table.eval(7, &one, &value, &g));
  EXPECT_FALSE(table.eval(-1, &one, &value, &g));
  EXPECT_FALSE(table.eval(inverse, &one, nullptr, &g));
  EXPECT_TRUE(table.eval(inverse, &one, &value, &g));
  EXPECT_NEAR(g, -1.0, 1e-12);
  // a constant expression that is not finite is an error at compile
  const ConfigError e = error_of([&] { table.compile("1/0", {"x"}, here); });
  EXPECT_TRUE(contains(e, "expected a finite number")) << e.what();
}

TEST(UserExpressions, SyntaxErrorsCarryPointerAndPosition) {
  ExpressionTable table(spring_constants());
  const ConfigError e = error_of([&] {
    table.compile("k*theta + (c*theta_dot", {"theta", "theta_dot"}, here);
  });
  EXPECT_EQ(e.file(), "model.json");
  EXPECT_EQ(e.pointer(), "/contributions/3/torque");
  EXPECT_TRUE(contains(e, "cannot evaluate expression 'k*theta + (c*theta_dot'"))
      << e.what();
  EXPECT_TRUE(contains(e, "position")) << e.what();

  const ConfigError assignment =
      error_of([&] { table.compile("theta = 3", {"theta"}, here); });
  EXPECT_TRUE(contains(assignment, "assignment")) << assignment.what();

  const ConfigError two = error_of([&] { table.compile("theta, 2", {"theta"}, here); });
  EXPECT_TRUE(contains(two, "expected one")) << two.what();
}

TEST(UserExpressions, UnknownNamesSuggestVariablesAndConstants) {
  ExpressionTable table(spring_constants());
  const ConfigError variable = error_of([&] {
    table.compile("k*thetta + c*theta_dot", {"theta", "theta_dot"}, here);
  });
  EXPECT_TRUE(contains(variable, "unknown name 'thetta'")) << variable.what();
  EXPECT_TRUE(contains(variable, "did you mean 'theta'")) << variable.what();

  const ConfigError constant = error_of([&] {
    table.compile("kk*theta", {"theta", "theta_dot"}, here);
  });
  EXPECT_TRUE(contains(constant, "unknown name 'kk'")) << constant.what();
  EXPECT_TRUE(contains(constant, "'k'")) << constant.what();
}

TEST(UserExpressions, BadVariableNames) {
  ExpressionTable table(spring_constants());
  const ConfigError twice = error_of([&] {
    table.compile("theta", {"theta", "omega", "theta"}, here);
  });
  EXPECT_TRUE(contains(twice, "variable 'theta' is listed twice")) << twice.what();

  const ConfigError user_constant = error_of([&] { table.compile("k", {"k"}, here); });
  EXPECT_TRUE(
      contains(user_constant, "variable name 'k' is already the name of a constant"))
      << user_constant.what();
  const ConfigError builtin_constant =
      error_of([&] { table.compile("pi", {"pi"}, here); });
  EXPECT_TRUE(contains(builtin_constant, "already the name of a constant"))
      << builtin_constant.what();

  const ConfigError reserved = error_of([&] { table.compile("sin", {"sin"}, here); });
  EXPECT_TRUE(contains(reserved, "variable name 'sin' is reserved")) << reserved.what();

  const ConfigError not_identifier = error_of([&] { table.compile("1", {"2x"}, here); });
  EXPECT_TRUE(contains(not_identifier, "not an identifier")) << not_identifier.what();
  const ConfigError empty = error_of([&] { table.compile("1", {""}, here); });
  EXPECT_TRUE(contains(empty, "not an identifier")) << empty.what();

  EXPECT_EQ(table.size(), 0);  // nothing was added by the failures
}

TEST(UserExpressions, AccessorsAndUnknownIds) {
  ExpressionTable table{Constants()};
  const auto id = table.compile("a+b", {"a", "b"}, here);
  EXPECT_EQ(table.text(id), "a+b");
  EXPECT_EQ(table.var_names(id), (std::vector<std::string>{"a", "b"}));
  EXPECT_THROW((void)table.text(5), ConfigError);
}

TEST(UserExpressions, MovedTableStillEvaluates) {
  ExpressionTable table{Constants()};
  const auto id = table.compile("3*x^2", {"x"}, here);
  ExpressionTable moved = std::move(table);
  const double x = 2.0;
  double value = 0, g = 0;
  ASSERT_TRUE(moved.eval(id, &x, &value, &g));
  EXPECT_EQ(value, 12.0);
  EXPECT_NEAR(g, 12.0, 1e-11);
}

TEST(UserExpressions, EvalDoesNotAllocate) {
  ExpressionTable table(spring_constants());
  const long at_start = g_allocations.load();
  const auto a =
      table.compile("k*theta + c*theta_dot + 0.3*theta^3", {"theta", "theta_dot"}, here);
  const auto b = table.compile("sin(x)*exp(y) + z", {"x", "y", "z"}, here);
  EXPECT_GT(g_allocations.load() - at_start, 0);  // the counter sees muparser's
  const long before = g_allocations.load();
  double value = 0;
  double g[3];
  for (int k = 0; k < 100; ++k) {
    const double v[3] = {sample(k, 0), sample(k, 1), sample(k, 2)};
    table.eval(a, v, &value, g);
    table.eval(b, v, &value, g);
    table.eval(b, v, &value, nullptr);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}
