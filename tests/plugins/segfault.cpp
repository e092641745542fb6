// Test plugin: creates fine, then its residual writes through a null pointer. The
// harness must report every check that evaluates it as crashed (signal 11), and still
// run the others.
#include <alula/sdk.hpp>

namespace {

class SegfaultSpring {
 public:
  static constexpr const char* doc = "Residual dereferences a null pointer (tests only).";
  static constexpr const char* example = R"({"node": "n0"})";
  static void declare(alula::ParamSpec& p) { p.node("node", "the node"); }
  SegfaultSpring(const alula::Params& p, const alula::Host&) : node_(p.node("node")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    return i;
  }
  void residual(const alula::Eval&, std::span<double> f) const {
    // volatile pointer and target: the compiler can neither see the null (and turn the
    // store into a trap) nor drop the store.
    volatile double* volatile nowhere = nullptr;
    *nowhere = static_cast<double>(f.size());
  }
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}

 private:
  alula_index node_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(SegfaultSpring, "segfault_spring")
ALULA_PLUGIN("test_segfault", "0.0.1")
