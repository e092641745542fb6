// Test plugin: mistakes the conformance checks added for issue 20 catch and the older
// ones did not (test_conformance.cpp, docs/conformance.md).
//
// Equations that pass every pointwise check (their Jacobians are exact for their
// residuals) but that the IDA smoke run cannot integrate (smoke_ida):
//   index3_rod          a rigid rod as a contribution: an algebraic multiplier lambda,
//                       node rows G^T lambda and the internal row |x1 - x0| - L0 = 0, an
//                       index-3 DAE (the kernel integrates such a thing only as a
//                       constraint, GGL)
//   level1_sign_hinge   x1 - x0 held constant (a constraint) whose level-1 row is
//                       v1 + v0 instead of its time derivative v1 - v0
//   level2_sign_hinge   the same with the level-2 row a1 + a0 instead of a1 - a0 (NOT
//                       caught: the level-2 rows only seed IDA's initial accelerations)
// A dashpot deflection declared algebraic (algebraic_rates):
//   algebraic_dashpot   a Maxwell element (spring k and dashpot c in series): the
//                       dashpot deflection q has the rate equation c q' = k (l - L0 - q),
//                       but is declared ALGEBRAIC (the C++ SDK refuses a missing
//                       internal_class at create; a C plugin's NULL is algebraic too)
// A small wrong block beside a stiff one (the jacobian check's per-block normalisation):
//   weak_damper_sign    a 1e4 N/m axial spring and a 1e-5 N s/m damper on the relative
//                       velocity, the damper's node-0-force x node-1-velocity block
//                       written with the wrong sign: 2e-5 against the instance's 1e4
//                       (2e-9, below the limit when every entry was divided by the
//                       largest one); "wrong_sign": false is the right damper, whose
//                       blocks must pass although the residual (500 N) rounds at 1e-10 of
//                       their 1e-5
#include <alula/sdk.hpp>

namespace {

using alula::Mat3;
using alula::Vec3;

alula::Vec3 reference_difference(const alula::Host& host, alula_index n1,
                                 alula_index n2) {
  Vec3 x1, x2;
  Mat3 R;
  host.reference(n1, x1, R);
  host.reference(n2, x2, R);
  return x2 - x1;
}

class Index3Rod {
 public:
  static constexpr const char* doc =
      "Rigid rod written as a contribution with an algebraic multiplier (tests only: "
      "an index-3 DAE).";
  static constexpr uint32_t flags =
      ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE | ALULA_FLAG_BALANCED;
  static constexpr const char* example = R"({"node1": "n0", "node2": "n1"})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
  }
  Index3Rod(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")), n2_(p.node("node2")) {
    L0_ = reference_difference(host, n1_, n2_).norm();
  }
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.n_internal = 1;
    i.internal_class = {ALULA_INTERNAL_ALGEBRAIC};
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    const Vec3 d = e.nodes[1].x - e.nodes[0].x;
    const double l = d.norm();
    const Vec3 F = e.q[0] * d / l;
    alula::map3(f, alula::row_of(0, 0)) -= F;
    alula::map3(f, alula::row_of(1, 0)) += F;
    f[12] = l - L0_;
  }
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    const Vec3 d = e.nodes[1].x - e.nodes[0].x;
    const double l = d.norm();
    const Vec3 u = d / l;
    const Mat3 K = e.q[0] * (Mat3::Identity() - u * u.transpose()) / l;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        jw.add_block(alula::row_of(r, 0), alula::col_of(c, alula::kColX),
                     ((r == c) ? alpha : -alpha) * K);
    for (int i = 0; i < 3; ++i) {
      jw.add(alula::row_of(0, i), 24, -alpha * u[i]);
      jw.add(alula::row_of(1, i), 24, alpha * u[i]);
      jw.add(12, alula::col_of(0, alula::kColX + i), -alpha * u[i]);
      jw.add(12, alula::col_of(1, alula::kColX + i), alpha * u[i]);
    }
  }

 private:
  alula_index n1_, n2_;
  double L0_ = 1.0;
};

// g = x2 - x1 - d0 (three equations); its level-1 and level-2 rows with a sign flipped
// on node 1 when the variant says so. Node rows: the reactions G^T lambda of g at every
// level.
template <int WrongLevel>
class SignHinge {
 public:
  static constexpr const char* doc =
      "Two nodes kept at a constant offset, with a level-1 or level-2 row that is not "
      "the time derivative of the one below (tests only).";
  static constexpr const char* example = R"({"node1": "n1", "node2": "n2"})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first node");
    p.node("node2", "second node");
  }
  SignHinge(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        d0_(reference_difference(host, n1_, n2_)) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.n_internal = 3;
    return i;
  }
  // The sign of node 1's term at a level: -1 (right), +1 where the variant is wrong.
  static double s1(int level) { return level == WrongLevel ? 1.0 : -1.0; }

  void residual(const alula::Eval& e, std::span<double> f) const {
    const Vec3 lambda(e.q[0], e.q[1], e.q[2]);
    alula::map3(f, alula::row_of(0, 0)) -= lambda;
    alula::map3(f, alula::row_of(1, 0)) += lambda;
    const auto& a = e.nodes[0];
    const auto& b = e.nodes[1];
    Vec3 g;
    if (e.level == 0)
      g = b.x - a.x - d0_;
    else if (e.level == 1)
      g = b.v + s1(1) * a.v;
    else
      g = b.a + s1(2) * a.a;
    alula::map3(f, 12) += g;
  }
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    for (int i = 0; i < 3; ++i) {
      jw.add(alula::row_of(0, i), 24 + i, -alpha);
      jw.add(alula::row_of(1, i), 24 + i, alpha);
      const alula_index c = e.level == 0 ? alula::kColX : alula::kColV;
      jw.add(12 + i, alula::col_of(0, c + i), s1(e.level) * alpha);
      jw.add(12 + i, alula::col_of(1, c + i), alpha);
    }
  }

 private:
  alula_index n1_, n2_;
  Vec3 d0_;
};

// Maxwell element: node force k (l - L0 - q) u, internal row c q' - k (l - L0 - q).
class AlgebraicDashpot {
 public:
  static constexpr const char* doc =
      "Spring and dashpot in series whose dashpot deflection is declared algebraic "
      "(tests only).";
  static constexpr uint32_t flags =
      ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE | ALULA_FLAG_BALANCED;
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 1000.0, "damping": 20.0})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.real("stiffness", "N/m", "spring stiffness k").positive();
    p.real("damping", "N s/m", "dashpot coefficient c").positive();
  }
  AlgebraicDashpot(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        k_(p.real("stiffness")),
        c_(p.real("damping")) {
    L0_ = reference_difference(host, n1_, n2_).norm();
  }
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.n_internal = 1;
    i.internal_class = {ALULA_INTERNAL_ALGEBRAIC};  // the mistake: it has a rate
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    const Vec3 d = e.nodes[1].x - e.nodes[0].x;
    const double l = d.norm();
    const double N = k_ * (l - L0_ - e.q[0]);
    alula::map3(f, alula::row_of(0, 0)) -= N * d / l;
    alula::map3(f, alula::row_of(1, 0)) += N * d / l;
    f[12] = c_ * e.q_dot[0] - N;
  }
  void jacobian(const alula::Eval& e, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    const Vec3 d = e.nodes[1].x - e.nodes[0].x;
    const double l = d.norm();
    const Vec3 u = d / l;
    const double N = k_ * (l - L0_ - e.q[0]);
    const Mat3 K =
        k_ * u * u.transpose() + N * (Mat3::Identity() - u * u.transpose()) / l;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        jw.add_block(alula::row_of(r, 0), alula::col_of(c, alula::kColX),
                     ((r == c) ? alpha : -alpha) * K);
    for (int i = 0; i < 3; ++i) {
      jw.add(alula::row_of(0, i), 24, alpha * k_ * u[i]);
      jw.add(alula::row_of(1, i), 24, -alpha * k_ * u[i]);
      jw.add(12, alula::col_of(0, alula::kColX + i), alpha * k_ * u[i]);
      jw.add(12, alula::col_of(1, alula::kColX + i), -alpha * k_ * u[i]);
    }
    jw.add(12, 24, alpha * k_ + beta * c_);
  }

 private:
  alula_index n1_, n2_;
  double k_, c_, L0_ = 1.0;
};

// Axial spring k and an isotropic damper c on the relative velocity: node 1 gets
// F = k (l - L0) u + c (v2 - v1), node 0 -F.
class WeakDamperSign {
 public:
  static constexpr const char* doc =
      "Stiff spring with a weak damper whose Jacobian block has the wrong sign (tests "
      "only).";
  static constexpr uint32_t flags = ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE;
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 1.0e4, "damping": 1.0e-5})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.real("stiffness", "N/m", "axial stiffness k").positive();
    p.real("damping", "N s/m", "damping c of the relative velocity").positive();
    p.boolean("wrong_sign", "write the damper block with the wrong sign (false: right)")
        .defaults(true);
  }
  WeakDamperSign(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        k_(p.real("stiffness")),
        c_(p.real("damping")),
        wrong_(p.boolean("wrong_sign")) {
    L0_ = reference_difference(host, n1_, n2_).norm();
  }
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    const Vec3 d = e.nodes[1].x - e.nodes[0].x;
    const double l = d.norm();
    const Vec3 F = k_ * (l - L0_) * d / l + c_ * (e.nodes[1].v - e.nodes[0].v);
    alula::map3(f, alula::row_of(0, 0)) -= F;
    alula::map3(f, alula::row_of(1, 0)) += F;
  }
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    const Vec3 d = e.nodes[1].x - e.nodes[0].x;
    const double l = d.norm();
    const Vec3 u = d / l;
    const Mat3 K = k_ * u * u.transpose() +
                   k_ * (l - L0_) * (Mat3::Identity() - u * u.transpose()) / l;
    const Mat3 C = c_ * Mat3::Identity();
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        const double s = (r == c) ? alpha : -alpha;
        jw.add_block(alula::row_of(r, 0), alula::col_of(c, alula::kColX), s * K);
        // The mistake: the block of node 0's force in node 1's velocity gets +C.
        const double sc = (wrong_ && r == 0 && c == 1) ? alpha : s;
        jw.add_block(alula::row_of(r, 0), alula::col_of(c, alula::kColV), sc * C);
      }
    }
  }

 private:
  alula_index n1_, n2_;
  double k_, c_, L0_ = 1.0;
  bool wrong_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(Index3Rod, "index3_rod")
ALULA_REGISTER_CONSTRAINT(SignHinge<1>, "level1_sign_hinge")
ALULA_REGISTER_CONSTRAINT(SignHinge<2>, "level2_sign_hinge")
ALULA_REGISTER_CONTRIBUTION(AlgebraicDashpot, "algebraic_dashpot")
ALULA_REGISTER_CONTRIBUTION(WeakDamperSign, "weak_damper_sign")
ALULA_PLUGIN("test_conformance_bugs", "0.0.1")
