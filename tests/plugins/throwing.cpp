// Test plugin: a contribution whose constructor throws (the kernel must report the
// message with the config pointer and never crash).
#include <alula/sdk.hpp>

namespace {

class Thrower {
 public:
  static constexpr const char* doc = "Throws from its constructor (tests only).";
  static constexpr const char* example = R"({"node": "n0"})";
  static void declare(alula::ParamSpec& p) { p.node("node", "the node"); }
  Thrower(const alula::Params&, const alula::Host&) {
    throw std::runtime_error("thrower: deliberate failure in the constructor");
  }
  alula::InstanceInfo info() const { return {}; }
  void residual(const alula::Eval&, std::span<double>) const {}
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(Thrower, "thrower")
ALULA_PLUGIN("throwing", "0.0.1")
