// Config library: validating parameter objects against plugin declarations.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "alula/config/drives.hpp"
#include "alula/config/error.hpp"
#include "alula/config/params.hpp"

using alula::config::check_declarations;
using alula::config::ConfigError;
using alula::config::Constants;
using alula::config::DriveTable;
using alula::config::ResolvedParams;
using alula::config::Resolver;
using alula::config::validate_params;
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

// type is the ABI field's int32_t, not alula_param_type: a test passes an unknown value
// (99), which the enum cannot hold (UBSan: invalid enum load).
alula_param_decl make(const char* name, int32_t type, int32_t required, const char* unit,
                      const char* doc, const char* default_json = nullptr,
                      double min = -HUGE_VAL, double max = HUGE_VAL,
                      int32_t min_exclusive = 0, int32_t max_exclusive = 0,
                      alula_index length = 0, const char* choices = nullptr) {
  return alula_param_decl{name, type, required,      unit,          doc,    default_json,
                          min,  max,  min_exclusive, max_exclusive, length, choices};
}

// "n<k>" (built without "literal" + std::string: GCC 12 -Wrestrict false positive).
std::string label(int k) {
  std::string out = "n";
  out += std::to_string(k);
  return out;
}

// Nodes n0..n11 (ids 100 + k), node sets "tip" and "root", drives through a DriveTable.
class FakeResolver : public Resolver {
 public:
  explicit FakeResolver(const Constants& constants) : drives(constants) {
    for (int k = 0; k < 12; ++k) nodes[label(k)] = 100 + k;
    sets["tip"] = {110, 111};
    sets["root"] = {100};
  }
  std::optional<alula_index> node(std::string_view label) const override {
    const auto it = nodes.find(std::string(label));
    if (it == nodes.end()) return std::nullopt;
    return it->second;
  }
  std::vector<std::string> node_labels() const override {
    std::vector<std::string> out;
    for (int k = 0; k < 12; ++k) out.push_back(label(k));
    return out;
  }
  std::optional<std::vector<alula_index>> node_set(std::string_view name) const override {
    const auto it = sets.find(std::string(name));
    if (it == sets.end()) return std::nullopt;
    return it->second;
  }
  std::vector<std::string> node_set_names() const override { return {"root", "tip"}; }
  alula_index drive(const json& value, const std::string& pointer) override {
    return drives.add_inline(value, Where{"model.json", pointer});
  }

  std::map<std::string, alula_index> nodes;
  std::map<std::string, std::vector<alula_index>> sets;
  DriveTable drives;
};

class Params : public ::testing::Test {
 protected:
  Params() : resolver(constants()) {
    decls = {
        make("stiffness", ALULA_PARAM_REAL, 1, "N/m", "spring stiffness", nullptr, 0.0,
             HUGE_VAL, 1, 0),
        make("damping", ALULA_PARAM_REAL, 0, "N s/m", "viscous damping", "0", 0.0, 1e6, 0,
             1),
        make("n_modes", ALULA_PARAM_INTEGER, 0, "", "modes kept", "4", 1, 100),
        make("verbose", ALULA_PARAM_BOOL, 0, "-", "print details", "false"),
        make("mode", ALULA_PARAM_ENUM, 0, "-", "law", "\"linear\"", -HUGE_VAL, HUGE_VAL,
             0, 0, 0, "linear|quadratic|cubic"),
        make("offset", ALULA_PARAM_REAL_ARRAY, 0, "m", "offset of the attachment",
             "[0, 0, 0]", -HUGE_VAL, HUGE_VAL, 0, 0, 3),
        make("node", ALULA_PARAM_NODE, 1, "-", "attached node"),
        make("nodes", ALULA_PARAM_NODE_LIST, 0, "-", "other nodes"),
        make("force", ALULA_PARAM_DRIVE, 0, "N", "applied force", "0"),
        make("partner", ALULA_PARAM_INSTANCE, 0, "-", "coupled instance"),
        make("extra", ALULA_PARAM_JSON, 0, "-", "free-form settings", "{\"a\": 1}"),
        make("title", ALULA_PARAM_STRING, 0, "-", "a title", "\"\""),
    };
  }

  static const Constants& constants() {
    static const Constants c = [] {
      Constants k;
      k.define("k0", 1500.0, Where{"model.json", "/constants/k0"});
      return k;
    }();
    return c;
  }

  ResolvedParams run(const json& object) {
    return validate_params(decls.data(), static_cast<alula_index>(decls.size()), object,
                           "model.json", "/elements/3", constants(), resolver);
  }

  ConfigError fail(const json& object) {
    return error_of([&] { run(object); });
  }

  static json minimal() {
    return {{"type", "spring"}, {"stiffness", 10.0}, {"node", "n1"}};
  }
  static json with(const std::string& key, const json& value) {
    json o = minimal();
    o[key] = value;
    return o;
  }

  std::vector<alula_param_decl> decls;
  FakeResolver resolver;
};

}  // namespace

TEST_F(Params, ValidObjectAllTypes) {
  const json object = {{"type", "spring"},
                       {"label", "s1"},
                       {"stiffness", "2*k0"},
                       {"damping", 3.5},
                       {"n_modes", 7},
                       {"verbose", true},
                       {"mode", "cubic"},
                       {"offset", {1.0, "k0/1000", -2}},
                       {"node", "n4"},
                       {"nodes", {"n2", "n3"}},
                       {"force", "100*sin(t)"},
                       {"partner", "wing"},
                       {"extra", {{"x", {1, 2}}}},
                       {"title", "hello"}};
  const ResolvedParams p = run(object);
  const auto& v = p.values();
  ASSERT_EQ(v.size(), decls.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    EXPECT_STREQ(v[k].name, decls[k].name);
    EXPECT_EQ(v[k].type, decls[k].type);
    EXPECT_EQ(v[k].given, 1) << v[k].name;
  }
  EXPECT_DOUBLE_EQ(v[0].real, 3000.0);
  EXPECT_DOUBLE_EQ(v[1].real, 3.5);
  EXPECT_EQ(v[2].integer, 7);
  EXPECT_DOUBLE_EQ(v[2].real, 7.0);
  EXPECT_EQ(v[3].integer, 1);
  EXPECT_EQ(v[4].integer, 2);
  EXPECT_STREQ(v[4].text, "cubic");
  ASSERT_EQ(v[5].count, 3);
  EXPECT_DOUBLE_EQ(v[5].reals[0], 1.0);
  EXPECT_DOUBLE_EQ(v[5].reals[1], 1.5);
  EXPECT_DOUBLE_EQ(v[5].reals[2], -2.0);
  EXPECT_EQ(v[6].integer, 104);
  EXPECT_STREQ(v[6].text, "n4");
  ASSERT_EQ(v[7].count, 2);
  EXPECT_EQ(v[7].ids[0], 102);
  EXPECT_EQ(v[7].ids[1], 103);
  EXPECT_EQ(v[8].integer, 0);  // the first drive of the table
  EXPECT_STREQ(v[8].text, "100*sin(t)");
  EXPECT_EQ(resolver.drives.text(v[8].integer), "100*sin(t)");
  EXPECT_STREQ(v[9].text, "wing");
  EXPECT_EQ(json::parse(v[10].text), json::parse(R"({"x": [1, 2]})"));
  EXPECT_STREQ(v[11].text, "hello");
  EXPECT_EQ(p.find("mode"), &v[4]);
  EXPECT_EQ(p.find("nothing"), nullptr);
}

TEST_F(Params, DefaultsAndAbsentOptionals) {
  const ResolvedParams p = run(minimal());
  const auto& v = p.values();
  EXPECT_EQ(v[0].given, 1);
  EXPECT_EQ(v[1].given, 0);
  EXPECT_DOUBLE_EQ(v[1].real, 0.0);
  EXPECT_EQ(v[2].integer, 4);
  EXPECT_EQ(v[3].integer, 0);
  EXPECT_STREQ(v[4].text, "linear");
  EXPECT_EQ(v[4].integer, 0);
  EXPECT_EQ(v[5].count, 3);
  EXPECT_DOUBLE_EQ(v[5].reals[2], 0.0);
  EXPECT_EQ(v[7].given, 0);  // no default: empty
  EXPECT_EQ(v[7].count, 0);
  EXPECT_EQ(v[7].ids, nullptr);
  EXPECT_EQ(v[8].given, 0);
  double out[3];
  resolver.drives.eval(v[8].integer, 1.0, 1.0, out);  // default drive "0"
  EXPECT_EQ(out[0], 0.0);
  EXPECT_EQ(v[9].given, 0);
  EXPECT_STREQ(v[9].text, "");
  EXPECT_STREQ(v[10].text, "{\"a\":1}");
}

TEST_F(Params, CopyAndMoveKeepPointersIntoOwnStorage) {
  const json object = with("offset", {1, 2, 3});
  ResolvedParams original = run(object);
  ResolvedParams copy = original;
  EXPECT_NE(copy.values()[5].reals, original.values()[5].reals);
  EXPECT_NE(copy.values()[6].text, original.values()[6].text);
  EXPECT_NE(copy.values()[0].name, original.values()[0].name);
  const std::vector<alula_param_value> before = original.values();
  ResolvedParams moved = std::move(original);
  original = ResolvedParams();  // whatever the source held is gone
  EXPECT_STREQ(moved.values()[0].name, "stiffness");
  EXPECT_STREQ(moved.values()[6].text, "n1");
  EXPECT_DOUBLE_EQ(moved.values()[5].reals[2], 3.0);
  EXPECT_STREQ(copy.values()[6].text, "n1");
  EXPECT_DOUBLE_EQ(copy.values()[5].reals[1], 2.0);
  EXPECT_EQ(moved.values()[5].reals, before[5].reals);  // a move keeps the buffers
}

TEST_F(Params, NotAnObject) {
  const ConfigError e = fail(json::array({1}));
  EXPECT_STREQ(
      e.what(),
      "model.json:/elements/3: expected a JSON object of parameters, got an array "
      "of 1 element");
}

TEST_F(Params, UnknownKeyWithSuggestion) {
  const ConfigError e = fail(with("stifness", 3));
  EXPECT_STREQ(
      e.what(),
      "model.json:/elements/3/stifness: unknown parameter 'stifness'; did you mean "
      "'stiffness'?");
}

TEST_F(Params, ReservedKeysSkipped) {
  const json object = {
      {"type", "spring"}, {"label", 7}, {"stiffness", 1}, {"node", "n0"}};
  EXPECT_EQ(run(object).values()[0].real, 1.0);
}

TEST_F(Params, MissingRequired) {
  json object = minimal();
  object.erase("stiffness");
  const ConfigError e = fail(object);
  EXPECT_EQ(e.pointer(), "/elements/3");
  EXPECT_EQ(e.message(),
            "missing required parameter 'stiffness' (a number (N/m): spring stiffness)");
}

TEST_F(Params, Mistyped) {
  const ConfigError real = fail(with("stiffness", true));
  EXPECT_STREQ(
      real.what(),
      "model.json:/elements/3/stiffness: expected a number (N/m) for 'stiffness', "
      "got true");
  const ConfigError boolean = fail(with("verbose", "true"));
  EXPECT_EQ(boolean.pointer(), "/elements/3/verbose");
  EXPECT_EQ(boolean.message(),
            "expected true or false for 'verbose', got a string 'true'");
  const ConfigError one = fail(with("verbose", 1));
  EXPECT_EQ(one.message(), "expected true or false for 'verbose', got the number 1");
  const ConfigError node = fail(with("node", 3));
  EXPECT_EQ(node.message(),
            "expected a node label (a string) for 'node', got the number 3");
  const ConfigError title = fail(with("title", json::object()));
  EXPECT_EQ(title.message(), "expected a string for 'title', got an empty object");
  const ConfigError drive = fail(with("force", nullptr));
  EXPECT_EQ(
      drive.message(),
      "expected a number, a drive name or an expression of t and lambda for 'force', "
      "got null");
}

TEST_F(Params, ExpressionErrorsAtThePointer) {
  const ConfigError e = fail(with("stiffness", "2*kO"));
  EXPECT_EQ(e.pointer(), "/elements/3/stiffness");
  EXPECT_NE(e.message().find("unknown name 'kO'"), std::string::npos);
  EXPECT_NE(e.message().find("did you mean 'k0'?"), std::string::npos) << e.what();
}

TEST_F(Params, OutOfRange) {
  const ConfigError exclusive = fail(with("stiffness", 0));
  EXPECT_STREQ(exclusive.what(),
               "model.json:/elements/3/stiffness: value 0 N/m for 'stiffness' is out of "
               "range: expected > 0 (exclusive)");
  const ConfigError upper = fail(with("damping", 1e6));
  EXPECT_EQ(upper.pointer(), "/elements/3/damping");
  EXPECT_EQ(upper.message(),
            "value 1e+06 N s/m for 'damping' is out of range: expected >= 0 (inclusive) "
            "and < 1e+06 (exclusive)");
  EXPECT_EQ(run(with("damping", 0)).values()[1].real, 0.0);  // inclusive lower bound
  const ConfigError integer = fail(with("n_modes", 101));
  EXPECT_EQ(
      integer.message(),
      "value 101 for 'n_modes' is out of range: expected >= 1 (inclusive) and <= 100 "
      "(inclusive)");
}

TEST_F(Params, EnumChoices) {
  const ConfigError e = fail(with("mode", "quadratik"));
  EXPECT_STREQ(
      e.what(),
      "model.json:/elements/3/mode: unknown choice 'quadratik' for 'mode'; did you "
      "mean 'quadratic'?");
  const ConfigError far = fail(with("mode", "zz"));
  EXPECT_EQ(
      far.message(),
      "unknown choice 'zz' for 'mode'; expected one of 'linear', 'quadratic', 'cubic'");
  const ConfigError type = fail(with("mode", 2));
  EXPECT_EQ(
      type.message(),
      "expected one of 'linear', 'quadratic' or 'cubic' for 'mode', got the number 2");
}

TEST_F(Params, RealArrayLengthAndItems) {
  const ConfigError length = fail(with("offset", {1, 2}));
  EXPECT_STREQ(length.what(),
               "model.json:/elements/3/offset: expected an array of 3 numbers (m) for "
               "'offset', got 2 numbers");
  const ConfigError item = fail(with("offset", {1, true, 2}));
  EXPECT_EQ(item.pointer(), "/elements/3/offset/1");
  EXPECT_EQ(item.message(), "expected a number (m) for item 1 of 'offset', got true");
  const ConfigError type = fail(with("offset", 5));
  EXPECT_EQ(type.message(),
            "expected an array of 3 numbers (m) for 'offset', got the number 5");
}

TEST_F(Params, UnknownNodeWithSuggestion) {
  const ConfigError e = fail(with("node", "n13"));
  EXPECT_STREQ(e.what(),
               "model.json:/elements/3/node: unknown node 'n13' for 'node'; did you mean "
               "'n1', 'n3', 'n10'?");
}

TEST_F(Params, NodeListAndNodeSet) {
  const ResolvedParams p = run(with("nodes", "tip"));
  const auto& v = p.values()[7];
  ASSERT_EQ(v.count, 2);
  EXPECT_EQ(v.ids[0], 110);
  EXPECT_EQ(v.ids[1], 111);
  EXPECT_STREQ(v.text, "tip");

  const ConfigError set = fail(with("nodes", "tipp"));
  EXPECT_EQ(set.pointer(), "/elements/3/nodes");
  EXPECT_EQ(set.message(), "unknown node set 'tipp' for 'nodes'; did you mean 'tip'?");
  const ConfigError single = fail(with("nodes", "n2"));
  EXPECT_NE(single.message().find("'n2' is a node: write [\"n2\"]"), std::string::npos)
      << single.what();
  const ConfigError item = fail(with("nodes", {"n1", "m2"}));
  EXPECT_EQ(item.pointer(), "/elements/3/nodes/1");
  EXPECT_NE(item.message().find("unknown node 'm2' in 'nodes'; did you mean 'n2'"),
            std::string::npos)
      << item.what();
  const ConfigError type = fail(with("nodes", 4));
  EXPECT_EQ(type.message(),
            "expected an array of node labels or a node-set name for 'nodes', got the "
            "number 4");
}

TEST_F(Params, NodeListLength) {
  decls[7].length = 2;
  EXPECT_EQ(run(with("nodes", {"n1", "n2"})).values()[7].count, 2);
  const ConfigError e = fail(with("nodes", "root"));
  EXPECT_EQ(e.pointer(), "/elements/3/nodes");
  EXPECT_EQ(e.message(), "expected 2 nodes for 'nodes', got 1");
}

TEST_F(Params, IntegerMustBeIntegral) {
  const ConfigError e = fail(with("n_modes", 2.5));
  EXPECT_STREQ(e.what(),
               "model.json:/elements/3/n_modes: expected an integer (dimensionless) for "
               "'n_modes', got 2.5");
  EXPECT_EQ(run(with("n_modes", 3.0)).values()[2].integer, 3);
  EXPECT_EQ(run(with("n_modes", "2*3")).values()[2].integer, 6);
  const ConfigError expression = fail(with("n_modes", "k0/7"));
  EXPECT_NE(expression.message().find("expected an integer"), std::string::npos);
  const ConfigError huge = fail(with("n_modes", 18446744073709551615ull));
  EXPECT_NE(huge.message().find("too large for an integer"), std::string::npos);
  const ConfigError type = fail(with("n_modes", {1}));
  EXPECT_EQ(
      type.message(),
      "expected an integer (dimensionless) for 'n_modes', got an array of 1 element");
}

TEST_F(Params, DriveByNameAndNumber) {
  const auto flap =
      resolver.drives.add_named("flap", json("sin(t)"), Where{"m", "/drives"});
  EXPECT_EQ(run(with("force", "flap")).values()[8].integer, flap);
  const ResolvedParams p = run(with("force", 42.0));
  EXPECT_DOUBLE_EQ(p.values()[8].real, 42.0);
  EXPECT_STREQ(p.values()[8].text, "42.0");
  const ConfigError e = fail(with("force", "sin(t"));
  EXPECT_EQ(e.pointer(), "/elements/3/force");
  EXPECT_NE(e.message().find("Missing parenthesis"), std::string::npos) << e.what();
}

TEST_F(Params, MalformedDefaultInDeclaration) {
  decls[1].default_json = "{oops";
  const ConfigError e = fail(minimal());
  EXPECT_EQ(e.pointer(), "/elements/3");
  EXPECT_EQ(
      e.message(),
      "plugin declares a malformed default for parameter 'damping': '{oops' is not JSON");
  decls[1].default_json = "-5";  // parses, but out of range
  const ConfigError range = fail(minimal());
  EXPECT_NE(range.message().find("plugin declares an invalid default '-5' for parameter "
                                 "'damping': value -5 N s/m"),
            std::string::npos)
      << range.what();
}

// ------------------------------------------------------------ check_declarations

TEST_F(Params, DeclarationsOfTheFixtureAreValid) {
  EXPECT_NO_THROW(
      check_declarations(decls.data(), static_cast<alula_index>(decls.size()), "spring"));
}

TEST(CheckDeclarations, Duplicate) {
  const alula_param_decl d[] = {make("k", ALULA_PARAM_REAL, 1, "N/m", "a"),
                                make("k", ALULA_PARAM_REAL, 1, "N/m", "b")};
  const ConfigError e = error_of([&] { check_declarations(d, 2, "spring"); });
  EXPECT_STREQ(e.what(), "type 'spring':/params/1: parameter 'k' is declared twice");
}

TEST(CheckDeclarations, InvalidNames) {
  for (const char* bad : {"Stiff", "1k", "k-x", "", "k x"}) {
    const alula_param_decl d[] = {make(bad, ALULA_PARAM_REAL, 1, "", "")};
    const ConfigError e = error_of([&] { check_declarations(d, 1, "spring"); });
    EXPECT_EQ(e.pointer(), "/params/0");
    EXPECT_NE(e.message().find("is not of the form [a-z][a-z0-9_]*"), std::string::npos)
        << e.what();
  }
  const alula_param_decl null_name[] = {make(nullptr, ALULA_PARAM_REAL, 1, "", "")};
  EXPECT_NE(
      error_of([&] { check_declarations(null_name, 1, "s"); }).message().find("NULL"),
      std::string::npos);
}

TEST(CheckDeclarations, ReservedName) {
  const alula_param_decl d[] = {make("ok", ALULA_PARAM_REAL, 1, "", ""),
                                make("label", ALULA_PARAM_STRING, 1, "", "")};
  const ConfigError e = error_of([&] { check_declarations(d, 2, "spring"); });
  EXPECT_EQ(e.pointer(), "/params/1");
  EXPECT_EQ(e.message(),
            "parameter 'label': name is reserved for the config ('type' or 'label')");
}

TEST(CheckDeclarations, TypeChoicesRangeDefault) {
  const alula_param_decl type[] = {make("k", 99, 1, "", "")};
  EXPECT_EQ(error_of([&] { check_declarations(type, 1, "s"); }).message(),
            "parameter 'k' has unknown type 99");
  const alula_param_decl no_choices[] = {make("m", ALULA_PARAM_ENUM, 1, "-", "")};
  EXPECT_EQ(error_of([&] { check_declarations(no_choices, 1, "s"); }).message(),
            "parameter 'm': enum without choices");
  const alula_param_decl twice[] = {
      make("m", ALULA_PARAM_ENUM, 1, "-", "", nullptr, 0, 0, 0, 0, 0, "a|b|a")};
  EXPECT_EQ(error_of([&] { check_declarations(twice, 1, "s"); }).message(),
            "parameter 'm': choice 'a' is listed twice");
  const alula_param_decl range[] = {
      make("k", ALULA_PARAM_REAL, 1, "", "", nullptr, 2, 1)};
  EXPECT_EQ(error_of([&] { check_declarations(range, 1, "s"); }).message(),
            "parameter 'k': min 2 is greater than max 1");
  const alula_param_decl malformed[] = {make("k", ALULA_PARAM_REAL, 0, "", "", "1..2")};
  EXPECT_EQ(error_of([&] { check_declarations(malformed, 1, "s"); }).message(),
            "parameter 'k': plugin declares a malformed default '1..2'");
  const alula_param_decl wrong[] = {make("k", ALULA_PARAM_BOOL, 0, "", "", "1")};
  EXPECT_EQ(error_of([&] { check_declarations(wrong, 1, "s"); }).message(),
            "parameter 'k': invalid default '1': expected true or false for 'k', got the "
            "number 1");
  const alula_param_decl drive[] = {
      make("f", ALULA_PARAM_DRIVE, 0, "N", "", "\"sin(t\"")};
  EXPECT_NE(error_of([&] { check_declarations(drive, 1, "s"); })
                .message()
                .find("Missing parenthesis"),
            std::string::npos);
  const alula_param_decl flags[] = {make("k", ALULA_PARAM_REAL, 2, "", "")};
  EXPECT_NE(error_of([&] { check_declarations(flags, 1, "s"); }).message().find("0 or 1"),
            std::string::npos);
}
