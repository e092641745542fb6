// CondensedLU with the nodes' positions and quaternions, or their velocities,
// eliminated through their kinematic rows (kinematic_elimination.hpp) against the
// plain KLU solve (SparseLU) of the full Newton matrix dF/dy + c dF/dy', on real
// models in both constraint formulations: the clamped
// shell plate (EAS parameters condensed first; GGL's mu terms in the clamped nodes'
// kinematic rows fill neighbouring force rows) and the pendulum (a revolute hinge whose
// dense GGL block couples both nodes' kinematic rows to both nodes' unknowns, so only
// one node may be eliminated). The states are off the constraint manifold with
// quaternions off unit length, non-zero rates and multipliers, so Xi(q), Omega_L(w)
// and the mu terms all differ from their textbook values: the elimination must read
// them from the matrix.
//
// Tolerance: both solves are backward-stable direct solves of the same system, so
// they agree to about cond(A) eps; observed (printed) 1e-14 .. 1.3e-12. 1e-10 relative
// (the brief's) leaves a margin of 70 or more. Each planted bug fails: the Schur update
// left out (every case, 0.02 .. 18), the right-hand side's reduction or the
// back-substitution's -X dC left out (every case, 2e-6 .. 0.4), the fill left out (the
// GGL cases, 1.4e-4 .. 1e3 or a singular factor), velocities eliminated without the
// kept row (a singular factor), the independence of eliminated nodes not checked (the
// GGL pendulum's structure breaks), no rank check (the fallback case), the private
// unknowns not renumbered through the kinematic stage (out of range: a crash).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <vector>

#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/condensed_lu.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/kernel/solver/kinematic_elimination.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "alula/kernel/solver/sparse_lu.hpp"
#include "alula/kernel/solver/state_io.hpp"
#include "clamped_plate_model.hpp"
#include "model_fixture.hpp"
#include "relative_difference.hpp"

namespace {

using namespace alula::kernel;
using Index = alula_index;

const char* const kPendulum = R"json({"alula": 1,
  "nodes": [{"label": "ground", "position": [0, 0, 0]},
            {"label": "pivot", "position": [0, 0, 0]}],
  "constraints": [
    {"type": "clamp", "label": "ground_clamp", "node": "ground"},
    {"type": "revolute_hinge", "label": "hinge", "node1": "ground", "node2": "pivot"}],
  "contributions": [
    {"type": "rigid_body", "label": "bob", "node": "pivot", "mass": 1,
     "offset": [1, 0, 0], "inertia": [0.01, 0.02, 0.03]},
    {"type": "gravity", "label": "weight", "nodes": ["pivot"], "mass": 1,
     "offsets": [1, 0, 0], "acceleration": [0, -9.81, 0]}],
  "analysis": {"type": "check"}})json";

// A model's Newton matrix at a moving state off the manifold.
struct NewtonMatrix {
  alula::test::ModelFixture f;
  DofMap dofs;
  Assembler A;
  std::vector<double> J;

  NewtonMatrix(std::initializer_list<std::string> plugins, const char* config,
               Layout layout, double cj)
      : f(plugins, config), dofs(DofMap::build(f.model(), layout)), A(f.model(), dofs) {
    const auto n = static_cast<std::size_t>(A.n());
    State st = f.state;
    for (std::size_t k = 0; k < st.nodes.size(); ++k) {
      const double s = static_cast<double>(k);
      st.nodes[k].x[2] += 2e-5 * std::sin(0.9 * s);
      st.nodes[k].v[2] = 0.3 * std::cos(0.4 * s);
      st.nodes[k].w[0] = 2.0 * std::sin(1.1 * s + 0.3);
      st.nodes[k].w[1] = 1.5 * std::cos(0.7 * s);
    }
    std::vector<Eigen::Vector4d> quats;
    for (const auto& s : st.nodes)
      quats.push_back(quat::from_rotation(Eigen::Map<const Eigen::Matrix3d>(s.R)));
    std::vector<double> y(n), yp(n);
    store_dynamic(dofs, f.model(), st, quats, y.data(), yp.data());
    for (std::size_t i = 0; i < n; ++i) {  // |q| != 1, multipliers and mu != 0
      const double s = static_cast<double>(i);
      const DofKind kind = dofs.kind[i];
      const double size = kind == DofKind::Position || kind == DofKind::InternalAlgebraic
                              ? 1e-6
                          : kind == DofKind::Quaternion ? 1e-2
                                                        : 1e-1;
      y[i] += size * std::sin(1.7 * s);
      yp[i] += 1e-1 * std::cos(0.3 * s);
    }
    EvalContext c;
    c.analysis = ALULA_ANALYSIS_DYNAMIC;
    c.y = y.data();
    c.yp = yp.data();
    c.cj = cj;
    load_dynamic(dofs, f.model(), 0.013, y.data(), yp.data(), st);
    J.assign(static_cast<std::size_t>(A.nnz()), 0.0);
    A.jacobian(st, c, 1.0, cj, J.data());
  }
  Index n() const { return A.n(); }
  std::vector<double> rhs() const {
    std::vector<double> b(static_cast<std::size_t>(A.n()));
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::sin(1.3 * double(i)) + 0.2;
    return b;
  }
  // The slot of (r, c), -1 if not in the pattern.
  Index slot(Index r, Index c) const {
    for (Index k = A.col_ptr()[static_cast<std::size_t>(c)];
         k < A.col_ptr()[static_cast<std::size_t>(c) + 1]; ++k)
      if (A.row_idx()[static_cast<std::size_t>(k)] == r) return k;
    return -1;
  }
};

std::vector<double> klu_solve(const NewtonMatrix& m, const std::vector<double>& J) {
  SparseLU lu(m.n(), m.A.col_ptr(), m.A.row_idx());
  EXPECT_TRUE(lu.factor(J.data()));
  auto b = m.rhs();
  lu.solve(b.data());
  return b;
}

std::vector<double> condensed_solve(CondensedLU& lu, const NewtonMatrix& m,
                                    const std::vector<double>& J) {
  EXPECT_TRUE(lu.factor(J.data()));
  auto b = m.rhs();
  lu.solve(b.data());
  return b;
}

// A formulation and the unknowns the kinematic rows eliminate (p a node: 6 or 7).
struct Case {
  Layout layout;
  Eliminated eliminated;
};
std::string case_name(const Case& c) {
  return std::string(layout_name(c.layout)) +
         (c.eliminated == Eliminated::Velocities ? ", velocities" : ", positions");
}

class CondensedLUKinematic : public ::testing::TestWithParam<Case> {
 protected:
  Index p() const { return GetParam().eliminated == Eliminated::Velocities ? 6 : 7; }
  CondensedLUOptions options(bool condense = true) const {
    CondensedLUOptions o;
    o.condense = condense;
    o.eliminated = GetParam().eliminated;
    return o;
  }
  // The unknowns a node's block eliminates, and its kinematic rows.
  Index eliminated_unknown(const NodeDofs& nd, Index k) const {
    if (p() == 6) return k < 3 ? nd.v + k : nd.w + k - 3;
    return k < 3 ? nd.x + k : nd.rot + k - 3;
  }
  static Index kinematic_row(const NodeDofs& nd, Index k) {
    return k < 3 ? nd.x + k : nd.rot + k - 3;
  }
};

// The plate: 5 x 4 nodes, 12 shells with 8 EAS parameters, 4 clamped nodes (one clamp
// each). Every node is eliminated: a clamp touches one node, so no kinematic row meets
// another node's eliminated unknowns. KLU factors n - 8*12 - p*20 unknowns (p = 6 or
// 7), with the EAS condensation and without it, and the solve is plain KLU's.
TEST_P(CondensedLUKinematic, PlateSolveMatchesKlu) {
  NewtonMatrix m({"shell4", "clamp", "gravity", "drag_load"},
                 alula::test::kClampedPlateModel, GetParam().layout, 850.0);
  const auto ref = klu_solve(m, m.J);
  const auto blocks = kinematic_blocks(m.dofs);
  ASSERT_EQ(blocks.size(), 20u);
  for (const bool condense : {true, false}) {
    CondensedLU lu(m.n(), m.A.col_ptr(), m.A.row_idx(),
                   private_unknowns(m.f.model(), m.dofs), options(condense), blocks);
    EXPECT_EQ(lu.kinematic_eliminated(), p() * 20);
    EXPECT_EQ(lu.condensed_unknowns(), condense ? 8 * 12 : 0);  // one group a shell
    EXPECT_EQ(lu.groups(), condense ? 12 : 0);
    EXPECT_EQ(lu.reduced_size(), m.n() - (condense ? 8 * 12 : 0) - p() * 20);
    const double d = relative_difference(condensed_solve(lu, m, m.J), ref);
    std::cout << "  plate " << case_name(GetParam())
              << (condense ? ", EAS condensed" : "") << ": factored " << lu.reduced_size()
              << " of " << m.n() << " (" << lu.reduced_nonzeros() << " nonzeros of "
              << m.J.size() << "), |x - x_klu| / |x_klu| = " << d << "\n";
    EXPECT_LT(d, 1e-10);
    // New values on the same pattern: a refactorisation, the same agreement.
    std::vector<double> J2 = m.J;
    for (std::size_t k = 0; k < J2.size(); ++k) J2[k] *= 1.0 + 0.01 * std::sin(double(k));
    EXPECT_LT(relative_difference(condensed_solve(lu, m, J2), klu_solve(m, J2)), 1e-10);
    EXPECT_EQ(lu.full_factorisations(), 1);
    EXPECT_EQ(lu.kinematic_fallbacks(), 0);
  }
}

// The pendulum: index 3 eliminates both nodes (constraint rows add nothing to
// kinematic rows); GGL's hinge block (dense, over both nodes) puts each node's
// velocity, position and quaternion columns in the other's kinematic rows, so only the
// first node (ground) is eliminated. The solve is plain KLU's either way.
TEST_P(CondensedLUKinematic, PendulumSolveMatchesKlu) {
  NewtonMatrix m({"clamp", "revolute_hinge", "rigid_body", "gravity"}, kPendulum,
                 GetParam().layout, 400.0);
  const Index nodes = GetParam().layout == Layout::DynamicGGL ? 1 : 2;
  CondensedLU lu(m.n(), m.A.col_ptr(), m.A.row_idx(), {}, options(),
                 kinematic_blocks(m.dofs));
  EXPECT_EQ(lu.kinematic_eliminated(), p() * nodes);
  EXPECT_EQ(lu.reduced_size(), m.n() - p() * nodes);
  const double d = relative_difference(condensed_solve(lu, m, m.J), klu_solve(m, m.J));
  std::cout << "  pendulum " << case_name(GetParam()) << ": factored "
            << lu.reduced_size() << " of " << m.n() << ", |x - x_klu| / |x_klu| = " << d
            << "\n";
  EXPECT_LT(d, 1e-10);
}

// A node whose pivot block is rank-deficient (the plate's node 9 with its x rows'
// entries on v, or on x, zeroed; the matrix still regular through the force rows):
// that node keeps its unknowns, the others are eliminated, the solve is still KLU's.
TEST_P(CondensedLUKinematic, FallsBackForARankDeficientBlock) {
  NewtonMatrix m({"shell4", "clamp", "gravity", "drag_load"},
                 alula::test::kClampedPlateModel, GetParam().layout, 850.0);
  const NodeDofs& nd = m.dofs.nodes[9];
  for (Index r = 0; r < 3; ++r)
    for (Index c = 0; c < 3; ++c) {
      const Index s = m.slot(nd.x + r, eliminated_unknown(nd, c));
      if (s >= 0) m.J[static_cast<std::size_t>(s)] = 0.0;
    }
  CondensedLU lu(m.n(), m.A.col_ptr(), m.A.row_idx(),
                 private_unknowns(m.f.model(), m.dofs), options(),
                 kinematic_blocks(m.dofs));
  const auto x = condensed_solve(lu, m, m.J);
  EXPECT_EQ(lu.kinematic_fallbacks(), 1);
  EXPECT_EQ(lu.kinematic_eliminated(), p() * 19);
  EXPECT_EQ(lu.reduced_size(), m.n() - 8 * 12 - p() * 19);
  const double d = relative_difference(x, klu_solve(m, m.J));
  std::cout << "  plate " << case_name(GetParam())
            << ", node 9 rank-deficient: |x - x_klu| / |x_klu| = " << d << "\n";
  EXPECT_LT(d, 1e-10);
}

// The pendulum with the entries that keep the second node from being eliminated made
// larger (each node's kinematic rows on the other's eliminated unknowns: the hinge's
// mu terms, or zeros): still KLU's solve, which holds only if that node is really left
// in.
TEST_P(CondensedLUKinematic, KeepsANodeWhoseKinematicRowsMeetAnEliminatedOne) {
  if (GetParam().layout != Layout::DynamicGGL) GTEST_SKIP() << "GGL's hinge rows only";
  NewtonMatrix m({"clamp", "revolute_hinge", "rigid_body", "gravity"}, kPendulum,
                 GetParam().layout, 400.0);
  const NodeDofs &g = m.dofs.nodes[0], &q = m.dofs.nodes[1];
  int planted = 0;
  for (Index r = 0; r < 7; ++r)
    for (Index c = 0; c < p(); ++c)
      for (const auto& [rr, cc] :
           {std::pair{kinematic_row(g, r), eliminated_unknown(q, c)},
            std::pair{kinematic_row(q, r), eliminated_unknown(g, c)}}) {
        const Index s = m.slot(rr, cc);
        if (s < 0) continue;
        m.J[static_cast<std::size_t>(s)] += 0.7 * std::sin(double(3 * r + c) + 0.5);
        ++planted;
      }
  ASSERT_GT(planted, 0);
  CondensedLU lu(m.n(), m.A.col_ptr(), m.A.row_idx(), {}, options(),
                 kinematic_blocks(m.dofs));
  EXPECT_EQ(lu.kinematic_eliminated(), p());
  const double d = relative_difference(condensed_solve(lu, m, m.J), klu_solve(m, m.J));
  std::cout << "  pendulum " << case_name(GetParam())
            << ", cross entries non-zero: |x - x_klu| / |x_klu| = " << d << "\n";
  EXPECT_LT(d, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, CondensedLUKinematic,
    ::testing::Values(Case{Layout::DynamicGGL, Eliminated::Positions},
                      Case{Layout::DynamicIndex3, Eliminated::Positions},
                      Case{Layout::DynamicGGL, Eliminated::Velocities},
                      Case{Layout::DynamicIndex3, Eliminated::Velocities}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return std::string(layout_name(i.param.layout)) +
             (i.param.eliminated == Eliminated::Velocities ? "_velocities"
                                                           : "_positions");
    });

// The static layout has no kinematic rows: nothing to eliminate.
TEST(CondensedLUKinematic, StaticLayoutHasNoBlocks) {
  alula::test::ModelFixture f({"shell4", "clamp", "gravity", "drag_load"},
                              alula::test::kClampedPlateModel);
  EXPECT_TRUE(kinematic_blocks(DofMap::build(f.model(), Layout::Static)).empty());
}

}  // namespace
