// clamp: one node held at a fixed position and orientation, or carried by a prescribed
// rotation about a fixed axis (the flapping root of a wing or a plate).
//
// Equations (6). With x0, R0 the clamped position and orientation (default: the node's
// reference ones) and, when an angle drive beta(t) is given, the rotation
// Q(t) = exp(beta(t) n) about the unit axis n through the pivot c,
//     xc(t) = c + Q(t) (x0 - c),   Rc(t) = Q(t) R0       (without a drive: x0, R0)
//     g_0..2 = x - xc(t)
//     g_3..5 = phi = log(R Rc^T)          (rotation from Rc to R, global components)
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
// rows (dg/dt, d2g/dt2 along the node motion and in time, through the drive's value and
// two rates) from it: see alula/ad_jacobian.hpp. The gradient G does not depend on the
// drive, so the reactions keep their meaning; their power -(lambda_f . v + moment . w)
// is the work rate of the prescribed motion.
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
      "ones), or carries it by a prescribed rotation angle(t) about a fixed axis through "
      "a pivot. Six equations g = [x - xc(t); log(R Rc(t)^T)]; the multipliers are the "
      "force and the moment the node applies to the clamp (global components).";
  static constexpr const char* example =
      R"j({"node": "n3", "axis": [0, 1, 0], "pivot": [0, 0, 0], "angle": "0.3*sin(2*pi*t)"})j";

  static void declare(alula::ParamSpec& p) {
    p.node("node", "the clamped node");
    p.vec3("position", "m", "clamped position x0, global (default: the reference one)")
        .optional();
    p.vec3("orientation", "rad",
           "clamped orientation R0 as a rotation vector, global (default: the reference "
           "one)")
        .optional();
    p.vec3("axis", "", "axis n of the prescribed rotation, global (normalised)")
        .optional();
    p.vec3("pivot", "m", "a point c on the rotation axis, global").defaults({0, 0, 0});
    p.drive("angle", "prescribed rotation beta(t) about the axis, rad (needs axis)")
        .optional();
  }

  Clamp(const alula::Params& p, const alula::Host& host)
      : host_(host), node_(p.node("node")) {
    host.reference(node_, x0_, R0_);
    if (p.given("position")) x0_ = p.vec3("position");
    if (p.given("orientation")) R0_ = alula::so3::exp(p.vec3("orientation"));
    if (p.given("angle") != p.given("axis"))
      throw alula::Error(p.given("angle") ? "'angle' is given without 'axis'"
                                          : "'axis' is given without 'angle'");
    if (p.given("pivot") && !p.given("angle"))
      throw alula::Error(
          "'pivot' is given without a prescribed rotation ('axis', 'angle')");
    if (p.given("angle")) {
      const Vec3 n = p.vec3("axis");
      if (!(n.norm() > 0.0)) throw alula::Error("'axis' must not be zero");
      axis_ = n.normalized();
      pivot_ = p.vec3("pivot");
      angle_ = p.drive("angle");
      driven_ = true;
    }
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
    Mat3T<S> Rc = R0_.cast<S>();
    Vec3T<S> xc = x0_.cast<S>();
    if (driven_) {
      const auto t = alula::ad::time_of(e);
      const alula::DriveValue d = host_.drive(angle_, alula::ad::value(t), e.lambda);
      const S beta = alula::ad::drive_value(t, d.value, d.rate, d.second_rate);
      const Mat3T<S> Q = alula::so3::exp(Vec3T<S>(axis_.cast<S>() * beta));
      Rc = Q * R0_;
      xc = pivot_ + Q * (x0_ - pivot_);
    }
    const Mat3T<S> D = n.R * Rc.transpose();
    const Vec3T<S> phi = alula::so3::log(D);
    const Vec3T<S> lambda_f(e.q[0], e.q[1], e.q[2]);
    const Vec3T<S> lambda_m(e.q[3], e.q[4], e.q[5]);
    const Vec3T<S> moment =
        alula::so3::tangent_inverse(phi).transpose() * lambda_m;  // Gamma^{-T} lambda_m
    for (int i = 0; i < 3; ++i) {
      f[i] += lambda_f[i];
      f[3 + i] += moment[i];
      f[6 + i] = n.x[i] - xc[i];
      f[9 + i] = phi[i];
    }
  }

 private:
  alula::Host host_;
  alula_index node_;
  Vec3 x0_;
  Mat3 R0_;
  bool driven_ = false;
  Vec3 axis_ = Vec3::UnitZ(), pivot_ = Vec3::Zero();
  alula_index angle_ = 0;
};

}  // namespace

ALULA_REGISTER_CONSTRAINT(Clamp, "clamp")
ALULA_PLUGIN("clamp", "1.0.0")
