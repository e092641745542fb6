// The strains of the element and their first variations B = de/dq written out by hand
// (README.md, "Strains"; the values are those of shell_strain.hpp, which stays the
// reference: tests/test_shell4.cpp compares the two with dual numbers).
//
// Directions q: node n's position (6n + i) and spatial virtual rotation theta_n
// (6n + 3 + k), R_n -> exp(theta_n) R_n; the EAS parameters add constant rows, kept
// apart (eas_rows()).
//
// Orientation field (orientation_field.hpp), T_n = R_n A_n, M = 1/4 sum T_n = U P:
//   polar factor  dU = [omega x] U, omega = U (tr(P) I - P)^{-1} 1/4 sum_n C_n U^T
//   theta_n
//                 with Q_n = U^T T_n and C_n = tr(Q_n) I - Q_n, from the symmetry of
//                 P = U^T M (skew(U^T dM) = [((tr P) I - P) U^T omega x] for symmetric P,
//                 and axial([a x] Q + Q^T [a x]) = (tr(Q) I - Q) a);
//   phi_n = log(Q_n): Q_n is perturbed on the left by U^T (theta_n - omega), so
//                 d phi_n = Gamma(phi_n)^{-1} U^T (theta_n - omega).
// At a point, phi = sum N_n phi_n and T = U exp(phi) turns by the spatial
//   psi = omega + U Gamma(phi) d phi,
// so the natural strain e_a(j) = T_j . y,a - ref has
//   d e_a(j) = T_j . d y,a + (T_j x y,a) . psi,
// and the curvature kappa_k = Gamma(phi)^T phi/k = Gamma(-phi) phi/k has
//   d kappa_k = -D(-phi, phi/k) d phi + Gamma(phi)^T d phi/k,
// D(theta, b) = d(Gamma(theta) b)/d theta (alula::so3::d_tangent).
//
// Everything is templated on the scalar: in double it is the residual's B; in a dual
// over the 12 nodal rotations it gives dB/dtheta exactly, the geometric stiffness.
#pragma once

#include "lifted_rotation.hpp"
#include "shell_strain.hpp"

namespace shell4 {

template <class S>
using RotationRows = Eigen::Matrix<S, 3, kNodalDirections>;  // d(3-vector)/d theta
template <class S>
using StrainB = Eigen::Matrix<S, 12, kNodeDirections>;  // de/dq over the node directions
using EasRows = Eigen::Matrix<double, 12, kEasParameters>;  // de/d alpha (constant)

// The orientation field with what its variation needs: Tbar = U, phi_n, and the
// linear maps above, omega = sum_n UHinv C_n U^T theta_n (UHinv = U H^{-1} / 4,
// H = tr(P) I - P) and d phi_n = Gamma_inv[n] U^T (theta_n - omega).
template <class S>
struct FieldState {
  OrientationField<S> f;
  M3<S> UHinv;
  std::array<M3<S>, 4> C;
  std::array<M3<S>, 4> Gamma_inv;
};

// The linear maps of the field (UHinv, C_n, Gamma_inv_n) from the nodal triads T_n,
// their mean and Tbar = U (in v.f.Tbar); phi_n = log(U^T T_n) too when take_log, else
// v.f.phi is given (the seeded geometric pass, seeded_element_state()).
template <class S>
void field_maps(const std::array<M3<S>, 4>& T, const M3<S>& mean, bool take_log,
                FieldState<S>& v) {
  const M3<S>& U = v.f.Tbar;
  const M3<S> Ut = U.transpose();
  const M3<S> P = Ut * mean;
  M3<S> H = -P;
  const S trP = P.trace();
  for (int i = 0; i < 3; ++i) H(i, i) += trP;
  // H^{-1} (H is symmetric positive definite: P's eigenvalues are positive).
  v.UHinv = (S(0.25) * U) * inverse_transpose(H).transpose();
  for (std::size_t n = 0; n < 4; ++n) {
    const M3<S> Q = Ut * T[n];
    if (take_log) v.f.phi[n] = alula::so3::log(Q);
    v.C[n] = -Q;
    const S trQ = Q.trace();
    for (int i = 0; i < 3; ++i) v.C[n](i, i) += trQ;
    if constexpr (std::is_same_v<S, double>)
      v.Gamma_inv[n] = alula::so3::tangent_inverse(v.f.phi[n]);
    else
      v.Gamma_inv[n] = lifted_tangent_inverse<S>(v.f.phi[n]);
  }
}

template <class S>
FieldState<S> field_state(const std::array<M3<S>, 4>& R,
                          const std::array<Eigen::Matrix3d, 4>& A) {
  FieldState<S> v;
  std::array<M3<S>, 4> T;
  M3<S> mean = M3<S>::Zero();
  for (std::size_t n = 0; n < 4; ++n) {
    T[n] = R[n] * A[n].cast<S>();
    mean += T[n];
  }
  mean = (S(0.25) * mean).eval();
  v.f.Tbar = polar_rotation<S>(mean);
  field_maps<S>(T, mean, true, v);
  return v;
}

// The orientation field and its variation with the nodal rotations as matrices.
template <class S>
struct FieldVariation {
  OrientationField<S> f;
  RotationRows<S> omega;                // spatial turn of Tbar
  std::array<RotationRows<S>, 4> dphi;  // d phi_n
};

template <class S>
FieldVariation<S> field_variation(const FieldState<S>& st) {
  FieldVariation<S> v;
  v.f = st.f;
  const M3<S> Ut = st.f.Tbar.transpose();
  for (std::size_t n = 0; n < 4; ++n)
    v.omega.template block<3, 3>(0, 3 * static_cast<int>(n)) = st.UHinv * (st.C[n] * Ut);
  for (std::size_t n = 0; n < 4; ++n) {
    const M3<S> GU = st.Gamma_inv[n] * Ut;
    v.dphi[n].noalias() = -GU * v.omega;
    v.dphi[n].template block<3, 3>(0, 3 * static_cast<int>(n)) += GU;
  }
  return v;
}

// Natural strains at a point with their rows of B (row j + 3 a), and the interpolated
// rotation vector with its variation and Gamma(phi) (the curvatures need them).
template <class S>
struct PointVariation {
  Eigen::Matrix<S, 3, 2> e_nat;
  Eigen::Matrix<S, 6, kNodeDirections> B_nat;
  V3<S> phi;
  RotationRows<S> dphi;
  M3<S> Gamma;
  M3<S> T;                   // the triad
  RotationRows<S> Psi;       // its spatial turn: dT = [Psi x] T
  Eigen::Matrix<S, 3, 2> y;  // y,a
};

template <class S>
void point_variation(const PointData& p, const std::array<V3<S>, 4>& x,
                     const FieldVariation<S>& v, PointVariation<S>& k) {
  k.phi = V3<S>::Zero();
  k.dphi.setZero();
  Eigen::Matrix<S, 3, 2>& y = k.y;
  y.setZero();
  for (std::size_t n = 0; n < 4; ++n) {
    k.phi += p.N[n] * v.f.phi[n];
    k.dphi += p.N[n] * v.dphi[n];
    for (int a = 0; a < 2; ++a) y.col(a) += p.dN_dxi(static_cast<int>(n), a) * x[n];
  }
  M3<S>& T = k.T;
  T = v.f.Tbar * alula::so3::exp(k.phi);
  k.Gamma = alula::so3::tangent(k.phi);
  RotationRows<S>& Psi = k.Psi;
  Psi = v.omega;
  Psi.noalias() += (v.f.Tbar * k.Gamma) * k.dphi;
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < 3; ++j) {
      const int r = j + 3 * a;
      const V3<S> Tj = T.col(j);
      const V3<S> ya = y.col(a);
      k.e_nat(j, a) = Tj.dot(ya) - p.ref_nat(j, a);
      const Eigen::Matrix<S, 1, kNodalDirections> br = Tj.cross(ya).transpose() * Psi;
      for (int n = 0; n < 4; ++n) {
        k.B_nat.template block<1, 3>(r, 6 * n + kPositionOffset) =
            p.dN_dxi(n, a) * Tj.transpose();
        k.B_nat.template block<1, 3>(r, 6 * n + kRotationOffset) =
            br.template segment<3>(3 * n);
      }
    }
}

// The EAS rows of B at a Gauss point: the enhanced strains are linear in alpha with
// these geometric coefficients (shell_strain.hpp, strains()).
inline EasRows eas_rows(const ElementGeometry& g, const PointData& p) {
  EasRows B = EasRows::Zero();
  const PointData& c = g.centre_point;
  const double scale = c.det_J / p.det_J;
  const double xi_a[2] = {p.xi, p.eta};
  for (int kk = 0; kk < 2; ++kk)
    for (int j = 0; j < 2; ++j)
      for (int a = 0; a < 2; ++a) {
        const double w = scale * c.J_inv(a, kk) * xi_a[a];
        B(3 * kk + j, 2 * a + j) = w;
        B(6 + 3 * kk + j, 4 + 2 * a + j) = w;
      }
  return B;
}

// A point's rotation state with its variation along the nodal rotations, kept for
// seeding the geometric pass (seeded_element_state()); phi_s and dphi_s at the Gauss
// points only.
template <class S>
struct PointSeed {
  V3<S> phi;
  RotationRows<S> dphi;
  M3<S> T;
  RotationRows<S> Psi;
  Eigen::Matrix<S, 3, 2> y;
  Eigen::Matrix<S, 3, 2> phi_s;           // phi/k
  std::array<RotationRows<S>, 2> dphi_s;  // d phi/k
};

template <class S>
void keep_seed(const PointVariation<S>& k, PointSeed<S>& seed) {
  seed.phi = k.phi;
  seed.dphi = k.dphi;
  seed.T = k.T;
  seed.Psi = k.Psi;
  seed.y = k.y;
}

// Strains at the four Gauss points with their node rows of B, and the rotation state
// with its variation (the field, the tying and Gauss points). alpha: the EAS
// parameters or null; eas: eas_rows() of the Gauss points (used with alpha).
template <class S>
struct StrainVariations {
  std::array<Strain<S>, 4> e;
  std::array<StrainB<S>, 4> B;
  FieldVariation<S> field;
  std::array<PointSeed<S>, 4> tying;
  std::array<PointSeed<S>, 4> gauss;
};

template <class S>
void strain_variations(const ElementGeometry& g, const Formulation& form,
                       const std::array<V3<S>, 4>& x, const std::array<M3<S>, 4>& R,
                       const std::array<Eigen::Matrix3d, 4>& A, const double* alpha,
                       const std::array<EasRows, 4>& eas, StrainVariations<S>& out) {
  out.field = field_variation<S>(field_state<S>(R, A));
  const FieldVariation<S>& v = out.field;
  // ANS: the transverse shears e_xi(3) at A, C and e_eta(3) at B, D with their rows.
  std::array<S, 4> gt{};
  std::array<Eigen::Matrix<S, 1, kNodeDirections>, 4> Bt;
  PointVariation<S> k;
  if (form.ans)
    for (std::size_t t = 0; t < 4; ++t) {
      point_variation<S>(g.tying[t], x, v, k);
      keep_seed(k, out.tying[t]);
      const int a = t < 2 ? 0 : 1;
      gt[t] = k.e_nat(2, a);
      Bt[t] = k.B_nat.row(2 + 3 * a);
    }
  for (std::size_t q = 0; q < 4; ++q) {
    const PointData& p = g.gauss[q];
    point_variation<S>(p, x, v, k);
    PointSeed<S>& seed = out.gauss[q];
    keep_seed(k, seed);
    if (form.ans) {
      const double xi = p.xi, eta = p.eta;
      k.e_nat(2, 0) = 0.5 * (1.0 - eta) * gt[0] + 0.5 * (1.0 + eta) * gt[1];
      k.e_nat(2, 1) = 0.5 * (1.0 - xi) * gt[2] + 0.5 * (1.0 + xi) * gt[3];
      k.B_nat.row(2) = 0.5 * (1.0 - eta) * Bt[0] + 0.5 * (1.0 + eta) * Bt[1];
      k.B_nat.row(5) = 0.5 * (1.0 - xi) * Bt[2] + 0.5 * (1.0 + xi) * Bt[3];
    }
    Strain<S>& e = out.e[q];
    StrainB<S>& B = out.B[q];
    // Cartesian linear strains: eps_k(j) = sum_a e_a(j) (J^{-1})_{a k}.
    const Eigen::Matrix<S, 3, 2> eps = k.e_nat * p.J_inv;
    for (int kk = 0; kk < 2; ++kk) {
      e.template segment<3>(3 * kk) = eps.col(kk);
      for (int j = 0; j < 3; ++j)
        B.row(3 * kk + j) =
            p.J_inv(0, kk) * k.B_nat.row(j) + p.J_inv(1, kk) * k.B_nat.row(j + 3);
    }
    // Curvatures and their rows (rotation directions only).
    const M3<S> GammaT = k.Gamma.transpose();
    for (int c = 0; c < 2; ++c) {
      V3<S> phi_s = V3<S>::Zero();
      RotationRows<S>& dphi_s = seed.dphi_s[static_cast<std::size_t>(c)];
      dphi_s.setZero();
      for (std::size_t n = 0; n < 4; ++n) {
        const double w = p.dN_ds(static_cast<int>(n), c);
        phi_s += w * v.f.phi[n];
        dphi_s += w * v.dphi[n];
      }
      seed.phi_s.col(c) = phi_s;
      e.template segment<3>(6 + 3 * c) = GammaT * phi_s;
      RotationRows<S> dk = GammaT * dphi_s;
      dk.noalias() -= alula::so3::d_tangent(V3<S>(-k.phi), phi_s) * k.dphi;
      for (int n = 0; n < 4; ++n) {
        B.template block<3, 3>(6 + 3 * c, 6 * n + kPositionOffset).setZero();
        B.template block<3, 3>(6 + 3 * c, 6 * n + kRotationOffset) =
            dk.template block<3, 3>(0, 3 * n);
      }
    }
    if (alpha != nullptr) {
      const Eigen::Map<const Eigen::Matrix<double, kEasParameters, 1>> a(alpha);
      const Strain<double> ea = eas[q] * a;
      for (int i = 0; i < 12; ++i) e[i] += ea[i];
    }
  }
}

// ------------------------------------------------------- the forces, in reverse
// The internal forces F = B^T sigma without forming B: the adjoint of each step above,
// in the reverse order. At a point, with lambda_a the stresses conjugate to the
// natural strains e_a and l_k those of kappa_k,
//   positions       F_x_n += sum_a N_n,a T lambda_a
//   turn of T       m = sum_a (T lambda_a) x y,a       (psi . m)
//   phi             g_phi = Gamma^T U^T m - D(-phi, phi/k)^T l_k,  g_phi/k = Gamma l_k
// gathered at the nodes, g_n = sum N_n g_phi + N_n/k g_phi/k; then the field,
//   u_n = U Gamma_inv_n^T g_n,   F_theta_n = u_n + Omega_n^T (sum m - sum_m u_m),
// Omega_n = UHinv C_n U^T. A few 3x3 products per point, in double for the residual
// and in a dual over the rotations for the geometric stiffness.

// The quantities of a point the forces reuse. The positions are never differentiated
// here (the geometric pass is over the rotations), so y,a is a double.
template <class S>
struct PointState {
  V3<S> phi;
  M3<S> T;
  M3<S> Gamma;
  Eigen::Matrix<double, 3, 2> y;  // y,a (natural derivatives of the position)
  Eigen::Matrix<S, 3, 2> phi_s;   // phi/k (Gauss points only)
};

template <class S>
struct ElementState {
  FieldState<S> field;
  std::array<PointState<S>, 4> tying;
  std::array<PointState<S>, 4> gauss;
  std::array<Strain<S>, 4> e;  // the strains at the Gauss points
};

template <class S>
void point_state(const PointData& p, const std::array<V3<double>, 4>& x,
                 const OrientationField<S>& f, bool curvature, PointState<S>& k) {
  k.phi = V3<S>::Zero();
  k.y = Eigen::Matrix<double, 3, 2>::Zero();
  k.phi_s = Eigen::Matrix<S, 3, 2>::Zero();
  for (std::size_t n = 0; n < 4; ++n) {
    k.phi += p.N[n] * f.phi[n];
    for (int a = 0; a < 2; ++a) k.y.col(a) += p.dN_dxi(static_cast<int>(n), a) * x[n];
    if (curvature)
      for (int c = 0; c < 2; ++c)
        k.phi_s.col(c) += p.dN_ds(static_cast<int>(n), c) * f.phi[n];
  }
  k.T = f.Tbar * alula::so3::exp(k.phi);
  k.Gamma = alula::so3::tangent(k.phi);
}

// The state and the strains at the Gauss points (alpha: the EAS parameters or null).
template <class S>
void element_state(const ElementGeometry& g, const Formulation& form,
                   const std::array<V3<double>, 4>& x, const std::array<M3<S>, 4>& R,
                   const std::array<Eigen::Matrix3d, 4>& A, const double* alpha,
                   const std::array<EasRows, 4>& eas, ElementState<S>& s) {
  s.field = field_state<S>(R, A);
  std::array<S, 4> gt{};
  if (form.ans)
    for (std::size_t t = 0; t < 4; ++t) {
      point_state<S>(g.tying[t], x, s.field.f, false, s.tying[t]);
      const int a = t < 2 ? 0 : 1;
      gt[t] = s.tying[t].T.col(2).dot(s.tying[t].y.col(a)) - g.tying[t].ref_nat(2, a);
    }
  for (std::size_t q = 0; q < 4; ++q) {
    const PointData& p = g.gauss[q];
    PointState<S>& k = s.gauss[q];
    point_state<S>(p, x, s.field.f, true, k);
    Eigen::Matrix<S, 3, 2> e_nat;
    for (int a = 0; a < 2; ++a)
      for (int j = 0; j < 3; ++j)
        e_nat(j, a) = k.T.col(j).dot(k.y.col(a)) - p.ref_nat(j, a);
    if (form.ans) {
      e_nat(2, 0) = 0.5 * (1.0 - p.eta) * gt[0] + 0.5 * (1.0 + p.eta) * gt[1];
      e_nat(2, 1) = 0.5 * (1.0 - p.xi) * gt[2] + 0.5 * (1.0 + p.xi) * gt[3];
    }
    const Eigen::Matrix<S, 3, 2> eps = e_nat * p.J_inv;
    const Eigen::Matrix<S, 3, 2> kap = k.Gamma.transpose() * k.phi_s;
    Strain<S>& e = s.e[q];
    e.template segment<3>(0) = eps.col(0);
    e.template segment<3>(3) = eps.col(1);
    e.template segment<3>(6) = kap.col(0);
    e.template segment<3>(9) = kap.col(1);
    if (alpha != nullptr) {
      const Eigen::Map<const Eigen::Matrix<double, kEasParameters, 1>> a(alpha);
      const Strain<double> ea = eas[q] * a;
      for (int i = 0; i < 12; ++i) e[i] += ea[i];
    }
  }
}

// ------------------------------------------------- the seeded geometric pass
// The geometric stiffness differentiates the reverse forces along the 12 nodal
// rotations. Rather than recomputing the field (the polar factor's iteration, log) and
// the point triads (exp) in dual numbers, their duals are seeded from the values and
// first variations the double pass already has (StrainVariations):
//   Tbar = U          dU = [omega x] U
//   phi_n             d phi_n (FieldVariation)
//   T at a point      dT = [Psi x] T
//   phi, phi/k        d phi, d phi/k
// and only what the forces read beyond these (the field's maps UHinv, C_n, Gamma_inv_n
// and Gamma at the points) is evaluated in dual arithmetic from the seeded values
// (field_maps(), lifted_tangent(): the coefficients lifted, lifted_rotation.hpp).
// Values are those of the double pass; gradients are the
// exact first variations, so the result is that of element_state() in duals up to
// rounding.

// The dual of a 3-vector from its value and its variation d (3 x 12): entry i with
// gradient row i of d.
template <class S>
V3<S> seeded(const V3<double>& v, const RotationRows<double>& d) {
  V3<S> r;
  for (int i = 0; i < 3; ++i) r[i] = S(v[i], d.row(i).transpose());
  return r;
}

// The dual of a matrix whose columns turn with the spatial rotations Psi (3 x 12):
// d(column m) along direction d = Psi_d x M_m.
template <class S>
M3<S> seeded_turning(const M3<double>& M, const RotationRows<double>& Psi) {
  M3<S> r;
  for (int m = 0; m < 3; ++m)
    for (int i = 0; i < 3; ++i) r(i, m).val = M(i, m);
  for (int d = 0; d < kNodalDirections; ++d) {
    const V3<double> w = Psi.col(d);
    for (int m = 0; m < 3; ++m) {
      const V3<double> c = w.cross(V3<double>(M.col(m)));
      for (int i = 0; i < 3; ++i) r(i, m).grad[d] = c[i];
    }
  }
  return r;
}

// The same for node n's triad, which turns with node n's rotation only: direction
// 3n + k is e_k x M_m, the others are zero.
template <class S>
M3<S> seeded_nodal_turning(const M3<double>& M, int n) {
  M3<S> r;
  for (int m = 0; m < 3; ++m)
    for (int i = 0; i < 3; ++i) r(i, m) = S(M(i, m));
  for (int k = 0; k < 3; ++k)
    for (int m = 0; m < 3; ++m) {
      const V3<double> c = V3<double>::Unit(k).cross(V3<double>(M.col(m)));
      for (int i = 0; i < 3; ++i) r(i, m).grad[3 * n + k] = c[i];
    }
  return r;
}

template <class S>
void seeded_point_state(const PointSeed<double>& seed, bool curvature, PointState<S>& k) {
  k.phi = seeded<S>(seed.phi, seed.dphi);
  k.T = seeded_turning<S>(seed.T, seed.Psi);
  k.Gamma = lifted_tangent<S>(k.phi);
  k.y = seed.y;
  if (curvature)
    for (int c = 0; c < 2; ++c)
      k.phi_s.col(c) = seeded<S>(V3<double>(seed.phi_s.col(c)),
                                 seed.dphi_s[static_cast<std::size_t>(c)]);
}

// The element state over the rotations, S = Dual<12>, seeded from the double pass v
// (strain_variations() at the same state); R: the nodal orientations. The strains
// s.e are not set (the forces do not read them).
template <class S>
void seeded_element_state(const Formulation& form, const StrainVariations<double>& v,
                          const std::array<M3<double>, 4>& R,
                          const std::array<Eigen::Matrix3d, 4>& A, ElementState<S>& s) {
  static_assert(S::size == kNodalDirections, "a dual over the 12 nodal rotations");
  // The nodal triads T_n = R_n A_n turn with node n's rotation only.
  std::array<M3<S>, 4> T;
  M3<S> mean = M3<S>::Zero();
  for (std::size_t n = 0; n < 4; ++n) {
    T[n] = seeded_nodal_turning<S>(M3<double>(R[n] * A[n]), static_cast<int>(n));
    mean += T[n];
  }
  mean = (S(0.25) * mean).eval();
  s.field.f.Tbar = seeded_turning<S>(v.field.f.Tbar, v.field.omega);
  for (std::size_t n = 0; n < 4; ++n)
    s.field.f.phi[n] = seeded<S>(v.field.f.phi[n], v.field.dphi[n]);
  field_maps<S>(T, mean, false, s.field);
  if (form.ans)
    for (std::size_t t = 0; t < 4; ++t)
      seeded_point_state<S>(v.tying[t], false, s.tying[t]);
  for (std::size_t q = 0; q < 4; ++q) seeded_point_state<S>(v.gauss[q], true, s.gauss[q]);
}

// ADDS sum_gp B_gp^T sigma_gp into the 24 node rows of out. sigma: the stress
// resultants times the Gauss weights det J (held fixed: double).
template <class S>
void add_node_forces(const ElementGeometry& g, const Formulation& form,
                     const ElementState<S>& s, const std::array<Strain<double>, 4>& sigma,
                     S* out) {
  std::array<V3<S>, 4> gn;  // adjoints of phi_n
  for (auto& v : gn) v = V3<S>::Zero();
  V3<S> m_sum = V3<S>::Zero();
  // A point's natural-strain stresses lambda (3 x 2) and curvature stresses l (3 x 2,
  // or null) into the node rows, gn and m_sum.
  auto point = [&](const PointData& p, const PointState<S>& k,
                   const Eigen::Matrix<double, 3, 2>& lambda,
                   const Eigen::Matrix<double, 3, 2>* l) {
    V3<S> m = V3<S>::Zero();
    for (int a = 0; a < 2; ++a) {
      const V3<S> ta = k.T * lambda.col(a);
      for (int n = 0; n < 4; ++n) {
        const double w = p.dN_dxi(n, a);
        for (int i = 0; i < 3; ++i) out[6 * n + kPositionOffset + i] += w * ta[i];
      }
      m += cross_double(ta, V3<double>(k.y.col(a)));
    }
    m_sum += m;
    V3<S> gphi = k.Gamma.transpose() * (s.field.f.Tbar.transpose() * m);
    if (l != nullptr)
      for (int c = 0; c < 2; ++c) {
        const V3<double> lc = l->col(c);
        // The residual keeps the matrix form (its arithmetic unchanged to the bit); the
        // geometric pass takes the cheaper vector form, equal to rounding.
        if constexpr (std::is_same_v<S, double>)
          gphi.noalias() -=
              alula::so3::d_tangent(V3<S>(-k.phi), V3<S>(k.phi_s.col(c))).transpose() *
              lc;
        else
          gphi -= d_tangent_transpose_times<S>(V3<S>(-k.phi), V3<S>(k.phi_s.col(c)), lc);
        const V3<S> gs = k.Gamma * lc;
        for (std::size_t n = 0; n < 4; ++n) gn[n] += p.dN_ds(static_cast<int>(n), c) * gs;
      }
    for (std::size_t n = 0; n < 4; ++n) gn[n] += p.N[n] * gphi;
  };
  // ANS: the transverse-shear stresses of the Gauss points go to the tying points.
  std::array<double, 4> lt{};
  for (std::size_t q = 0; q < 4; ++q) {
    const PointData& p = g.gauss[q];
    const Strain<double>& sg = sigma[q];
    Eigen::Matrix<double, 3, 2>
        lambda;  // lambda(j, a) = sum_k J_inv(a, k) sigma_eps(j, k)
    for (int a = 0; a < 2; ++a)
      for (int j = 0; j < 3; ++j)
        lambda(j, a) = p.J_inv(a, 0) * sg[j] + p.J_inv(a, 1) * sg[3 + j];
    if (form.ans) {
      lt[0] += 0.5 * (1.0 - p.eta) * lambda(2, 0);
      lt[1] += 0.5 * (1.0 + p.eta) * lambda(2, 0);
      lt[2] += 0.5 * (1.0 - p.xi) * lambda(2, 1);
      lt[3] += 0.5 * (1.0 + p.xi) * lambda(2, 1);
      lambda(2, 0) = 0.0;
      lambda(2, 1) = 0.0;
    }
    Eigen::Matrix<double, 3, 2> l;
    l.col(0) = sg.template segment<3>(6);
    l.col(1) = sg.template segment<3>(9);
    point(p, s.gauss[q], lambda, &l);
  }
  if (form.ans)
    for (std::size_t t = 0; t < 4; ++t) {
      Eigen::Matrix<double, 3, 2> lambda = Eigen::Matrix<double, 3, 2>::Zero();
      lambda(2, t < 2 ? 0 : 1) = lt[t];
      point(g.tying[t], s.tying[t], lambda, nullptr);
    }
  // The field: u_n = U Gamma_inv_n^T g_n, F_theta_n = u_n + Omega_n^T (m_sum - sum u).
  const M3<S>& U = s.field.f.Tbar;
  std::array<V3<S>, 4> u;
  V3<S> rest = m_sum;
  for (std::size_t n = 0; n < 4; ++n) {
    u[n] = U * (s.field.Gamma_inv[n].transpose() * gn[n]);
    rest -= u[n];
  }
  const V3<S> h = s.field.UHinv.transpose() * rest;
  for (std::size_t n = 0; n < 4; ++n) {
    const V3<S> r = u[n] + U * (s.field.C[n].transpose() * h);
    for (int i = 0; i < 3; ++i) out[6 * n + kRotationOffset + i] += r[i];
  }
}

}  // namespace shell4
