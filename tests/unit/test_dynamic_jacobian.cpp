// The assembled dynamic Jacobian dF/dy + cj dF/dy' (what IDA factorises) against
// central differences of the assembled dynamic residual F(t, y, y'), in both
// constraint formulations: the plugins' blocks chained to the quaternion unknowns, the
// kinematic rows, GGL's mu terms and the index-3 row scaling together. The model is a
// small flapping plate: lumped-mass shells, a clamp patch carried by a driven rotation,
// at a state off the constraint manifold with non-zero rates and multipliers. Two
// loads declare a sparsity pattern (the assembler keeps only those entries): gravity
// on two distant nodes with offset masses (moment rows on the rotation columns, which
// land on four quaternion columns) and a linear drag on the plate (velocity columns).
// The gravity load is large (1 kg at 1000 m/s^2) so that its moment derivatives stand
// well above the tolerance set by the shells' stiffness: with 0.01 kg at g, a mask that
// dropped the fourth quaternion column passed unnoticed; with these it fails.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "alula/kernel/solver/state_io.hpp"
#include "clamped_plate_model.hpp"
#include "model_fixture.hpp"

namespace {

using alula::kernel::Assembler;
using alula::kernel::DofMap;
using alula::kernel::EvalContext;
using alula::kernel::Layout;

const char* const kConfig = alula::test::kClampedPlateModel;

class DynamicJacobian : public ::testing::TestWithParam<Layout> {};

TEST_P(DynamicJacobian, MatchesCentralDifferencesOfTheResidual) {
  alula::test::ModelFixture f({"shell4", "clamp", "gravity", "drag_load"}, kConfig);
  alula::kernel::Model& m = f.model();
  const DofMap dofs = DofMap::build(m, GetParam());
  Assembler A(m, dofs);
  const std::size_t n = static_cast<std::size_t>(A.n());

  // A deformed, moving state; then every unknown and rate nudged by a smooth pattern
  // (quaternions off unit length, multipliers and mu non-zero).
  alula::kernel::State st = f.state;
  for (std::size_t k = 0; k < st.nodes.size(); ++k) {
    const double s = static_cast<double>(k);
    st.nodes[k].x[2] += 2e-5 * std::sin(0.9 * s);
    st.nodes[k].v[2] = 0.3 * std::cos(0.4 * s);
    st.nodes[k].w[0] = 2.0 * std::sin(1.1 * s);
  }
  std::vector<Eigen::Vector4d> quats;
  for (const auto& s : st.nodes)
    quats.push_back(
        alula::kernel::quat::from_rotation(Eigen::Map<const Eigen::Matrix3d>(s.R)));
  std::vector<double> y(n), yp(n);
  alula::kernel::store_dynamic(dofs, m, st, quats, y.data(), yp.data());
  // Positions, rotations and the EAS parameters are nudged little (1e-6 m, 1e-5 rad,
  // 1e-6: strains ~1e-4 keep the internal forces, and so the differences' round-off,
  // moderate).
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i);
    const auto kind = dofs.kind[i];
    using alula::kernel::DofKind;
    const double size = kind == DofKind::Position || kind == DofKind::InternalAlgebraic
                            ? 1e-6
                        : kind == DofKind::Quaternion ? 1e-5
                                                      : 1e-3;
    y[i] += size * std::sin(1.7 * s);
    yp[i] += 1e-1 * std::cos(0.3 * s);
  }

  const double t = 0.037, cj = 850.0;
  const auto context = [&](const std::vector<double>& yy,
                           const std::vector<double>& yyp) {
    EvalContext c;
    c.analysis = ALULA_ANALYSIS_DYNAMIC;
    c.y = yy.data();
    c.yp = yyp.data();
    c.cj = cj;
    return c;
  };
  const auto residual = [&](const std::vector<double>& yy,
                            const std::vector<double>& yyp) {
    alula::kernel::load_dynamic(dofs, m, t, yy.data(), yyp.data(), st);
    std::vector<double> F(n);
    A.residual(st, context(yy, yyp), F.data());
    return F;
  };

  alula::kernel::load_dynamic(dofs, m, t, y.data(), yp.data(), st);
  std::vector<double> J(static_cast<std::size_t>(A.nnz()));
  A.jacobian(st, context(y, yp), 1.0, cj, J.data());
  Eigen::MatrixXd Jd =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t c = 0; c < n; ++c)
    for (auto k = A.col_ptr()[c]; k < A.col_ptr()[c + 1]; ++k)
      Jd(A.row_idx()[static_cast<std::size_t>(k)], static_cast<Eigen::Index>(c)) +=
          J[static_cast<std::size_t>(k)];

  // Central differences. In y, step h = 1e-6 relative to each unknown: truncation
  // ~ h^2 |F'''| and round-off ~ eps |F|_max / h. F is affine in y' (the rates enter
  // the kinematic rows and the inertial forces linearly), so the y' columns take a unit
  // step: exact up to round-off eps |F|_max. The tolerance is 1e-6 of the column's
  // largest entry plus 100 times the round-off.
  const auto F0 = residual(y, yp);
  double fmax = 0.0;
  for (double v : F0) fmax = std::max(fmax, std::abs(v));
  const double eps = std::numeric_limits<double>::epsilon();
  double worst = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(y[c])), hp = 1.0;
    auto yplus = y, yminus = y, ypplus = yp, ypminus = yp;
    yplus[c] += h;
    yminus[c] -= h;
    ypplus[c] += hp;
    ypminus[c] -= hp;
    const auto Fp = residual(yplus, yp), Fm = residual(yminus, yp);
    const auto Gp = residual(y, ypplus), Gm = residual(y, ypminus);
    double scale = 0.0;
    for (std::size_t r = 0; r < n; ++r)
      scale = std::max(scale, std::abs(Jd(static_cast<Eigen::Index>(r),
                                          static_cast<Eigen::Index>(c))));
    const double tol = 1e-6 * scale + 100 * eps * fmax * (1 / h + cj / hp);
    for (std::size_t r = 0; r < n; ++r) {
      const double jac = Jd(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      const double fd = (Fp[r] - Fm[r]) / (2 * h) + cj * (Gp[r] - Gm[r]) / (2 * hp);
      const double err = std::abs(fd - jac);
      worst = std::max(worst, err / tol);
      EXPECT_LT(err, tol) << "row " << r << " (kind " << static_cast<int>(dofs.kind[r])
                          << "), column " << c << " (kind "
                          << static_cast<int>(dofs.kind[c]) << "): differences " << fd
                          << ", Jacobian " << jac;
    }
  }
  std::cout << "  largest difference / tolerance: " << worst << " (|F|_max " << fmax
            << ")\n";
}

// The declared patterns keep the global pattern: gravity's two distant nodes, dense,
// would couple them; its pattern (each node's moment rows on its own rotation) and the
// drag's (each node's force rows on its own velocity) add nothing to the shells' and
// kinematic entries.
TEST_P(DynamicJacobian, DeclaredPatternsAddOnlyTheirEntries) {
  std::string without = kConfig;
  const auto from = without.find(",\n    {\"type\": \"gravity\"");
  const auto to = without.find("}],", without.find("\"drag_load\""));
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  without.erase(from, to + 1 - from);
  alula::test::ModelFixture with_loads({"shell4", "clamp", "gravity", "drag_load"},
                                       kConfig);
  alula::test::ModelFixture shells_only({"shell4", "clamp"}, without);
  const Assembler A(with_loads.model(), DofMap::build(with_loads.model(), GetParam()));
  const Assembler B(shells_only.model(), DofMap::build(shells_only.model(), GetParam()));
  ASSERT_EQ(A.n(), B.n());
  EXPECT_EQ(A.nnz(), B.nnz());
}

INSTANTIATE_TEST_SUITE_P(Formulations, DynamicJacobian,
                         ::testing::Values(Layout::DynamicGGL, Layout::DynamicIndex3));

}  // namespace
