// Test plugin: the example spring with one deliberately wrong Jacobian entry (rows of
// node 1's force y, column of node 0's position x: 5 % of the stiffness too much). The
// conformance harness must name that block and DOF; everything else is right.
#include "axial_spring.hpp"

namespace {

class WrongJacobianSpring {
 public:
  static constexpr const char* doc = "Spring with one wrong Jacobian entry (tests only).";
  static constexpr uint32_t flags =
      ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE | ALULA_FLAG_BALANCED;
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 1000.0})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.real("stiffness", "N/m", "axial stiffness").min(0.0);
  }
  WrongJacobianSpring(const alula::Params& p, const alula::Host& host)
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
    alula_test::add_spring_rows(f, alula_test::axial_spring(e, k_, L0_).F);
  }
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    alula_test::add_spring_block(jw, alpha, alula_test::axial_spring(e, k_, L0_).K);
    jw.add(alula::row_of(1, 1), alula::col_of(0, alula::kColX), alpha * 0.05 * k_);
  }

 private:
  alula_index n1_, n2_;
  double k_, L0_ = 1.0;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(WrongJacobianSpring, "wrong_jacobian_spring")
ALULA_PLUGIN("test_wrong_jacobian", "0.0.1")
