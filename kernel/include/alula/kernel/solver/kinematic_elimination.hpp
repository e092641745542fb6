// Elimination of unknowns through the nodes' kinematic rows: CondensedLU's first stage,
// before the condensation of the private unknowns and KLU.
//
// In the dynamic layouts each node has 7 kinematic rows K (x: c dx - dv, q: (c I -
// 1/2 Omega_L(w)) dq - 1/2 Xi(q) dw, plus GGL's mu terms), indexed as its x and q
// unknowns. They eliminate p unknowns E of the node, either
//  - its positions and quaternion (x, q: p = 7; the default): M = K's block on E is
//    c I - 1/2 Omega_L(w) (+ mu terms), regular for c > 0 (Omega_L is skew); KLU then
//    factors the velocities v, w (6 a node), or
//  - its velocities (v, w: p = 6): M = [-I 0; 0 -1/2 Xi(q)] (+ mu terms) has full
//    column rank (Xi^T Xi = |q|^2 I) and the left null vector (0, q): one kinematic
//    row, |q|'s equation, stays; KLU factors x, q (7 a node).
// With the Householder QR M = Q [R; 0], the rows Q^T K give the p pivot rows
//   dE = W b_K - X dC,   W = R^-1 Q_1^T (p x 7),  X = W N,
// (N: K on the other columns C), and for p = 6 the kept row q_7^T K (exactly (0, q)^T K
// for the assembler's M), less its round-off part on dE. Every other row r with
// entries on E loses Y_r dE (Schur complement: S = A_rest - Y X on the rows and columns
// kept), with the pattern's fill (GGL: neighbouring force rows on a node's mu columns)
// found once, symbolically.
//
// Which: on the 16x6 flapping plate (1595 unknowns after the EAS condensation) KLU
// factors 762 (positions eliminated), 881 (velocities) or 1595 (neither), with
// L + U of 72k, 89k and 116k entries and refactor flops of 3.6e6, 4.8e6 and 3.7e6:
// KLU's own ordering already pivots on the kinematic rows to eliminate x and q (cheap:
// their rows hold 2 blocks), so it factors the velocity form without being told, and
// eliminating the velocities instead leaves it 7 unknowns a node rather than 6.
//
// Everything is read from the values (M, N, Y), so the elimination is exact for
// whatever the assembler writes. A node is eliminated when its E columns have entries
// in its kinematic rows and its kinematic rows and E columns do not meet another
// eliminated node's (then the pivot blocks are independent and the eliminations
// commute: mechanisms whose GGL blocks couple two nodes' kinematic rows to both nodes'
// unknowns keep one of them). A node whose M turns out rank-deficient at factor() is
// reported, and the caller rebuilds without it (exclude()).
//
// Rows and columns of the reduced matrix: the columns are the kept unknowns in order;
// each kept row keeps its unknown's index (positions eliminated: the force and moment
// rows stay on v, w). With the velocities eliminated, a node's 6 force and moment rows
// (indexed as v, w) and its kept kinematic row take the indices of its x and q (so S
// stays square with a block per node): force rows on x, the kept row on the
// quaternion's scalar part, the moment rows on its vector part, so that the diagonal
// holds the entries KLU's diagonal preference pivots on (its ordering is chosen for
// diagonal pivots: with the moment rows on s, whose entries vanish at small rotations,
// the 16x6 plate's factor filled up and refactoring took 3 times the run).
#pragma once

#include <array>
#include <vector>

#include "alula/abi.h"
#include "alula/kernel/solver/dof_map.hpp"

namespace alula::kernel {

// Which unknowns the kinematic rows eliminate: the velocities (v, w: 6 a node, one
// kinematic row kept) or the positions (x, q: 7 a node, every kinematic row a pivot).
enum class Eliminated { Velocities, Positions };

struct KinematicBlock {
  std::array<alula_index, 7> rows{};  // kinematic rows (= the x and q unknowns)
  std::array<alula_index, 6> cols{};  // velocity unknowns (v, w)
};

// The nodes' blocks of a dynamic layout (none for the static one).
std::vector<KinematicBlock> kinematic_blocks(const DofMap& d);

class KinematicElimination {
 public:
  // The square CSC pattern of the matrix A the stage reduces, and the candidate blocks
  // in its numbering.
  KinematicElimination(alula_index n, const std::vector<alula_index>& col_ptr,
                       const std::vector<alula_index>& row_idx,
                       std::vector<KinematicBlock> candidates, Eliminated eliminated);

  // The reduced matrix's values from A's; false when an eliminated block's M is not of
  // full column rank (failed_candidate() names it: exclude it and rebuild).
  bool reduce_matrix(const double* a, double* s);
  // b (A's numbering) -> the reduced right-hand side.
  void reduce_rhs(const double* b, double* reduced);
  // The reduced solution -> x (A's numbering), with the eliminated velocities.
  void back_substitute(const double* reduced, double* x);

  // Rebuilds the structure without this candidate (a fallback: allocates).
  void exclude(alula_index candidate);

  alula_index size() const { return n2_; }
  const std::vector<alula_index>& col_ptr() const { return s_ptr_; }
  const std::vector<alula_index>& row_idx() const { return s_row_; }
  alula_index nonzeros() const { return static_cast<alula_index>(s_row_.size()); }
  alula_index eliminated_blocks() const {
    return static_cast<alula_index>(blocks_.size());
  }
  alula_index eliminated_unknowns() const { return p_ * eliminated_blocks(); }
  alula_index failed_candidate() const { return failed_; }
  alula_index excluded() const { return static_cast<alula_index>(excluded_.size()); }
  // The reduced column of A's unknown (-1: eliminated).
  alula_index reduced_of(alula_index u) const {
    return col_of_[static_cast<std::size_t>(u)];
  }
  // A's unknown of a reduced column.
  alula_index unknown_of(alula_index reduced_col) const {
    return kept_[static_cast<std::size_t>(reduced_col)];
  }

 private:
  struct Block {
    alula_index candidate = 0;
    // E: the p eliminated unknowns; C: the other columns of K; R: the other rows of E.
    alula_index nc = 0, nr = 0;  // |C|, |R|
    std::size_t idx = 0;         // offset in idx_: C (nc), then R (nr), reduced indices
    std::size_t slots = 0;       // offset in slot_: K x [E, C] (7 (p + nc)), R x E (p nr)
    std::size_t targets = 0;     // offset in target_: R x C (nr nc), kept row x C (nc)
    std::size_t values = 0;    // offset in pool_: W (p x 7), q7 (7), m7 (p), X, Y, z (p)
    alula_index kept_row = 0;  // reduced row of q7^T K (-1: positions eliminated)
  };
  void build();
  const alula_index* eliminated_of(const KinematicBlock& b) const;
  template <int P>
  bool reduce_matrix(const double* a, double* s);
  template <int P>
  void reduce_rhs(const double* b, double* reduced);
  template <int P>
  void back_substitute(const double* reduced, double* x);

  alula_index n_, p_, n2_ = 0;
  std::vector<alula_index> col_ptr_, row_idx_;
  std::vector<KinematicBlock> candidates_;
  std::vector<alula_index> excluded_;
  std::vector<Block> blocks_;
  std::vector<alula_index> idx_, slot_, target_;
  std::vector<double> pool_, work_;
  std::vector<alula_index> col_of_, row_of_;  // A's unknown / row -> reduced (-1: gone)
  std::vector<alula_index> kept_;             // reduced column -> A's unknown
  std::vector<alula_index> s_ptr_, s_row_;    // the reduced pattern
  std::vector<alula_index> copy_from_, copy_to_;  // A slot -> reduced slot
  std::vector<alula_index> zero_;                 // reduced slots no copy writes
  alula_index failed_ = -1;
};

}  // namespace alula::kernel
