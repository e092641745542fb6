// Test plugin: the example spring (linear, axial, no damping) whose Jacobian is the
// exact one times a constant factor s (`jacobian_scale`, default 1.5). Newton on it
// converges linearly, the error shrinking by |1 - 1/s| per iteration (1/3 for s = 1.5),
// instead of quadratically: each increment is then only 1/s of the residual over the
// stiffness, so with a load small against the stiffness the static convergence test's
// residual criterion, not its increment criterion, decides when Newton stops. The
// static residual-tolerance test (tests/validation/test_static_convergence.cpp) needs
// exactly that. Declared ALULA_FLAG_APPROXIMATE_JACOBIAN: the conformance harness skips
// its exactness checks and keeps the others.
#include "axial_spring.hpp"

namespace {

class ScaledJacobianSpring {
 public:
  static constexpr const char* doc =
      "Linear axial spring whose Jacobian is scaled by a constant (tests only).";
  static constexpr uint32_t flags = ALULA_FLAG_APPROXIMATE_JACOBIAN |
                                    ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE |
                                    ALULA_FLAG_BALANCED;
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 1000.0, "jacobian_scale": 1.5})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.real("stiffness", "N/m", "axial stiffness k").min(0.0);
    p.real("jacobian_scale", "-", "factor on the exact Jacobian")
        .defaults(1.5)
        .positive();
  }
  ScaledJacobianSpring(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        k_(p.real("stiffness")),
        s_(p.real("jacobian_scale")) {
    if (n1_ == n2_) throw alula::Error("node1 and node2 must differ");
    alula::Vec3 x1, x2;
    alula::Mat3 R;
    host.reference(n1_, x1, R);
    host.reference(n2_, x2, R);
    L0_ = (x2 - x1).norm();
    if (!(L0_ > 0.0)) throw alula::Error("the two nodes coincide");
  }
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.cell_type = ALULA_CELL_LINE;
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    if (!((e.nodes[1].x - e.nodes[0].x).norm() > 0.0))
      throw alula::Recoverable("spring collapsed to zero length");
    alula_test::add_spring_rows(f, alula_test::axial_spring(e, k_, L0_).F);
  }
  // The example spring's exact position block K (damping zero), times s.
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    alula_test::add_spring_block(jw, alpha, s_ * alula_test::axial_spring(e, k_, L0_).K);
  }
  alula::Energy energy(const alula::Eval& e) const {
    const double stretch = (e.nodes[1].x - e.nodes[0].x).norm() - L0_;
    return {0.0, 0.5 * k_ * stretch * stretch};
  }

 private:
  alula_index n1_, n2_;
  double k_, s_, L0_ = 1.0;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(ScaledJacobianSpring, "scaled_jacobian_spring")
ALULA_PLUGIN("test_scaled_jacobian", "0.0.1")
