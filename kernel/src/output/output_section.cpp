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
    if (kind.node && pr.node < 0)
      fail(m.file, ptr, "probe of " + quantity + " needs a \"node\"");
    pr.component = value_named(q, "component").text;
    if (!kind.node) pr.component = "norm";  // a scalar: one column
    pr.scale = value_named(q, "scale").real;
    pr.analysis =
        analysis_type == "dynamic" ? ALULA_ANALYSIS_DYNAMIC : ALULA_ANALYSIS_STATIC;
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
    if (!seen.insert(pr.name).second)
      fail(m.file, ptr + "/name", "duplicate probe name '" + pr.name + "'");
    o.probes.push_back(std::move(pr));
  }
  return o;
}

}  // namespace alula::kernel::detail
