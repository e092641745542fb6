// Config library: command-line overrides "/json/pointer=value".
#include <gtest/gtest.h>

#include <string>

#include "alula/config/error.hpp"
#include "alula/config/overrides.hpp"
#include "alula/config/source.hpp"

using alula::config::apply_override;
using alula::config::apply_overrides;
using alula::config::ConfigError;
using alula::config::parse_text;
using alula::config::Source;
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

Source sample() {
  return parse_text(R"({"solver": {"tol": 1e-6, "method": "newton"},
                        "loads": [{"value": 1}, {"value": 2}], "n": 3})",
                    "model.json");
}

}  // namespace

TEST(Overrides, ReplacesNumberParsedAsJson) {
  Source s = sample();
  apply_override(s, "/solver/tol=1e-9");
  EXPECT_TRUE(s.root["solver"]["tol"].is_number_float());
  EXPECT_DOUBLE_EQ(s.root["solver"]["tol"].get<double>(), 1e-9);
  EXPECT_EQ(s.root["solver"]["method"], "newton");
  ASSERT_EQ(s.overrides.size(), 1u);
  EXPECT_EQ(s.overrides[0], "/solver/tol=1e-9");
}

TEST(Overrides, NonJsonValueIsAString) {
  Source s = sample();
  apply_override(s, "/solver/method=modified newton");
  EXPECT_EQ(s.root["solver"]["method"], "modified newton");
  apply_override(s, "/solver/quoted=\"42\"");
  EXPECT_EQ(s.root["solver"]["quoted"], "42");  // JSON string
  apply_override(s, "/solver/flag=true");
  EXPECT_EQ(s.root["solver"]["flag"], true);
  apply_override(s, "/solver/empty=");
  EXPECT_EQ(s.root["solver"]["empty"], "");
  apply_override(s, "/solver/eq=a=b");  // split at the first '='
  EXPECT_EQ(s.root["solver"]["eq"], "a=b");
}

TEST(Overrides, StructuredValue) {
  Source s = sample();
  apply_override(s, R"(/solver/limits={"iterations": 20, "ratio": [1, 2]})");
  EXPECT_EQ(s.root["solver"]["limits"]["iterations"], 20);
  EXPECT_EQ(s.root["solver"]["limits"]["ratio"], json::array({1, 2}));
}

TEST(Overrides, CreatesNestedMembers) {
  Source s = sample();
  apply_override(s, "/output/vtu/every=10");
  EXPECT_EQ(s.root["output"], json::parse(R"({"vtu": {"every": 10}})"));
}

TEST(Overrides, ArrayIndexAndAppend) {
  Source s = sample();
  apply_override(s, "/loads/1/value=5");
  EXPECT_EQ(s.root["loads"][1]["value"], 5);
  apply_override(s, "/loads/2={\"value\": 7}");  // index == size appends
  apply_override(s, "/loads/-/value=9");         // "-" appends, then creates a member
  ASSERT_EQ(s.root["loads"].size(), 4u);
  EXPECT_EQ(s.root["loads"][2]["value"], 7);
  EXPECT_EQ(s.root["loads"][3], json::parse(R"({"value": 9})"));
  EXPECT_EQ(s.overrides.size(), 3u);
}

TEST(Overrides, EscapedTokens) {
  Source s = sample();
  apply_override(s, "/units/m~1s=1");
  apply_override(s, "/units/a~0b=2");
  EXPECT_EQ(s.root["units"]["m/s"], 1);
  EXPECT_EQ(s.root["units"]["a~b"], 2);
}

TEST(Overrides, IndexPastEndIsAnError) {
  Source s = sample();
  const ConfigError e = error_of([&] { apply_override(s, "/loads/5/value=1"); });
  EXPECT_EQ(e.pointer(), "/loads");
  EXPECT_NE(e.message().find("override '/loads/5/value=1'"), std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("index 5 is past the end of an array of 2"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(s.root["loads"].size(), 2u);  // unchanged
  EXPECT_TRUE(s.overrides.empty());
}

TEST(Overrides, BadPointerSyntax) {
  Source s = sample();
  const ConfigError no_slash = error_of([&] { apply_override(s, "solver/tol=1"); });
  EXPECT_NE(no_slash.message().find("override 'solver/tol=1'"), std::string::npos);
  EXPECT_NE(no_slash.message().find("must start with '/'"), std::string::npos);

  const ConfigError bad_escape = error_of([&] { apply_override(s, "/solver/a~2=1"); });
  EXPECT_EQ(bad_escape.pointer(), "/solver");
  EXPECT_NE(bad_escape.message().find("override '/solver/a~2=1'"), std::string::npos);
  EXPECT_NE(bad_escape.message().find("'~' must be followed by 0"), std::string::npos);

  const ConfigError no_equal = error_of([&] { apply_override(s, "/solver/tol"); });
  EXPECT_NE(no_equal.message().find("found no '='"), std::string::npos);

  const ConfigError empty = error_of([&] { apply_override(s, "=3"); });
  EXPECT_NE(empty.message().find("needs a JSON pointer"), std::string::npos);

  const ConfigError bad_index = error_of([&] { apply_override(s, "/loads/01=3"); });
  EXPECT_EQ(bad_index.pointer(), "/loads");
  EXPECT_NE(bad_index.message().find("expected an array index or '-'"),
            std::string::npos);
  EXPECT_TRUE(s.overrides.empty());
}

TEST(Overrides, CannotDescendIntoScalar) {
  Source s = sample();
  const ConfigError e = error_of([&] { apply_override(s, "/n/x=1"); });
  EXPECT_EQ(e.pointer(), "/n");
  EXPECT_NE(e.message().find("cannot descend into the number 3 with 'x'"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(s.root["n"], 3);
}

TEST(Overrides, ApplyManyInOrder) {
  Source s = sample();
  apply_overrides(s, {"/n=4", "/n=5"});
  EXPECT_EQ(s.root["n"], 5);
  EXPECT_EQ(s.overrides, (std::vector<std::string>{"/n=4", "/n=5"}));
}
