#include "alula/kernel/schema_document.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "alula/config/schema.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/sections.hpp"

using nlohmann::json;

namespace alula::kernel {
namespace {

json spec_schema(const std::string& name, const ParamSpec& spec,
                 const std::vector<std::string>& reserved) {
  const auto& d = spec.decls();
  return config::param_object_schema(name, d.data(), static_cast<alula_index>(d.size()),
                                     reserved);
}

// The declaration of parameter `name` of type `type`, or NULL.
const alula_param_decl* declared(const alula_type_decl& d, const std::string& name,
                                 int32_t type) {
  for (alula_index k = 0; k < d.n_params; ++k)
    if (d.params[k].name != nullptr && std::string(d.params[k].name) == name &&
        d.params[k].type == type)
      return &d.params[k];
  return nullptr;
}

// The instance-generating keys a type accepts ("elements" fills a node list 'nodes' of
// 4 or any length, "for_each_node" the node parameter for_each_node_parameter() names,
// "along" a node list 'nodes' of any length or a fixed length >= 2), each exclusive with
// the parameter it fills and with the other generating keys: a required parameter
// becomes "exactly one of the parameter and the keys that fill it".
void add_generators(json& s, const alula_type_decl& d) {
  struct Generator {
    std::string key, param, doc;
    bool accepted;
  };
  const std::string each = for_each_node_parameter(d);
  const alula_param_decl* nodes = declared(d, "nodes", ALULA_PARAM_NODE_LIST);
  const bool quad_list = nodes != nullptr && (nodes->length == 0 || nodes->length == 4);
  const std::size_t window = nodes != nullptr ? along_window(*nodes) : 0;
  const std::vector<Generator> all = {
      {"elements", "nodes",
       "mesh name: one instance per quad, 'nodes' = its 4 nodes, labels <label>.<k>",
       quad_list},
      {"for_each_node", each.empty() ? "node" : each,
       "node set name: one instance per node, the node parameter = that node, labels "
       "<label>.<node label>",
       !each.empty() && declared(d, each, ALULA_PARAM_NODE) != nullptr},
      {"along", "nodes",
       "node set name: one instance per window of " + std::to_string(window) +
           " consecutive nodes, successive windows sharing their end node, 'nodes' = "
           "the window, labels <label>.<w>",
       window >= 2},
  };
  std::vector<Generator> generators;
  for (const auto& g : all)
    if (g.accepted) generators.push_back(g);
  if (generators.empty()) return;

  json all_of = json::array();
  std::vector<std::string> params;  // each filled parameter once, in order
  for (const auto& g : generators) {
    s["properties"][g.key] = {{"type", "string"}, {"description", g.doc}};
    if (std::find(params.begin(), params.end(), g.param) == params.end())
      params.push_back(g.param);
  }
  for (const auto& param : params) {
    json required = json::array();
    bool was_required = false;
    for (const auto& r : s["required"]) {
      if (r == param)
        was_required = true;
      else
        required.push_back(r);
    }
    s["required"] = required;
    if (was_required) {
      json one_of = json::array({{{"required", {param}}}});
      for (const auto& g : generators)
        if (g.param == param) one_of.push_back({{"required", {g.key}}});
      all_of.push_back({{"oneOf", std::move(one_of)}});
    } else {
      for (const auto& g : generators)
        if (g.param == param) all_of.push_back({{"not", {{"required", {param, g.key}}}}});
    }
  }
  for (std::size_t a = 0; a < generators.size(); ++a)
    for (std::size_t b = a + 1; b < generators.size(); ++b)
      all_of.push_back({{"not", {{"required", {generators[a].key, generators[b].key}}}}});
  s["allOf"] = all_of;
}

// A section schema holding any type of one kind, picked by "type".
json instances_of_kind(const Registry& r, int kind) {
  json one_of = json::array();
  const std::vector<std::string> reserved = {"type", "label", "comment"};
  for (const auto& [name, e] : r.types()) {
    if (e.decl->kind != kind) continue;
    json s =
        config::param_object_schema(name, e.decl->params, e.decl->n_params, reserved);
    s["properties"]["label"] = {{"type", "string"},
                                {"description", "unique instance label"}};
    s["properties"]["comment"] = {{"type", "string"}};
    if (kind != ALULA_KIND_CONSTRAINT)
      s["properties"]["initial_internal"] = {
          {"type", "array"},
          {"items", {{"type", {"number", "string"}}}},
          {"description",
           "values the instance's internal unknowns start from, one per unknown"}};
    s["description"] = e.decl->doc;
    add_generators(s, *e.decl);
    one_of.push_back(s);
  }
  json items = one_of.empty() ? json{{"type", "object"}} : json{{"oneOf", one_of}};
  return {{"type", "array"}, {"items", items}};
}

}  // namespace

json config_schema(const Registry& r) {
  json s;
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["title"] = "Alula config, schema version 1";
  s["type"] = "object";
  s["required"] = {"alula", "analysis"};
  s["additionalProperties"] = false;
  json& p = s["properties"];
  p["alula"] = {{"const", 1}, {"description", "config schema version"}};
  p["title"] = {{"type", "string"}};
  p["plugins"] = {
      {"type", "array"},
      {"items", {{"type", "string"}}},
      {"description", "plugins by name (searched) or path (relative to the config)"}};
  p["constants"] = {
      {"type", "object"},
      {"additionalProperties", {{"type", {"number", "string"}}}},
      {"description", "named numbers; a string is an expression of earlier ones"}};
  p["drives"] = {{"type", "object"},
                 {"additionalProperties", {{"type", {"number", "string"}}}},
                 {"description", "named expressions of t, lambda and the constants"}};
  p["nodes"] = {{"type", "array"}, {"items", spec_schema("", node_section_spec(), {})}};
  p["nodes"]["items"]["properties"].erase("type");
  p["meshes"] = meshes_section_schema();
  {
    const json point = {{"type", "array"},
                        {"items", {{"type", {"number", "string"}}}},
                        {"minItems", 3},
                        {"maxItems", 3}};
    const json mesh = {{"type", "string"}, {"description", "select from this mesh only"}};
    const json forms = json::array(
        {{{"type", "array"},
          {"items", {{"type", "string"}}},
          {"description", "node labels"}},
         {{"type", "object"},
          {"properties",
           {{"mesh", mesh},
            {"where",
             {{"type", "string"},
              {"description", "nodes where this expression of x, y, z is non-zero"}}}}},
          {"required", {"where"}},
          {"additionalProperties", false}},
         {{"type", "object"},
          {"properties", {{"mesh", mesh}, {"nearest", point}}},
          {"required", {"nearest"}},
          {"additionalProperties", false}},
         {{"type", "object"},
          {"properties",
           {{"union",
             {{"type", "array"},
              {"items", {{"type", "string"}}},
              {"minItems", 1},
              {"description", "node sets, duplicates removed, order kept"}}}}},
          {"required", {"union"}},
          {"additionalProperties", false}}});
    p["node_sets"] = {{"type", "object"}, {"additionalProperties", {{"oneOf", forms}}}};
  }
  p["contributions"] = instances_of_kind(r, ALULA_KIND_CONTRIBUTION);
  p["constraints"] = instances_of_kind(r, ALULA_KIND_CONSTRAINT);
  p["aerodynamics"] = instances_of_kind(r, ALULA_KIND_AERO_MODEL);
  p["mappers"] = instances_of_kind(r, ALULA_KIND_MAPPER);
  json analyses = json::array();
  for (const auto& a : analysis_types()) {
    json as = spec_schema(a.name, a.spec, {"type", "comment"});
    as["description"] = a.doc;
    analyses.push_back(as);
  }
  p["analysis"] = {{"oneOf", analyses}};
  json out = spec_schema("", output_section_spec(), {});
  out["properties"].erase("type");
  json probe = spec_schema("", probe_spec(), {});
  probe["properties"].erase("type");
  out["properties"]["probes"] = {{"type", "array"}, {"items", probe}};
  p["output"] = out;
  return s;
}

}  // namespace alula::kernel
