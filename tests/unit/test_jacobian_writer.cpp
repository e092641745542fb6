// The SDK's JacobianWriter (alula/jacobian.hpp) over the C writer of the ABI: every
// block shape an element writes lands at its (row, col) with its values. A 1 x 3 block
// (one internal equation's row over a node's position columns) did not compile: the
// column-major copy of a single row is an Eigen static assertion (issue 20).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <map>
#include <utility>

#include "alula/jacobian.hpp"

namespace {

// A dense local matrix filled through the C writer.
struct Captured {
  std::map<std::pair<alula_index, alula_index>, double> entries;
  alula_jacobian_writer writer() {
    alula_jacobian_writer w{};
    w.ctx = this;
    w.add = [](void* c, alula_index r, alula_index k, alula_real v) {
      static_cast<Captured*>(c)->entries[{r, k}] += v;
    };
    w.add_block = [](void* c, alula_index r0, alula_index c0, alula_index nr,
                     alula_index nc, const alula_real* v, alula_index ld) {
      for (alula_index j = 0; j < nc; ++j)
        for (alula_index i = 0; i < nr; ++i)
          static_cast<Captured*>(c)->entries[{r0 + i, c0 + j}] += v[i + j * ld];
    };
    return w;
  }
  double at(alula_index r, alula_index c) const {
    const auto it = entries.find({r, c});
    return it == entries.end() ? 0.0 : it->second;
  }
};

TEST(JacobianWriter, ARowBlockLandsAlongItsRow) {
  Captured m;
  const alula_jacobian_writer w = m.writer();
  const alula::JacobianWriter jw(&w);
  const Eigen::RowVector3d row(1.0, 2.0, 3.0);
  jw.add_block(12, alula::col_of(1, alula::kColX), row);
  jw.add_block(13, 0, Eigen::Matrix<double, 1, 3>(4.0, 5.0, 6.0) * 2.0);  // an expression
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(m.at(12, 12 + c), row[c]);
    EXPECT_EQ(m.at(13, c), 2.0 * (4.0 + c));
  }
  EXPECT_EQ(m.entries.size(), 6u);
}

TEST(JacobianWriter, ColumnSquareAndDynamicBlocksLandWhereTheyBelong) {
  Captured m;
  const alula_jacobian_writer w = m.writer();
  const alula::JacobianWriter jw(&w);
  Eigen::Matrix3d a;
  a << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  jw.add_block(3, 6, a.transpose());  // an expression of a 3 x 3
  jw.add_block(0, 30, Eigen::Vector3d(-1.0, -2.0, -3.0));
  Eigen::MatrixXd d(2, 4);
  d << 1, 2, 3, 4, 5, 6, 7, 8;
  jw.add_block(20, 1, d.middleCols(1, 3));  // a dynamic view with a leading dimension
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(m.at(3 + i, 6 + j), a(j, i));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(m.at(i, 30), -(i + 1.0));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(m.at(20 + i, 1 + j), d(i, 1 + j));
}

}  // namespace
