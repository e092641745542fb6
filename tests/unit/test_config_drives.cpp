// Config library: drives, their value and time derivatives.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <string>

#include "alula/config/drives.hpp"
#include "alula/config/error.hpp"

using alula::config::ConfigError;
using alula::config::Constants;
using alula::config::DriveTable;
using alula::config::Where;
using nlohmann::json;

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

constexpr double pi = std::numbers::pi;
const Where here{"model.json", "/elements/2/angle"};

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

// Sample times: a spread over [0, 2.5] that avoids a grid aligned with the drives.
double sample_time(int k) {
  return 0.0123 + 2.5 * k / 97.0 + 1e-3 * std::sin(k);
}

}  // namespace

TEST(Drives, SineAt30HzValueAndDerivatives) {
  DriveTable table{Constants()};
  const auto id = table.add_inline(json("sin(2*pi*30*t)"), here);
  const double w = 2 * pi * 30;
  double worst1 = 0, worst2 = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = sample_time(k);
    double out[3];
    table.eval(id, t, 1.0, out);
    EXPECT_NEAR(out[0], std::sin(w * t), 1e-14);
    worst1 = std::max(worst1, std::abs(out[1] - w * std::cos(w * t)) / w);
    worst2 = std::max(worst2, std::abs(out[2] + w * w * std::sin(w * t)) / (w * w));
  }
  EXPECT_LT(worst1, 1e-9);  // relative to the amplitudes w and w^2
  EXPECT_LT(worst2, 1e-6);
}

TEST(Drives, RaisedCosineValueAndDerivatives) {
  DriveTable table{Constants()};
  const auto id = table.add_named("flap", json("17*deg*(1-cos(2*pi*5*t))"), here);
  const double a = 17 * pi / 180;
  const double w = 2 * pi * 5;
  double worst1 = 0, worst2 = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = sample_time(k);
    double out[3];
    table.eval(id, t, 1.0, out);
    EXPECT_NEAR(out[0], a * (1 - std::cos(w * t)), 1e-14);
    worst1 = std::max(worst1, std::abs(out[1] - a * w * std::sin(w * t)) / (a * w));
    worst2 =
        std::max(worst2, std::abs(out[2] - a * w * w * std::cos(w * t)) / (a * w * w));
  }
  EXPECT_LT(worst1, 1e-9);
  EXPECT_LT(worst2, 1e-6);
}

TEST(Drives, PolynomialInTime) {
  DriveTable table{Constants()};
  const auto id = table.add_inline(json("3*t^3 - 2*t^2 + 0.5*t + 4"), here);
  for (int k = 0; k < 50; ++k) {
    const double t = sample_time(k);
    double out[3];
    table.eval(id, t, 0.0, out);
    EXPECT_NEAR(out[0], 3 * t * t * t - 2 * t * t + 0.5 * t + 4, 1e-12);
    EXPECT_NEAR(out[1], 9 * t * t - 4 * t + 0.5, 1e-9 * (9 * t * t + 4 * t + 0.5));
    EXPECT_NEAR(out[2], 18 * t - 4, 1e-7 * (18 * t + 4));
  }
}

TEST(Drives, ConstantDrivesHaveExactlyZeroDerivatives) {
  Constants constants;
  constants.define("F0", 250.0, here);
  DriveTable table(constants);
  const auto number = table.add_inline(json(12.5), here);
  const auto expression = table.add_inline(json("F0*cos(30*deg)"), here);
  EXPECT_FALSE(table.depends_on_t(number));
  EXPECT_FALSE(table.depends_on_t(expression));
  for (const auto id : {number, expression}) {
    double out[3] = {-1, -1, -1};
    table.eval(id, 0.7, 0.3, out);
    EXPECT_EQ(out[1], 0.0);
    EXPECT_EQ(out[2], 0.0);
  }
  double out[3];
  table.eval(number, 0.0, 0.0, out);
  EXPECT_EQ(out[0], 12.5);
  EXPECT_EQ(table.text(number), "12.5");
  table.eval(expression, 5.0, 1.0, out);
  EXPECT_NEAR(out[0], 250.0 * std::sqrt(3.0) / 2, 1e-12);
}

TEST(Drives, LambdaDependentDrive) {
  DriveTable table{Constants()};
  const auto id = table.add_named("ramp", json("1000*lambda^2"), here);
  EXPECT_FALSE(table.depends_on_t(id));
  EXPECT_TRUE(table.depends_on_lambda(id));
  double out[3];
  table.eval(id, 0.0, 0.5, out);
  EXPECT_DOUBLE_EQ(out[0], 250.0);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], 0.0);
  table.eval(id, 0.0, 1.0, out);
  EXPECT_DOUBLE_EQ(out[0], 1000.0);

  const auto both = table.add_inline(json("lambda*t^2"), here);
  table.eval(both, 2.0, 0.5, out);
  EXPECT_NEAR(out[0], 2.0, 1e-14);
  EXPECT_NEAR(out[1], 2.0, 1e-9);  // d/dt lambda t^2 = 2 lambda t
  EXPECT_NEAR(out[2], 1.0, 1e-6);
}

TEST(Drives, NamesInlineReferencesAndAccessors) {
  DriveTable table{Constants()};
  const auto flap = table.add_named("flap", json("sin(t)"), here);
  EXPECT_EQ(table.add_inline(json("flap"), here), flap);  // a drive name
  const auto other = table.add_inline(json("cos(t)"), here);
  EXPECT_NE(other, flap);
  EXPECT_EQ(table.size(), 2);
  EXPECT_EQ(table.name(flap), "flap");
  EXPECT_EQ(table.name(other), "");
  EXPECT_EQ(table.text(other), "cos(t)");
  EXPECT_EQ(*table.find("flap"), flap);
  EXPECT_FALSE(table.find("nope").has_value());
  EXPECT_EQ(table.names(), std::vector<std::string>{"flap"});
}

TEST(Drives, MovedTableStillEvaluates) {
  DriveTable table{Constants()};
  const auto id = table.add_inline(json("2*t"), here);
  DriveTable moved = std::move(table);
  double out[3];
  moved.eval(id, 3.0, 0.0, out);
  EXPECT_DOUBLE_EQ(out[0], 6.0);
  EXPECT_NEAR(out[1], 2.0, 1e-12);
}

TEST(Drives, EvalDoesNotAllocate) {
  DriveTable table{Constants()};
  const long at_start = g_allocations.load();
  const auto a = table.add_inline(json("17*deg*(1-cos(2*pi*5*t))"), here);
  const auto b = table.add_inline(json("lambda*sin(t)"), here);
  EXPECT_GT(g_allocations.load() - at_start,
            0);  // the counter sees muparser's allocations
  double out[3];
  const long before = g_allocations.load();
  for (int k = 0; k < 100; ++k) {
    table.eval(a, 0.01 * k, 1.0, out);
    table.eval(b, 0.01 * k, 0.5, out);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(Drives, ParseErrorsCarryPointerAndPosition) {
  DriveTable table{Constants()};
  const ConfigError e = error_of([&] { table.add_inline(json("sin(2*pi*t"), here); });
  EXPECT_EQ(e.pointer(), "/elements/2/angle");
  EXPECT_NE(
      e.message().find("cannot evaluate expression 'sin(2*pi*t': Missing parenthesis"),
      std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("position 11"), std::string::npos) << e.what();

  const ConfigError unknown =
      error_of([&] { table.add_inline(json("sin(2*pi*tt)"), here); });
  EXPECT_NE(unknown.message().find("unknown name 'tt'"), std::string::npos);
  EXPECT_NE(unknown.message().find("did you mean 't'"), std::string::npos)
      << unknown.what();

  const ConfigError lam = error_of([&] { table.add_inline(json("lamda*2"), here); });
  EXPECT_NE(lam.message().find("did you mean 'lambda'?"), std::string::npos)
      << lam.what();

  table.add_named("flap", json("sin(t)"), here);
  const ConfigError nested = error_of([&] { table.add_inline(json("2*flap"), here); });
  EXPECT_NE(nested.message().find("not other drives"), std::string::npos)
      << nested.what();

  const ConfigError assign = error_of([&] { table.add_inline(json("t=3"), here); });
  EXPECT_NE(assign.message().find("assignment"), std::string::npos);

  const ConfigError type = error_of([&] { table.add_inline(json::array({1, 2}), here); });
  EXPECT_EQ(
      type.message(),
      "expected a number, a drive name or an expression of t and lambda, got an array "
      "of 2 elements");
}

TEST(Drives, NamedDriveChecks) {
  Constants constants;
  constants.define("A", 1.0, here);
  DriveTable table(constants);
  table.add_named("flap", json("sin(t)"), here);
  EXPECT_NE(error_of([&] { table.add_named("flap", json(1), here); })
                .message()
                .find("already defined"),
            std::string::npos);
  EXPECT_NE(error_of([&] { table.add_named("A", json(1), here); })
                .message()
                .find("name of a constant"),
            std::string::npos);
  EXPECT_NE(error_of([&] { table.add_named("lambda", json(1), here); })
                .message()
                .find("reserved"),
            std::string::npos);
  EXPECT_NE(error_of([&] { table.add_named("a b", json(1), here); })
                .message()
                .find("not an identifier"),
            std::string::npos);
  EXPECT_NE(error_of([&] { table.add_named("g", json(true), here); })
                .message()
                .find("expected a number or an expression of t and lambda"),
            std::string::npos);
}

TEST(Drives, UnknownIdIsAConfigError) {
  DriveTable table{Constants()};
  double out[3];
  const ConfigError e = error_of([&] { table.eval(3, 0.0, 0.0, out); });
  EXPECT_NE(e.message().find("no drive with id 3"), std::string::npos);
}
