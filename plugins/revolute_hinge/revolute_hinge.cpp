// revolute_hinge: a spherical hinge whose relative rotation is only about one axis,
// optionally driven.
//
// Frames. Node n carries an attachment offset o_n and a hinge-frame orientation Q_n,
// both in its own frame: the hinge point seen from node n is p_n = x_n + r_n,
// r_n = R_n o_n, and the hinge frames are A = R1 Q1 and B = R2 Q2 (columns a_k, b_k,
// global). The hinge axis is the z axis of each frame.
// Defaults: o1 = 0, Q1 = I; o2 and Q2 such that the constraint holds at the reference
// with the two hinge frames coinciding there:
//     o2 = R2_0^T (x1_0 + R1_0 o1 - x2_0),   Q2 = R2_0^T R1_0 Q1.
//
// Equations (5, or 6 with a driven angle).
//     g_0..2 = p1 - p2                        (the spherical hinge)
//     g_3    = a1 . b3,   g_4 = a2 . b3       (b3 stays normal to a1 and a2: b3 = a3)
//     g_5    = atan2(u2 . b1, u1 . b1),       (the angle error, driven hinges only)
//              u1 = c a1 + s a2, u2 = c a2 - s a1, c = cos theta_d(t), s = sin theta_d(t)
// When b3 = a3, b1 = cos(theta) a1 + sin(theta) a2 with theta the hinge angle (the
// rotation of B relative to A about the axis, B = A exp(theta e_z)), and
// u1 . b1 = cos(theta - theta_d), u2 . b1 = sin(theta - theta_d): g_5 is the angle
// error wrapped to (-pi, pi], so a drive may turn through any number of revolutions.
//
// Constraint gradient (spatial virtual rotations: delta a = theta1 x a,
// delta b = theta2 x b, delta r_n = theta_n x r_n).
//     spherical:  dg = dx1 - [r1 x] theta1 - dx2 + [r2 x] theta2
//     g_3:        dg = (a1 x b3) . (theta1 - theta2);  g_4 likewise with a2
//     g_5:        dg = k . (theta1 - theta2),  k = ((X u2 - Y u1) x b1) / (X^2 + Y^2),
//                 X = u1 . b1, Y = u2 . b1
// Reactions, node rows += G^T lambda:
//     node 1: force += l_s, moment += r1 x l_s + l3 (a1 x b3) + l4 (a2 x b3) + l5 k
//     node 2: force -= l_s, moment -= r2 x l_s + l3 (a1 x b3) + l4 (a2 x b3) + l5 k
// At a consistent state b3 = a3, so a1 x b3 = -a2, a2 x b3 = a1 and k = -a3. The
// hinge then applies to node 2 the force l_s (at p2) and the moment
// l4 a1 - l3 a2 - l5 a3 (node 1 the opposite): l_s is the force node 1 transmits to
// node 2 (N), l4 and -l3 the moments about a1 and a2 that it transmits (N m), and -l5
// the driving moment about the axis a3 that the hinge applies to node 2 (N m).
#include <alula/sdk.hpp>

namespace {

using alula::Mat3;
using alula::Mat3T;
using alula::Vec3;
using alula::Vec3T;

class RevoluteHinge {
 public:
  static constexpr const char* doc =
      "Revolute hinge: a spherical hinge (points x_n + R_n o_n coincide) that also keeps "
      "the z axes of the hinge frames A = R1 Q1 and B = R2 Q2 aligned; optionally the "
      "hinge angle (rotation of B relative to A about the axis) follows a drive. "
      "Defaults make the hinge frames coincide at the reference. 5 equations (6 when "
      "driven); multipliers: the force node 1 transmits to node 2 (global), the two "
      "bending moments, and the moment about the axis.";
  static constexpr const char* example =
      R"J({"node1": "n1", "node2": "n2", "offset1": [0.1, -0.05, 0.2],
          "orientation1": [0.3, 0.0, -0.2], "angle": "0.4*sin(3*t)"})J";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first node");
    p.node("node2", "second node");
    p.vec3("offset1", "m", "hinge point from node 1, node-1 frame")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("offset2", "m",
           "hinge point from node 2, node-2 frame (default: the point of node 1 at the "
           "reference)")
        .optional();
    p.vec3("orientation1", "rad",
           "hinge frame of node 1 as a rotation vector in the node-1 frame: Q1 = "
           "exp(orientation1); the hinge axis is Q1's z axis")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("orientation2", "rad",
           "hinge frame of node 2 as a rotation vector in the node-2 frame (default: the "
           "frame coinciding with node 1's hinge frame at the reference)")
        .optional();
    p.drive("angle", "prescribed hinge angle theta_d(t), rad (default: free rotation)")
        .optional();
  }

  RevoluteHinge(const alula::Params& p, const alula::Host& host)
      : host_(host),
        n1_(p.node("node1")),
        n2_(p.node("node2")),
        o1_(p.vec3("offset1")),
        Q1_(alula::so3::exp(p.vec3("orientation1"))),
        driven_(p.given("angle")),
        angle_(driven_ ? p.drive("angle") : -1) {
    if (n1_ == n2_) throw alula::Error("node1 and node2 must differ");
    Vec3 x1, x2;
    Mat3 R1, R2;
    host.reference(n1_, x1, R1);
    host.reference(n2_, x2, R2);
    o2_ = p.given("offset2") ? Vec3(p.vec3("offset2"))
                             : Vec3(R2.transpose() * (x1 + R1 * o1_ - x2));
    Q2_ = p.given("orientation2") ? alula::so3::exp(p.vec3("orientation2"))
                                  : Mat3(R2.transpose() * R1 * Q1_);
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.n_internal = driven_ ? 6 : 5;
    i.cell_type = ALULA_CELL_LINE;
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    const auto& n1 = e.nodes[0];
    const auto& n2 = e.nodes[1];
    const Vec3T<S> r1 = n1.R * o1_;
    const Vec3T<S> r2 = n2.R * o2_;
    const Mat3T<S> A = n1.R * Q1_;
    const Mat3T<S> B = n2.R * Q2_;
    const Vec3T<S> a1 = A.col(0), a2 = A.col(1), b1 = B.col(0), b3 = B.col(2);
    const Vec3T<S> l_s(e.q[0], e.q[1], e.q[2]);

    // Moment rows common to both nodes (+ on node 1, - on node 2).
    Vec3T<S> m = e.q[3] * a1.cross(b3) + e.q[4] * a2.cross(b3);
    f[15] = a1.dot(b3);
    f[16] = a2.dot(b3);
    if (driven_) {
      using std::atan2;
      using std::cos;
      using std::sin;
      const auto t = alula::ad::time_of(e);
      const alula::DriveValue d = host_.drive(angle_, alula::ad::value(t), e.lambda);
      const auto theta_d = alula::ad::drive_value(t, d.value, d.rate, d.second_rate);
      const S c = cos(theta_d), s = sin(theta_d);
      const Vec3T<S> u1 = c * a1 + s * a2;
      const Vec3T<S> u2 = c * a2 - s * a1;
      const S X = u1.dot(b1), Y = u2.dot(b1);
      f[17] = atan2(Y, X);
      const Vec3T<S> k = (X * u2 - Y * u1).cross(b1) / (X * X + Y * Y);
      m += e.q[5] * k;
    }
    const Vec3T<S> m1 = r1.cross(l_s) + m;
    const Vec3T<S> m2 = r2.cross(l_s) + m;
    for (int i = 0; i < 3; ++i) {
      f[i] += l_s[i];
      f[3 + i] += m1[i];
      f[6 + i] -= l_s[i];
      f[9 + i] -= m2[i];
      f[12 + i] = n1.x[i] + r1[i] - n2.x[i] - r2[i];
    }
  }

 private:
  alula::Host host_;
  alula_index n1_, n2_;
  Vec3 o1_, o2_;
  Mat3 Q1_, Q2_;
  bool driven_;
  alula_index angle_;
};

}  // namespace

ALULA_REGISTER_CONSTRAINT(RevoluteHinge, "revolute_hinge")
ALULA_PLUGIN("revolute_hinge", "1.0.0")
