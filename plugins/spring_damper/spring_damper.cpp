// Spring-damper: a translational spring and damper between attachment points on two
// nodes (README.md has the derivation).
//
// Attachment point i sits at o_i in node i's frame: p_i = x_i + R_i o_i, moving with
// p_i_dot = v_i + w_i x (R_i o_i). With d = p2 - p1, l = |d|, e = d / l,
//     N = k (l - L0) + c e . (p2_dot - p1_dot)
// is the axial force (tension positive) and F = N e. Residual convention (alula/abi.h):
// a node supplies to the element the force the element exerts on it, reversed, so
//     r_F,2 = +F,  r_M,2 = (R2 o2) x F,     r_F,1 = -F,  r_M,1 = -(R1 o1) x F.
// Forces sum to zero and the moments about any point too (F is parallel to d). The
// Jacobian comes from the templated residual by forward-mode AD (exact).
// Potential energy V = 1/2 k (l - L0)^2.
#include <algorithm>
#include <alula/sdk.hpp>
#include <cmath>
#include <type_traits>
#include <utility>

namespace {

using alula::Mat3;
using alula::Vec3;
using alula::Vec3T;

// The scalar of an evaluation (double, or a dual number in the Jacobian pass).
template <class E>
using Scalar =
    typename std::remove_cvref_t<decltype(std::declval<E>().nodes[0].x)>::Scalar;

class SpringDamper {
 public:
  static constexpr const char* doc =
      "Translational linear spring-damper between attachment points (offsets in the "
      "node frames) of two nodes; axial force k (l - L0) + c dl/dt, its moments about "
      "the nodes and the spring's potential energy.";
  // Objective and balanced always; rigid-invariant when L0 is the reference distance
  // (then the reference state is unstressed): added per instance in info().
  static constexpr uint32_t flags = ALULA_FLAG_OBJECTIVE | ALULA_FLAG_BALANCED;
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "offset1": [0.05, 0.02, -0.01],
          "offset2": [-0.03, 0.04, 0.02], "stiffness": 1500.0, "damping": 3.0})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first node");
    p.node("node2", "second node");
    p.vec3("offset1", "m", "attachment point on node 1, node-1 frame")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("offset2", "m", "attachment point on node 2, node-2 frame")
        .defaults({0.0, 0.0, 0.0});
    p.real("stiffness", "N/m", "axial stiffness k").min(0.0);
    p.real("damping", "N s/m", "axial damping c").defaults(0.0).min(0.0);
    p.real("length", "m", "unstretched length L0 (default: the reference distance)")
        .optional()
        .min(0.0);
  }

  SpringDamper(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        o1_(p.vec3("offset1")),
        o2_(p.vec3("offset2")),
        k_(p.real("stiffness")),
        c_(p.real("damping")) {
    if (n1_ == n2_) throw alula::Error("node1 and node2 must differ");
    Vec3 x1, x2;
    Mat3 R1, R2;
    host.reference(n1_, x1, R1);
    host.reference(n2_, x2, R2);
    const double l_ref = ((x2 + R2 * o2_) - (x1 + R1 * o1_)).norm();
    if (p.given("length")) {
      L0_ = p.real("length");
      unstressed_at_reference_ = std::abs(L0_ - l_ref) <= 1e-12 * std::max(1.0, l_ref);
    } else {
      if (!(l_ref > 0.0))
        throw alula::Error(
            "the attachment points coincide at the reference: give 'length'");
      L0_ = l_ref;
      unstressed_at_reference_ = true;
    }
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.cell_type = ALULA_CELL_LINE;
    if (unstressed_at_reference_) i.flags = ALULA_FLAG_RIGID_INVARIANT;
    i.outputs = {{"axial_force", "N", ALULA_OUTPUT_INSTANCE, 1},
                 {"length", "m", ALULA_OUTPUT_INSTANCE, 1}};
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    const Axial<S> a = axial(e);
    const Vec3T<S> F = a.N * a.e;
    const Vec3T<S> M1 = a.r1.cross(F), M2 = a.r2.cross(F);
    for (int i = 0; i < 3; ++i) {
      f[i] -= F[i];
      f[3 + i] -= M1[i];
      f[6 + i] += F[i];
      f[9 + i] += M2[i];
    }
  }

  void output(const alula::Eval& e, std::span<double> out) const {
    const Axial<double> a = axial(e);
    out[0] = a.N;
    out[1] = a.l;
  }

  alula::Energy energy(const alula::Eval& e) const {
    const double s = axial(e).l - L0_;
    return {0.0, 0.5 * k_ * s * s};
  }

 private:
  template <class S>
  struct Axial {
    Vec3T<S> r1, r2, e;  // R_i o_i, unit axis
    S l, N;
  };

  template <class E, class S = Scalar<E>>
  Axial<S> axial(const E& ev) const {
    const auto& n1 = ev.nodes[0];
    const auto& n2 = ev.nodes[1];
    Axial<S> a;
    a.r1 = n1.R * o1_.cast<S>();
    a.r2 = n2.R * o2_.cast<S>();
    const Vec3T<S> d = (n2.x + a.r2) - (n1.x + a.r1);
    using std::sqrt;
    a.l = sqrt(d.squaredNorm());
    if (!(a.l > 0.0)) throw alula::Recoverable("spring-damper collapsed to zero length");
    a.e = d / a.l;
    const Vec3T<S> dv = (n2.v + n2.w.cross(a.r2)) - (n1.v + n1.w.cross(a.r1));
    a.N = k_ * (a.l - L0_) + c_ * a.e.dot(dv);
    return a;
  }

  alula_index n1_, n2_;
  Vec3 o1_, o2_;
  double k_, c_, L0_ = 0.0;
  bool unstressed_at_reference_ = false;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(SpringDamper, "spring_damper")
ALULA_PLUGIN("spring_damper", "1.0.0")
