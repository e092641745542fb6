// Instance generation: "elements": <mesh> makes one instance per quad (filling
// "nodes"), "for_each_node": <set> one per node (filling "node"), "along": <set> one per
// window of k consecutive nodes sharing end nodes (filling "nodes"). The other keys are
// validated once, with the generated parameter set to its first value.
#include <array>

#include "alula/config/format.hpp"
#include "alula/config/names.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/error.hpp"
#include "builder_parts.hpp"

using nlohmann::json;

namespace alula::kernel {
namespace detail {
namespace {

// The declaration of parameter `name` of type `type`, or NULL.
const alula_param_decl* declared(const alula_type_decl& d, const char* name,
                                 int32_t type) {
  for (alula_index k = 0; k < d.n_params; ++k)
    if (d.params[k].name != nullptr && std::string_view(d.params[k].name) == name &&
        d.params[k].type == type)
      return &d.params[k];
  return nullptr;
}

std::size_t index_of(const config::ResolvedParams& p, const char* name) {
  const auto& v = p.values();
  for (std::size_t k = 0; k < v.size(); ++k)
    if (std::string_view(v[k].name) == name) return k;
  throw KernelError(std::string("internal: no parameter ") + name);
}

// Instance generation validates the object once, with the generated parameter set to
// its first value, and shares the result: every other key is the same for every
// generated instance, and a 48 x 48 mesh would otherwise validate (and register inline
// drives) 2304 times. Only the generated parameter's value changes per instance.
config::ResolvedParams validate_once(Model& m, const TypeEntry& entry, json first,
                                     const std::string& ptr) {
  ModelResolver resolver(m);
  const alula_type_decl& d = *entry.decl;
  return config::validate_params(d.params, d.n_params, first, m.file, ptr, m.constants,
                                 resolver, instance_reserved_keys());
}

// "elements": "<mesh>": one instance per quad, "nodes" = the quad's 4 nodes (CCW about
// the mesh normal), labels <label>.<k>.
void create_over_elements(Model& m, const TypeEntry& entry, const json& obj,
                          const std::string& ptr, const std::string& section,
                          const std::string& label) {
  const json& e = obj.at("elements");
  const std::string at = ptr + "/elements";
  const std::string type = entry.decl->name;
  if (!e.is_string())
    fail(m.file, at, "expected a mesh name (a string), got " + config::describe(e));
  const std::string& name = e.get_ref<const std::string&>();
  const auto found = m.meshes.find(name);
  if (found == m.meshes.end()) {
    std::vector<std::string> names;
    for (const auto& [n, ignored] : m.meshes) names.push_back(n);
    fail(m.file, at,
         "unknown mesh " + config::quote(name) + "; " +
             config::suggest(name, names, "mesh"));
  }
  const Mesh& mesh = found->second;
  if (mesh.type == "line")
    fail(m.file, at,
         "mesh '" + name + "' is a line: it has no quads; use \"along\": \"" + name +
             ".all\" for one instance per window of consecutive nodes (the type's "
             "'nodes' length)");
  const alula_param_decl* nodes = declared(*entry.decl, "nodes", ALULA_PARAM_NODE_LIST);
  if (nodes == nullptr)
    fail(m.file, at,
         "type '" + type +
             "' has no node-list parameter 'nodes' for \"elements\" to fill with each "
             "element's 4 nodes");
  if (nodes->length > 0 && nodes->length != 4)
    fail(m.file, at,
         "type '" + type + "' takes " + std::to_string(nodes->length) +
             " nodes in 'nodes', but an element of mesh '" + name + "' has 4");
  if (obj.contains("nodes"))
    fail(m.file, ptr + "/nodes",
         "'nodes' is filled from mesh '" + name +
             "' by \"elements\": remove it (or remove \"elements\")");
  if (mesh.quads.empty()) fail(m.file, at, "mesh '" + name + "' has no elements");

  json first = obj;
  json& list = first["nodes"] = json::array();
  for (alula_index local : mesh.quads.front())
    list.push_back(mesh.labels[static_cast<std::size_t>(local)]);
  const config::ResolvedParams params = validate_once(m, entry, std::move(first), ptr);
  std::vector<alula_param_value> values = params.values();
  const std::size_t slot = index_of(params, "nodes");
  for (std::size_t k = 0; k < mesh.quads.size(); ++k) {
    const std::array<alula_index, 4> ids = mesh.quad_node_ids(k);
    values[slot].ids = ids.data();
    values[slot].count = 4;
    create_validated(m, entry, values.data(), static_cast<alula_index>(values.size()),
                     ptr, section, label + "." + std::to_string(k));
  }
}

// The node set a generating key ("for_each_node", "along") names, with its name, or an
// error at <ptr>/<key>: not a string; a mesh or a node named instead of a set (saying
// what to give: if_node for a node); an unknown name (with a suggestion).
std::pair<std::string, const std::vector<alula_index>&> generating_node_set(
    const Model& m, const json& obj, const std::string& key, const std::string& ptr,
    const std::string& if_node) {
  const json& e = obj.at(key);
  const std::string at = ptr + "/" + key;
  if (!e.is_string())
    fail(m.file, at, "expected a node set name (a string), got " + config::describe(e));
  const std::string& name = e.get_ref<const std::string&>();
  const auto found = m.node_sets.find(name);
  if (found != m.node_sets.end()) return {name, found->second};
  if (m.meshes.count(name) != 0)
    fail(m.file, at,
         "unknown node set " + config::quote(name) + "; " + config::quote(name) +
             " is a mesh: give one of its node sets, e.g. \"" + name + ".all\"");
  if (m.node_ids.count(name) != 0)
    fail(m.file, at,
         "unknown node set " + config::quote(name) + "; " + config::quote(name) +
             " is a node: " + if_node);
  std::vector<std::string> names;
  for (const auto& [n, ignored] : m.node_sets) names.push_back(n);
  fail(m.file, at,
       "unknown node set " + config::quote(name) + "; " +
           config::suggest(name, names, "node set"));
}

// "for_each_node": "<node set>": one instance per node of the set, "node" (or the only
// required node parameter) = that node,
// labels <label>.<node label>.
void create_for_each_node(Model& m, const TypeEntry& entry, const json& obj,
                          const std::string& ptr, const std::string& section,
                          const std::string& label) {
  const std::string at = ptr + "/for_each_node";
  const std::string type = entry.decl->name;
  const auto& [name, set] = generating_node_set(m, obj, "for_each_node", ptr,
                                                "give it as \"node\" for one instance");
  const std::string key = for_each_node_parameter(*entry.decl);
  if (key.empty())
    fail(m.file, at,
         "type '" + type +
             "' has neither a node parameter 'node' nor exactly one required node "
             "parameter for \"for_each_node\" to fill with each node of the set");
  if (obj.contains(key))
    fail(m.file, ptr + "/" + key,
         "'" + key + "' is filled from node set '" + name +
             "' by \"for_each_node\": remove it (or remove \"for_each_node\")");
  if (set.empty())
    fail(m.file, at, "node set '" + name + "' is empty: no instance would be made");

  json first = obj;
  first[key] = m.nodes[static_cast<std::size_t>(set.front())].label;
  const config::ResolvedParams params = validate_once(m, entry, std::move(first), ptr);
  std::vector<alula_param_value> values = params.values();
  const std::size_t slot = index_of(params, key.c_str());
  for (alula_index id : set) {
    const std::string& node_label = m.nodes[static_cast<std::size_t>(id)].label;
    values[slot].integer = id;
    values[slot].text = node_label.c_str();
    create_validated(m, entry, values.data(), static_cast<alula_index>(values.size()),
                     ptr, section, label + "." + node_label);
  }
}

// "along": "<node set>": one instance per window of k consecutive nodes of the set,
// successive windows sharing their end node, "nodes" = the window, labels <label>.<w>.
void create_along(Model& m, const TypeEntry& entry, const json& obj,
                  const std::string& ptr, const std::string& section,
                  const std::string& label) {
  const std::string at = ptr + "/along";
  const std::string type = entry.decl->name;
  const auto& [name, set] = generating_node_set(
      m, obj, "along", ptr, "\"along\" takes a node set of at least 2 nodes");
  const alula_param_decl* nodes = declared(*entry.decl, "nodes", ALULA_PARAM_NODE_LIST);
  if (nodes == nullptr)
    fail(m.file, at,
         "type '" + type +
             "' has no node-list parameter 'nodes' for \"along\" to fill with each "
             "window of consecutive nodes");
  const std::size_t k = along_window(*nodes);
  if (k == 0)
    fail(m.file, at,
         "type '" + type +
             "' takes 1 node in 'nodes': \"along\" needs windows of at least 2 nodes "
             "(use \"for_each_node\" for one instance per node)");
  if (obj.contains("nodes"))
    fail(m.file, ptr + "/nodes",
         "'nodes' is filled from node set '" + name +
             "' by \"along\": remove it (or remove \"along\")");
  const std::size_t size = set.size();
  if (size < k || (size - 1) % (k - 1) != 0) {
    // The admissible sizes 1 + w (k - 1), w >= 1, nearest below and above.
    const std::size_t step = k - 1;
    const std::size_t above = size < k ? k : 1 + ((size - 1) / step + 1) * step;
    std::string nearest = std::to_string(above);
    if (size > k)
      nearest = std::to_string(1 + (size - 1) / step * step) + " or " + nearest;
    fail(m.file, at,
         "node set '" + name + "' has " + std::to_string(size) + " node" +
             (size == 1 ? "" : "s") + ", but windows of " + std::to_string(k) +
             " nodes (type '" + type + "') sharing their end nodes need 1 + w * " +
             std::to_string(step) + " nodes for w >= 1 windows (" + std::to_string(k) +
             ", " + std::to_string(k + step) + ", " + std::to_string(k + 2 * step) +
             ", ...; nearest: " + nearest + ")");
  }

  json first = obj;
  json& list = first["nodes"] = json::array();
  for (std::size_t i = 0; i < k; ++i)
    list.push_back(m.nodes[static_cast<std::size_t>(set[i])].label);
  const config::ResolvedParams params = validate_once(m, entry, std::move(first), ptr);
  std::vector<alula_param_value> values = params.values();
  const std::size_t slot = index_of(params, "nodes");
  const std::size_t windows = (size - 1) / (k - 1);
  for (std::size_t w = 0; w < windows; ++w) {
    values[slot].ids = set.data() + w * (k - 1);
    values[slot].count = static_cast<alula_index>(k);
    create_validated(m, entry, values.data(), static_cast<alula_index>(values.size()),
                     ptr, section, label + "." + std::to_string(w));
  }
}

}  // namespace

bool generate_instances(Model& m, const TypeEntry& entry, const json& obj,
                        const std::string& ptr, const std::string& section,
                        const std::string& label) {
  // contains(), not member_or_null: "elements": null is a bad mesh name, not absence.
  std::vector<std::string> generating;
  for (const char* key : {"elements", "for_each_node", "along"})
    if (obj.contains(key)) generating.emplace_back(key);
  if (generating.size() > 1)
    fail(m.file, ptr,
         "give at most one of \"elements\", \"for_each_node\" and \"along\" (got \"" +
             generating[0] + "\" and \"" + generating[1] + "\")");
  if (generating.empty()) return false;
  if (generating[0] == "elements")
    create_over_elements(m, entry, obj, ptr, section, label);
  else if (generating[0] == "for_each_node")
    create_for_each_node(m, entry, obj, ptr, section, label);
  else
    create_along(m, entry, obj, ptr, section, label);
  return true;
}

}  // namespace detail

std::size_t along_window(const alula_param_decl& nodes) {
  if (nodes.length == 0) return 2;
  return nodes.length >= 2 ? static_cast<std::size_t>(nodes.length) : 0;
}

std::string for_each_node_parameter(const alula_type_decl& d) {
  std::string key;
  int required = 0;
  for (alula_index k = 0; k < d.n_params; ++k) {
    const alula_param_decl& p = d.params[k];
    if (p.type != ALULA_PARAM_NODE) continue;
    if (std::string(p.name) == "node") return "node";
    if (p.required != 0) {
      key = p.name;
      ++required;
    }
  }
  return required == 1 ? key : std::string();
}

}  // namespace alula::kernel
