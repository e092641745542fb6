// The sparse eigen solver: shift-invert about sigma on the sparse K and M, for models
// beyond the dense solver's reach.
//
// 1. Constraints: u = Z v, Z a sparse orthonormal null-space basis of G = dg/du
//    (sparse_null_space.hpp: block-wise SVD, the dense path's basis block by block).
// 2. Reduced unknowns y = (v, q), q the internal algebraic unknowns (EAS, ...), kept:
//      A = [Z^T K_uu Z, Z^T K_uq; K_qu Z, K_qq],   B = [Z^T M_uu Z, 0; 0, 0].
//    The finite eigenvalues of the pencil (A, B) are those of the dense path's
//    statically condensed problem: the rows of massless unknowns say
//    A_0m y_m + A_00 y_0 = 0, which is the condensation. The sparse LU of A - sigma B
//    does it, with no condensed matrix formed.
// 3. B = L L^T on the massive directions (mass_factor.hpp), and the operator
//      C = L^T (A - sigma B)^-1 L = (H - sigma I)^-1,   H = L^-1 A_c L^-T,
//    the shift-invert of the dense path's standard problem M^-1/2 K M^-1/2 (A_c the
//    condensed stiffness). (A - sigma B) is factored once (KLU); each application of C
//    is one pair of triangular solves.
// 4. Symmetric A (about the reference, or a symmetric prestressed tangent): C is
//    symmetric, Spectra's SymEigsShiftSolver (Lanczos). Otherwise (spatial rotation
//    increments under stress, follower loads) GenEigsRealShiftSolver (Arnoldi), real
//    shift, complex eigenvalues possible. The `modes` eigenvalues nearest sigma are
//    returned, ascending in their real part. Symmetry is judged on A as the dense path
//    judges its condensed K_r (relative asymmetry above 1e-10 about a static state).
// 5. Shapes: y = (A - sigma B)^-1 L w for an eigenvector w of C, u = Z v.
#pragma once

#include <Eigen/SparseCore>

#include "eigen_modes.hpp"

namespace alula::kernel {

// K, M: the static-layout stiffness and acceleration Jacobians (square, all unknowns).
// Throws KernelError when A - sigma B is singular (sigma an eigenvalue: a model with
// rigid-body modes at sigma = 0) or the iteration does not converge.
EigenModes sparse_eigen(const Eigen::SparseMatrix<double>& K,
                        const Eigen::SparseMatrix<double>& M, const EigenProblem& p);

}  // namespace alula::kernel
