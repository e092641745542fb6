// The dense eigen solver, for models up to a few thousand unknowns: every eigenpair of
// the reduced problem.
//   1. constraints: u = Z v with Z an orthonormal null-space basis of G (an SVD);
//   2. internal algebraic unknowns (EAS parameters, ...) are condensed statically,
//      K_uu - K_uq K_qq^-1 K_qu; they carry no mass;
//   3. massless directions of Z^T M Z (rotations without rotary inertia) are condensed
//      the same way in the eigenbasis of the reduced mass;
//   4. the standard problem M^-1/2 K M^-1/2 w = omega^2 w: at the unstressed reference
//      K is symmetric and is symmetrised (Eigen's SelfAdjointEigenSolver; the asymmetry
//      found is reported); prestressed, K is in general not symmetric (the tangent
//      for spatial rotation increments under stress) and the general EigenSolver
//      takes it as it is, omega^2 the real parts.
#pragma once

#include <Eigen/Core>

#include "eigen_modes.hpp"

namespace alula::kernel {

// K, Macc: the static-layout stiffness and acceleration Jacobians, dense.
EigenModes dense_eigen(const Eigen::MatrixXd& K, const Eigen::MatrixXd& Macc,
                       const EigenProblem& p);

}  // namespace alula::kernel
