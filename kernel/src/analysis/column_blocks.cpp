#include "column_blocks.hpp"

#include <algorithm>
#include <numeric>

namespace alula::kernel {

std::vector<std::vector<Eigen::Index>> column_blocks(
    const Eigen::SparseMatrix<double>& A) {
  const auto n = static_cast<std::size_t>(A.cols());
  // Union-find over the columns, the root of a set its lowest column.
  std::vector<Eigen::Index> parent(n);
  std::iota(parent.begin(), parent.end(), Eigen::Index{0});
  const auto find = [&](Eigen::Index i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
      auto& p = parent[static_cast<std::size_t>(i)];
      p = parent[static_cast<std::size_t>(p)];  // path halving
      i = p;
    }
    return i;
  };
  std::vector<char> touched(n, 0);
  // A row's first column seen, which its later columns join. Exact zeros join nothing:
  // they are entries of an assembly pattern, not dependencies.
  std::vector<Eigen::Index> row_first(static_cast<std::size_t>(A.rows()), -1);
  for (Eigen::Index c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it) {
      if (it.value() == 0.0) continue;
      touched[static_cast<std::size_t>(c)] = 1;
      auto& first = row_first[static_cast<std::size_t>(it.row())];
      if (first < 0) {
        first = c;
        continue;
      }
      const Eigen::Index a = find(first), b = find(c);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<Eigen::Index> block_of(n, -1);
  std::vector<std::vector<Eigen::Index>> blocks;
  for (Eigen::Index c = 0; c < A.cols(); ++c) {
    if (!touched[static_cast<std::size_t>(c)]) continue;
    auto& b = block_of[static_cast<std::size_t>(find(c))];
    if (b < 0) {
      b = static_cast<Eigen::Index>(blocks.size());
      blocks.emplace_back();
    }
    blocks[static_cast<std::size_t>(b)].push_back(c);
  }
  return blocks;
}

}  // namespace alula::kernel
