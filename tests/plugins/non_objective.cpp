// Test plugin: declares OBJECTIVE, but its force acts along a fixed global direction
// (x), N = k (l - L0): zero when moved rigidly and with an exact Jacobian, yet the
// force does not turn with a superposed rotation. The harness must fail objectivity.
#include <alula/sdk.hpp>

namespace {

class NonObjectiveSpring {
 public:
  static constexpr const char* doc = "Force along a fixed global axis (tests only).";
  static constexpr uint32_t flags = ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE;
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 1000.0})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.real("stiffness", "N/m", "stiffness").min(0.0);
  }
  NonObjectiveSpring(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")), n2_(p.node("node2")), k_(p.real("stiffness")) {
    alula::Vec3 x1, x2;
    alula::Mat3 R;
    host.reference(n1_, x1, R);
    host.reference(n2_, x2, R);
    L0_ = (x2 - x1).norm();
  }
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    const double l = (e.nodes[1].x - e.nodes[0].x).norm();
    f[alula::row_of(1, 0)] += k_ * (l - L0_);
    f[alula::row_of(0, 0)] -= k_ * (l - L0_);
  }
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    const alula::Vec3 d = e.nodes[1].x - e.nodes[0].x;
    const alula::Vec3 g = alpha * k_ * d / d.norm();  // d(k (l - L0)) / dx2
    for (int c = 0; c < 3; ++c) {
      jw.add(alula::row_of(1, 0), alula::col_of(1, alula::kColX) + c, g[c]);
      jw.add(alula::row_of(1, 0), alula::col_of(0, alula::kColX) + c, -g[c]);
      jw.add(alula::row_of(0, 0), alula::col_of(1, alula::kColX) + c, -g[c]);
      jw.add(alula::row_of(0, 0), alula::col_of(0, alula::kColX) + c, g[c]);
    }
  }

 private:
  alula_index n1_, n2_;
  double k_, L0_ = 1.0;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(NonObjectiveSpring, "non_objective_spring")
ALULA_PLUGIN("test_non_objective", "0.0.1")
