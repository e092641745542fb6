#include "alula/kernel/schema_document.hpp"

#include "alula/config/schema.hpp"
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

// A section schema holding any type of one kind, picked by "type".
json instances_of_kind(const Registry& r, int kind) {
  json one_of = json::array();
  for (const auto& [name, e] : r.types()) {
    if (e.decl->kind != kind) continue;
    json s = config::param_object_schema(name, e.decl->params, e.decl->n_params,
                                         instance_reserved_keys());
    s["properties"]["label"] = {{"type", "string"},
                                {"description", "unique instance label"}};
    s["properties"]["comment"] = {{"type", "string"}};
    s["description"] = e.decl->doc;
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
  p["node_sets"] = {
      {"type", "object"},
      {"additionalProperties", {{"type", "array"}, {"items", {{"type", "string"}}}}}};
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
