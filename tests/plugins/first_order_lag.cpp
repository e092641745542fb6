// Test plugin: one differential internal unknown with its own rate equation and no
// force on its node, tau q' + q = 0, so q(t) = q(0) exp(-t / tau): the initial values of
// internal unknowns from the config ("initial_internal") and the probes of internal
// unknowns have an analytic answer (issue 20). "lag_without_class" is the same type
// without internal_class, the mistake the C++ SDK now refuses.
#include <alula/sdk.hpp>

namespace {

template <bool kDeclareClass>
class Lag {
 public:
  static constexpr const char* doc =
      "tau q' + q = 0 on one internal unknown q; no force (tests only).";
  static constexpr const char* example = R"({"node": "n0", "tau": 0.5})";
  static void declare(alula::ParamSpec& p) {
    p.node("node", "any node (the instance needs one)");
    p.real("tau", "s", "time constant").positive();
  }
  Lag(const alula::Params& p, const alula::Host&)
      : node_(p.node("node")), tau_(p.real("tau")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.n_internal = 1;
    if constexpr (kDeclareClass) i.internal_class = {ALULA_INTERNAL_DIFFERENTIAL};
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    f[6] = tau_ * e.q_dot[0] + e.q[0];
  }
  void jacobian(const alula::Eval&, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    jw.add(6, 12, alpha + beta * tau_);
  }

 private:
  alula_index node_;
  double tau_;
};

using DeclaredLag = Lag<true>;
using UndeclaredLag = Lag<false>;

}  // namespace

ALULA_REGISTER_CONTRIBUTION(DeclaredLag, "first_order_lag")
ALULA_REGISTER_CONTRIBUTION(UndeclaredLag, "lag_without_class")
ALULA_PLUGIN("test_first_order_lag", "0.0.1")
