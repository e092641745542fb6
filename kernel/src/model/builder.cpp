#include "alula/kernel/builder.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <set>

#include "alula/config/error.hpp"
#include "alula/config/format.hpp"
#include "alula/config/names.hpp"
#include "alula/config/params.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/log.hpp"
#include "alula/rotation.hpp"
#include "readers.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace alula::kernel {
namespace {

const char* const kSections[] = {
    "alula",        "title",   "plugins",   "constants",     "drives",
    "nodes",        "meshes",  "node_sets", "contributions", "constraints",
    "aerodynamics", "mappers", "analysis",  "output"};

struct InstanceSection {
  const char* name;
  int kind;
};
const InstanceSection kInstanceSections[] = {
    {"contributions", ALULA_KIND_CONTRIBUTION},
    {"constraints", ALULA_KIND_CONSTRAINT},
    {"aerodynamics", ALULA_KIND_AERO_MODEL},
    {"mappers", ALULA_KIND_MAPPER},
};

[[noreturn]] void fail(const std::string& file, const std::string& ptr,
                       const std::string& m) {
  throw config::ConfigError(file, ptr, m);
}

// Node labels, node sets and drives as the parameter validator sees them.
class ModelResolver : public config::Resolver {
 public:
  explicit ModelResolver(Model& m) : m_(m) {}
  std::optional<alula_index> node(std::string_view label) const override {
    auto it = m_.node_ids.find(std::string(label));
    if (it == m_.node_ids.end()) return std::nullopt;
    return it->second;
  }
  std::vector<std::string> node_labels() const override {
    std::vector<std::string> l;
    l.reserve(m_.nodes.size());
    for (const auto& n : m_.nodes) l.push_back(n.label);
    return l;
  }
  std::optional<std::vector<alula_index>> node_set(std::string_view name) const override {
    auto it = m_.node_sets.find(std::string(name));
    if (it == m_.node_sets.end()) return std::nullopt;
    return it->second;
  }
  std::vector<std::string> node_set_names() const override {
    std::vector<std::string> names;
    names.reserve(m_.node_sets.size());
    for (const auto& [name, ids] : m_.node_sets) names.push_back(name);
    return names;
  }
  alula_index drive(const json& value, const std::string& pointer) override {
    if (!m_.drives) m_.drives.emplace(m_.constants);
    return m_.drives->add_inline(value, config::Where{m_.file, pointer});
  }

 private:
  Model& m_;
};

const json& member_or_null(const json& obj, const char* key) {
  static const json null_value;
  auto it = obj.find(key);
  return it == obj.end() ? null_value : *it;
}

Eigen::Vector3d vec3_of(const alula_param_value& v) {
  return {v.reals[0], v.reals[1], v.reals[2]};
}

const alula_param_value& value_named(const config::ResolvedParams& p, const char* name) {
  for (const auto& v : p.values())
    if (std::string_view(v.name) == name) return v;
  throw KernelError(std::string("internal: no parameter ") + name);
}

Eigen::Vector3d read_vec3(const json& j, const std::string& file, const std::string& ptr,
                          const config::Constants& c) {
  return detail::read_vec3(j, config::Where{file, ptr}, c);
}

// {"rotation_vector": [..]} | {"axis": [..], "angle": a} | {"x": [..], "y": [..]}
Eigen::Matrix3d read_orientation(const json& j, const std::string& file,
                                 const std::string& ptr, const config::Constants& c) {
  const char* expected =
      "expected {\"rotation_vector\": [3 numbers]}, {\"axis\": [3 numbers], \"angle\": "
      "number} or {\"x\": [3 numbers], \"y\": [3 numbers]}";
  if (!j.is_object()) fail(file, ptr, expected);
  std::set<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  if (keys == std::set<std::string>{"rotation_vector"}) {
    return so3::exp(read_vec3(j["rotation_vector"], file, ptr + "/rotation_vector", c));
  }
  if (keys == std::set<std::string>{"axis", "angle"}) {
    Eigen::Vector3d axis = read_vec3(j["axis"], file, ptr + "/axis", c);
    if (axis.norm() == 0.0) fail(file, ptr + "/axis", "the axis must not be zero");
    const double angle = c.number(j["angle"], config::Where{file, ptr + "/angle"});
    return so3::exp(Eigen::Vector3d(axis.normalized() * angle));
  }
  if (keys == std::set<std::string>{"x", "y"}) {
    return detail::frame_from_x_y(read_vec3(j["x"], file, ptr + "/x", c),
                                  read_vec3(j["y"], file, ptr + "/y", c),
                                  config::Where{file, ptr});
  }
  fail(file, ptr, expected);
}

void read_constants(const json& root, Model& m) {
  const json& j = member_or_null(root, "constants");
  if (j.is_null()) return;
  if (!j.is_object()) fail(m.file, "/constants", "expected an object of name: number");
  m.constants.define_all(j, config::Where{m.file, "/constants"});
}

void read_drives(const json& root, Model& m) {
  m.drives.emplace(m.constants);
  const json& j = member_or_null(root, "drives");
  if (j.is_null()) return;
  if (!j.is_object()) fail(m.file, "/drives", "expected an object of name: expression");
  for (auto it = j.begin(); it != j.end(); ++it)
    m.drives->add_named(it.key(), it.value(),
                        config::Where{m.file, "/drives"}.child(it.key()));
}

void read_nodes(const json& root, Model& m, ModelResolver& resolver) {
  const json& j = member_or_null(root, "nodes");
  if (j.is_null()) return;
  if (!j.is_array()) fail(m.file, "/nodes", "expected an array of node objects");
  const auto& decls = node_section_spec().decls();
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string ptr = "/nodes/" + std::to_string(i);
    const auto p =
        config::validate_params(decls.data(), static_cast<alula_index>(decls.size()),
                                j[i], m.file, ptr, m.constants, resolver, {});
    NodeRecord n;
    n.label = value_named(p, "label").text;
    n.pointer = ptr;
    if (n.label.empty()) fail(m.file, ptr + "/label", "a node label must not be empty");
    if (m.node_ids.count(n.label) != 0)
      fail(m.file, ptr + "/label",
           "duplicate node label '" + n.label + "' (first at " +
               m.nodes[static_cast<std::size_t>(m.node_ids[n.label])].pointer + ")");
    n.x0 = vec3_of(value_named(p, "position"));
    if (value_named(p, "orientation").given)
      n.R0 = read_orientation(j[i]["orientation"], m.file, ptr + "/orientation",
                              m.constants);
    n.v0 = vec3_of(value_named(p, "velocity"));
    n.w0 = vec3_of(value_named(p, "angular_velocity"));
    m.node_ids[n.label] = static_cast<alula_index>(m.nodes.size());
    m.nodes.push_back(std::move(n));
  }
}

// Creates an instance from validated values (pointers valid during the call) and adds
// it to the model; checks what the instance declared.
Instance& create_validated(Model& m, const TypeEntry& entry,
                           const alula_param_value* values, alula_index n_values,
                           const std::string& ptr, const std::string& section,
                           const std::string& label) {
  if (Instance* other = m.find_instance(label))
    fail(m.file, ptr + "/label",
         "duplicate label '" + label + "' (first at " + other->pointer + ")");
  const alula_type_decl& d = *entry.decl;
  auto inst = std::make_unique<Instance>();
  inst->section = section;
  inst->pointer = ptr;
  inst->type = &entry;
  inst->model = &m;
  inst->label = label;
  install_host_services(*inst);
  alula_message msg{};
  void* self = nullptr;
  alula_instance_info info{};
  const alula_status s =
      d.vtable->create(&inst->host, values, n_values, &self, &info, &msg);
  if (s != ALULA_OK || self == nullptr) {
    fail(m.file, ptr,
         std::string(kind_name(d.kind)) + " '" + inst->label + "' of type " + d.name +
             " (plugin " + entry.plugin->path + ") refused its parameters: " +
             (msg.text[0] != '\0' ? msg.text : "no message"));
  }
  inst->self = self;
  inst->info = info;
  inst->q.assign(static_cast<std::size_t>(std::max<alula_index>(info.n_internal, 0)),
                 0.0);
  inst->q_dot = inst->q;
  Instance* raw = inst.get();
  m.by_label[raw->label] = raw;
  m.instances.push_back(std::move(inst));

  // What the instance declared must make sense before anything uses it.
  auto bad = [&](const std::string& what) {
    fail(m.file, ptr, raw->describe() + " declared " + what);
  };
  if (info.n_nodes < 0 || (info.n_nodes > 0 && info.nodes == nullptr))
    bad("a malformed node list");
  for (alula_index k = 0; k < info.n_nodes; ++k)
    if (info.nodes[k] < 0 || static_cast<std::size_t>(info.nodes[k]) >= m.nodes.size())
      bad("node id " + std::to_string(info.nodes[k]) + ", which does not exist");
  if (info.n_internal < 0) bad("a negative number of internal unknowns");
  if (d.kind == ALULA_KIND_CONSTRAINT && info.n_internal == 0)
    bad("no constraint equations");
  if (info.n_outputs < 0 || (info.n_outputs > 0 && info.outputs == nullptr))
    bad("a malformed output field list");
  if (info.n_pattern > 0 &&
      (info.pattern_rows == nullptr || info.pattern_cols == nullptr))
    bad("a malformed sparsity pattern");
  return *raw;
}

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

}  // namespace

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

namespace {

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

void create_instance(Model& m, const Registry& registry, const json& obj,
                     const std::string& ptr, const InstanceSection& sec,
                     std::size_t index_in_section) {
  if (!obj.is_object()) fail(m.file, ptr, "expected an object with a \"type\"");
  const json& t = member_or_null(obj, "type");
  if (!t.is_string()) fail(m.file, ptr, "missing \"type\" (a registered type name)");
  const std::string type = t.get<std::string>();
  const TypeEntry* entry = registry.find(type);
  if (entry == nullptr)
    fail(m.file, ptr + "/type",
         "unknown type '" + type + "'; " +
             config::suggest(type, registry.names(), "type") +
             " (`alula plugins` lists the known types)");
  if (entry->decl->kind != sec.kind)
    fail(m.file, ptr + "/type",
         "type '" + type + "' is a " + kind_name(entry->decl->kind) + ", but \"" +
             sec.name + "\" holds " + kind_name(sec.kind) + "s");

  std::string label;
  const json& l = member_or_null(obj, "label");
  if (l.is_null()) {
    label = type + "_" + std::to_string(index_in_section);
  } else if (l.is_string() && !l.get<std::string>().empty()) {
    label = l.get<std::string>();
  } else {
    fail(m.file, ptr + "/label", "expected a non-empty string");
  }
  // contains(), not member_or_null: "elements": null is a bad mesh name, not absence.
  std::vector<std::string> generating;
  for (const char* key : {"elements", "for_each_node", "along"})
    if (obj.contains(key)) generating.emplace_back(key);
  if (generating.size() > 1)
    fail(m.file, ptr,
         "give at most one of \"elements\", \"for_each_node\" and \"along\" (got \"" +
             generating[0] + "\" and \"" + generating[1] + "\")");
  if (!generating.empty()) {
    if (generating[0] == "elements")
      return create_over_elements(m, *entry, obj, ptr, sec.name, label);
    if (generating[0] == "for_each_node")
      return create_for_each_node(m, *entry, obj, ptr, sec.name, label);
    return create_along(m, *entry, obj, ptr, sec.name, label);
  }
  add_instance(m, *entry, obj, ptr, sec.name, label);
}

}  // namespace

Instance& add_instance(Model& m, const TypeEntry& entry, const json& obj,
                       const std::string& ptr, const std::string& section,
                       const std::string& label) {
  // The label first: a duplicate is reported before any parameter problem.
  if (Instance* other = m.find_instance(label))
    fail(m.file, ptr + "/label",
         "duplicate label '" + label + "' (first at " + other->pointer + ")");
  ModelResolver resolver(m);
  const alula_type_decl& d = *entry.decl;
  const auto params =
      config::validate_params(d.params, d.n_params, obj, m.file, ptr, m.constants,
                              resolver, instance_reserved_keys());
  return create_validated(m, entry, params.values().data(),
                          static_cast<alula_index>(params.values().size()), ptr, section,
                          label);
}

namespace {

void read_instances(const json& root, Model& m, const Registry& registry) {
  for (const auto& sec : kInstanceSections) {
    const json& j = member_or_null(root, sec.name);
    if (j.is_null()) continue;
    const std::string sp = std::string("/") + sec.name;
    if (!j.is_array()) fail(m.file, sp, "expected an array of objects with a \"type\"");
    for (std::size_t i = 0; i < j.size(); ++i)
      create_instance(m, registry, j[i], sp + "/" + std::to_string(i), sec, i);
  }
}

AnalysisSettings read_analysis(const json& root, Model& m, ModelResolver& resolver) {
  AnalysisSettings a;
  const json& j = member_or_null(root, "analysis");
  if (j.is_null())
    fail(m.file, "/analysis", "missing section \"analysis\" ({\"type\": ...})");
  if (!j.is_object()) fail(m.file, "/analysis", "expected an object with a \"type\"");
  const json& t = member_or_null(j, "type");
  std::vector<std::string> names;
  for (const auto& at : analysis_types()) names.push_back(at.name);
  if (!t.is_string())
    fail(m.file, "/analysis", "missing \"type\" (one of the analysis types)");
  for (const auto& at : analysis_types()) {
    if (at.name != t.get<std::string>()) continue;
    const auto& decls = at.spec.decls();
    const auto p = config::validate_params(
        decls.data(), static_cast<alula_index>(decls.size()), j, m.file, "/analysis",
        m.constants, resolver, {"type", "comment"});
    a.type = at.name;
    if (a.type == "static" && j.value("path", std::string()) == "displacement" &&
        (!j.contains("control_node") || !j.contains("control_value")))
      fail(m.file, "/analysis",
           "\"path\": \"displacement\" needs \"control_node\" and \"control_value\" "
           "(and optionally \"control_component\", default z)");
    for (const auto& v : p.values()) {
      switch (v.type) {
        case ALULA_PARAM_REAL:
          a.params[v.name] = v.real;
          break;
        case ALULA_PARAM_INTEGER:
          a.params[v.name] = v.integer;
          break;
        case ALULA_PARAM_BOOL:
          a.params[v.name] = v.integer != 0;
          break;
        default:
          a.params[v.name] = v.text != nullptr ? v.text : "";
          break;
      }
    }
    return a;
  }
  fail(m.file, "/analysis/type",
       "unknown analysis type '" + t.get<std::string>() + "'; " +
           config::suggest(t.get<std::string>(), names, "analysis type"));
}

OutputSettings read_output(const json& root, Model& m, ModelResolver& resolver,
                           const std::string& analysis_type) {
  OutputSettings o;
  const json& j = member_or_null(root, "output");
  if (j.is_null()) return o;
  const auto& decls = output_section_spec().decls();
  const auto p =
      config::validate_params(decls.data(), static_cast<alula_index>(decls.size()), j,
                              m.file, "/output", m.constants, resolver, {});
  o.interval = value_named(p, "interval").real;
  o.vtu = value_named(p, "vtu").integer != 0;
  o.vtu_interval = value_named(p, "vtu_interval").real;
  const json& probes = member_or_null(j, "probes");
  if (probes.is_null()) return o;
  if (!probes.is_array())
    fail(m.file, "/output/probes", "expected an array of probe objects");
  const auto& pd = probe_spec().decls();
  std::set<std::string> seen;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const std::string ptr = "/output/probes/" + std::to_string(i);
    const auto q =
        config::validate_params(pd.data(), static_cast<alula_index>(pd.size()), probes[i],
                                m.file, ptr, m.constants, resolver, {});
    Probe pr;
    pr.name = value_named(q, "name").text;
    pr.node = value_named(q, "node").integer;
    pr.quantity = value_named(q, "quantity").text;
    const bool reaction =
        pr.quantity == "reaction_force" || pr.quantity == "reaction_moment";
    const bool node_quantity =
        reaction || pr.quantity == "position" || pr.quantity == "displacement" ||
        pr.quantity == "rotation_vector" || pr.quantity == "velocity" ||
        pr.quantity == "angular_velocity";
    if (node_quantity && pr.node < 0)
      fail(m.file, ptr, "probe of " + pr.quantity + " needs a \"node\"");
    pr.component = value_named(q, "component").text;
    if (!node_quantity) pr.component = "norm";  // a scalar: one column
    pr.scale = value_named(q, "scale").real;
    pr.analysis =
        analysis_type == "dynamic" ? ALULA_ANALYSIS_DYNAMIC : ALULA_ANALYSIS_STATIC;
    const bool time_quantity =
        pr.quantity == "time" || pr.quantity == "power" || pr.quantity == "work";
    if (time_quantity && analysis_type != "dynamic")
      fail(m.file, ptr + "/quantity",
           "a probe of " + pr.quantity + " needs a dynamic analysis (this one is '" +
               analysis_type + "')");
    const alula_param_value& about = value_named(q, "about");
    const alula_param_value& frame = value_named(q, "frame");
    if (about.given != 0 && pr.quantity != "reaction_moment")
      fail(m.file, ptr + "/about",
           "\"about\" is the reference point of a reaction_moment; a probe of " +
               pr.quantity + " takes none");
    if (frame.given != 0 && !reaction)
      fail(m.file, ptr + "/frame",
           "\"frame\" gives the components of a reaction; a probe of " + pr.quantity +
               " takes none");
    if (about.given != 0) pr.about = about.integer;
    if (frame.given != 0) pr.frame = frame.integer;
    const bool summed = reaction || pr.quantity == "kinetic_energy" ||
                        pr.quantity == "potential_energy" ||
                        pr.quantity == "total_energy" || pr.quantity == "power" ||
                        pr.quantity == "work";
    const alula_param_value& sel = value_named(q, "instances");
    if (sel.given != 0) {
      if (!summed)
        fail(m.file, ptr + "/instances",
             "\"instances\" selects what an energy, power, work or reaction probe sums "
             "over; a probe of " +
                 pr.quantity + " takes none");
      const std::string label = sel.text;
      for (std::size_t k = 0; k < m.instances.size(); ++k) {
        const std::string& l = m.instances[k]->label;
        if (l == label ||
            (l.size() > label.size() && l.compare(0, label.size(), label) == 0 &&
             l[label.size()] == '.'))
          pr.instances.push_back(k);
      }
      if (pr.instances.empty())
        fail(m.file, ptr + "/instances",
             "no instance is labelled '" + label + "' or '" + label + ".<...>'");
    } else if (summed) {
      // Default: every instance, and for a reaction every contribution, whose sum at a
      // supported node is the reaction of its constraints.
      for (std::size_t k = 0; k < m.instances.size(); ++k)
        if (!reaction || m.instances[k]->kind() == ALULA_KIND_CONTRIBUTION)
          pr.instances.push_back(k);
    }
    if (!seen.insert(pr.name).second)
      fail(m.file, ptr + "/name", "duplicate probe name '" + pr.name + "'");
    o.probes.push_back(std::move(pr));
  }
  return o;
}

}  // namespace

void load_plugins(const config::Source& src, Loader& loader, Registry& registry) {
  const json& j = member_or_null(src.root, "plugins");
  if (!j.is_null()) {
    if (!j.is_array())
      fail(src.file, "/plugins", "expected an array of plugin names or paths");
    const fs::path base = fs::path(src.file).parent_path();
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string ptr = "/plugins/" + std::to_string(i);
      if (!j[i].is_string())
        fail(src.file, ptr, "expected a plugin name or path (string)");
      try {
        registry.add(loader.load(resolve_plugin(j[i].get<std::string>(), base)));
      } catch (const KernelError& e) {
        fail(src.file, ptr, e.what());
      }
    }
  }
  for (const auto& problem : loader.load_search_path())
    log().warn("skipped a plugin on the search path: {}", problem);
  for (const auto& p : loader.plugins()) registry.add(*p);
}

BuiltModel build_model(const config::Source& src, const Registry& registry) {
  BuiltModel b;
  b.model = std::make_unique<Model>();
  Model& m = *b.model;
  m.file = src.file;
  const json& root = src.root;

  for (auto it = root.begin(); it != root.end(); ++it) {
    bool known = false;
    for (const char* s : kSections) known = known || it.key() == s;
    if (!known) {
      std::vector<std::string> names(std::begin(kSections), std::end(kSections));
      fail(m.file, "/" + it.key(),
           "unknown section '" + it.key() + "'; " +
               config::suggest(it.key(), names, "section"));
    }
  }
  const json& title = member_or_null(root, "title");
  if (!title.is_null() && !title.is_string()) fail(m.file, "/title", "expected a string");
  const json& version = member_or_null(root, "alula");
  if (!version.is_number_integer() || version.get<long long>() != 1)
    fail(m.file, "/alula", "expected the config schema version: \"alula\": 1");

  ModelResolver resolver(m);
  read_constants(root, m);
  read_drives(root, m);
  m.expressions.emplace(m.constants);
  read_nodes(root, m, resolver);
  detail::read_meshes(root, m);
  detail::read_node_sets(root, m);
  m.reset_state_to_reference();
  read_instances(root, m, registry);
  b.analysis = read_analysis(root, m, resolver);
  b.output = read_output(root, m, resolver, b.analysis.type);
  return b;
}

}  // namespace alula::kernel
