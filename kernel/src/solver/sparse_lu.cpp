#include "alula/kernel/solver/sparse_lu.hpp"

#include <klu.h>

#include "alula/kernel/error.hpp"

namespace alula::kernel {
namespace {
klu_l_common& common(void* p) {
  return *static_cast<klu_l_common*>(p);
}
klu_l_symbolic* sym(void* p) {
  return static_cast<klu_l_symbolic*>(p);
}
klu_l_numeric* num(void* p) {
  return static_cast<klu_l_numeric*>(p);
}
void free_numeric(void*& p, klu_l_common* c) {
  auto* n = num(p);
  klu_l_free_numeric(&n, c);
  p = nullptr;
}
}  // namespace

SparseLU::SparseLU(alula_index n, const std::vector<alula_index>& col_ptr,
                   const std::vector<alula_index>& row_idx)
    : n_(n), col_ptr_(col_ptr), row_idx_(row_idx) {
  common_ = new klu_l_common;
  klu_l_defaults(&common(common_));
  symbolic_ = klu_l_analyze(n_, col_ptr_.data(), row_idx_.data(), &common(common_));
  if (symbolic_ == nullptr) throw KernelError("sparse LU: symbolic analysis failed");
}

SparseLU::~SparseLU() {
  if (numeric_ != nullptr) free_numeric(numeric_, &common(common_));
  if (symbolic_ != nullptr) {
    auto* s = sym(symbolic_);
    klu_l_free_symbolic(&s, &common(common_));
  }
  delete static_cast<klu_l_common*>(common_);
}

// A refactor keeps the pivot order of the last full factorisation. It holds while its
// pivots stay comparable to what fresh partial pivoting found then: KLU's rcond (the
// smallest over the largest |u_ii|) and its reciprocal pivot growth (the smallest, over
// the columns, of max |a_ij| / max |u_ij|) within a factor kDegrade of those of the last
// full factorisation. An absolute floor on rcond (as SUNDIALS' KLU solver has) forces
// a full factorisation, and its allocations, at every step of a model whose Newton
// matrix is merely badly scaled (flap plate: rcond 3.5e-13 at every factorisation).
bool SparseLU::refactor_holds(double* vals) {
  constexpr double kDegrade = 1e-2;
  klu_l_common& c = common(common_);
  if (klu_l_refactor(col_ptr_.data(), row_idx_.data(), vals, sym(symbolic_),
                     num(numeric_), &c) != 1)
    return false;
  if (klu_l_rcond(sym(symbolic_), num(numeric_), &c) != 1 ||
      !(c.rcond >= kDegrade * rcond_full_))
    return false;
  if (klu_l_rgrowth(col_ptr_.data(), row_idx_.data(), vals, sym(symbolic_), num(numeric_),
                    &c) != 1 ||
      !(c.rgrowth >= kDegrade * rgrowth_full_))
    return false;
  return true;
}

bool SparseLU::factor(const double* values) {
  ++factorisations_;
  klu_l_common& c = common(common_);
  auto* vals = const_cast<double*>(values);  // KLU does not write the values
  if (numeric_ != nullptr) {
    if (refactor_holds(vals)) {
      ++refactors_;
      singular_col_ = -1;
      return true;
    }
    free_numeric(numeric_, &c);
  }
  ++full_;
  numeric_ = klu_l_factor(col_ptr_.data(), row_idx_.data(), vals, sym(symbolic_), &c);
  if (numeric_ == nullptr || c.status == KLU_SINGULAR) {
    singular_col_ = c.singular_col;
    if (numeric_ != nullptr) free_numeric(numeric_, &c);
    return false;
  }
  klu_l_rcond(sym(symbolic_), num(numeric_), &c);
  rcond_full_ = c.rcond;
  klu_l_rgrowth(col_ptr_.data(), row_idx_.data(), vals, sym(symbolic_), num(numeric_),
                &c);
  rgrowth_full_ = c.rgrowth;
  singular_col_ = -1;
  return true;
}

void SparseLU::solve(double* b) const {
  if (numeric_ == nullptr)
    throw KernelError("sparse LU: solve before a successful factor");
  klu_l_solve(sym(symbolic_), num(numeric_), n_, 1, b, &common(common_));
}

double SparseLU::rcond() const {
  if (numeric_ == nullptr) return 0.0;
  klu_l_rcond(sym(symbolic_), num(numeric_), &common(common_));
  return common(common_).rcond;
}

}  // namespace alula::kernel
