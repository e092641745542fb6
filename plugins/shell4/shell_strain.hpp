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
#pragma once

#include "orientation_field.hpp"
#include "shell_geometry.hpp"

namespace shell4 {

inline constexpr int kEasParameters = 8;

struct Formulation {
  bool ans = true;  // assumed natural transverse shear
  bool eas = true;  // enhanced membrane and bending strains (8 internal unknowns)
};

template <class S>
using Strain = Eigen::Matrix<S, 12, 1>;

// Natural strains e_a (columns a = xi, eta) at a point, and the point's triad data.
template <class S>
struct PointKinematics {
  Eigen::Matrix<S, 3, 2> e_nat;  // T^T y,a - t^T Y,a
  V3<S> phi;
  M3<S> T;
};

template <class S>
PointKinematics<S> point_kinematics(const PointData& p, const std::array<V3<S>, 4>& x,
                                    const OrientationField<S>& f) {
  PointKinematics<S> k;
  k.phi = V3<S>::Zero();
  Eigen::Matrix<S, 3, 2> y_nat = Eigen::Matrix<S, 3, 2>::Zero();
  for (std::size_t n = 0; n < 4; ++n) {
    k.phi += p.N[n] * f.phi[n];
    for (int a = 0; a < 2; ++a) y_nat.col(a) += p.dN_dxi(static_cast<int>(n), a) * x[n];
  }
  k.T = f.Tbar * alula::so3::exp(k.phi);
  k.e_nat = k.T.transpose() * y_nat - p.ref_nat.cast<S>();
  return k;
}

// The transverse shears of the ANS field at every Gauss point: gamma(a, gp).
template <class S>
std::array<Eigen::Matrix<S, 2, 1>, 4> ans_shears(const ElementGeometry& g,
                                                 const std::array<V3<S>, 4>& x,
                                                 const OrientationField<S>& f) {
  const S gA = point_kinematics(g.tying[0], x, f).e_nat(2, 0);
  const S gC = point_kinematics(g.tying[1], x, f).e_nat(2, 0);
  const S gB = point_kinematics(g.tying[2], x, f).e_nat(2, 1);
  const S gD = point_kinematics(g.tying[3], x, f).e_nat(2, 1);
  std::array<Eigen::Matrix<S, 2, 1>, 4> r;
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
template <class S>
Strain<S> strains(const ElementGeometry& g, const PointData& p,
                  const std::array<V3<S>, 4>& x, const OrientationField<S>& f,
                  const Eigen::Matrix<S, 2, 1>* shear, const S* alpha) {
  PointKinematics<S> k = point_kinematics(p, x, f);
  if (shear != nullptr) {
    k.e_nat(2, 0) = (*shear)[0];
    k.e_nat(2, 1) = (*shear)[1];
  }
  const Eigen::Matrix<S, 3, 2> eps = k.e_nat * p.J_inv;
  Eigen::Matrix<S, 3, 2> phi_s = Eigen::Matrix<S, 3, 2>::Zero();
  for (std::size_t n = 0; n < 4; ++n)
    for (int c = 0; c < 2; ++c)
      phi_s.col(c) += p.dN_ds(static_cast<int>(n), c) * f.phi[n];
  const M3<S> GammaT = alula::so3::tangent(k.phi).transpose();
  Eigen::Matrix<S, 3, 2> kap = GammaT * phi_s;
  Strain<S> e;
  e.template segment<3>(0) = eps.col(0);
  e.template segment<3>(3) = eps.col(1);
  e.template segment<3>(6) = kap.col(0);
  e.template segment<3>(9) = kap.col(1);
  if (alpha != nullptr) {
    const PointData& c = g.centre_point;
    const double scale = c.det_J / p.det_J;
    const double xi_a[2] = {p.xi, p.eta};
    for (int kk = 0; kk < 2; ++kk)
      for (int j = 0; j < 2; ++j) {
        S m(0.0), b(0.0);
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
template <class S>
std::array<Strain<S>, 4> gauss_strains(const ElementGeometry& g, const Formulation& form,
                                       const std::array<V3<S>, 4>& x,
                                       const OrientationField<S>& f, const S* alpha) {
  std::array<Strain<S>, 4> e;
  if (form.ans) {
    const auto sh = ans_shears(g, x, f);
    for (std::size_t q = 0; q < 4; ++q)
      e[q] = strains(g, g.gauss[q], x, f, &sh[q], form.eas ? alpha : nullptr);
  } else {
    for (std::size_t q = 0; q < 4; ++q)
      e[q] = strains<S>(g, g.gauss[q], x, f, nullptr, form.eas ? alpha : nullptr);
  }
  return e;
}

}  // namespace shell4
