// Writing Jacobian entries in an instance's local numbering (see alula/abi.h):
//   rows    6 n + c (c: 0..2 force, 3..5 moment), then 6 nn + k
//   columns 12 n + c (c: 0..2 x, 3..5 theta_delta, 6..8 v, 9..11 w), then 12 nn + k
#pragma once

#include <Eigen/Core>

#include "alula/abi.h"

namespace alula {

// Column offsets of a node's unknowns inside its 12-column group.
enum NodeColumn : alula_index { kColX = 0, kColTheta = 3, kColV = 6, kColW = 9 };

inline constexpr alula_index row_of(alula_index node, alula_index c) {
  return 6 * node + c;
}
inline constexpr alula_index col_of(alula_index node, alula_index c) {
  return 12 * node + c;
}

class JacobianWriter {
 public:
  explicit JacobianWriter(const alula_jacobian_writer* w) : w_(w) {}
  void add(alula_index row, alula_index col, double v) const {
    w_->add(w_->ctx, row, col, v);
  }
  // Adds a dense block (any Eigen expression) at (row0, col0).
  template <class Derived>
  void add_block(alula_index row0, alula_index col0,
                 const Eigen::MatrixBase<Derived>& block) const {
    // Column-major, as the writer reads it; Eigen requires a single row to be stored
    // row-major, which for one row is the same layout (leading dimension 1).
    constexpr int kOrder =
        Derived::RowsAtCompileTime == 1 && Derived::ColsAtCompileTime != 1
            ? Eigen::RowMajor
            : Eigen::ColMajor;
    using Plain =
        Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime,
                      kOrder, Derived::MaxRowsAtCompileTime,
                      Derived::MaxColsAtCompileTime>;
    const Plain b = block;  // fixed-size blocks stay on the stack
    w_->add_block(w_->ctx, row0, col0, b.rows(), b.cols(), b.data(), b.rows());
  }
  const alula_jacobian_writer* raw() const { return w_; }

 private:
  const alula_jacobian_writer* w_;
};

}  // namespace alula
