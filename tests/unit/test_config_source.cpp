// Config library: ConfigError format, loading files and parsing text.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "alula/config/error.hpp"
#include "alula/config/source.hpp"

using alula::config::ConfigError;
using alula::config::load_file;
using alula::config::parse_text;
using alula::config::Where;

namespace {

// The ConfigError thrown by f; fails the test if none is thrown.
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

}  // namespace

TEST(ConfigError, PointerForm) {
  const ConfigError e("model.json", "/elements/3/stiffness", "expected a number");
  EXPECT_STREQ(e.what(), "model.json:/elements/3/stiffness: expected a number");
  EXPECT_EQ(e.file(), "model.json");
  EXPECT_EQ(e.pointer(), "/elements/3/stiffness");
  EXPECT_EQ(e.message(), "expected a number");
  EXPECT_EQ(e.line(), 0u);
}

TEST(ConfigError, RootPointerShownAsSlash) {
  const ConfigError e("model.json", "", "expected an object");
  EXPECT_STREQ(e.what(), "model.json:/: expected an object");
  EXPECT_EQ(e.pointer(), "");
}

TEST(ConfigError, ParseForm) {
  const ConfigError e("model.json", 4, 17, "syntax error");
  EXPECT_STREQ(e.what(), "model.json:4:17: syntax error");
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.column(), 17u);
}

TEST(ConfigError, WhatIsOneLine) {
  const ConfigError e("a\nb.json", "/x", "first\nsecond\r\tthird");
  EXPECT_STREQ(e.what(), "a b.json:/x: first second  third");
  EXPECT_EQ(e.message(), "first\nsecond\r\tthird");  // the accessor keeps the text
}

TEST(Where, ChildEscapesTokens) {
  const Where root{"f.json", ""};
  EXPECT_EQ(root.child("a/b").child("m~n").child(std::size_t{2}).pointer, "/a~1b/m~0n/2");
  const ConfigError e = error_of([&] { root.child("k").fail("bad"); });
  EXPECT_STREQ(e.what(), "f.json:/k: bad");
}

TEST(ParseText, ValidObject) {
  const auto s = parse_text(R"({"a": 1, "b": [true, "x"]})", "inline.json");
  EXPECT_EQ(s.file, "inline.json");
  EXPECT_EQ(s.root.at("a").get<int>(), 1);
  EXPECT_EQ(s.root.at("b").at(1).get<std::string>(), "x");
  EXPECT_TRUE(s.overrides.empty());
}

TEST(ParseText, MalformedGivesLineAndColumn) {
  // The error is at the 'x' on line 3, column 8.
  const std::string text = "{\n  \"a\": 1,\n  \"b\": x\n}\n";
  const ConfigError e = error_of([&] { parse_text(text, "model.json"); });
  EXPECT_EQ(e.file(), "model.json");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.column(), 8u);
  const std::string what = e.what();
  EXPECT_EQ(what.rfind("model.json:3:8: ", 0), 0u) << what;
  EXPECT_NE(what.find("syntax error"), std::string::npos) << what;
  EXPECT_EQ(what.find("[json.exception"), std::string::npos) << what;
  EXPECT_EQ(what.find("parse error at line"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
}

TEST(ParseText, MissingCommaPosition) {
  const ConfigError e = error_of([] { parse_text("{\"a\": 1 \"b\": 2}", "m.json"); });
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.column(), 11u);  // nlohmann's convention: the last byte of the token "b"
  EXPECT_NE(std::string(e.what()).find("expected '}'"), std::string::npos) << e.what();
}

TEST(ParseText, TruncatedInput) {
  const ConfigError e = error_of([] { parse_text("{\"a\": [1, 2", "m.json"); });
  EXPECT_EQ(e.line(), 1u);
  EXPECT_NE(std::string(e.what()).find("unexpected end of input"), std::string::npos)
      << e.what();
}

TEST(ParseText, EmptyText) {
  const ConfigError e = error_of([] { parse_text("", "empty.json"); });
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.column(), 1u);
  EXPECT_NE(std::string(e.what()).find("empty.json:1:1: "), std::string::npos)
      << e.what();
}

TEST(ParseText, RootMustBeObject) {
  const ConfigError e = error_of([] { parse_text("[1, 2]", "list.json"); });
  EXPECT_EQ(e.pointer(), "");
  EXPECT_STREQ(
      e.what(),
      "list.json:/: expected a JSON object at the root, got an array of 2 elements");
}

TEST(ParseText, DuplicateKeyIsAnError) {
  const ConfigError e = error_of(
      [] { parse_text(R"({"nodes": [{"label": "a", "label": "b"}]})", "d.json"); });
  EXPECT_EQ(e.pointer(), "/nodes/0/label");
  EXPECT_NE(e.message().find("'label' appears twice"), std::string::npos) << e.what();
}

TEST(ParseText, DuplicatePointerCountsArrayElements) {
  const ConfigError e = error_of(
      [] { parse_text(R"({"a": [1, [2, 3], {"x": 1}, {"y": 1, "y": 2}]})", "d.json"); });
  EXPECT_EQ(e.pointer(), "/a/3/y");
}

TEST(ParseText, DeepNestingRefused) {
  const std::string text =
      "{\"a\":" + std::string(1000, '[') + std::string(1000, ']') + "}";
  const ConfigError e = error_of([&] { parse_text(text, "deep.json"); });
  EXPECT_NE(e.message().find("nested deeper than 256"), std::string::npos) << e.what();
  EXPECT_EQ(e.pointer().rfind("/a/0/0/0", 0), 0u);
}

TEST(LoadFile, MissingFileNamesFileAndReason) {
  const std::string path = "/nonexistent-dir/no-such-config.json";
  const ConfigError e = error_of([&] { load_file(path); });
  EXPECT_EQ(e.file(), path);
  const std::string what = e.what();
  EXPECT_EQ(what.rfind(path + ":/: cannot open the file: ", 0), 0u) << what;
  EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
}

TEST(LoadFile, DirectoryIsAnError) {
  const ConfigError e = error_of([] { load_file("/tmp"); });
  EXPECT_NE(std::string(e.what()).find("it is a directory"), std::string::npos)
      << e.what();
}

TEST(LoadFile, ReadsAndReportsPositionsInTheFile) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string good = (dir / "alula_test_config_good.json").string();
  const std::string bad = (dir / "alula_test_config_bad.json").string();
  std::ofstream(good) << "{\"solver\": {\"tol\": 1e-8}}";
  std::ofstream(bad) << "{\n\n  \"solver\": {\"tol\": 1e-8,}\n}";
  const auto s = load_file(good);
  EXPECT_EQ(s.file, good);
  EXPECT_DOUBLE_EQ(s.root.at("solver").at("tol").get<double>(), 1e-8);
  const ConfigError e = error_of([&] { load_file(bad); });
  EXPECT_EQ(e.file(), bad);
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.column(), 26u);  // the '}' after the trailing comma
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

// Issue 19: ill-formed UTF-8 is refused with the line, column and offset of the first
// bad byte, wherever it is (nlohmann quoted the raw bytes, or said "invalid literal").
TEST(ParseText, InvalidUtf8GivesTheFirstBadByte) {
  const ConfigError e =
      error_of([] { parse_text("{\"a\": 1,\n \"t\": \"x\xff\"}", "u.json"); });
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.column(), 9u);  // line 2: ' "t": "x', then the byte
  EXPECT_EQ(e.message(),
            "invalid UTF-8: byte 0xFF at byte offset 17 (a config must be "
            "UTF-8 text)");
  // Overlong '/' (C0 AF), a UTF-16 surrogate (ED A0 80), past U+10FFFF (F4 90 80 80), a
  // lone continuation byte, a truncated sequence: each refused at its first byte.
  for (const std::string bad :
       {"\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\x80", "\xe2\x82"}) {
    const ConfigError b =
        error_of([&] { parse_text("{\"t\": \"" + bad + "\"}", "u.json"); });
    EXPECT_EQ(b.column(), 8u) << b.what();
    EXPECT_NE(b.message().find("invalid UTF-8"), std::string::npos) << b.what();
  }
  // Two-, three- and four-byte characters are fine.
  const auto s = parse_text("{\"t\": \"é – 𝜔\"}", "u.json");
  EXPECT_EQ(s.root["t"], "é – 𝜔");
}

// Issue 19: /dev/zero was read forever. Reading stops at kMaxConfigBytes.
TEST(LoadFile, SizeIsCapped) {
  const ConfigError e = error_of([] { load_file("/dev/zero"); });
  EXPECT_EQ(
      std::string(e.what()),
      "/dev/zero:/: cannot read the file: it is larger than 64 MiB, the limit for a "
      "config file");
  EXPECT_EQ(alula::config::kMaxConfigBytes, std::size_t{64} << 20);
}
