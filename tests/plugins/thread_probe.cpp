// Test plugin: a contribution whose residual reports the OpenMP team size a region opened
// from its hook would get (omp_get_max_threads()) as a force along x, so a test can see
// whether the kernel's choice of a serial assembly pass reaches the plugins' own OpenMP
// regions (tests/unit/test_parallel_assembly.cpp).
#include <omp.h>

#include <alula/sdk.hpp>

namespace {

class ThreadProbe {
 public:
  static constexpr const char* doc =
      "Residual f_x = omp_get_max_threads() in the hook (tests only).";
  static constexpr const char* example = R"({"node": "n0"})";
  // Serial, like a coupling whose model runs its own OpenMP loops.
  static constexpr bool concurrent = false;
  static void declare(alula::ParamSpec& p) { p.node("node", "the node"); }
  ThreadProbe(const alula::Params& p, const alula::Host&) : node_(p.node("node")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    return i;
  }
  void residual(const alula::Eval&, std::span<double> f) const {
    f[0] = static_cast<double>(omp_get_max_threads());
  }
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}

 private:
  alula_index node_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(ThreadProbe, "thread_probe")
ALULA_PLUGIN("thread_probe", "0.0.1")
