// Generalised strains of the element at a point (seed eqs. 1-4; README.md, "Strains").
//
// With T the interpolated triad, y the position field and derivatives along the
// reference arc lengths s_k (k = 1, 2):
//   linear strain   eps_k   = T^T y/k - t^T Y/k               (eq. 1, in the T frame)
//   angular strain  kappa_k = Gamma(phi)^T phi/k               (eq. 2 with eq. 12;
//                   T^T T/k = [Gamma(phi)^T phi/k x] for T = Tbar exp(phi), and the
//                   reference curvature of the constant frame t is zero)
// packed as e = (eps_1, eps_2, kappa_1, kappa_2), 12 components, in the order of the
// constitutive matrix (eq. 16).
//
// Assumed Natural Strain (Bathe-Dvorkin): the transverse shears, third components of
// the natural strains e_a = T^T y,a - t^T Y,a, are sampled at the edge midpoints
// A (0,-1), C (0,1) for xi and B (-1,0), D (1,0) for eta, and interpolated linearly
// across the element. Enhanced Assumed Strain: the in-plane components (j = 1, 2) of
// eps_k and of kappa_k get
//   (det J0 / det J) sum_a (J0^{-1})_{a k} xi_a alpha_{a j}
// (the derivatives of Wilson's incompatible modes (1 - xi_a^2), mapped with the centre
// Jacobian J0 so the modes integrate to zero against any constant stress: the patch
// test holds). 4 membrane and 4 bending parameters.
//
// Three scalars. The triads, phi, Gamma and the curvatures depend on the rotations
// alone and y,a on the positions alone; the two meet only in T^T y,a, and the EAS
// parameters only add to the strains. So the code is templated on a rotation scalar SR,
// a position scalar SP and a full scalar SX (the strains, the EAS parameters), joined
// by widen() and widened_dot(). Differentiated, SR and SP are duals over their own 12
// directions, and no product pays for entries that are structurally zero in one of its
// factors (most of the work is rotation-only); in double all three are double.
#pragma once

#include <type_traits>

#include "orientation_field.hpp"
#include "shell_geometry.hpp"

namespace shell4 {

inline constexpr int kEasParameters = 8;
// Direction layout of the differentiated strains. Full scalar: node n's position i at
// 6n + i, its spatial virtual rotation k at 6n + 3 + k, the EAS parameters from 24.
// Position and rotation scalars: node n's component k at 3n + k.
inline constexpr int kNodeDirections = 24;
inline constexpr int kNodalDirections = 12;  // of the position or rotation scalar
inline constexpr int kPositionOffset = 0;    // within a node's 6 full directions
inline constexpr int kRotationOffset = 3;

// A position-only (Offset 0) or rotation-only (Offset 3) scalar as a full one: direction
// 3n + k goes to 6n + Offset + k, the other entries are zero. The identity in double.
template <class SX, int Offset, class S3>
SX widen(const S3& r) {
  if constexpr (std::is_same_v<SX, S3>) {
    return r;
  } else {
    static_assert(std::is_same_v<typename SX::Value, typename S3::Value> &&
                      S3::size == kNodalDirections && SX::size >= kNodeDirections,
                  "widen: a Dual<12, T> of one kind into a Dual<K >= 24, T>");
    SX w(r.val);
    for (int n = 0; n < 4; ++n)
      w.grad.template segment<3>(6 * n + Offset) = r.grad.template segment<3>(3 * n);
    return w;
  }
}

// u . v for a rotation-only u and a position-only v, as a full scalar: the product rule
// over the two disjoint direction sets, each gradient times the other factor's value.
// The plain dot product in double.
template <class SX, class SR, class SP>
SX widened_dot(const V3<SR>& u, const V3<SP>& v) {
  if constexpr (std::is_same_v<SX, SR>) {
    static_assert(std::is_same_v<SP, SR>, "widened_dot: all double or all duals");
    return u.dot(v);
  } else {
    static_assert(SR::size == kNodalDirections && SP::size == kNodalDirections &&
                      SX::size >= kNodeDirections,
                  "widened_dot: two Dual<12, T> into a Dual<K >= 24, T>");
    using S = typename SX::Value;
    using G = Eigen::Matrix<S, kNodalDirections, 1>;
    S val = u[0].val * v[0].val;
    G gx = u[0].val * v[0].grad;  // position directions
    G gr = v[0].val * u[0].grad;  // rotation directions
    for (int i = 1; i < 3; ++i) {
      val += u[i].val * v[i].val;
      gx += u[i].val * v[i].grad;
      gr += v[i].val * u[i].grad;
    }
    SX r(val);
    for (int n = 0; n < 4; ++n) {
      r.grad.template segment<3>(6 * n + kPositionOffset) = gx.template segment<3>(3 * n);
      r.grad.template segment<3>(6 * n + kRotationOffset) = gr.template segment<3>(3 * n);
    }
    return r;
  }
}

struct Formulation {
  bool ans = true;  // assumed natural transverse shear
  bool eas = true;  // enhanced membrane and bending strains (8 internal unknowns)
};

template <class S>
using Strain = Eigen::Matrix<S, 12, 1>;

// Natural strains e_a (columns a = xi, eta) at a point, and the point's rotation
// vector relative to Tbar.
template <class SR, class SX>
struct PointKinematics {
  Eigen::Matrix<SX, 3, 2> e_nat;  // T^T y,a - t^T Y,a
  V3<SR> phi;
};

template <class SR, class SP, class SX>
PointKinematics<SR, SX> point_kinematics(const PointData& p,
                                         const std::array<V3<SP>, 4>& x,
                                         const OrientationField<SR>& f) {
  PointKinematics<SR, SX> k;
  k.phi = V3<SR>::Zero();
  Eigen::Matrix<SP, 3, 2> y_nat = Eigen::Matrix<SP, 3, 2>::Zero();
  for (std::size_t n = 0; n < 4; ++n) {
    k.phi += p.N[n] * f.phi[n];
    for (int a = 0; a < 2; ++a) y_nat.col(a) += p.dN_dxi(static_cast<int>(n), a) * x[n];
  }
  const M3<SR> T = f.Tbar * alula::so3::exp(k.phi);
  for (int a = 0; a < 2; ++a) {
    const V3<SP> y = y_nat.col(a);
    for (int j = 0; j < 3; ++j)
      k.e_nat(j, a) = widened_dot<SX>(V3<SR>(T.col(j)), y) - p.ref_nat(j, a);
  }
  return k;
}

// The transverse shears of the ANS field at every Gauss point: gamma(a, gp).
template <class SR, class SP, class SX>
std::array<Eigen::Matrix<SX, 2, 1>, 4> ans_shears(const ElementGeometry& g,
                                                  const std::array<V3<SP>, 4>& x,
                                                  const OrientationField<SR>& f) {
  const SX gA = point_kinematics<SR, SP, SX>(g.tying[0], x, f).e_nat(2, 0);
  const SX gC = point_kinematics<SR, SP, SX>(g.tying[1], x, f).e_nat(2, 0);
  const SX gB = point_kinematics<SR, SP, SX>(g.tying[2], x, f).e_nat(2, 1);
  const SX gD = point_kinematics<SR, SP, SX>(g.tying[3], x, f).e_nat(2, 1);
  std::array<Eigen::Matrix<SX, 2, 1>, 4> r;
  for (std::size_t q = 0; q < 4; ++q) {
    const double xi = g.gauss[q].xi, eta = g.gauss[q].eta;
    r[q][0] = 0.5 * (1.0 - eta) * gA + 0.5 * (1.0 + eta) * gC;
    r[q][1] = 0.5 * (1.0 - xi) * gB + 0.5 * (1.0 + xi) * gD;
  }
  return r;
}

// The 12 generalised strains at a point. shear: the ANS transverse shears at this
// point (natural components) or null for the displacement-based ones; alpha: the 8 EAS
// parameters or null.
template <class SR, class SP, class SX>
Strain<SX> strains(const ElementGeometry& g, const PointData& p,
                   const std::array<V3<SP>, 4>& x, const OrientationField<SR>& f,
                   const Eigen::Matrix<SX, 2, 1>* shear, const SX* alpha) {
  PointKinematics<SR, SX> k = point_kinematics<SR, SP, SX>(p, x, f);
  if (shear != nullptr) {
    k.e_nat(2, 0) = (*shear)[0];
    k.e_nat(2, 1) = (*shear)[1];
  }
  const Eigen::Matrix<SX, 3, 2> eps = k.e_nat * p.J_inv;
  Eigen::Matrix<SR, 3, 2> phi_s = Eigen::Matrix<SR, 3, 2>::Zero();
  for (std::size_t n = 0; n < 4; ++n)
    for (int c = 0; c < 2; ++c)
      phi_s.col(c) += p.dN_ds(static_cast<int>(n), c) * f.phi[n];
  const M3<SR> GammaT = alula::so3::tangent(k.phi).transpose();
  const Eigen::Matrix<SR, 3, 2> kap = GammaT * phi_s;
  Strain<SX> e;
  e.template segment<3>(0) = eps.col(0);
  e.template segment<3>(3) = eps.col(1);
  for (int i = 0; i < 3; ++i) {
    e[6 + i] = widen<SX, kRotationOffset>(kap(i, 0));
    e[9 + i] = widen<SX, kRotationOffset>(kap(i, 1));
  }
  if (alpha != nullptr) {
    const PointData& c = g.centre_point;
    const double scale = c.det_J / p.det_J;
    const double xi_a[2] = {p.xi, p.eta};
    for (int kk = 0; kk < 2; ++kk)
      for (int j = 0; j < 2; ++j) {
        SX m(0.0), b(0.0);
        for (int a = 0; a < 2; ++a) {
          const double w = scale * c.J_inv(a, kk) * xi_a[a];
          m += w * alpha[2 * a + j];
          b += w * alpha[4 + 2 * a + j];
        }
        e[3 * kk + j] += m;
        e[6 + 3 * kk + j] += b;
      }
  }
  return e;
}

// Strains at the four Gauss points.
template <class SR, class SP, class SX>
std::array<Strain<SX>, 4> gauss_strains(const ElementGeometry& g, const Formulation& form,
                                        const std::array<V3<SP>, 4>& x,
                                        const OrientationField<SR>& f, const SX* alpha) {
  std::array<Strain<SX>, 4> e;
  const SX* a = form.eas ? alpha : nullptr;
  if (form.ans) {
    const auto sh = ans_shears<SR, SP, SX>(g, x, f);
    for (std::size_t q = 0; q < 4; ++q)
      e[q] = strains<SR, SP, SX>(g, g.gauss[q], x, f, &sh[q], a);
  } else {
    for (std::size_t q = 0; q < 4; ++q)
      e[q] = strains<SR, SP, SX>(g, g.gauss[q], x, f, nullptr, a);
  }
  return e;
}

}  // namespace shell4
