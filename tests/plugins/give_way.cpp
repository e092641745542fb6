// Test plugin: a contribution that adds nothing to the equations but reports a
// recoverable failure (alula::Recoverable) at every static evaluation beyond a load
// parameter, as a structure that gives way would. Load control then closes in on that
// load with ever smaller steps and never passes it: the static path's watchdog must end
// the run (test_cli_reliability).
#include <alula/sdk.hpp>

namespace {

class GiveWay {
 public:
  static constexpr const char* doc =
      "Fails recoverably at every static evaluation with lambda > limit; adds no force "
      "(tests only).";
  static constexpr const char* example = R"({"node": "n0", "limit": 0.5})";
  static void declare(alula::ParamSpec& p) {
    p.node("node", "any node (the instance needs one)");
    p.real("limit", "", "the load parameter beyond which every evaluation fails");
  }
  GiveWay(const alula::Params& p, const alula::Host&)
      : node_(p.node("node")), limit_(p.real("limit")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    return i;
  }
  void residual(const alula::Eval& e, std::span<double>) const { check(e); }
  void jacobian(const alula::Eval& e, double, double,
                const alula::JacobianWriter&) const {
    check(e);
  }

 private:
  void check(const alula::Eval& e) const {
    if (e.analysis == ALULA_ANALYSIS_STATIC && e.lambda > limit_)
      throw alula::Recoverable("give_way: beyond the limit load");
  }
  alula_index node_;
  double limit_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(GiveWay, "give_way")
ALULA_PLUGIN("test_give_way", "0.0.1")
