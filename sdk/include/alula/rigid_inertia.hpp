// Inertia forces of a rigid body carried by a node: the rigid_body plugin's physics, for
// any element that lumps its mass or its rotary inertia into bodies at its nodes
// (shell4, beam3: NodeBody below).
//
// The node is a reference point O of the body, not necessarily its centre of mass C.
// In the node frame the centre sits at c0 and the inertia about O is J_o (both
// constant); in global components, with R the node orientation,
//     c   = R c0                                        (O -> C)
//     J_n = R J_o R^T                                   (inertia about O)
// and the inertia forces are the rates of the linear momentum m (v + w x c) and of the
// angular momentum about the moving point O, J_n w + m c x v:
//     F = m (a + w_dot x c + w x (w x c))
//     M = m c x a + J_n w_dot + w x (J_n w)
// Templated on the scalar so that the SDK's dual numbers differentiate it exactly.
#pragma once

#include "alula/autodiff.hpp"
#include "alula/node.hpp"

namespace alula {

// J_o from the inertia about the centre of mass J_cm (node frame) by parallel axes.
inline Mat3 inertia_about_node(double m, const Vec3& c0, const Mat3& J_cm) {
  return J_cm + m * (c0.squaredNorm() * Mat3::Identity() - c0 * c0.transpose());
}

// The rigid body one node of an element carries, in the node frame: its mass m, its
// centre of mass c0 (from the node), its inertia J_cm about that centre and J_o about
// the node (J_o = inertia_about_node(m, c0, J_cm), kept so that the forces need no
// parallel-axes step per evaluation). An element that lumps its mass into nodal bodies
// (shell4 and beam3 with mass "lumped") fills all four; one that lumps only its rotary
// inertia (beam3 "consistent", shell4 "consistent") has m = 0 and c0 = 0, so
// J_o = J_cm. Pass the fields to add_rigid_inertia (m, c0, J_o),
// rigid_inertia_jacobian (m, c0, J_o) and rigid_kinetic_energy (m, c0, J_cm).
struct NodeBody {
  double m = 0.0;
  Vec3 c0 = Vec3::Zero();    // centre of mass from the node, node frame
  Mat3 J_cm = Mat3::Zero();  // about the centre of mass, node frame
  Mat3 J_o = Mat3::Zero();   // about the node point, node frame
};

// ADDS the inertia force F (3) and moment M (3) of the body into f[0..5].
template <class S>
void add_rigid_inertia(const NodeT<S>& n, double m, const Vec3& c0, const Mat3& J_o,
                       S* f) {
  const Vec3T<S> c = n.R * c0.cast<S>();
  const Mat3T<S> Jn = n.R * J_o.cast<S>() * n.R.transpose();
  const Vec3T<S> F = m * (n.a + n.w_dot.cross(c) + n.w.cross(n.w.cross(c)));
  const Vec3T<S> M = m * c.cross(n.a) + Jn * n.w_dot + n.w.cross(Jn * n.w);
  for (int i = 0; i < 3; ++i) {
    f[i] += F[i];
    f[3 + i] += M[i];
  }
}

// alpha dF/dy + beta dF/dy' of add_rigid_inertia over the node's 12 columns of the ABI
// (x, theta, v, w; the accelerations are the rates of v and w, so they carry beta),
// exact, by one pass of first-order duals: the positions, the spatial virtual rotations
// (dR = [e_k x] R), the velocities and the angular velocities are seeded with alpha,
// the accelerations with beta. For elements that lump their mass into nodal bodies.
inline Eigen::Matrix<double, 6, 12> rigid_inertia_jacobian(const Node& nd, double m,
                                                           const Vec3& c0,
                                                           const Mat3& J_o, double alpha,
                                                           double beta) {
  using S = ad::Dual<12>;
  NodeT<S> s;
  for (int i = 0; i < 3; ++i) {
    s.x[i] = S(nd.x[i]);
    s.x[i].grad[i] = alpha;
    s.v[i] = S(nd.v[i]);
    s.v[i].grad[6 + i] = alpha;
    s.a[i] = S(nd.a[i]);
    s.a[i].grad[6 + i] = beta;
    s.w[i] = S(nd.w[i]);
    s.w[i].grad[9 + i] = alpha;
    s.w_dot[i] = S(nd.w_dot[i]);
    s.w_dot[i].grad[9 + i] = beta;
    for (int j = 0; j < 3; ++j) s.R(i, j) = S(nd.R(i, j));
  }
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) {
      const Vec3 d = alpha * Vec3::Unit(k).cross(nd.R.col(c));
      for (int i = 0; i < 3; ++i) s.R(i, c).grad[3 + k] = d[i];
    }
  S f[6];
  add_rigid_inertia(s, m, c0, J_o, f);
  Eigen::Matrix<double, 6, 12> J;
  for (int r = 0; r < 6; ++r) J.row(r) = f[r].grad.transpose();
  return J;
}

// Kinetic energy 1/2 m |v_C|^2 + 1/2 w_b^T J_cm w_b, v_C = v + w x c, w_b = R^T w.
inline double rigid_kinetic_energy(const Node& n, double m, const Vec3& c0,
                                   const Mat3& J_cm) {
  const Vec3 vc = n.v + n.w.cross(n.R * c0);
  const Vec3 wb = n.R.transpose() * n.w;
  return 0.5 * m * vc.squaredNorm() + 0.5 * wb.dot(J_cm * wb);
}

}  // namespace alula
