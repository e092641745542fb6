#include "sparse_null_space.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "column_blocks.hpp"

namespace alula::kernel {

SparseNullSpace sparse_null_space(const Eigen::SparseMatrix<double>& G) {
  const Eigen::Index n = G.cols();
  const auto blocks = column_blocks(G);
  // Each block's dense rows and columns of G (a row belongs to the block of its
  // columns), and its SVD; the rank tolerance needs the largest singular value of all.
  std::vector<Eigen::Index> block_of(static_cast<std::size_t>(n), -1);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (Eigen::Index c : blocks[b])
      block_of[static_cast<std::size_t>(c)] = static_cast<Eigen::Index>(b);
  std::vector<std::vector<Eigen::Triplet<double>>> entries(blocks.size());
  std::vector<std::vector<Eigen::Index>> row_local(blocks.size());
  std::vector<Eigen::Index> row_in_block(static_cast<std::size_t>(G.rows()), -1);
  for (Eigen::Index c = 0; c < G.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(G, c); it; ++it) {
      if (it.value() == 0.0) continue;
      const auto b = static_cast<std::size_t>(block_of[static_cast<std::size_t>(c)]);
      auto& r = row_in_block[static_cast<std::size_t>(it.row())];
      if (r < 0) {
        r = static_cast<Eigen::Index>(row_local[b].size());
        row_local[b].push_back(it.row());
      }
      const auto j =
          std::lower_bound(blocks[b].begin(), blocks[b].end(), c) - blocks[b].begin();
      entries[b].emplace_back(r, j, it.value());
    }
  SparseNullSpace out;
  std::vector<Eigen::JacobiSVD<Eigen::MatrixXd>> svd(blocks.size());
  double smax = 0.0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto nb = static_cast<Eigen::Index>(blocks[b].size());
    Eigen::MatrixXd Gb =
        Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(row_local[b].size()), nb);
    for (const auto& t : entries[b]) Gb(t.row(), t.col()) += t.value();
    svd[b].compute(Gb, Eigen::ComputeFullV);
    smax = std::max(smax, svd[b].singularValues().maxCoeff());
    out.largest_block = std::max(out.largest_block, nb);
  }
  const double tol = 1e-10 * std::max(1.0, smax);
  // Z: the free columns as they are, then each block's null-space columns.
  std::vector<Eigen::Triplet<double>> z;
  Eigen::Index zc = 0;
  for (Eigen::Index c = 0; c < n; ++c)
    if (block_of[static_cast<std::size_t>(c)] < 0) z.emplace_back(c, zc++, 1.0);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    Eigen::Index rank = 0;
    for (Eigen::Index k = 0; k < svd[b].singularValues().size(); ++k)
      if (svd[b].singularValues()[k] > tol) ++rank;
    out.rank += rank;
    const auto nb = static_cast<Eigen::Index>(blocks[b].size());
    const Eigen::MatrixXd V = svd[b].matrixV().rightCols(nb - rank);
    for (Eigen::Index k = 0; k < V.cols(); ++k, ++zc)
      for (Eigen::Index i = 0; i < nb; ++i)
        if (V(i, k) != 0.0)
          z.emplace_back(blocks[b][static_cast<std::size_t>(i)], zc, V(i, k));
  }
  out.Z.resize(n, zc);
  out.Z.setFromTriplets(z.begin(), z.end());
  return out;
}

}  // namespace alula::kernel
