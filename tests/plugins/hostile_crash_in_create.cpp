// Hostile test plugin: loads cleanly, then its instance constructor (the create hook)
// writes through a null pointer: SIGSEGV while the model is built. `alula run` and
// `validate` must name the instance, its type and this file as they die
// (test_cli_hostile). In a directory of its own, off every other test's search path.
#include <alula/sdk.hpp>

namespace {

class CrashInCreate {
 public:
  static constexpr const char* doc = "Create writes through a null pointer (tests only).";
  static constexpr const char* example = R"({"node": "n0"})";
  static void declare(alula::ParamSpec& p) { p.node("node", "the node"); }
  CrashInCreate(const alula::Params& p, const alula::Host&) : node_(p.node("node")) {
    // volatile pointer and target: the compiler can neither see the null nor drop the
    // store.
    volatile int* volatile nowhere = nullptr;
    *nowhere = static_cast<int>(node_);
  }
  alula::InstanceInfo info() const { return {}; }
  void residual(const alula::Eval&, std::span<double>) const {}
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}

 private:
  alula_index node_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(CrashInCreate, "crash_in_create")
ALULA_PLUGIN("test_hostile_crash_in_create", "0.0.1")
