#include "alula/kernel/solver/aged_newton.hpp"

#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <map>
#include <mutex>

namespace alula::kernel {
namespace {

struct Age {
  int max_age = 0;
  int solves = 0;  // since the last matrix evaluation
  int (*inner_solve)(SUNNonlinearSolver, N_Vector, N_Vector, N_Vector, realtype,
                     booleantype, void*) = nullptr;
  int (*inner_free)(SUNNonlinearSolver) = nullptr;
};

// The solver object has no room for the age, so it lives here, by solver.
std::mutex registry_mutex;
std::map<SUNNonlinearSolver, Age>& registry() {
  static std::map<SUNNonlinearSolver, Age> r;
  return r;
}

Age& age_of(SUNNonlinearSolver s) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  return registry().at(s);
}

int aged_solve(SUNNonlinearSolver s, N_Vector y0, N_Vector y, N_Vector w, realtype tol,
               booleantype call_setup, void* mem) {
  Age& a = age_of(s);
  if (a.solves >= a.max_age) call_setup = SUNTRUE;
  if (call_setup) a.solves = 0;
  ++a.solves;
  return a.inner_solve(s, y0, y, w, tol, call_setup, mem);
}

int aged_free(SUNNonlinearSolver s) {
  int (*inner)(SUNNonlinearSolver) = nullptr;
  {
    std::lock_guard<std::mutex> lock(registry_mutex);
    inner = registry().at(s).inner_free;
    registry().erase(s);
  }
  return inner(s);
}

}  // namespace

SUNNonlinearSolver make_aged_newton(N_Vector y, SUNContext ctx, int max_age) {
  SUNNonlinearSolver s = SUNNonlinSol_Newton(y, ctx);
  if (s == nullptr || max_age <= 0) return s;
  {
    std::lock_guard<std::mutex> lock(registry_mutex);
    registry()[s] = Age{max_age, 0, s->ops->solve, s->ops->free};
  }
  s->ops->solve = &aged_solve;
  s->ops->free = &aged_free;
  return s;
}

}  // namespace alula::kernel
