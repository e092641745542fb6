// CondensedLU (private unknowns condensed, S equilibrated, KLU) against the plain KLU
// solve (SparseLU) of the same matrix: on random element matrices with private
// unknowns, badly scaled rows and columns and one element whose private unknowns would
// cause fill (not condensed), and on the Jacobians of a real model (shell4 with its
// EAS parameters, a clamp, loads), dynamic and static.
//
// Tolerance: both are backward-stable direct solves of the same system, so they agree
// to about cond(A) eps. Observed (printed): 1e-15 on the random blocks, 4e-14 on the
// dynamic and 5e-13 on the static model Jacobian; 1e-10 relative (what the brief asks)
// leaves a margin of 200 or more, while each planted bug (no reduction of b, no Schur
// update, no fill check, no unscaling) gives 1e-3 or worse.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <vector>

#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/condensed_lu.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "alula/kernel/solver/sparse_lu.hpp"
#include "alula/kernel/solver/state_io.hpp"
#include "clamped_plate_model.hpp"
#include "model_fixture.hpp"
#include "relative_difference.hpp"

namespace {

using alula::kernel::CondensedLU;
using alula::kernel::CondensedLUOptions;
using alula::kernel::SparseLU;
using Index = alula_index;

struct Csc {
  Index n = 0;
  std::vector<Index> ptr, row;
  std::vector<double> val;
};

// The structural pattern (entries of a dense matrix marked in `pattern`) and values.
Csc to_csc(const Eigen::MatrixXd& A, const Eigen::Matrix<bool, -1, -1>& pattern) {
  Csc c;
  c.n = A.rows();
  c.ptr.push_back(0);
  for (Index j = 0; j < A.cols(); ++j) {
    for (Index i = 0; i < A.rows(); ++i)
      if (pattern(i, j)) {
        c.row.push_back(i);
        c.val.push_back(A(i, j));
      }
    c.ptr.push_back(static_cast<Index>(c.row.size()));
  }
  return c;
}

// x from the plain KLU path, and from CondensedLU.
std::vector<double> klu_solve(const Csc& A, std::vector<double> b) {
  SparseLU lu(A.n, A.ptr, A.row);
  EXPECT_TRUE(lu.factor(A.val.data()));
  lu.solve(b.data());
  return b;
}
std::vector<double> condensed_solve(CondensedLU& lu, const Csc& A,
                                    std::vector<double> b) {
  EXPECT_TRUE(lu.factor(A.val.data()));
  lu.solve(b.data());
  return b;
}

// A 6 x 4 grid of nodes with 3 unknowns each, 15 quadrilateral elements, each with 5
// private unknowns in two uncoupled groups (3 + 2); 2 multiplier-like unknowns
// (constraints on two nodes, zero diagonal). Element matrices: SPD (B B^T + 17 I) plus
// a 10% unsymmetric part, the groups' off-diagonal blocks zeroed.
struct RandomElements {
  static constexpr Index kNx = 6, kNy = 4, kInternal = 5;
  Index n_nodes = kNx * kNy, n_elem = (kNx - 1) * (kNy - 1);
  Index n = 3 * n_nodes + kInternal * n_elem + 2;
  Eigen::MatrixXd A;
  Eigen::Matrix<bool, -1, -1> P;
  std::vector<std::vector<Index>> private_sets;

  explicit RandomElements(unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    A = Eigen::MatrixXd::Zero(n, n);
    P = Eigen::Matrix<bool, -1, -1>::Constant(n, n, false);
    for (Index ey = 0; ey + 1 < kNy; ++ey)
      for (Index ex = 0; ex + 1 < kNx; ++ex) {
        const Index e = ey * (kNx - 1) + ex;
        const Index nodes[4] = {ey * kNx + ex, ey * kNx + ex + 1, (ey + 1) * kNx + ex + 1,
                                (ey + 1) * kNx + ex};
        std::vector<Index> dofs;
        for (Index nd : nodes)
          for (Index c = 0; c < 3; ++c) dofs.push_back(3 * nd + c);
        std::vector<Index> priv;
        for (Index k = 0; k < kInternal; ++k)
          priv.push_back(3 * n_nodes + kInternal * e + k);
        dofs.insert(dofs.end(), priv.begin(), priv.end());
        private_sets.push_back(priv);
        const auto m = static_cast<Index>(dofs.size());
        Eigen::MatrixXd B(m, m), N(m, m);
        for (Index i = 0; i < m; ++i)
          for (Index j = 0; j < m; ++j) {
            B(i, j) = u(gen);
            N(i, j) = 0.1 * u(gen);
          }
        Eigen::MatrixXd K =
            B * B.transpose() + double(m) * Eigen::MatrixXd::Identity(m, m) + N;
        for (Index i = 12; i < 15; ++i)  // private groups {0,1,2} and {3,4} uncoupled
          for (Index j = 15; j < 17; ++j) K(i, j) = K(j, i) = 0.0;
        for (Index i = 0; i < m; ++i)
          for (Index j = 0; j < m; ++j) {
            const bool coupled = !(i >= 12 && j >= 12 && (i < 15) != (j < 15));
            A(dofs[i], dofs[j]) += K(i, j);
            P(dofs[i], dofs[j]) = P(dofs[i], dofs[j]) || coupled;
          }
      }
    // Two multipliers tying node 0's x and the last node's z (zero diagonal).
    const Index l0 = n - 2, l1 = n - 1, a = 0, b = 3 * (n_nodes - 1) + 2;
    A(l0, a) = A(a, l0) = 1.0;
    A(l1, b) = A(b, l1) = 1.0;
    P(l0, a) = P(a, l0) = P(l1, b) = P(b, l1) = true;
  }
};

TEST(CondensedLU, MatchesKluOnRandomElementBlocks) {
  RandomElements r(7);
  // Badly scaled rows and columns (10^-4 .. 10^4), as positions against rotations and
  // multipliers: the equilibration has to undo them inside, the solution must not show
  // them.
  std::mt19937 gen(3);
  std::uniform_int_distribution<int> p(-4, 4);
  Eigen::VectorXd dr(r.n), dc(r.n);
  for (Index i = 0; i < r.n; ++i) {
    dr(i) = std::pow(10.0, p(gen));
    dc(i) = std::pow(10.0, p(gen));
  }
  const Eigen::MatrixXd As = dr.asDiagonal() * r.A * dc.asDiagonal();
  const Csc A = to_csc(As, r.P);
  std::vector<double> b(static_cast<std::size_t>(r.n));
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::sin(0.7 * double(i)) + 0.1;

  CondensedLU lu(A.n, A.ptr, A.row, r.private_sets);
  EXPECT_EQ(lu.condensed_unknowns(), RandomElements::kInternal * r.n_elem);
  EXPECT_EQ(lu.groups(), 2 * r.n_elem);  // two uncoupled groups per element
  EXPECT_EQ(lu.reduced_nonzeros(),
            static_cast<Index>(A.row.size()) -
                (r.n_elem * (3 * 3 + 2 * 2 + 2 * 12 * 5)));  // A_ii, A_in, A_ni gone
  const auto ref = klu_solve(A, b);
  const auto x = condensed_solve(lu, A, b);
  const double d = relative_difference(x, ref);
  std::cout << "  random blocks: |x - x_klu| / |x_klu| = " << d << "\n";
  EXPECT_LT(d, 1e-10);

  // Same pattern, new values: a refactorisation, still the same solution.
  Csc A2 = A;
  for (std::size_t k = 0; k < A2.val.size(); ++k)
    A2.val[k] *= 1.0 + 0.01 * std::sin(double(k));
  const auto x2 = condensed_solve(lu, A2, b);
  EXPECT_LT(relative_difference(x2, klu_solve(A2, b)), 1e-10);
  EXPECT_EQ(lu.full_factorisations(), 1);
  EXPECT_EQ(lu.refactorisations(), 1);

  // Nothing condensed, nothing scaled: the same solution as well.
  CondensedLUOptions plain;
  plain.condense = false;
  plain.equilibrate = false;
  CondensedLU off(A.n, A.ptr, A.row, r.private_sets, plain);
  EXPECT_EQ(off.condensed_unknowns(), 0);
  EXPECT_LT(relative_difference(condensed_solve(off, A, b), ref), 1e-10);
}

// An element's private group coupled to a node outside its element block: the Schur
// complement would add entries the pattern lacks, so that group stays in S (the other
// group of the same element is still condensed), and the solution is unchanged.
TEST(CondensedLU, LeavesAGroupThatWouldFillInS) {
  RandomElements r(11);
  const Index priv0 = r.private_sets[0][0];  // element 0's first group {0,1,2}
  const Index far = 3 * (r.n_nodes - 1);     // the last node, not in element 0
  r.A(priv0, far) = 0.3;
  r.A(far, priv0) = -0.2;
  r.P(priv0, far) = r.P(far, priv0) = true;
  const Csc A = to_csc(r.A, r.P);
  std::vector<double> b(static_cast<std::size_t>(r.n));
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::cos(0.3 * double(i));
  CondensedLU lu(A.n, A.ptr, A.row, r.private_sets);
  EXPECT_EQ(lu.condensed_unknowns(), RandomElements::kInternal * r.n_elem - 3);
  EXPECT_EQ(lu.groups(), 2 * r.n_elem - 1);
  EXPECT_LT(relative_difference(condensed_solve(lu, A, b), klu_solve(A, b)), 1e-10);
}

// A group whose block is singular: factor() fails and names one of its unknowns.
TEST(CondensedLU, ReportsASingularPrivateBlock) {
  RandomElements r(5);
  const std::vector<Index>& g = r.private_sets[2];
  for (Index i = 3; i < 5; ++i)  // element 2's group {3,4}: its 2x2 block zeroed
    for (Index j = 3; j < 5; ++j) r.A(g[i], g[j]) = 0.0;
  const Csc A = to_csc(r.A, r.P);
  CondensedLU lu(A.n, A.ptr, A.row, r.private_sets);
  EXPECT_FALSE(lu.factor(A.val.data()));
  EXPECT_TRUE(lu.singular_column() == g[3] || lu.singular_column() == g[4]);
}

// The Jacobians of a real model: a shell4 plate (8 EAS parameters per element), a
// clamped patch, gravity and drag, in the dynamic (GGL, cj = 850) and static layouts,
// at a deformed, moving state.
const char* const kConfig = alula::test::kClampedPlateModel;

class ModelJacobian : public ::testing::TestWithParam<alula::kernel::Layout> {};

TEST_P(ModelJacobian, CondensedSolveMatchesKlu) {
  using namespace alula::kernel;
  alula::test::ModelFixture f({"shell4", "clamp", "gravity", "drag_load"}, kConfig);
  Model& m = f.model();
  const Layout layout = GetParam();
  const DofMap dofs = DofMap::build(m, layout);
  Assembler A(m, dofs);
  const auto n = static_cast<std::size_t>(A.n());
  State st = f.state;
  for (std::size_t k = 0; k < st.nodes.size(); ++k) {
    st.nodes[k].x[2] += 2e-5 * std::sin(0.9 * double(k));
    st.nodes[k].v[2] = 0.3 * std::cos(0.4 * double(k));
  }
  std::vector<double> J(static_cast<std::size_t>(A.nnz()));
  EvalContext c;
  const double cj = 850.0;
  std::vector<double> y(n), yp(n);
  if (layout == Layout::Static) {
    A.jacobian(st, c, 1.0, 0.0, J.data());
  } else {
    std::vector<Eigen::Vector4d> quats;
    for (const auto& s : st.nodes)
      quats.push_back(quat::from_rotation(Eigen::Map<const Eigen::Matrix3d>(s.R)));
    store_dynamic(dofs, m, st, quats, y.data(), yp.data());
    c.analysis = ALULA_ANALYSIS_DYNAMIC;
    c.y = y.data();
    c.yp = yp.data();
    load_dynamic(dofs, m, 0.01, y.data(), yp.data(), st);
    A.jacobian(st, c, 1.0, cj, J.data());
  }
  const Csc Acsc{A.n(), A.col_ptr(), A.row_idx(), J};
  std::vector<double> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = std::sin(1.3 * double(i)) + 0.2;
  CondensedLU lu(A.n(), A.col_ptr(), A.row_idx(), private_unknowns(m, dofs));
  const Index elements = 4 * 3;  // 8 EAS parameters each, all condensed
  EXPECT_EQ(lu.condensed_unknowns(), 8 * elements);
  const auto ref = klu_solve(Acsc, b);
  const auto x = condensed_solve(lu, Acsc, b);
  const double d = relative_difference(x, ref);
  std::cout << "  " << layout_name(layout) << ": |x - x_klu| / |x_klu| = " << d
            << ", rcond of the scaled S " << lu.rcond() << "\n";
  EXPECT_LT(d, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Layouts, ModelJacobian,
                         ::testing::Values(alula::kernel::Layout::DynamicGGL,
                                           alula::kernel::Layout::Static));

}  // namespace
