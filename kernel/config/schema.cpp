#include "alula/config/schema.hpp"

#include <cmath>

#include "alula/config/params.hpp"

namespace alula::config {
namespace {

using json = nlohmann::json;

std::string text_of(const char* p) {
  return p != nullptr ? std::string(p) : std::string();
}

void add_bounds(json& schema, const alula_param_decl& d) {
  if (std::isfinite(d.min))
    schema[d.min_exclusive != 0 ? "exclusiveMinimum" : "minimum"] = d.min;
  if (std::isfinite(d.max))
    schema[d.max_exclusive != 0 ? "exclusiveMaximum" : "maximum"] = d.max;
}

// A number within the bounds, or a string holding an expression of constants.
json real_schema(const alula_param_decl& d) {
  json number = {{"type", "number"}};
  add_bounds(number, d);
  return {
      {"anyOf", json::array({number,
                             {{"type", "string"},
                              {"description", "an expression of named constants"}}})}};
}

void add_length(json& schema, const alula_param_decl& d) {
  if (d.length > 0) {
    schema["minItems"] = d.length;
    schema["maxItems"] = d.length;
  }
}

json param_schema(const alula_param_decl& d) {
  json s;
  switch (d.type) {
    case ALULA_PARAM_REAL:
      s = real_schema(d);
      break;
    case ALULA_PARAM_INTEGER: {
      json integer = {{"type", "integer"}};
      add_bounds(integer, d);
      s = {{"anyOf",
            json::array({integer,
                         {{"type", "string"},
                          {"description", "an expression of named constants"}}})}};
      break;
    }
    case ALULA_PARAM_BOOL:
      s = {{"type", "boolean"}};
      break;
    case ALULA_PARAM_STRING:
    case ALULA_PARAM_NODE:
    case ALULA_PARAM_INSTANCE:
      s = {{"type", "string"}};
      break;
    case ALULA_PARAM_ENUM:
      s = {{"type", "string"}, {"enum", split_choices(d.choices)}};
      break;
    case ALULA_PARAM_REAL_ARRAY:
      s = {{"type", "array"}, {"items", real_schema(d)}};
      add_length(s, d);
      break;
    case ALULA_PARAM_NODE_LIST: {
      json list = {{"type", "array"}, {"items", {{"type", "string"}}}};
      add_length(list, d);
      s = {{"anyOf",
            json::array(
                {list, {{"type", "string"}, {"description", "a node-set name"}}})}};
      break;
    }
    case ALULA_PARAM_DRIVE:
      s = {{"type", json::array({"number", "string"})}};
      break;
    default:  // ALULA_PARAM_JSON and anything unknown: any value
      s = json::object();
      break;
  }
  std::string description = text_of(d.doc);
  const std::string unit = text_of(d.unit);
  if (!unit.empty() && unit != "-") {
    description += (description.empty() ? "[" : " [") + unit + "]";
  }
  if (!description.empty()) s["description"] = description;
  if (d.default_json != nullptr) {
    json value = json::parse(d.default_json, nullptr, false);
    if (!value.is_discarded()) s["default"] = std::move(value);
  }
  return s;
}

}  // namespace

json param_object_schema(const std::string& type_name, const alula_param_decl* decls,
                         alula_index n, const std::vector<std::string>& reserved) {
  json properties = json::object();
  json required = json::array();
  for (const std::string& key : reserved) {
    if (key == "type") {
      properties[key] = {{"const", type_name}};
      required.push_back(key);
    } else if (key == "label") {
      properties[key] = {{"type", "string"}, {"description", "label of the instance"}};
    } else {
      properties[key] = json::object();
    }
  }
  for (alula_index k = 0; decls != nullptr && k < n; ++k) {
    const alula_param_decl& d = decls[k];
    const std::string name = text_of(d.name);
    properties[name] = param_schema(d);
    if (d.required != 0) required.push_back(name);
  }
  return {{"title", type_name},
          {"type", "object"},
          {"properties", std::move(properties)},
          {"required", std::move(required)},
          {"additionalProperties", false}};
}

}  // namespace alula::config
