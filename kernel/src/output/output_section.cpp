// The "output" section: interval, VTU switches and the probes, each checked against
// its quantity's traits (probes.cpp).
#include <set>

#include "../model/builder_parts.hpp"
#include "alula/config/format.hpp"
#include "alula/config/names.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/error.hpp"

using nlohmann::json;

namespace alula::kernel::detail {

namespace {

// A probe of quantity "output": the instance by label, one of its declared fields by
// name, the node for a node field, and the component.
void read_output_field(const Model& m, const std::string& ptr,
                       const config::ResolvedParams& q, Probe& pr) {
  const alula_param_value& label = value_named(q, "instance");
  const alula_param_value& field = value_named(q, "field");
  if (label.given == 0)
    fail(m.file, ptr, "a probe of an output field needs \"instance\"");
  if (field.given == 0) fail(m.file, ptr, "a probe of an output field needs \"field\"");
  const Instance* inst = m.find_instance(label.text);
  if (inst == nullptr)
    fail(m.file, ptr + "/instance",
         "no instance is labelled '" + std::string(label.text) + "'");
  for (std::size_t k = 0; k < m.instances.size(); ++k)
    if (m.instances[k].get() == inst) pr.instance = k;
  std::string names;
  std::size_t offset = 0;
  const alula_output_decl* found = nullptr;
  for (alula_index k = 0; k < inst->info.n_outputs; ++k) {
    const alula_output_decl& o = inst->info.outputs[k];
    names += (names.empty() ? "" : ", ") + std::string(o.name);
    if (found == nullptr && std::string(o.name) == field.text) {
      found = &o;
      pr.field_offset = offset;
    }
    offset +=
        static_cast<std::size_t>(o.n_components) *
        (o.location == ALULA_OUTPUT_NODE ? static_cast<std::size_t>(inst->info.n_nodes)
                                         : 1u);
  }
  if (found == nullptr)
    fail(m.file, ptr + "/field",
         inst->describe() + " declares no output field '" + field.text + "'" +
             (names.empty() ? std::string(" (it declares none)")
                            : "; it declares: " + names));
  if (inst->vt().output == nullptr)
    fail(m.file, ptr + "/instance",
         inst->describe() + " declares output fields but has no output hook");
  pr.field_components = found->n_components;
  if (found->location == ALULA_OUTPUT_NODE) {
    bool mine = false;
    for (alula_index n = 0; n < inst->info.n_nodes; ++n)
      mine |= inst->info.nodes[n] == pr.node;
    if (pr.node < 0 || !mine)
      fail(m.file, ptr + "/node",
           "field '" + std::string(field.text) + "' of " + inst->describe() +
               " is per node: \"node\" must name one of the instance's nodes");
  } else if (pr.node >= 0) {
    fail(m.file, ptr + "/node",
         "field '" + std::string(field.text) +
             "' is one value set per instance; give no \"node\"");
  }
  const alula_param_value& index = value_named(q, "index");
  const int n = pr.field_components;
  if (index.given != 0) {
    if (index.integer < 0 || index.integer >= n)
      fail(m.file, ptr + "/index",
           "field '" + std::string(field.text) + "' has " + std::to_string(n) +
               " components: index must be 0.." + std::to_string(n - 1));
    pr.field_index = static_cast<int>(index.integer);
    pr.component = "index";
  } else if (pr.component == "x" || pr.component == "y" || pr.component == "z") {
    const int c = pr.component[0] - 'x';
    if (c >= n)
      fail(m.file, ptr + "/component",
           "field '" + std::string(field.text) + "' has " + std::to_string(n) +
               " component(s): \"" + pr.component + "\" is not one of them");
    pr.field_index = c;
  }
}

// A probe of quantity "internal" or "internal_rate": the instance by label and the
// index of one of its internal unknowns.
void read_internal_unknown(const Model& m, const std::string& ptr,
                           const config::ResolvedParams& q, Probe& pr) {
  const alula_param_value& label = value_named(q, "instance");
  const alula_param_value& index = value_named(q, "index");
  if (label.given == 0)
    fail(m.file, ptr, "a probe of an internal unknown needs \"instance\"");
  if (index.given == 0)
    fail(m.file, ptr, "a probe of an internal unknown needs \"index\" (0-based)");
  if (value_named(q, "field").given != 0)
    fail(m.file, ptr + "/field",
         "\"field\" names an output field; a probe of an internal unknown takes none");
  const Instance* inst = m.find_instance(label.text);
  if (inst == nullptr)
    fail(m.file, ptr + "/instance",
         "no instance is labelled '" + std::string(label.text) + "'");
  for (std::size_t k = 0; k < m.instances.size(); ++k)
    if (m.instances[k].get() == inst) pr.instance = k;
  const alula_index n = inst->info.n_internal;
  if (index.integer < 0 || index.integer >= n)
    fail(m.file, ptr + "/index",
         inst->describe() + " has " + std::to_string(n) + " internal unknown(s)" +
             (n > 0 ? ": index must be 0.." + std::to_string(n - 1) : std::string()));
  pr.field_index = static_cast<int>(index.integer);
}

}  // namespace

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
    pr.kind = find_probe_kind(value_named(q, "quantity").text);
    if (pr.kind == nullptr) throw KernelError("internal: probe quantity without traits");
    const ProbeKind& kind = *pr.kind;
    const std::string& quantity = kind.name;
    if (pr.node >= 0 && !kind.node && !kind.output_field)
      fail(m.file, ptr + "/node", "a probe of " + quantity + " takes no \"node\"");
    if (kind.node && pr.node < 0)
      fail(m.file, ptr, "probe of " + quantity + " needs a \"node\"");
    pr.component = value_named(q, "component").text;
    if (!kind.node && !kind.output_field) pr.component = "norm";  // a scalar: one column
    pr.scale = value_named(q, "scale").real;
    pr.analysis =
        analysis_type == "dynamic" ? ALULA_ANALYSIS_DYNAMIC : ALULA_ANALYSIS_STATIC;
    pr.integral = value_named(q, "integral").integer != 0;
    if (pr.integral && analysis_type != "dynamic")
      fail(m.file, ptr + "/integral",
           "a time integral needs a dynamic analysis (this one is '" + analysis_type +
               "')");
    if (pr.integral && quantity == "work")
      fail(m.file, ptr + "/integral",
           "a work probe is already the time integral of the power: take \"integral\" "
           "off, or integrate a \"power\" probe");
    if (kind.dynamic_only && analysis_type != "dynamic")
      fail(m.file, ptr + "/quantity",
           "a probe of " + quantity + " needs a dynamic analysis (this one is '" +
               analysis_type + "')");
    const alula_param_value& about = value_named(q, "about");
    const alula_param_value& frame = value_named(q, "frame");
    if (about.given != 0 && !kind.takes_about)
      fail(m.file, ptr + "/about",
           "\"about\" is the reference point of a reaction_moment; a probe of " +
               quantity + " takes none");
    if (frame.given != 0 && !kind.takes_frame)
      fail(m.file, ptr + "/frame",
           "\"frame\" gives the components of a reaction; a probe of " + quantity +
               " takes none");
    if (about.given != 0) pr.about = about.integer;
    if (frame.given != 0) pr.frame = frame.integer;
    const alula_param_value& sel = value_named(q, "instances");
    if (sel.given != 0) {
      if (!kind.summed)
        fail(m.file, ptr + "/instances",
             "\"instances\" selects what an energy, power, work or reaction probe sums "
             "over; a probe of " +
                 quantity + " takes none");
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
    } else if (kind.summed) {
      // Default: every instance, and for a reaction every contribution, whose sum at a
      // supported node is the reaction of its constraints.
      for (std::size_t k = 0; k < m.instances.size(); ++k)
        if (!kind.contributions_by_default ||
            m.instances[k]->kind() == ALULA_KIND_CONTRIBUTION)
          pr.instances.push_back(k);
    }
    if (kind.output_field)
      read_output_field(m, ptr, q, pr);
    else if (kind.internal_unknown)
      read_internal_unknown(m, ptr, q, pr);
    else
      for (const char* name : {"instance", "field", "index"})
        if (value_named(q, name).given != 0)
          fail(m.file, ptr + "/" + name,
               "\"" + std::string(name) +
                   "\" belongs to a probe of an output field or an internal "
                   "unknown; a probe of " +
                   quantity + " takes none");
    if (!seen.insert(pr.name).second)
      fail(m.file, ptr + "/name", "duplicate probe name '" + pr.name + "'");
    // probes.csv's first column is the abscissa: a probe of its name would repeat it.
    const std::string abscissa = analysis_type == "dynamic" ? "t" : "lambda";
    if (pr.name == abscissa)
      fail(m.file, ptr + "/name",
           "'" + abscissa +
               "' is probes.csv's first column (the abscissa); give the probe "
               "another name");
    o.probes.push_back(std::move(pr));
  }
  return o;
}

}  // namespace alula::kernel::detail
