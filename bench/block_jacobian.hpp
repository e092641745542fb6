// One instance's Jacobian through its plugin hook into a preallocated local matrix, with
// a writer like the assembler's (kernel/src/solver/assembler.cpp: range test, add): the
// cost a Newton iteration pays per element, shared by the element benchmarks.
#pragma once

#include <Eigen/Core>

#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/model.hpp"

namespace alula::bench {

class BlockJacobian {
 public:
  // `in` must outlive this object (the evaluation points into it).
  BlockJacobian(const kernel::Instance& inst, const kernel::InstanceEvalInput& in)
      : J(Eigen::MatrixXd::Zero(inst.n_rows(), inst.n_cols())),
        inst_(inst),
        ev_(in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0)) {}
  BlockJacobian(const BlockJacobian&) = delete;
  BlockJacobian& operator=(const BlockJacobian&) = delete;

  // J = dF/dy + 0 dF/dy' from the hook; false when the hook reports an error.
  bool fill() {
    J.setZero();
    alula_message msg{};
    return inst_.vt().jacobian(inst_.self, &ev_, 1.0, 0.0, &writer_, &msg) == ALULA_OK;
  }

  Eigen::MatrixXd J;

 private:
  static void add(void* ctx, alula_index r, alula_index c, alula_real v) {
    Eigen::MatrixXd& J = *static_cast<Eigen::MatrixXd*>(ctx);
    if (r < 0 || c < 0 || r >= J.rows() || c >= J.cols()) return;
    J(r, c) += v;
  }
  static void add_block(void* ctx, alula_index r0, alula_index c0, alula_index nr,
                        alula_index nc, const alula_real* values, alula_index ld) {
    Eigen::MatrixXd& J = *static_cast<Eigen::MatrixXd*>(ctx);
    if (r0 < 0 || c0 < 0 || r0 + nr > J.rows() || c0 + nc > J.cols()) return;
    for (alula_index j = 0; j < nc; ++j)
      for (alula_index i = 0; i < nr; ++i) J(r0 + i, c0 + j) += values[i + j * ld];
  }

  const kernel::Instance& inst_;
  const alula_eval ev_;
  const alula_jacobian_writer writer_{&J, &add, &add_block};
};

}  // namespace alula::bench
