// IDA's Newton solver with a bound on the age of its Jacobian.
//
// IDA re-evaluates the iteration matrix dF/dy + cj dF/dy' only when cj has changed by
// more than its dcj (a change of step size or order) or after a convergence failure;
// while the step size stays put, the matrix of many steps ago is kept. That is right
// for a mechanism, and wrong for a stiff structure turning through large angles: its
// membrane stiffness turns with it, the old matrix soon makes Newton diverge, and each
// divergence cuts the step by 4 (the flapping plate at 30 Hz took 370000 steps that
// way, docs/solvers.md). CVODE bounds the age (msbp, 20 steps); IDA 6 does not, so this
// wrapper does: it is SUNDIALS' own Newton solver (SUNNonlinSol_Newton) whose solve asks
// for a new matrix once the current one has served max_age solves.
#pragma once

#include <sundials/sundials_nonlinearsolver.h>

namespace alula::kernel {

// Makes a Newton solver for IDA on vectors like y; max_age <= 0 leaves IDA's own rule.
// Free it with SUNNonlinSolFree after IDAFree.
SUNNonlinearSolver make_aged_newton(N_Vector y, SUNContext ctx, int max_age);

}  // namespace alula::kernel
