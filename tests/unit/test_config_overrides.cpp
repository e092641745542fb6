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

// Issue 19: a value nested 60000 deep overflowed the stack in the summary's dump. The
// file limit (256 levels in all) holds for overrides: /title is one level (the root),
// so 255 levels of value fit and 256 do not.
TEST(Overrides, NestingLimitOfFilesHolds) {
  Source s = sample();
  const auto nested = [](std::size_t n) {
    return std::string(n, '[') + std::string(n, ']');
  };
  apply_override(s, "/title=" + nested(255));
  EXPECT_TRUE(s.root["title"].is_array());
  const ConfigError e = error_of([&] { apply_override(s, "/title=" + nested(256)); });
  EXPECT_EQ(e.pointer(), "/title");
  EXPECT_EQ(e.message().rfind("override '/title=[[[", 0), 0u) << e.what();
  EXPECT_NE(e.message().find("nested deeper than 256 levels, the limit of config files "
                             "(the pointer's path counts for 1 level)"),
            std::string::npos)
      << e.what();
  const ConfigError huge =
      error_of([&] { apply_override(s, "/title=" + nested(60000)); });
  EXPECT_NE(huge.message().find("nested deeper than 256"), std::string::npos);
  // The message quotes at most 80 bytes of the override, not 120000.
  EXPECT_LT(std::string(huge.what()).size(), 400u);
  EXPECT_EQ(s.root["title"].size(), 1u);  // a refused override changes nothing
}

TEST(Overrides, DeepPointerCountsItsLevels) {
  Source s = sample();
  std::string pointer;
  for (int k = 0; k < 256; ++k) pointer += "/a";
  apply_override(s, pointer + "=1");  // 256 containers: the root and 255 objects
  const ConfigError e = error_of([&] { apply_override(s, pointer + "/a=1"); });
  EXPECT_NE(e.message().find("(the pointer's path counts for 257 levels)"),
            std::string::npos)
      << e.what();
}

// Issue 19: a broken JSON value fell back to a string and met "expected an object, got
// a string" later. A value that starts like JSON is JSON or an error.
TEST(Overrides, BrokenJsonValueIsAParseError) {
  Source s = sample();
  const ConfigError e =
      error_of([&] { apply_override(s, R"(/solver={"method": newton})"); });
  EXPECT_EQ(e.pointer(), "/solver");
  EXPECT_NE(e.message().find("the value is not valid JSON (at byte 13 of the value): "
                             "syntax error while parsing value - invalid literal"),
            std::string::npos)
      << e.what();
  for (const char* bad : {"/x=[1, 2", "/x=\"open", "/x=  {"}) {
    const ConfigError b = error_of([&] { apply_override(s, bad); });
    EXPECT_NE(b.message().find("not valid JSON"), std::string::npos) << b.what();
  }
  EXPECT_EQ(s.root["solver"]["method"], "newton");
  // Plain text is still a string.
  apply_override(s, "/analysis/type=check");
  EXPECT_EQ(s.root["analysis"]["type"], "check");
  apply_override(s, "/x=1 2");
  EXPECT_EQ(s.root["x"], "1 2");
}

// Issue 19: an invalid byte reached nlohmann's dump (type_error.316, no location).
TEST(Overrides, InvalidUtf8IsRefusedWithItsOffset) {
  Source s = sample();
  const ConfigError e = error_of([&] {
    apply_override(s,
                   "/solver/method=ab\xff"
                   "c");
  });
  EXPECT_EQ(e.message(),
            "override '/solver/method=ab?c': invalid UTF-8: byte 0xFF at byte offset 17 "
            "of the override (values must be UTF-8 text)");
  const ConfigError key = error_of([&] { apply_override(s, "/\xc3(=1"); });
  EXPECT_NE(key.message().find("byte 0xC3 at byte offset 1"), std::string::npos)
      << key.what();
  apply_override(s, "/solver/method=Newton–Raphson");  // an en dash: valid UTF-8
  EXPECT_EQ(s.root["solver"]["method"], "Newton–Raphson");
}
