#include "alula/kernel/solver/ida_linear_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <exception>
#include <memory>

namespace alula::kernel {
namespace {

struct Content {
  std::unique_ptr<CondensedLU> lu;
  sunindextype last_flag = SUNLS_SUCCESS;
};

Content& content(SUNLinearSolver s) {
  return *static_cast<Content*>(s->content);
}

SUNLinearSolver_Type get_type(SUNLinearSolver) {
  return SUNLINEARSOLVER_DIRECT;
}
SUNLinearSolver_ID get_id(SUNLinearSolver) {
  return SUNLINEARSOLVER_CUSTOM;
}
int initialize(SUNLinearSolver) {
  return SUNLS_SUCCESS;
}

// A singular block or S is recoverable for IDA (as SUNLinSol_KLU's singular factor):
// it retries with a smaller step, a different cj.
int setup(SUNLinearSolver s, SUNMatrix A) {
  Content& c = content(s);
  c.last_flag = c.lu->factor(SUNSparseMatrix_Data(A)) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  return static_cast<int>(c.last_flag);
}

int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  Content& c = content(s);
  N_VScale(1.0, b, x);
  c.lu->solve(N_VGetArrayPointer(x));
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver s) {
  return content(s).last_flag;
}

int free_solver(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete static_cast<Content*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_condensed_linear_solver(
    SUNContext ctx, alula_index n, const std::vector<alula_index>& col_ptr,
    const std::vector<alula_index>& row_idx,
    const std::vector<std::vector<alula_index>>& private_sets,
    const CondensedLUOptions& options, const std::vector<KinematicBlock>& kinematic) {
  auto c = std::make_unique<Content>();
  c->lu = std::make_unique<CondensedLU>(n, col_ptr, row_idx, private_sets, options,
                                        kinematic);
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  s->ops->gettype = get_type;
  s->ops->getid = get_id;
  s->ops->initialize = initialize;
  s->ops->setup = setup;
  s->ops->solve = solve;
  s->ops->lastflag = last_flag;
  s->ops->free = free_solver;
  s->content = c.release();
  return s;
}

const CondensedLU* condensed_lu_of(SUNLinearSolver ls) {
  if (ls == nullptr || ls->ops->free != free_solver) return nullptr;
  return content(ls).lu.get();
}

}  // namespace alula::kernel
