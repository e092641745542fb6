// Test plugin `test_event_counter`: a contribution with no forces that names event times
// n * period (ABI 1.1 next_event) and counts the event calls it receives, so a test can
// see when the kernel calls them: once at the start, then at each n * period, after the
// output rows of that time. Outputs: `events` (calls so far), `last_event_time`.
// `bad_next_event`: next_event returns t itself, which the kernel must refuse.
#include <alula/sdk.hpp>

#include <cmath>

namespace {

class EventCounter {
 public:
  static constexpr const char* doc =
      "Test: names events every `period` seconds and counts the event calls.";
  static constexpr const char* example = R"({"node": "n0", "period": 0.01})";
  static void declare(alula::ParamSpec& p) {
    p.node("node", "the node it sits on (no forces)");
    p.real("period", "s", "time between events").positive();
    p.boolean("bad_next_event", "next_event returns t itself").defaults(false);
  }
  EventCounter(const alula::Params& p, const alula::Host&)
      : node_(p.node("node")),
        period_(p.real("period")),
        bad_(p.boolean("bad_next_event")) {}

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.outputs = {{"events", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"last_event_time", "s", ALULA_OUTPUT_INSTANCE, 1}};
    return i;
  }
  void residual(const alula::Eval&, std::span<double>) const {}
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}

  // The grid n * period from the integer n, never an accumulated sum.
  double next_event(double t) const {
    if (bad_) return t;
    const double n = std::floor(t / period_ + 1e-9);
    return (n + 1.0) * period_;
  }
  void event(const alula::Eval& e) {
    ++events_;
    last_ = e.t;
  }
  void output(const alula::Eval&, std::span<double> v) const {
    v[0] = static_cast<double>(events_);
    v[1] = last_;
  }

 private:
  alula_index node_;
  double period_;
  bool bad_;
  long events_ = 0;
  double last_ = -1.0;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(EventCounter, "test_event_counter")
ALULA_PLUGIN("test_event_counter", "1.0.0")
