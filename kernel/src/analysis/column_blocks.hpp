// The independent blocks of a sparse matrix's columns: the connected components of the
// graph whose vertices are the columns and in which each row joins every column it has
// a nonzero in. Columns with no nonzero belong to no block. A constraint Jacobian or a
// lumped mass matrix splits into many small blocks (a node's, a joint's two nodes'),
// each of which can then be treated as a small dense matrix.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

namespace alula::kernel {

// Each block's columns in ascending order; blocks ordered by their first column.
std::vector<std::vector<Eigen::Index>> column_blocks(
    const Eigen::SparseMatrix<double>& A);

}  // namespace alula::kernel
