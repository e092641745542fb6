// The element's orientation field (seed section 2.1; README.md, "Orientation field").
//
//   T_n   = R_n R_0n^T t                       nodal shell triads (eq. 7), t the
//                                              element frame in the reference
//   Tbar  = polar(1/4 sum_n T_n)               average triad: the rotation nearest to
//                                              the mean of the nodal triads
//   phi_n = log(Tbar^T T_n)                    nodal rotations relative to Tbar
//   T(xi) = Tbar exp(sum_n N_n(xi) phi_n)      interpolated triad
//
// The mean of rotation matrices is not a rotation; the seed's exp(log(.)) of it is not
// defined. We take the orthogonal factor of its polar decomposition M = U P, which is
// the rotation closest to M in the Frobenius norm (the chordal L2 mean). It commutes
// with rotations on both sides, polar(Q M S) = Q polar(M) S, so the field is objective
// and independent of the reference frames of the nodes.
//
// Everything is templated on the scalar: the element differentiates it with dual
// numbers, so the variation of Tbar (which the seed does not write out) is exact.
#pragma once

#include <alula/autodiff.hpp>
#include <alula/errors.hpp>
#include <alula/rotation.hpp>
#include <array>
#include <cmath>

namespace shell4 {

template <class S>
using V3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using M3 = Eigen::Matrix<S, 3, 3>;

// M^{-T} = [m2 x m3, m3 x m1, m1 x m2] / det M (columns m_i of M).
template <class S>
M3<S> inverse_transpose(const M3<S>& M) {
  const V3<S> m1 = M.col(0), m2 = M.col(1), m3 = M.col(2);
  const V3<S> c1 = m2.cross(m3);
  const S det = m1.dot(c1);
  M3<S> C;
  C.col(0) = c1;
  C.col(1) = m3.cross(m1);
  C.col(2) = m1.cross(m2);
  return C * (S(1.0) / det);
}

// Orthogonal polar factor by Newton's iteration U <- (U + U^{-T}) / 2, quadratically
// convergent from M when det M > 0. At an orthogonal U the iteration map is the
// projection onto the tangent space of SO(3) at U, so once the value has converged one
// more step makes the dual part (the derivative) exact as well.
template <class S>
M3<S> polar_rotation(const M3<S>& M) {
  M3<S> U = M;
  const double det = alula::ad::value(M.determinant());
  if (!(det > 0.0))
    throw alula::Recoverable(
        "shell4: the nodal triads of an element differ by more than a half turn "
        "(their mean has determinant " +
        std::to_string(det) + ")");
  for (int it = 0; it < 40; ++it) {
    const M3<S> next = S(0.5) * (U + inverse_transpose(U));
    double change = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        change = std::max(change, std::abs(alula::ad::value(next(i, j) - U(i, j))));
    U = next;
    if (change < 1e-15) return S(0.5) * (U + inverse_transpose(U));
  }
  throw alula::Recoverable("shell4: the average triad did not converge");
}

// The nodal quantities of the field, computed once per evaluation.
template <class S>
struct OrientationField {
  M3<S> Tbar;
  std::array<V3<S>, 4> phi;  // relative rotation vectors (Tbar frame)
};

// A[n] = R_0n^T t: maps the current nodal orientation to the nodal shell triad.
template <class S>
OrientationField<S> orientation_field(const std::array<M3<S>, 4>& R,
                                      const std::array<Eigen::Matrix3d, 4>& A) {
  std::array<M3<S>, 4> T;
  M3<S> mean = M3<S>::Zero();
  for (std::size_t n = 0; n < 4; ++n) {
    T[n] = R[n] * A[n].cast<S>();
    mean += T[n];
  }
  OrientationField<S> f;
  f.Tbar = polar_rotation<S>(S(0.25) * mean);
  for (std::size_t n = 0; n < 4; ++n) {
    // Evaluated first: log() reads the entries of its argument more than once, and a
    // product expression would recompute them each time.
    const M3<S> Q = f.Tbar.transpose() * T[n];
    f.phi[n] = alula::so3::log(Q);
  }
  return f;
}

}  // namespace shell4
