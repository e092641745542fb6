// spherical_hinge: two nodes share a point; relative rotation is free.
//
// Equations (3). Each node carries an attachment offset o_n in its own frame; the hinge
// point seen from node n is p_n = x_n + r_n, r_n = R_n o_n (global). The constraint is
//     g = p1 - p2 = x1 + R1 o1 - x2 - R2 o2.
// Defaults: o1 = 0 (the hinge point is node 1) and o2 chosen so that g = 0 at the
// reference, o2 = R2_0^T (x1_0 + R1_0 o1 - x2_0): with neither offset given the hinge
// point is node 1's reference position, rigidly attached to node 2.
//
// Constraint gradient (spatial virtual rotations, delta r_n = theta_n x r_n):
//     dg = dx1 - [r1 x] theta1 - dx2 + [r2 x] theta2
// Reactions, node rows += G^T lambda ([r x]^T = -[r x]):
//     node 1: force += lambda,  moment += r1 x lambda
//     node 2: force -= lambda,  moment -= r2 x lambda
// so the hinge applies -lambda at p1 to node 1 and +lambda at p2 to node 2: lambda is
// the force node 1 transmits to node 2 through the hinge (global components, N).
#include <alula/sdk.hpp>

namespace {

using alula::Mat3;
using alula::Vec3;
using alula::Vec3T;

class SphericalHinge {
 public:
  static constexpr const char* doc =
      "Spherical hinge: the point x1 + R1 o1 of node 1 coincides with the point "
      "x2 + R2 o2 of node 2 (offsets in the node frames; o1 defaults to 0, o2 to the "
      "value that satisfies the constraint at the reference). Three equations; the "
      "multipliers are the force node 1 transmits to node 2 (global components).";
  static constexpr const char* example =
      R"({"node1": "n1", "node2": "n2", "offset1": [0.1, -0.05, 0.2]})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first node");
    p.node("node2", "second node");
    p.vec3("offset1", "m", "hinge point from node 1, node-1 frame (default: 0)")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("offset2", "m",
           "hinge point from node 2, node-2 frame (default: the point of node 1 at the "
           "reference)")
        .optional();
  }

  SphericalHinge(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")), n2_(p.node("node2")), o1_(p.vec3("offset1")) {
    if (n1_ == n2_) throw alula::Error("node1 and node2 must differ");
    if (p.given("offset2")) {
      o2_ = p.vec3("offset2");
    } else {
      Vec3 x1, x2;
      Mat3 R1, R2;
      host.reference(n1_, x1, R1);
      host.reference(n2_, x2, R2);
      o2_ = R2.transpose() * (x1 + R1 * o1_ - x2);
    }
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.n_internal = 3;
    i.cell_type = ALULA_CELL_LINE;
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    const auto& a = e.nodes[0];
    const auto& b = e.nodes[1];
    const Vec3T<S> r1 = a.R * o1_;
    const Vec3T<S> r2 = b.R * o2_;
    const Vec3T<S> lambda(e.q[0], e.q[1], e.q[2]);
    const Vec3T<S> m1 = r1.cross(lambda);
    const Vec3T<S> m2 = r2.cross(lambda);
    for (int i = 0; i < 3; ++i) {
      f[i] += lambda[i];
      f[3 + i] += m1[i];
      f[6 + i] -= lambda[i];
      f[9 + i] -= m2[i];
      f[12 + i] = a.x[i] + r1[i] - b.x[i] - r2[i];
    }
  }

 private:
  alula_index n1_, n2_;
  Vec3 o1_, o2_;
};

}  // namespace

ALULA_REGISTER_CONSTRAINT(SphericalHinge, "spherical_hinge")
ALULA_PLUGIN("spherical_hinge", "1.0.0")
