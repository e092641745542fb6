// Test plugin: sends its own process a signal at the first accepted step that reaches
// a given time (or load parameter, in statics), so a test kills or interrupts a run at a
// known point (issue 19: what a run keeps when it is killed or interrupted). Adds nothing
// to the equations.
#include <alula/sdk.hpp>
#include <csignal>
#include <cstdlib>

namespace {

class SignalAt {
 public:
  static constexpr const char* doc =
      "Raises a signal (9 SIGKILL, 15 SIGTERM, 2 SIGINT) at the first accepted step with "
      "t >= time (lambda >= time in statics), in a process whose environment has "
      "ALULA_TEST_SIGNAL_AT; no force "
      "(tests only).";
  static constexpr const char* example = R"({"node": "n0", "time": 1e9, "signal": 15})";
  static void declare(alula::ParamSpec& p) {
    p.node("node", "any node (the instance needs one)");
    p.real("time", "s", "the step at or after which the signal is raised (t, or lambda)");
    p.integer("signal", "the signal number").defaults(15.0).min(1.0).max(64.0);
  }
  SignalAt(const alula::Params& p, const alula::Host&)
      : node_(p.node("node")),
        time_(p.real("time")),
        signal_(static_cast<int>(p.integer("signal"))) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    return i;
  }
  void residual(const alula::Eval&, std::span<double>) const {}
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}
  // Saved in checkpoints, so a run resumed after its signal does not raise it again.
  std::size_t state_size() const { return 1; }
  void save(std::span<std::byte> b) const {
    b[0] = raised_ ? std::byte{1} : std::byte{0};
  }
  void load(std::span<const std::byte> b) { raised_ = b[0] != std::byte{0}; }
  void commit(const alula::Eval& e) {
    const double x = e.analysis == ALULA_ANALYSIS_STATIC ? e.lambda : e.t;
    if (!raised_ && armed_ && x >= time_) {
      raised_ = true;
      std::raise(signal_);
    }
  }

 private:
  alula_index node_;
  double time_;
  int signal_;
  bool raised_ = false;
  // Only a process started with ALULA_TEST_SIGNAL_AT in its environment raises: the
  // same config then runs uninterrupted, or resumes past the time, without it.
  bool armed_ = std::getenv("ALULA_TEST_SIGNAL_AT") != nullptr;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(SignalAt, "signal_at")
ALULA_PLUGIN("test_signal_at", "0.0.1")
