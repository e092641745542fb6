// A SUNDIALS linear solver (a direct, matrix-based SUNLinearSolver for IDA) that
// factors the Newton matrix with CondensedLU: the nodes' positions eliminated through
// their kinematic rows (if blocks are given), the private unknowns condensed, the rest
// equilibrated and factored by KLU. IDA's Newton iteration sees the exact solution of
// J x = b, as with SUNLinSol_KLU.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <vector>

#include "alula/kernel/solver/condensed_lu.hpp"

namespace alula::kernel {

// The pattern is the CSC pattern of the SUNSparseMatrix IDA will pass to setup();
// kinematic: the nodes' blocks whose velocities CondensedLU eliminates.
SUNLinearSolver make_condensed_linear_solver(
    SUNContext ctx, alula_index n, const std::vector<alula_index>& col_ptr,
    const std::vector<alula_index>& row_idx,
    const std::vector<std::vector<alula_index>>& private_sets,
    const CondensedLUOptions& options = {},
    const std::vector<KinematicBlock>& kinematic = {});

// The factorisation behind a solver made above (for statistics); nullptr otherwise.
const CondensedLU* condensed_lu_of(SUNLinearSolver ls);

}  // namespace alula::kernel
