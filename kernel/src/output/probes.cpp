#include "alula/kernel/probes.hpp"

#include <algorithm>
#include <cmath>

#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/probe_integrals.hpp"
#include "alula/rotation.hpp"

namespace alula::kernel {
namespace {

const alula_node_state& node_of(const ProbeContext& c, alula_index n) {
  return c.state.nodes[static_cast<std::size_t>(n)];
}

Eigen::Vector3d position(const Probe& p, const ProbeContext& c) {
  return Eigen::Map<const Eigen::Vector3d>(node_of(c, p.node).x);
}
Eigen::Vector3d displacement(const Probe& p, const ProbeContext& c) {
  return Eigen::Map<const Eigen::Vector3d>(node_of(c, p.node).x) -
         c.model.nodes[static_cast<std::size_t>(p.node)].x0;
}
Eigen::Vector3d rotation_vector(const Probe& p, const ProbeContext& c) {
  const Eigen::Map<const Eigen::Matrix3d> R(node_of(c, p.node).R);
  return so3::log(Eigen::Matrix3d(
      R * c.model.nodes[static_cast<std::size_t>(p.node)].R0.transpose()));
}
Eigen::Vector3d velocity(const Probe& p, const ProbeContext& c) {
  return Eigen::Map<const Eigen::Vector3d>(node_of(c, p.node).v);
}
Eigen::Vector3d angular_velocity(const Probe& p, const ProbeContext& c) {
  return Eigen::Map<const Eigen::Vector3d>(node_of(c, p.node).w);
}

// The force (rows 0..2) or moment (rows 3..5) the node transmits to the selected
// instances: the sum of their node rows at the node (alula/abi.h: a row holds what the
// instance subtracts from the node's balance, so the node applies the row to it). At a
// supported node with every contribution selected, the balance of the node makes this
// the reaction of its constraints, read from the elements' forces rather than from the
// multipliers. The moment is referred to the node `about` by M + (x - x_about) x F.
void reaction(const Probe& p, const ProbeContext& c, Eigen::Vector3d& F,
              Eigen::Vector3d& M) {
  F.setZero();
  M.setZero();
  Eigen::VectorXd f;
  for (std::size_t k : p.instances) {
    const Instance& inst = *c.model.instances[k];
    const alula_index* nodes = inst.info.nodes;
    for (alula_index n = 0; n < inst.info.n_nodes; ++n) {
      if (nodes[n] != p.node) continue;
      const InstanceEvalInput in = gather(inst, c.state);
      instance_residual(inst, in.eval(c.state.t, c.state.lambda, p.analysis, 0), f);
      F += f.segment<3>(6 * n);
      M += f.segment<3>(6 * n + 3);
      break;
    }
  }
}
Eigen::Vector3d in_frame(const Probe& p, const ProbeContext& c,
                         const Eigen::Vector3d& v) {
  if (p.frame < 0) return v;
  const Eigen::Map<const Eigen::Matrix3d> R(node_of(c, p.frame).R);
  return R.transpose() * v;
}
Eigen::Vector3d reaction_force(const Probe& p, const ProbeContext& c) {
  Eigen::Vector3d F, M;
  reaction(p, c, F, M);
  return in_frame(p, c, F);
}
Eigen::Vector3d reaction_moment(const Probe& p, const ProbeContext& c) {
  Eigen::Vector3d F, M;
  reaction(p, c, F, M);
  const auto x_of = [&](alula_index n) {
    return Eigen::Map<const Eigen::Vector3d>(node_of(c, n).x);
  };
  Eigen::Vector3d v = M;
  if (p.about >= 0) v += (x_of(p.node) - x_of(p.about)).cross(F);
  return in_frame(p, c, v);
}

// Kinetic and potential energy of the instances a probe selects.
std::pair<double, double> energies(const Probe& p, const ProbeContext& c) {
  double kinetic = 0.0, potential = 0.0;
  for (std::size_t k : p.instances) {
    const Instance& inst = *c.model.instances[k];
    if (inst.vt().energy == nullptr) continue;
    const InstanceEvalInput in = gather(inst, c.state);
    const alula_eval ev = in.eval(c.state.t, c.state.lambda, ALULA_ANALYSIS_CHECK, 0);
    double ke = 0.0, u = 0.0;
    alula_message msg{};
    check_hook(inst, inst.vt().energy(inst.self, &ev, &ke, &u, &msg), msg, "energy",
               &c.state);
    kinetic += ke;
    potential += u;
  }
  return {kinetic, potential};
}
double kinetic_energy(const Probe& p, const ProbeContext& c) {
  return energies(p, c).first;
}
double potential_energy(const Probe& p, const ProbeContext& c) {
  return energies(p, c).second;
}
double total_energy(const Probe& p, const ProbeContext& c) {
  const auto [kinetic, potential] = energies(p, c);
  return kinetic + potential;
}

double constraint_violation(const Probe&, const ProbeContext& c) {
  double worst = 0.0;
  Eigen::VectorXd f;
  for (const auto& inst : c.model.instances) {
    if (inst->kind() != ALULA_KIND_CONSTRAINT) continue;
    const InstanceEvalInput in = gather(*inst, c.state);
    instance_residual(*inst, in.eval(c.state.t, c.state.lambda, ALULA_ANALYSIS_CHECK, 0),
                      f);
    worst = std::max(worst, f.tail(inst->info.n_internal).cwiseAbs().maxCoeff());
  }
  return worst;
}
double time(const Probe&, const ProbeContext& c) {
  return c.state.t;
}
double power(const Probe& p, const ProbeContext& c) {
  return probe_power(p, c.model, c.state);
}
double work(const Probe&, const ProbeContext& c) {
  return c.work != nullptr ? c.work->value(c.index, c.model, c.state)[0] : 0.0;
}

// An instance's declared output field at the state (quantity "output"): the instance's
// output hook, then the field's components (of the probed node for a node field).
std::vector<double> output_field(const Probe& p, const ProbeContext& c) {
  const Instance& inst = *c.model.instances[p.instance];
  std::size_t total = 0;
  for (alula_index k = 0; k < inst.info.n_outputs; ++k) {
    const alula_output_decl& o = inst.info.outputs[k];
    total +=
        static_cast<std::size_t>(o.n_components) *
        (o.location == ALULA_OUTPUT_NODE ? static_cast<std::size_t>(inst.info.n_nodes)
                                         : 1u);
  }
  std::vector<double> all(total, 0.0);
  const InstanceEvalInput in = gather(inst, c.state);
  const alula_eval ev = in.eval(c.state.t, c.state.lambda, p.analysis, 0);
  alula_message msg{};
  check_hook(inst, inst.vt().output(inst.self, &ev, all.data(), &msg), msg, "output",
             &c.state);
  std::size_t first = p.field_offset;
  if (p.node >= 0) {  // a node field: the probed node's slot
    for (alula_index n = 0; n < inst.info.n_nodes; ++n)
      if (inst.info.nodes[n] == p.node)
        first +=
            static_cast<std::size_t>(n) * static_cast<std::size_t>(p.field_components);
  }
  const auto begin = all.begin() + static_cast<std::ptrdiff_t>(first);
  return std::vector<double>(begin, begin + p.field_components);
}

// An instance's internal unknown (quantity "internal") or its rate ("internal_rate"):
// a dashpot's deflection, an EAS parameter, a constraint's multiplier.
double internal_value(const Probe& p, const ProbeContext& c) {
  const Instance& inst = *c.model.instances[p.instance];
  return c.state.q[inst.q_first + static_cast<std::size_t>(p.field_index)];
}
double internal_rate(const Probe& p, const ProbeContext& c) {
  const Instance& inst = *c.model.instances[p.instance];
  return c.state.q_dot[inst.q_first + static_cast<std::size_t>(p.field_index)];
}

double instance_power(const Instance& inst, const State& s) {
  const InstanceEvalInput in = gather(inst, s);
  Eigen::VectorXd f;
  instance_residual(inst, in.eval(s.t, s.lambda, ALULA_ANALYSIS_DYNAMIC, 0), f);
  double p = 0.0;
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    const alula_node_state& ns = in.nodes[n];
    const Eigen::Index r = 6 * static_cast<Eigen::Index>(n);
    for (int i = 0; i < 3; ++i) p -= f[r + i] * ns.v[i] + f[r + 3 + i] * ns.w[i];
  }
  return p;
}

ProbeKind node_kind(const char* name, const char* doc,
                    Eigen::Vector3d (*fn)(const Probe&, const ProbeContext&)) {
  ProbeKind k;
  k.name = name;
  k.doc = doc;
  k.node = true;
  k.vector = fn;
  return k;
}
ProbeKind scalar_kind(const char* name, const char* doc,
                      double (*fn)(const Probe&, const ProbeContext&)) {
  ProbeKind k;
  k.name = name;
  k.doc = doc;
  k.scalar = fn;
  return k;
}

}  // namespace

const std::string& Probe::quantity() const {
  return kind->name;
}

const std::vector<ProbeKind>& probe_kinds() {
  static const std::vector<ProbeKind> table = [] {
    std::vector<ProbeKind> t;
    t.push_back(node_kind("position", "node position", &position));
    t.push_back(
        node_kind("displacement", "node position minus reference", &displacement));
    t.push_back(node_kind("rotation_vector", "log(R R0^T), global", &rotation_vector));
    t.push_back(node_kind("velocity", "node velocity", &velocity));
    t.push_back(
        node_kind("angular_velocity", "node angular velocity", &angular_velocity));
    for (auto [name, fn] : {std::pair{"kinetic_energy", &kinetic_energy},
                            std::pair{"potential_energy", &potential_energy},
                            std::pair{"total_energy", &total_energy}}) {
      ProbeKind k = scalar_kind(name, "summed over the instances that report it", fn);
      k.summed = true;
      t.push_back(std::move(k));
    }
    t.push_back(scalar_kind("constraint_violation",
                            "the largest |g| over all constraints",
                            &constraint_violation));
    {
      ProbeKind k = scalar_kind("time", "the time t", &time);
      k.dynamic_only = true;
      t.push_back(std::move(k));
    }
    for (auto [name, doc, fn] :
         {std::tuple{"power", "power of the instances' forces on their nodes", &power},
          std::tuple{"work", "time integral of that power since t = 0", &work}}) {
      ProbeKind k = scalar_kind(name, doc, fn);
      k.summed = true;
      k.dynamic_only = true;
      t.push_back(std::move(k));
    }
    for (auto [name, fn] : {std::pair{"reaction_force", &reaction_force},
                            std::pair{"reaction_moment", &reaction_moment}}) {
      ProbeKind k = node_kind(name,
                              "what the node transmits to the selected instances (the "
                              "sum of their node rows)",
                              fn);
      k.summed = true;
      k.takes_frame = true;
      k.takes_about = std::string_view(name) == "reaction_moment";
      k.contributions_by_default = true;
      t.push_back(std::move(k));
    }
    {
      ProbeKind k;
      k.name = "output";
      k.doc = "a declared output field of one instance";
      k.output_field = true;
      k.values = &output_field;
      t.push_back(std::move(k));
    }
    {
      ProbeKind k = scalar_kind(
          "internal",
          "an internal unknown of one instance (its multiplier for a constraint)",
          &internal_value);
      k.internal_unknown = true;
      t.push_back(std::move(k));
      ProbeKind r =
          scalar_kind("internal_rate", "the rate of an internal unknown", &internal_rate);
      r.internal_unknown = true;
      r.dynamic_only = true;
      t.push_back(std::move(r));
    }
    return t;
  }();
  return table;
}

std::size_t Probe::width() const {
  if (component != "all") return 1;
  if (kind->output_field) return static_cast<std::size_t>(field_components);
  return kind->node ? 3 : 1;
}

const ProbeKind* find_probe_kind(std::string_view name) {
  for (const ProbeKind& k : probe_kinds())
    if (k.name == name) return &k;
  return nullptr;
}

const ParamSpec& probe_spec() {
  static const ParamSpec spec = [] {
    std::string choices;
    for (const ProbeKind& k : probe_kinds())
      choices += (choices.empty() ? "" : "|") + k.name;
    ParamSpec p;
    p.string("name", "column name in the probe CSV");
    p.node("node", "node to probe (node quantities)").optional();
    p.choice("quantity", choices.c_str(),
             "what to record: node quantities in global components; energies summed over "
             "the instances that report them; the largest |g| over all constraints; the "
             "time t; the power of the instances' forces on their nodes and its time "
             "integral since t = 0 (dynamics); the force and moment the node transmits "
             "to the selected instances (the sum of their node rows: at a support, its "
             "reaction, from the contributions rather than the multipliers)");
    p.choice("component", "x|y|z|norm|all", "which component").defaults("all");
    p.string("instances",
             "energy, power, work and reactions: the instance labelled so and those "
             "generated from it ('<label>.<k>'); default every instance (every "
             "contribution for a reaction)")
        .optional();
    p.node("about",
           "reaction_moment: the node whose current position is the reference point of "
           "the moment; default the probed node")
        .optional();
    p.node("frame",
           "reaction_force and reaction_moment: the node whose frame gives the "
           "components; default global axes")
        .optional();
    p.string("instance",
             "output, internal, internal_rate: the label of the instance whose field or "
             "internal unknown is recorded")
        .optional();
    p.string("field", "output: the name of one of the instance's declared output fields")
        .optional();
    p.integer("index",
              "output: the component of the field (0-based), instead of \"component\" "
              "(x, y, z are 0, 1, 2; all: every component; norm: their norm); internal, "
              "internal_rate: which of the instance's internal unknowns (0-based)")
        .optional();
    p.real("scale", "", "factor applied to every column (e.g. 1/L, or f for t*f)")
        .defaults(1.0);
    p.boolean("integral",
              "dynamics: record the time integral since t = 0 of every column (after "
              "the scale), by the trapezoidal rule over the accepted steps: a cycle mean "
              "is the difference of two rows over the period, whatever the output "
              "interval")
        .defaults(false);
    return p;
  }();
  return spec;
}

std::vector<std::string> probe_columns(const std::vector<Probe>& probes) {
  std::vector<std::string> c;
  for (const auto& p : probes) {
    const std::size_t w = p.width();
    if (w == 1) {
      c.push_back(p.name);
    } else if (w == 3) {
      for (const char* s : {"_x", "_y", "_z"}) c.push_back(p.name + s);
    } else {
      for (std::size_t k = 0; k < w; ++k) c.push_back(p.name + "_" + std::to_string(k));
    }
  }
  return c;
}

double probe_power(const Probe& p, const Model& m, const State& s) {
  double sum = 0.0;
  for (std::size_t k : p.instances) sum += instance_power(*m.instances[k], s);
  return sum;
}

std::vector<double> probe_columns_at(const Probe& p, const ProbeContext& c) {
  if (p.kind->output_field) {
    const std::vector<double> v = p.kind->values(p, c);
    if (p.field_index >= 0) return {p.scale * v[static_cast<std::size_t>(p.field_index)]};
    if (p.component == "all") {
      std::vector<double> out;
      for (double x : v) out.push_back(p.scale * x);
      return out;
    }
    double n2 = 0.0;
    for (double x : v) n2 += x * x;
    return {p.scale * std::sqrt(n2)};
  }
  if (!p.kind->node) return {p.scale * p.kind->scalar(p, c)};
  const Eigen::Vector3d v = p.scale * p.kind->vector(p, c);
  if (p.component == "all") return {v[0], v[1], v[2]};
  if (p.component == "norm") return {v.norm()};
  return {v[p.component[0] - 'x']};
}

std::vector<double> probe_values(const std::vector<Probe>& probes, const Model& m,
                                 const State& s, const ProbeIntegrals* work) {
  const EvaluationScope scope(m, s);
  std::vector<double> out;
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const Probe& p = probes[k];
    const ProbeContext c{m, s, work, k};
    const std::vector<double> v = !p.integral       ? probe_columns_at(p, c)
                                  : work != nullptr ? work->value(k, m, s)
                                                    : std::vector<double>(p.width(), 0.0);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

}  // namespace alula::kernel
