// Sparse LU (SuiteSparse KLU) of a CSC matrix with a fixed pattern: the symbolic
// analysis is done once, later factorisations reuse the pivot order (KLU's refactor)
// and pivot afresh (a full factorisation, which allocates) only when the refactor's
// pivots have degraded.
#pragma once

#include <string>
#include <vector>

#include "alula/abi.h"

namespace alula::kernel {

class SparseLU {
 public:
  SparseLU(alula_index n, const std::vector<alula_index>& col_ptr,
           const std::vector<alula_index>& row_idx);
  ~SparseLU();
  SparseLU(const SparseLU&) = delete;
  SparseLU& operator=(const SparseLU&) = delete;

  // Factors the matrix with these values; false if singular (singular_column() says
  // which column had the zero pivot).
  bool factor(const double* values);
  // Solves in place (b holds the right-hand side, then the solution).
  void solve(double* b) const;
  alula_index singular_column() const { return singular_col_; }
  double rcond() const;  // cheap reciprocal condition estimate of the last factorisation
  long factorisations() const { return factorisations_; }
  // Of the factorisations: those that pivoted afresh (the first, a singular or degraded
  // refactor) and those that reused the pivot order.
  long full_factorisations() const { return full_; }
  long refactorisations() const { return refactors_; }

 private:
  bool refactor_holds(double* values);
  alula_index n_;
  std::vector<alula_index> col_ptr_, row_idx_;
  // KLU's objects (klu_l_symbolic, klu_l_numeric, klu_l_common), kept opaque here.
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  void* common_ = nullptr;
  alula_index singular_col_ = -1;
  long factorisations_ = 0, full_ = 0, refactors_ = 0;
  // KLU's rcond (min/max |u_ii|) and reciprocal pivot growth of the last full
  // factorisation: what partial pivoting achieves on these values, the reference a
  // refactor is judged against.
  double rcond_full_ = 0.0, rgrowth_full_ = 0.0;
};

}  // namespace alula::kernel
