// Test plugin: checks, at every hook the kernel calls, that the host services report the
// state of the evaluation itself, bit for bit: node_state of its own node equals the
// node in the evaluation, time() equals its t and load_parameter() its lambda. With
// "observe" it also reads a node that is not its own through node_state and compares it
// with what the instance owning that node was evaluated with in the same pass: every
// instance publishes its own node's evaluated state in a table shared by the plugin's
// instances, and the type is serial (concurrent = false), so within one pass of the
// assembler, the commit loop or the output the owner (declared first in the config)
// has published before the observer reads. A mismatch is a fatal error naming the hook.
// On destruction each instance writes to "report" how many checks passed per hook and
// the load parameters its residual was evaluated at.
#include <alula/sdk.hpp>

#include <bit>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string>

namespace {

// The evaluated state of each node, as its owner last saw it (one table per plugin .so).
std::map<alula_index, alula::Node>& published() {
  static std::map<alula_index, alula::Node> table;
  return table;
}

template <class M>
bool same_bits(const M& a, const M& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a.data()[i]) !=
        std::bit_cast<std::uint64_t>(b.data()[i]))
      return false;
  return true;
}
bool same_bits(const alula::Node& a, const alula::Node& b) {
  return same_bits(a.x, b.x) && same_bits(a.R, b.R) && same_bits(a.v, b.v) &&
         same_bits(a.w, b.w) && same_bits(a.a, b.a) && same_bits(a.w_dot, b.w_dot);
}
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

class HostIterate {
 public:
  static constexpr const char* doc =
      "Test: checks that the host services report the evaluation's own state at every "
      "hook (no forces).";
  static constexpr uint32_t flags =
      ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE | ALULA_FLAG_BALANCED;
  static constexpr bool concurrent = false;
  static constexpr const char* example = R"({"node": "n0"})";

  static void declare(alula::ParamSpec& p) {
    p.node("node", "its node");
    p.node("observe", "a node that is not its own, read through node_state").optional();
    p.string("report", "file the counts of passed checks are written to").optional();
  }

  HostIterate(const alula::Params& p, const alula::Host& host)
      : host_(host),
        node_(p.node("node")),
        observe_(p.given("observe") ? p.node("observe") : -1),
        report_(p.given("report") ? p.string("report") : "") {}

  ~HostIterate() {
    if (report_.empty()) return;
    std::ofstream o(report_);
    for (const auto& [hook, n] : counts_) o << hook << " " << n << "\n";
    o.precision(17);
    for (double l : residual_lambdas_) o << "residual_lambda " << l << "\n";
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.cell_type = ALULA_CELL_VERTEX;  // a VTU part, so the output hook is called
    i.outputs = {{"checked", "-", ALULA_OUTPUT_INSTANCE, 1}};
    return i;
  }

  void residual(const alula::Eval& e, std::span<double>) const {
    check(e, "residual");
    residual_lambdas_.insert(e.lambda);
  }
  void jacobian(const alula::Eval& e, double, double,
                const alula::JacobianWriter&) const {
    check(e, "jacobian");
  }
  void commit(const alula::Eval& e) { check(e, "commit"); }
  void output(const alula::Eval& e, std::span<double> v) const {
    check(e, "output");
    v[0] = 1.0;
  }
  alula::Energy energy(const alula::Eval& e) const {
    check(e, "energy");
    return {0.0, 0.0};
  }

 private:
  void check(const alula::Eval& e, const std::string& hook) const {
    const alula::Node own = host_.node(node_);
    if (!same_bits(own, e.nodes[0]))
      throw alula::Error(hook +
                         ": node_state of its own node differs from the evaluation");
    if (!same_bits(host_.time(), e.t))
      throw alula::Error(hook + ": time() = " + std::to_string(host_.time()) +
                         ", the evaluation's t = " + std::to_string(e.t));
    if (!same_bits(host_.load_parameter(), e.lambda))
      throw alula::Error(
          hook + ": load_parameter() = " + std::to_string(host_.load_parameter()) +
          ", the evaluation's lambda = " + std::to_string(e.lambda));
    published()[node_] = e.nodes[0];
    if (observe_ >= 0) {
      const auto it = published().find(observe_);
      if (it != published().end() && !same_bits(host_.node(observe_), it->second))
        throw alula::Error(hook +
                           ": node_state of the observed node differs from its owner's "
                           "evaluation in the same pass");
      if (it != published().end()) ++counts_[hook + "_observed"];
    }
    ++counts_[hook];
  }

  alula::Host host_;
  alula_index node_, observe_;
  std::string report_;
  mutable std::map<std::string, long> counts_;
  mutable std::set<double> residual_lambdas_;  // the lambdas residuals were asked at
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(HostIterate, "host_iterate")
ALULA_PLUGIN("test_host_iterate", "1.0.0")
