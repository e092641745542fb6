// The element's tangent stiffness kept in blocks by kind of direction, and written into
// the ABI's layout (shell4.cpp, stiffness()).
//
// Directions grouped: positions x (3n + i), spatial rotations theta (3n + k), the EAS
// parameters alpha (k). The material part sum_gp B^T D B skips the structural zeros of
// B (shell_variation.hpp): the curvature rows 6..11 have no position entries, and the
// membrane EAS modes (alpha 0..3) touch the rows 0..5 only, the bending ones (4..7) the
// rows 6..11 only, each column two rows (eas_rows()). D is symmetric (the ShellLaw
// contract; general_law() symmetrises), so the material part is symmetric: the theta-x,
// x-alpha and theta-alpha blocks are the transposes of the x-theta, alpha-x and
// alpha-theta ones and are not formed. Per Gauss point this is 6.8k multiply-adds
// with a dense D (4.6k with the isotropic one, D B from D's non-zero entries) instead
// of the 17k of the full 12 x 32 product.
//
// The geometric part (rotation columns only, shell4.cpp) adds to x-theta and
// theta-theta; its theta-x block is the transpose of its x-theta one (mixed partials
// commute), so theta-x stays the transpose of x-theta, while theta-theta is not
// symmetric (spatial increments away from equilibrium).
#pragma once

#include <alula/jacobian.hpp>

#include "shell_material.hpp"
#include "shell_variation.hpp"

namespace shell4 {

struct GroupedStiffness {
  using M12 = Eigen::Matrix<double, 12, 12>;
  using Rows8 = Eigen::Matrix<double, kEasParameters, 12>;
  M12 xx = M12::Zero();      // d F_x / d x
  M12 xt = M12::Zero();      // d F_x / d theta (and, transposed, d F_theta / d x)
  M12 tt = M12::Zero();      // d F_theta / d theta
  Rows8 ax = Rows8::Zero();  // d F_alpha / d x (and, transposed, d F_x / d alpha)
  Rows8 at = Rows8::Zero();  // d F_alpha / d theta (transposed: d F_theta / d alpha)
  Eigen::Matrix<double, kEasParameters, kEasParameters> aa =
      Eigen::Matrix<double, kEasParameters, kEasParameters>::Zero();

  // ADDS B^T D B of one Gauss point (D: the law's tangent times the Gauss weight; E:
  // the EAS rows of the point, or null without EAS).
  void add_material(const StrainB<double>& B, const EasRows* E, const Mat12& D) {
    using Rows12 = Eigen::Matrix<double, 12, 12, Eigen::RowMajor>;
    Eigen::Matrix<double, 6, 12, Eigen::RowMajor> Bx;  // rows 0..5, position directions
    Rows12 Bt;                                         // all rows, rotation directions
    for (int n = 0; n < 4; ++n) {
      Bx.middleCols<3>(3 * n) = B.block<6, 3>(0, 6 * n + kPositionOffset);
      Bt.middleCols<3>(3 * n) = B.block<12, 3>(0, 6 * n + kRotationOffset);
    }
    // D B over positions and over rotations, row by row from the non-zero entries of
    // D: the isotropic law has 20 of 144 (no membrane-bending coupling), a general
    // one costs what the dense product would.
    Rows12 Yx = Rows12::Zero(), Yt = Rows12::Zero();
    for (int k = 0; k < 12; ++k)
      for (int i = 0; i < 12; ++i) {
        const double d = D(i, k);
        if (d == 0.0) continue;
        if (k < 6) Yx.row(i) += d * Bx.row(k);
        Yt.row(i) += d * Bt.row(k);
      }
    xx.noalias() += Bx.transpose().lazyProduct(Yx.topRows<6>());
    xt.noalias() += Bx.transpose().lazyProduct(Yt.topRows<6>());
    tt.noalias() += Bt.transpose().lazyProduct(Yt);
    if (E == nullptr) return;
    // E^T Y and E^T D E from the two rows of each EAS column.
    Eigen::Matrix<double, 12, kEasParameters> DE;
    std::array<double, kEasParameters> w0, w1;
    for (int c = 0; c < kEasParameters; ++c) {
      const int r0 = eas_row(c, 0), r1 = eas_row(c, 1);
      w0[c] = (*E)(r0, c);
      w1[c] = (*E)(r1, c);
      ax.row(c) += w0[c] * Yx.row(r0) + w1[c] * Yx.row(r1);
      at.row(c) += w0[c] * Yt.row(r0) + w1[c] * Yt.row(r1);
      DE.col(c) = w0[c] * D.col(r0) + w1[c] * D.col(r1);
    }
    for (int c = 0; c < kEasParameters; ++c)
      aa.row(c) += w0[c] * DE.row(eas_row(c, 0)) + w1[c] * DE.row(eas_row(c, 1));
  }

  // The rows of EAS column c (eas_rows()): mode (a, j) of the membrane (c = 2a + j) or
  // of the bending (c = 4 + 2a + j) strains enters component j of the k-th Cartesian
  // derivative, row 3k + j of eps (k = 0, 1) or of kappa (6 + 3k + j), and no other.
  static int eas_row(int c, int k) { return (c < 4 ? 0 : 6) + 3 * k + c % 2; }

  // ADDS the geometric part G(c, j) = d F_c / d theta_j (c: the 24 node rows in the
  // ABI's order 6n + i, sigma held fixed).
  void add_geometric(const Eigen::Matrix<double, kNodeDirections, kNodalDirections>& G) {
    for (int n = 0; n < 4; ++n) {
      xt.middleRows<3>(3 * n) += G.middleRows<3>(6 * n + kPositionOffset);
      tt.middleRows<3>(3 * n) += G.middleRows<3>(6 * n + kRotationOffset);
    }
  }

  // Writes alpha K: node rows 6n + i (x, theta), EAS rows from 24; node columns 12n + i
  // (x, theta, then v, w untouched), EAS columns from 48. One block per node pair.
  void write(const alula::JacobianWriter& jw, double alpha, bool eas) const {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        Eigen::Matrix<double, 6, 6> k;
        k.topLeftCorner<3, 3>() = alpha * xx.block<3, 3>(3 * a, 3 * b);
        k.topRightCorner<3, 3>() = alpha * xt.block<3, 3>(3 * a, 3 * b);
        k.bottomLeftCorner<3, 3>() = alpha * xt.block<3, 3>(3 * b, 3 * a).transpose();
        k.bottomRightCorner<3, 3>() = alpha * tt.block<3, 3>(3 * a, 3 * b);
        jw.add_block(6 * a, 12 * b, k);
      }
    if (!eas) return;
    for (int n = 0; n < 4; ++n) {
      Eigen::Matrix<double, kEasParameters, 6> r;  // EAS rows, node n's columns
      r.leftCols<3>() = alpha * ax.middleCols<3>(3 * n);
      r.rightCols<3>() = alpha * at.middleCols<3>(3 * n);
      jw.add_block(kNodeDirections, 12 * n, r);
      jw.add_block(6 * n, 48, r.transpose());
    }
    jw.add_block(kNodeDirections, 48, alpha * aa);
  }
};

}  // namespace shell4
