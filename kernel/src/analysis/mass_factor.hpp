// A factor L of a symmetric positive semi-definite mass matrix, B = L L^T, with one
// column per massive direction: the massless ones (rotations without rotary inertia,
// nodes without mass) are left out, so that L^T (K - sigma B)^-1 L is the shift-invert
// operator of the standard problem on the massive directions alone, with the massless
// ones condensed statically by the solve itself (the dense path's step 3, implicitly).
//
// A lumped mass splits into per-node blocks (column_blocks): each is factored from its
// eigen-decomposition, V diag(sqrt(d)), with d below 1e-12 of the largest mass
// eigenvalue counted massless, the dense path's test. A block too large for that (a
// consistent mass couples the nodes of a whole mesh) is factored by a sparse Cholesky
// and must be positive definite.
#pragma once

#include <Eigen/SparseCore>
#include <string>

namespace alula::kernel {

struct MassFactor {
  Eigen::SparseMatrix<double> L;    // n x massive
  Eigen::Index massless = 0;        // n - massive
  Eigen::Index cholesky_block = 0;  // size of the largest block factored by Cholesky
};

// Throws KernelError if a large block is not positive definite.
MassFactor mass_factor(const Eigen::SparseMatrix<double>& B);

}  // namespace alula::kernel
