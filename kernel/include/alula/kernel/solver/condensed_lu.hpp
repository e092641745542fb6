// Sparse LU of a Newton matrix with the unknowns private to one element condensed out
// and the rest equilibrated, for IDA (through ida_linear_solver.hpp) and the static
// drivers.
//
// Condensing: the unknowns a contribution keeps to itself (shell4's EAS parameters)
// are split, at construction and from the pattern alone, into groups: the connected
// components of the internal-internal pattern of each contribution. A group I is
// condensed when it is small (<= max_group), its diagonal entries are in the pattern,
// it couples to no other contribution's private unknowns, and the rows R and columns
// C it couples to already form a dense block R x C of the pattern: then the Schur
// complement
//   S = A_nn - A_ni A_ii^-1 A_in
// has the pattern of A_nn (no fill). KLU factors S only; a solve reduces the right-hand
// side (b_n -= A_ni A_ii^-1 b_i), solves S x_n = b_n and back-substitutes
// (x_i = A_ii^-1 (b_i - A_in x_n)). Patterns, scatter maps and the groups' dense
// buffers are built once: factor() and solve() do not allocate (except KLU's full
// factorisation, see sparse_lu.hpp).
//
// Eliminating through the kinematic rows (dynamic layouts, kinematic_elimination.hpp):
// before the condensation, each node's x and q (or v and w) are eliminated through
// its kinematic rows, and the groups are found on that stage's reduced matrix, so KLU
// factors 6 (or 7) of each node's 13 unknowns. This order because a shell's EAS rows
// reach every unknown of its nodes (a dense block): condensed first, a group's C holds
// x, q, v and w of its 4 nodes (52 columns), condensed second only v and w (24), and
// the groups' Schur products shrink accordingly; the kinematic stage's pivot blocks do
// not involve private unknowns, so it sees A as it is. The solve undoes the stages in
// reverse.
//
// Equilibrating: the matrix KLU factors, S, is factored as Dr S Dc, with Dr and Dc from a
// few sweeps of Ruiz's scaling (rows and columns divided by the square root of their
// largest entry), recomputed from the values at each factor(): the Newton matrix mixes
// positions, rotations, velocities and multipliers with entries from 1 to 1e10, which
// KLU's row scaling alone leaves with an rcond of 1e-13. Scaling is internal (scale,
// solve, unscale): the solution is that of the unscaled system.
#pragma once

#include <memory>
#include <vector>

#include "alula/abi.h"
#include "alula/kernel/model.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/kernel/solver/kinematic_elimination.hpp"
#include "alula/kernel/solver/sparse_lu.hpp"

namespace alula::kernel {

struct CondensedLUOptions {
  bool condense = true;     // condense the private unknowns' groups
  bool equilibrate = true;  // Ruiz-scale the (condensed) matrix before KLU
  // Through the kinematic blocks given, if any: eliminate the positions (x, q: KLU
  // factors v, w) or the velocities (KLU factors x, q and |q|'s row).
  bool eliminate_kinematic = true;
  Eliminated eliminated = Eliminated::Positions;
  alula_index max_group = 64;
};

class CondensedLU {
 public:
  // private_sets: for each contribution, the unknowns only it sees (candidates; each
  // set is split into groups and each group checked as above). kinematic: the nodes'
  // kinematic rows and velocity unknowns (kinematic_blocks(); none: no elimination).
  CondensedLU(alula_index n, const std::vector<alula_index>& col_ptr,
              const std::vector<alula_index>& row_idx,
              const std::vector<std::vector<alula_index>>& private_sets,
              const CondensedLUOptions& options = {},
              const std::vector<KinematicBlock>& kinematic = {});
  ~CondensedLU();
  CondensedLU(const CondensedLU&) = delete;
  CondensedLU& operator=(const CondensedLU&) = delete;

  // Factors the matrix with these CSC values; false if singular (a group's block or
  // S), singular_column() naming an unknown of the original numbering. A node whose
  // velocity block is rank-deficient is no longer eliminated (the structure is rebuilt
  // once for it, allocating: kinematic_fallbacks()).
  bool factor(const double* values);
  // Solves in place (b holds the right-hand side, then the solution).
  void solve(double* b);
  alula_index singular_column() const { return singular_col_; }

  double rcond() const { return lu_->rcond(); }  // of the scaled matrix KLU factors
  long factorisations() const { return lu_->factorisations(); }
  long full_factorisations() const { return lu_->full_factorisations(); }
  long refactorisations() const { return lu_->refactorisations(); }
  alula_index condensed_unknowns() const { return en_ - nr_; }  // private ones
  alula_index groups() const { return static_cast<alula_index>(groups_.size()); }
  // What KLU factors (after both stages).
  alula_index reduced_size() const { return nr_; }
  alula_index reduced_nonzeros() const { return static_cast<alula_index>(s_row_.size()); }
  alula_index kinematic_eliminated() const {  // unknowns
    return kin_ ? kin_->eliminated_unknowns() : 0;
  }
  alula_index kinematic_fallbacks() const { return kin_ ? kin_->excluded() : 0; }

 private:
  struct Group {
    alula_index m = 0, nrow = 0, ncol = 0;
    std::size_t unknowns = 0;  // offset in idx_: I (m), then R (nrow), then C (ncol)
    std::size_t slots = 0;     // offset in slot_: ii (m*m), in (m*ncol), ni (nrow*m)
    std::size_t s_slots = 0;   // offset in s_slot_: S entries R x C (nrow*ncol)
    std::size_t values = 0;    // offset in pool_: LU (m*m), X (m*ncol), A_ni (nrow*m)
    std::size_t pivots = 0;    // offset in piv_
  };
  void find_groups(const std::vector<std::vector<alula_index>>& private_sets,
                   alula_index max_group);
  void build_stages();
  void build_reduced();
  alula_index original(alula_index u) const;  // the stages' numbering -> A's
  bool condense(const Group& g, const double* values);
  void equilibrate();

  alula_index n_, nr_ = 0;
  std::vector<alula_index> col_ptr_, row_idx_;
  CondensedLUOptions opt_;
  std::vector<Group> groups_;
  std::vector<alula_index> idx_, slot_, s_slot_, piv_;
  std::vector<double> pool_;
  std::vector<alula_index> reduced_of_;  // original unknown -> S index (-1: condensed)
  std::vector<alula_index> retained_;    // S index -> original unknown
  std::vector<alula_index> s_ptr_, s_row_, s_from_;  // S's CSC and source A slots
  std::vector<double> s_val_, row_scale_, col_scale_, cf_, rhs_, work_;
  // The kinematic stage (on A) and what it gives the groups' stage (en_, e_*: its
  // reduced matrix, or A).
  std::unique_ptr<KinematicElimination> kin_;
  std::vector<double> k_val_, k_rhs_;
  alula_index en_ = 0;
  const std::vector<alula_index>* e_ptr_ = nullptr;
  const std::vector<alula_index>* e_row_ = nullptr;
  std::vector<std::vector<alula_index>> private_sets_;
  std::unique_ptr<SparseLU> lu_;
  alula_index singular_col_ = -1;
};

// For each contribution with internal unknowns, those that are not multipliers (a
// contribution's own constraint rows have zero diagonal blocks): the candidates.
std::vector<std::vector<alula_index>> private_unknowns(const Model& m, const DofMap& d);

}  // namespace alula::kernel
