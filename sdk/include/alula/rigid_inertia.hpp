// Inertia forces of a rigid body carried by a node: the rigid_body plugin's physics, for
// any element that lumps its mass into bodies at its nodes (shell4's lumped inertia).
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

#include "alula/node.hpp"

namespace alula {

// J_o from the inertia about the centre of mass J_cm (node frame) by parallel axes.
inline Mat3 inertia_about_node(double m, const Vec3& c0, const Mat3& J_cm) {
  return J_cm + m * (c0.squaredNorm() * Mat3::Identity() - c0 * c0.transpose());
}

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

// Kinetic energy 1/2 m |v_C|^2 + 1/2 w_b^T J_cm w_b, v_C = v + w x c, w_b = R^T w.
inline double rigid_kinetic_energy(const Node& n, double m, const Vec3& c0,
                                   const Mat3& J_cm) {
  const Vec3 vc = n.v + n.w.cross(n.R * c0);
  const Vec3 wb = n.R.transpose() * n.w;
  return 0.5 * m * vc.squaredNorm() + 0.5 * wb.dot(J_cm * wb);
}

}  // namespace alula
