#include "alula/kernel/schema_document.hpp"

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

bool declares(const alula_type_decl& d, const char* name, int32_t type) {
  for (alula_index k = 0; k < d.n_params; ++k)
    if (d.params[k].name != nullptr && std::string(d.params[k].name) == name &&
        d.params[k].type == type &&
        (type != ALULA_PARAM_NODE_LIST || d.params[k].length == 0 ||
         d.params[k].length == 4))
      return true;
  return false;
}

// The instance-generating keys a type accepts ("elements" fills a node list 'nodes' of
// 4 or any length, "for_each_node" the node parameter for_each_node_parameter() names),
// each exclusive with the parameter it
// fills: a required parameter becomes "one of the two".
void add_generators(json& s, const alula_type_decl& d) {
  struct Generator {
    const char *key, *param, *doc;
    int32_t type;
  };
  const std::string each = for_each_node_parameter(d);
  const Generator generators[] = {
      {"elements", "nodes",
       "mesh name: one instance per quad, 'nodes' = its 4 nodes, labels <label>.<k>",
       ALULA_PARAM_NODE_LIST},
      {"for_each_node", each.empty() ? "node" : each.c_str(),
       "node set name: one instance per node, the node parameter = that node, labels "
       "<label>.<node label>",
       ALULA_PARAM_NODE},
  };
  json all_of = json::array();
  std::vector<std::string> keys;
  for (const auto& g : generators) {
    if (!declares(d, g.param, g.type)) continue;
    keys.emplace_back(g.key);
    s["properties"][g.key] = {{"type", "string"}, {"description", g.doc}};
    json required = json::array();
    bool was_required = false;
    for (const auto& r : s["required"]) {
      if (r == g.param)
        was_required = true;
      else
        required.push_back(r);
    }
    s["required"] = required;
    if (was_required)
      all_of.push_back(
          {{"oneOf", json::array({{{"required", {g.param}}}, {{"required", {g.key}}}})}});
    else
      all_of.push_back({{"not", {{"required", {g.param, g.key}}}}});
  }
  if (keys.size() == 2) all_of.push_back({{"not", {{"required", keys}}}});
  if (!all_of.empty()) s["allOf"] = all_of;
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
