// clamp: one node held at a fixed position and orientation.
//
// Equations (6). With x0, R0 the clamped position and orientation (default: the node's
// reference ones),
//     g_0..2 = x - x0
//     g_3..5 = phi = log(R R0^T)          (rotation from R0 to R, global components)
// log() is the principal logarithm (|phi| <= pi), smooth wherever the node is within a
// half turn of R0, which every state the clamp holds is.
//
// Constraint gradient G = dg/d(x, theta_delta) (spatial virtual rotations,
// delta R R^T = [theta_delta x]). A virtual rotation turns R R0^T into
// exp(theta_delta) exp(phi), whose logarithm is phi + Gamma^{-1}(phi) theta_delta to
// first order (alula/rotation.hpp), so
//     G = [ I  0 ; 0  Gamma^{-1}(phi) ].
// Reactions, node rows += G^T lambda:
//     force row  += lambda_f                  (q 0..2)
//     moment row += Gamma^{-T}(phi) lambda_m  (q 3..5)
// At a consistent state phi = 0 and Gamma^{-1} = I: lambda_f and lambda_m are then the
// force and the moment (about the node, global components) the node applies to the
// clamp; the clamp applies -lambda_f, -lambda_m to the node.
//
// The SDK differentiates residual_t (exact Jacobian) and forms the level-1 and level-2
// rows (dg/dt, d2g/dt2 along the node motion) from it: see alula/ad_jacobian.hpp.
#include <alula/sdk.hpp>

namespace {

using alula::Mat3;
using alula::Mat3T;
using alula::Vec3;
using alula::Vec3T;

class Clamp {
 public:
  static constexpr const char* doc =
      "Clamp: holds a node at a fixed position and orientation (default: its reference "
      "ones). Six equations g = [x - x0; log(R R0^T)]; the multipliers are the force and "
      "the moment the node applies to the clamp (global components).";
  static constexpr const char* example = R"({"node": "n3"})";

  static void declare(alula::ParamSpec& p) {
    p.node("node", "the clamped node");
    p.vec3("position", "m", "clamped position x0, global (default: the reference one)")
        .optional();
    p.vec3("orientation", "rad",
           "clamped orientation R0 as a rotation vector, global (default: the reference "
           "one)")
        .optional();
  }

  Clamp(const alula::Params& p, const alula::Host& host) : node_(p.node("node")) {
    host.reference(node_, x0_, R0_);
    if (p.given("position")) x0_ = p.vec3("position");
    if (p.given("orientation")) R0_ = alula::so3::exp(p.vec3("orientation"));
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.n_internal = 6;
    i.cell_type = ALULA_CELL_VERTEX;
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    const auto& n = e.nodes[0];
    const Mat3T<S> D = n.R * R0_.transpose();
    const Vec3T<S> phi = alula::so3::log(D);
    const Vec3T<S> lambda_f(e.q[0], e.q[1], e.q[2]);
    const Vec3T<S> lambda_m(e.q[3], e.q[4], e.q[5]);
    const Vec3T<S> moment =
        alula::so3::tangent_inverse(phi).transpose() * lambda_m;  // Gamma^{-T} lambda_m
    for (int i = 0; i < 3; ++i) {
      f[i] += lambda_f[i];
      f[3 + i] += moment[i];
      f[6 + i] = n.x[i] - x0_[i];
      f[9 + i] = phi[i];
    }
  }

 private:
  alula_index node_;
  Vec3 x0_;
  Mat3 R0_;
};

}  // namespace

ALULA_REGISTER_CONSTRAINT(Clamp, "clamp")
ALULA_PLUGIN("clamp", "1.0.0")
