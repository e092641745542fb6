#include "mass_factor.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <vector>

#include "alula/kernel/error.hpp"
#include "column_blocks.hpp"

namespace alula::kernel {

namespace {

// Blocks up to this size are factored densely (their eigen-decomposition costs the cube
// of the size: a node's 6, a joint's 12, a small rigid assembly's few hundred).
constexpr Eigen::Index kDenseBlock = 600;

using SpMat = Eigen::SparseMatrix<double>;

// B's rows and columns `idx` (ascending, a block of column_blocks: no entry of these
// columns lies outside it), gathered column by column.
SpMat sub(const SpMat& B, const std::vector<Eigen::Index>& idx) {
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t j = 0; j < idx.size(); ++j)
    for (SpMat::InnerIterator it(B, idx[j]); it; ++it) {
      if (it.value() == 0.0) continue;
      const auto i = std::lower_bound(idx.begin(), idx.end(), it.row()) - idx.begin();
      t.emplace_back(i, static_cast<Eigen::Index>(j), it.value());
    }
  SpMat S(static_cast<Eigen::Index>(idx.size()), static_cast<Eigen::Index>(idx.size()));
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

}  // namespace

MassFactor mass_factor(const SpMat& B) {
  const auto blocks = column_blocks(B);
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eig(blocks.size());
  double mmax = 0.0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const SpMat Bb = sub(B, blocks[b]);
    if (Bb.rows() <= kDenseBlock) {
      eig[b].compute(Eigen::MatrixXd(Bb));
      mmax = std::max(mmax, eig[b].eigenvalues().cwiseAbs().maxCoeff());
    } else {
      mmax = std::max(mmax, Bb.diagonal().cwiseAbs().maxCoeff());
    }
  }
  mmax = std::max(mmax, 1e-300);
  MassFactor out;
  std::vector<Eigen::Triplet<double>> l;
  Eigen::Index col = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto& idx = blocks[b];
    const auto nb = static_cast<Eigen::Index>(idx.size());
    if (nb <= kDenseBlock) {
      for (Eigen::Index k = 0; k < nb; ++k) {
        const double d = eig[b].eigenvalues()[k];
        if (d <= 1e-12 * mmax) continue;
        const double s = std::sqrt(d);
        for (Eigen::Index i = 0; i < nb; ++i)
          if (eig[b].eigenvectors()(i, k) != 0.0)
            l.emplace_back(idx[static_cast<std::size_t>(i)], col,
                           s * eig[b].eigenvectors()(i, k));
        ++col;
      }
      continue;
    }
    // P Bb P^T = Lc Lc^T, so Bb = (P^T Lc) (P^T Lc)^T.
    const SpMat Bb = sub(B, idx);
    const Eigen::SimplicialLLT<SpMat> llt(Bb);
    if (llt.info() != Eigen::Success)
      throw KernelError("eigen (sparse): the mass matrix couples " + std::to_string(nb) +
                        " unknowns and is not positive definite over them (massless "
                        "directions in a consistent mass); use method dense");
    const SpMat Lb = llt.permutationPinv() * SpMat(llt.matrixL());
    for (Eigen::Index k = 0; k < Lb.outerSize(); ++k)
      for (SpMat::InnerIterator it(Lb, k); it; ++it)
        l.emplace_back(idx[static_cast<std::size_t>(it.row())], col + k, it.value());
    col += nb;
    out.cholesky_block = std::max(out.cholesky_block, nb);
  }
  out.L.resize(B.rows(), col);
  out.L.setFromTriplets(l.begin(), l.end());
  out.massless = B.rows() - col;
  return out;
}

}  // namespace alula::kernel
