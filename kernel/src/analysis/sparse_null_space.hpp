// A sparse orthonormal basis Z of the null space of a constraint Jacobian G (rows:
// constraint equations, columns: node unknowns), for eliminating the constraints of a
// large model: u = Z v satisfies G u = 0 for every v.
//
// Constraints act on few unknowns each (a clamp or a total joint on one node's, a hinge
// on two nodes'), so G splits into independent blocks: the connected components of the
// graph whose vertices are the columns and in which a row joins every column it
// touches. An unknown no row touches is free (a column of the identity in Z); each
// block's null space is that of a small dense matrix, from its SVD. The singular values
// of G are those of its blocks together, so the rank test is the dense path's, 1e-10 of
// max(1, largest singular value of G), and Z is the dense path's basis up to a rotation
// within each block's null space: the reduced eigenproblem has the same eigenvalues.
// The cost is that of the dense SVD of the largest block (reported): small for supports
// and joints, cubic in its size for a constraint that ties many nodes together.
#pragma once

#include <Eigen/SparseCore>

namespace alula::kernel {

struct SparseNullSpace {
  Eigen::SparseMatrix<double> Z;  // columns x (columns - rank)
  Eigen::Index rank = 0;
  Eigen::Index largest_block = 0;  // columns of the largest dense block
};

SparseNullSpace sparse_null_space(const Eigen::SparseMatrix<double>& G);

}  // namespace alula::kernel
