// The instance sections ("contributions", "constraints", "aerodynamics", "mappers"):
// each object validated against its type's declaration, then created; generated
// instances ("elements", "for_each_node", "along") in instance_generation.cpp.
#include <algorithm>

#include "alula/config/format.hpp"
#include "alula/config/names.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/crash_report.hpp"
#include "alula/kernel/error.hpp"
#include "builder_parts.hpp"

using nlohmann::json;

namespace alula::kernel {
namespace detail {
namespace {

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

// "initial_internal": the values the internal unknowns of the instance (of each
// instance generated from the object) start from, one number or constant expression per
// unknown. A differential unknown starts there; an algebraic one takes it as the first
// guess of the consistent initial conditions (dynamics) or of Newton (statics). A
// constraint's multipliers are the kernel's to compute.
void initial_internal_values(Model& m, const json& obj, const std::string& ptr,
                             std::size_t first_new) {
  const json& v = member_or_null(obj, "initial_internal");
  if (v.is_null()) return;
  const std::string at = ptr + "/initial_internal";
  if (!v.is_array())
    fail(m.file, at,
         "expected an array of numbers, one per internal unknown, got " +
             config::describe(v));
  for (std::size_t k = first_new; k < m.instances.size(); ++k) {
    Instance& inst = *m.instances[k];
    if (inst.kind() == ALULA_KIND_CONSTRAINT)
      fail(m.file, at,
           inst.describe() +
               ": a constraint's internal unknowns are its multipliers, which the kernel "
               "computes; give no initial_internal");
    const auto n = static_cast<std::size_t>(inst.info.n_internal);
    if (v.size() != n)
      fail(m.file, at,
           inst.describe() + " has " + std::to_string(n) + " internal unknown(s); " +
               std::to_string(v.size()) + " initial value(s) given");
    inst.q0.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      inst.q0[i] =
          m.constants.number(v[i], config::Where{m.file, at + "/" + std::to_string(i)});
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
  const std::size_t first_new = m.instances.size();
  if (!generate_instances(m, *entry, obj, ptr, sec.name, label))
    add_instance(m, *entry, obj, ptr, sec.name, label);
  initial_internal_values(m, obj, ptr, first_new);
}

}  // namespace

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
  alula_status s = ALULA_OK;
  {
    const CrashActivity creating("in create of instance '" + label + "' (type " + d.name +
                                 ", plugin " + entry.plugin->path + ")");
    s = d.vtable->create(&inst->host, values, n_values, &self, &info, &msg);
  }
  if (s != ALULA_OK || self == nullptr) {
    fail(m.file, ptr,
         std::string(kind_name(d.kind)) + " '" + inst->label + "' of type " + d.name +
             " (plugin " + entry.plugin->path + ") refused its parameters: " +
             (msg.text[0] != '\0' ? msg.text : "no message"));
  }
  inst->self = self;
  inst->info = info;
  inst->q_first = m.n_internal_total;
  m.n_internal_total +=
      static_cast<std::size_t>(std::max<alula_index>(info.n_internal, 0));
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

void read_instances(const json& root, Model& m, const Registry& registry) {
  for (const auto& sec : kInstanceSections) {
    const json& j = member_or_null(root, sec.name);
    if (j.is_null()) continue;
    const std::string sp = std::string("/") + sec.name;
    if (!j.is_array()) fail(m.file, sp, "expected an array of objects with a \"type\"");
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string ptr = sp + "/" + std::to_string(i);
      naming_out_of_memory("while creating the instances of " + ptr,
                           [&] { create_instance(m, registry, j[i], ptr, sec, i); });
    }
  }
}

}  // namespace detail

using detail::create_validated;
using detail::fail;
using detail::ModelResolver;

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

}  // namespace alula::kernel
