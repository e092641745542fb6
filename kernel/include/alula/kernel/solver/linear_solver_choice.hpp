// analysis.linear_solver of the dynamic and static analyses: how the Newton matrix is
// factored (docs/solvers.md, "Linear algebra").
//   condensed  private unknowns condensed, the rest equilibrated, KLU (the default)
//   scaled     equilibrated, KLU, nothing condensed
//   klu        KLU on the matrix as assembled (dynamics: SUNDIALS' SUNLinSol_KLU)
#pragma once

namespace alula::kernel {

enum class LinearSolverChoice { Condensed, Scaled, Klu };
inline constexpr const char* kLinearSolverNames[] = {"condensed", "scaled", "klu"};
inline constexpr const char* kLinearSolverChoices = "condensed|scaled|klu";
inline constexpr const char* kLinearSolverHelp =
    "Newton matrix factorisation: condensed (the unknowns private to one element "
    "condensed out, the rest equilibrated, KLU), scaled (equilibrated, KLU), klu "
    "(KLU on the matrix as assembled)";

}  // namespace alula::kernel
