// Test plugin: a contribution whose residual turns NaN from a given time on (the run
// must stop with a message naming it, and keep summary.json and the rows written).
#include <alula/sdk.hpp>
#include <limits>

namespace {

class NanAfter {
 public:
  static constexpr const char* doc = "Residual becomes NaN at t >= t_nan (tests only).";
  static constexpr const char* example = R"({"node": "n0", "t_nan": 1.0})";
  // Evaluated serially by the kernel (tests/unit/test_parallel_assembly.cpp checks the
  // opt-out).
  static constexpr bool concurrent = false;
  static void declare(alula::ParamSpec& p) {
    p.node("node", "the node");
    p.real("t_nan", "s", "time from which the residual is NaN");
  }
  NanAfter(const alula::Params& p, const alula::Host&)
      : node_(p.node("node")), t_nan_(p.real("t_nan")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    if (e.t >= t_nan_) f[0] = std::numeric_limits<double>::quiet_NaN();
  }
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}

 private:
  alula_index node_;
  double t_nan_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(NanAfter, "nan_after")
ALULA_PLUGIN("nan_residual", "0.0.1")
