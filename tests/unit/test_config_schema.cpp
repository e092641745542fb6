// Config library: JSON Schema of a parameter object.
#include <gtest/gtest.h>

#include <cmath>

#include "alula/config/params.hpp"
#include "alula/config/schema.hpp"

using alula::config::default_reserved_keys;
using alula::config::param_object_schema;
using nlohmann::json;

namespace {

alula_param_decl make(const char* name, alula_param_type type, int32_t required,
                      const char* unit, const char* doc,
                      const char* default_json = nullptr, double min = -HUGE_VAL,
                      double max = HUGE_VAL, int32_t min_exclusive = 0,
                      int32_t max_exclusive = 0, alula_index length = 0,
                      const char* choices = nullptr) {
  return alula_param_decl{name, type, required,      unit,          doc,    default_json,
                          min,  max,  min_exclusive, max_exclusive, length, choices};
}

const alula_param_decl decls[] = {
    make("stiffness", ALULA_PARAM_REAL, 1, "N/m", "spring stiffness", nullptr, 0, 1e9, 1,
         0),
    make("n", ALULA_PARAM_INTEGER, 0, "", "count", "4", 1, 10, 0, 1),
    make("mode", ALULA_PARAM_ENUM, 0, "-", "law", "\"linear\"", -HUGE_VAL, HUGE_VAL, 0, 0,
         0, "linear|cubic"),
    make("offset", ALULA_PARAM_REAL_ARRAY, 0, "m", "offset", "[0,0,0]", -1, HUGE_VAL, 0,
         0, 3),
    make("nodes", ALULA_PARAM_NODE_LIST, 1, "-", "attached nodes", nullptr, -HUGE_VAL,
         HUGE_VAL, 0, 0, 2),
    make("force", ALULA_PARAM_DRIVE, 0, "N", "force", "0"),
    make("on", ALULA_PARAM_BOOL, 0, "-", "switch", "true"),
    make("extra", ALULA_PARAM_JSON, 0, "-", "anything"),
    make("broken", ALULA_PARAM_STRING, 0, "-", "", "{bad"),
};

}  // namespace

TEST(Schema, ObjectLevelKeys) {
  const json s = param_object_schema("spring", decls, 9, default_reserved_keys());
  EXPECT_EQ(s["title"], "spring");
  EXPECT_EQ(s["type"], "object");
  EXPECT_EQ(s["additionalProperties"], false);
  EXPECT_EQ(s["properties"]["type"], json::parse(R"({"const": "spring"})"));
  EXPECT_EQ(s["properties"]["label"]["type"], "string");
  EXPECT_EQ(s["required"], json::parse(R"(["type", "stiffness", "nodes"])"));
  EXPECT_EQ(s["properties"].size(), 11u);  // type, label and 9 parameters
}

TEST(Schema, RealWithExclusiveBoundAndUnit) {
  const json p =
      param_object_schema("spring", decls, 9, default_reserved_keys())["properties"];
  const json& k = p["stiffness"];
  EXPECT_EQ(k["description"], "spring stiffness [N/m]");
  EXPECT_FALSE(k.contains("default"));
  ASSERT_EQ(k["anyOf"].size(), 2u);
  EXPECT_EQ(k["anyOf"][0]["type"], "number");
  EXPECT_EQ(k["anyOf"][0]["exclusiveMinimum"], 0.0);
  EXPECT_EQ(k["anyOf"][0]["maximum"], 1e9);
  EXPECT_FALSE(k["anyOf"][0].contains("minimum"));
  EXPECT_EQ(k["anyOf"][1]["type"], "string");
}

TEST(Schema, OtherTypes) {
  const json p =
      param_object_schema("spring", decls, 9, default_reserved_keys())["properties"];
  EXPECT_EQ(p["n"]["anyOf"][0], json::parse(R"({"type": "integer", "minimum": 1.0,
                                                 "exclusiveMaximum": 10.0})"));
  EXPECT_EQ(p["n"]["default"], 4);
  EXPECT_EQ(p["n"]["description"], "count");  // dimensionless: no unit
  EXPECT_EQ(p["mode"]["type"], "string");
  EXPECT_EQ(p["mode"]["enum"], json::parse(R"(["linear", "cubic"])"));
  EXPECT_EQ(p["mode"]["default"], "linear");
  EXPECT_EQ(p["offset"]["type"], "array");
  EXPECT_EQ(p["offset"]["minItems"], 3);
  EXPECT_EQ(p["offset"]["maxItems"], 3);
  EXPECT_EQ(p["offset"]["items"]["anyOf"][0]["minimum"], -1.0);
  EXPECT_EQ(p["offset"]["default"], json::parse("[0,0,0]"));
  EXPECT_EQ(p["offset"]["description"], "offset [m]");
  EXPECT_EQ(p["nodes"]["anyOf"][0]["type"], "array");
  EXPECT_EQ(p["nodes"]["anyOf"][0]["minItems"], 2);
  EXPECT_EQ(p["nodes"]["anyOf"][0]["items"]["type"], "string");
  EXPECT_EQ(p["nodes"]["anyOf"][1]["type"], "string");
  EXPECT_EQ(p["force"]["type"], json::parse(R"(["number", "string"])"));
  EXPECT_EQ(p["force"]["default"], 0);
  EXPECT_EQ(p["on"]["type"], "boolean");
  EXPECT_EQ(p["on"]["default"], true);
  EXPECT_EQ(p["extra"], json::parse(R"({"description": "anything"})"));
  EXPECT_EQ(p["broken"],
            json::parse(R"({"type": "string"})"));  // malformed default left out
}
