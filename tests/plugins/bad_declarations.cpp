// Test plugin: a type whose declarations break the grammar every command holds a
// plugin to (issue 20: `plugins`, `describe`, `schema`, `validate` and `run` accepted
// them; only conformance refused). Built three times:
//   BAD_PARAM_NAME   a parameter named "Stiffness" (not [a-z][a-z0-9_]*)
//   DUPLICATE_PARAM  the parameter "k" declared twice
//   BAD_TYPE_NAME    the type named "Bad-Spring"
#include <alula/sdk.hpp>

namespace {

class Declared {
 public:
  static constexpr const char* doc = "Declares what the loader refuses (tests only).";
  static constexpr const char* example = R"({"node": "n0"})";
  static void declare(alula::ParamSpec& p) {
    p.node("node", "the node");
#if defined(BAD_PARAM_NAME)
    p.real("Stiffness", "N/m", "a name with a capital").defaults(1.0);
#elif defined(DUPLICATE_PARAM)
    p.real("k", "N/m", "first").defaults(1.0);
    p.real("k", "N/m", "second").defaults(2.0);
#endif
  }
  Declared(const alula::Params& p, const alula::Host&) : node_(p.node("node")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    return i;
  }
  void residual(const alula::Eval&, std::span<double>) const {}
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}

 private:
  alula_index node_;
};

}  // namespace

#if defined(BAD_TYPE_NAME)
ALULA_REGISTER_CONTRIBUTION(Declared, "Bad-Spring")
#else
ALULA_REGISTER_CONTRIBUTION(Declared, "declared")
#endif
ALULA_PLUGIN("test_bad_declarations", "0.0.1")
