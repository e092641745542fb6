// Config library: names and suggestions, named constants and constant expressions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "alula/config/error.hpp"
#include "alula/config/expressions.hpp"
#include "alula/config/names.hpp"

using alula::config::closest_names;
using alula::config::ConfigError;
using alula::config::Constants;
using alula::config::did_you_mean;
using alula::config::edit_distance;
using alula::config::suggest;
using alula::config::Where;
using nlohmann::json;

namespace {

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

const Where here{"model.json", "/elements/0/thickness"};

}  // namespace

TEST(Names, EditDistance) {
  EXPECT_EQ(edit_distance("stiffness", "stiffness"), 0u);
  EXPECT_EQ(edit_distance("stifness", "stiffness"), 1u);
  EXPECT_EQ(edit_distance("stiffnses", "stiffness"), 1u);  // transposition
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
}

TEST(Names, ClosestNamesNearestFirst) {
  const std::vector<std::string> names = {"damping", "stiffness", "stiff_axial", "mass"};
  EXPECT_EQ(closest_names("stifness", names), (std::vector<std::string>{"stiffness"}));
  EXPECT_EQ(closest_names("mas", names), (std::vector<std::string>{"mass"}));
  EXPECT_TRUE(closest_names("xyz", names).empty());
  const std::vector<std::string> nodes = {"n1", "n2", "n3", "n4", "n10"};
  EXPECT_EQ(closest_names("n5", nodes, 2), (std::vector<std::string>{"n1", "n2"}));
}

TEST(Names, Formatting) {
  EXPECT_EQ(did_you_mean({"a", "b"}), "did you mean 'a', 'b'?");
  EXPECT_EQ(did_you_mean({}), "");
  EXPECT_EQ(suggest("stifness", {"mass", "stiffness"}), "did you mean 'stiffness'?");
  EXPECT_EQ(suggest("zzz", {"mass", "stiffness"}), "expected one of 'mass', 'stiffness'");
  EXPECT_EQ(suggest("zzz", {}, "node"), "no node is defined");
  const std::vector<std::string> many = {"a1", "a2", "a3", "a4", "a5",
                                         "a6", "a7", "a8", "a9", "b0"};
  EXPECT_EQ(suggest("zzzzzzz", many),
            "expected one of 'a1', 'a2', 'a3', 'a4', 'a5', 'a6', 'a7', 'a8' and 2 more");
}

TEST(Constants, BuiltIns) {
  const Constants c;
  EXPECT_DOUBLE_EQ(*c.find("pi"), std::numbers::pi);
  EXPECT_DOUBLE_EQ(*c.find("deg"), std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(*c.find("e"), std::numbers::e);
  EXPECT_DOUBLE_EQ(c.evaluate("90*deg", here), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(c.evaluate("sin(pi/6)", here), 0.5);
  EXPECT_FALSE(c.find("E").has_value());
}

TEST(Constants, Expressions) {
  Constants c;
  c.define("E", 70e9, here);
  c.define("h", 0.002, here);
  c.define("nu", 0.3, here);
  EXPECT_DOUBLE_EQ(c.evaluate("E*h^3/12", here), 70e9 * 0.002 * 0.002 * 0.002 / 12);
  EXPECT_DOUBLE_EQ(c.evaluate("E*h^3/(12*(1-nu^2))", here),
                   70e9 * 8e-9 / (12 * (1 - 0.09)));
  EXPECT_DOUBLE_EQ(c.number(json(2.5), here), 2.5);
  EXPECT_DOUBLE_EQ(c.number(json(4), here), 4.0);
  EXPECT_DOUBLE_EQ(c.number(json("2*h"), here), 0.004);
  EXPECT_DOUBLE_EQ(c.number(json("1e3"), here), 1000.0);
}

TEST(Constants, UnknownNameListsClosest) {
  Constants c;
  c.define("E", 70e9, here);
  c.define("h", 0.002, here);
  c.define("thickness", 0.01, here);
  const ConfigError e = error_of([&] { c.evaluate("E*thicknes^3", here); });
  EXPECT_EQ(e.pointer(), "/elements/0/thickness");
  EXPECT_STREQ(e.what(),
               "model.json:/elements/0/thickness: unknown name 'thicknes' in expression "
               "'E*thicknes^3'; did you mean 'thickness'?");
  const ConfigError far = error_of([&] { c.evaluate("2*qqqqqq", here); });
  EXPECT_NE(far.message().find("unknown name 'qqqqqq'"), std::string::npos);
  EXPECT_NE(far.message().find("expected one of 'E', 'deg', 'e', 'h', 'pi', 'thickness'"),
            std::string::npos)
      << far.what();
}

TEST(Constants, SyntaxErrorsGiveMuparserMessage) {
  const Constants c;
  const ConfigError e = error_of([&] { c.evaluate("2*(3", here); });
  EXPECT_NE(e.message().find("cannot evaluate expression '2*(3': Missing parenthesis"),
            std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("position"), std::string::npos);
  const ConfigError empty = error_of([&] { c.evaluate("", here); });
  EXPECT_NE(empty.message().find("Expression is empty"), std::string::npos)
      << empty.what();
  const ConfigError commas = error_of([&] { c.evaluate("1,2", here); });
  EXPECT_NE(commas.message().find("gives 2 values"), std::string::npos) << commas.what();
  const ConfigError assign = error_of([&] { c.evaluate("pi=3", here); });
  EXPECT_NE(assign.message().find("assignment"), std::string::npos) << assign.what();
  EXPECT_DOUBLE_EQ(c.evaluate("pi==pi", here), 1.0);  // comparison is fine
  const ConfigError inf = error_of([&] { c.evaluate("1/0", here); });
  EXPECT_NE(inf.message().find("evaluates to inf; expected a finite number"),
            std::string::npos)
      << inf.what();
}

TEST(Constants, NumberRejectsOtherTypes) {
  const Constants c;
  const ConfigError e = error_of([&] { c.number(json(true), here); });
  EXPECT_EQ(e.message(), "expected a number or an expression of constants, got true");
  const ConfigError a = error_of([&] { c.number(json::array({1}), here); });
  EXPECT_EQ(a.message(),
            "expected a number or an expression of constants, got an array of 1 element");
}

TEST(Constants, DefineChecksNames) {
  Constants c;
  EXPECT_NE(
      error_of([&] { c.define("2x", 1, here); }).message().find("is not an identifier"),
      std::string::npos);
  EXPECT_NE(error_of([&] { c.define("t", 1, here); }).message().find("reserved"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.define("sin", 1, here); }).message().find("reserved"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.define("pi", 3, here); }).message().find("already defined"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.define("big", HUGE_VAL, here); }).message().find("finite"),
            std::string::npos);
}

TEST(Constants, DefineAllResolvesDependenciesInAnyOrder) {
  Constants c;
  // nlohmann sorts keys: "D" is visited before "E" and "h", which it uses.
  const json object = json::parse(R"j({"D": "E*h^3/(12*(1-nu^2))", "E": 70e9, "h": "2*t0",
                                       "nu": 0.3, "t0": 0.001})j");
  c.define_all(object, Where{"model.json", "/constants"});
  EXPECT_DOUBLE_EQ(*c.find("h"), 0.002);
  EXPECT_DOUBLE_EQ(*c.find("D"), 70e9 * 8e-9 / (12 * (1 - 0.09)));
}

TEST(Constants, DefineAllCycleAndUnknown) {
  Constants c;
  const Where at{"model.json", "/constants"};
  const ConfigError cycle =
      error_of([&] { c.define_all(json::parse(R"({"a": "b+1", "b": "2*a"})"), at); });
  EXPECT_EQ(cycle.pointer(), "/constants/a");
  EXPECT_NE(cycle.message().find("cycle"), std::string::npos) << cycle.what();
  Constants d;
  const ConfigError unknown = error_of(
      [&] { d.define_all(json::parse(R"({"a": "lenght*2", "length": 3})"), at); });
  EXPECT_EQ(unknown.pointer(), "/constants/a");
  EXPECT_NE(unknown.message().find("unknown name 'lenght'"), std::string::npos);
  EXPECT_NE(unknown.message().find("did you mean 'length'?"), std::string::npos)
      << unknown.what();
  const ConfigError type =
      error_of([&] { d.define_all(json::parse(R"({"z": [1]})"), at); });
  EXPECT_EQ(type.pointer(), "/constants/z");
  EXPECT_NE(type.message().find("expected a number or an expression"), std::string::npos);
}

TEST(Constants, CopyIsIndependent) {
  Constants a;
  a.define("k", 2.0, here);
  EXPECT_DOUBLE_EQ(a.evaluate("k*3", here), 6.0);  // builds a's cached parser
  Constants b = a;
  b.define("m", 5.0, here);
  EXPECT_DOUBLE_EQ(b.evaluate("k*m", here), 10.0);
  EXPECT_FALSE(a.contains("m"));
  EXPECT_NE(error_of([&] { a.evaluate("k*m", here); }).message().find("unknown name 'm'"),
            std::string::npos);
}
