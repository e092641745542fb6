// IDA's error-test vectors of a dynamic analysis, entry by entry against each unknown's
// kind: every kind gets its own configured tolerance (given distinct values here, so a
// tolerance handed to the wrong kind shows; the defaults of positions and rotations are
// equal and would hide it), and which unknowns are tested follows the formulation and
// rates_in_error_test. The settings come from a config through the builder, the path
// `alula run` takes.
#include <gtest/gtest.h>

#include <string>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "alula/kernel/analysis/error_test.hpp"
#include "alula/kernel/analysis/tangent_norm.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "model_fixture.hpp"

using alula::kernel::DofKind;
using alula::kernel::DofMap;
using alula::kernel::DynamicSettings;
using alula::kernel::Layout;

namespace {

std::string config(const std::string& formulation, const std::string& rates) {
  return R"({
  "alula": 1,
  "nodes": [{"label": "a", "position": [1, 0, 0]}, {"label": "b", "position": [0, 0, 1]}],
  "contributions": [{"type": "rec_contribution", "label": "rec", "node": "b", "gain": 1,
                     "mode": "c", "drive": "t", "count": 1, "flag": false,
                     "vector": [0, 0, 0]}],
  "constraints": [{"type": "rec_constraint", "label": "con", "node": "a", "drive": "t"}],
  "analysis": {"type": "dynamic", "t_end": 1, "formulation": ")" +
         formulation + R"(", "rates_in_error_test": ")" + rates + R"(",
               "atol_position": 1e-3, "atol_rotation": 2e-3, "atol_velocity": 3e-3,
               "atol_angular_velocity": 4e-3, "atol_internal": 5e-3}})";
}

void check(const std::string& formulation, const std::string& rates) {
  SCOPED_TRACE(formulation + ", rates " + rates);
  alula::test::ModelFixture f({"test_recording"}, config(formulation, rates));
  const DynamicSettings& s = f.built.analysis.get<DynamicSettings>();
  const Layout layout =
      formulation == "index3" ? Layout::DynamicIndex3 : Layout::DynamicGGL;
  const DofMap d = DofMap::build(f.model(), layout);
  std::vector<double> id(static_cast<std::size_t>(d.n)), atol(id.size());
  alula::kernel::error_test_vectors(d, s, id.data(), atol.data());
  const bool index3 = formulation == "index3";
  int seen[8] = {};
  for (std::size_t i = 0; i < id.size(); ++i) {
    const DofKind k = d.kind[i];
    ++seen[static_cast<int>(k)];
    switch (k) {
      case DofKind::Position:
        EXPECT_EQ(id[i], 1.0) << i;
        EXPECT_EQ(atol[i], 1e-3) << i;
        break;
      case DofKind::Quaternion:
        EXPECT_EQ(id[i], 1.0) << i;
        EXPECT_EQ(atol[i], 2e-3) << i;
        break;
      case DofKind::Velocity:
        EXPECT_EQ(id[i], !index3 && rates != "none" ? 1.0 : 0.0) << i;
        EXPECT_EQ(atol[i], 3e-3) << i;
        break;
      case DofKind::AngularVelocity:
        EXPECT_EQ(id[i], !index3 && rates == "all" ? 1.0 : 0.0) << i;
        EXPECT_EQ(atol[i], 4e-3) << i;
        break;
      case DofKind::InternalDifferential:
        EXPECT_EQ(id[i], 1.0) << i;
        EXPECT_EQ(atol[i], 5e-3 * d.scale[i]) << i;
        break;
      case DofKind::InternalAlgebraic:
        EXPECT_EQ(id[i], 0.0) << i;
        EXPECT_EQ(atol[i], 5e-3 * d.scale[i]) << i;
        break;
      case DofKind::Multiplier:
        EXPECT_EQ(id[i], 0.0) << i;
        break;
      case DofKind::Rotation:
        ADD_FAILURE() << "a static rotation unknown in a dynamic layout at " << i;
    }
  }
  // Every kind of a dynamic model is present (2 nodes, 1 differential and 1 algebraic
  // internal unknown, a constraint): nothing above was vacuous.
  for (DofKind k : {DofKind::Position, DofKind::Quaternion, DofKind::Velocity,
                    DofKind::AngularVelocity, DofKind::InternalDifferential,
                    DofKind::InternalAlgebraic, DofKind::Multiplier})
    EXPECT_GT(seen[static_cast<int>(k)], 0) << static_cast<int>(k);
}

}  // namespace

TEST(ErrorTest, EveryUnknownGetsTheToleranceOfItsKind) {
  for (const char* rates : {"all", "velocities", "none"}) check("ggl", rates);
  check("index3", "all");
}

// The defaults a config without tolerances gets, as docs/solvers.md states them.
TEST(ErrorTest, Defaults) {
  const DynamicSettings d;
  EXPECT_EQ(d.max_order, 2);  // orders above 2 are not A-stable
  EXPECT_EQ(d.rtol, 1e-6);
  EXPECT_EQ(d.atol_position, 1e-8);
  EXPECT_EQ(d.atol_rotation, 1e-8);
  EXPECT_EQ(d.atol_velocity, 1e-6);
  EXPECT_EQ(d.atol_angular_velocity, 1e-6);
  EXPECT_EQ(d.atol_internal, 1e-8);
}

namespace {

// Weighted squared error of one node's quaternion: what that node adds to IDA's WRMS
// sum for a local error dq at q.
double weighted_square(const DofMap& d, const DynamicSettings& s,
                       const Eigen::Vector4d& q, const Eigen::Vector4d& dq) {
  std::vector<double> id(static_cast<std::size_t>(d.n)), atol(id.size()),
      y(id.size(), 0.0), ewt(id.size());
  alula::kernel::error_test_vectors(d, s, id.data(), atol.data());
  const alula_index r = d.nodes[0].rot;
  for (int c = 0; c < 4; ++c) y[static_cast<std::size_t>(r + c)] = q[c];
  alula::kernel::error_weights(d, s, atol.data(), y.data(), ewt.data());
  double sum = 0.0;
  for (int c = 0; c < 4; ++c) {
    const double e = ewt[static_cast<std::size_t>(r + c)] * dq[c];
    sum += e * e;
  }
  return sum;
}

// The local error dq that a rotation error d_theta (spatial) makes at q: dq = 1/2 (0,
// d_theta) (x) q, tangent to q.
Eigen::Vector4d error_of(const Eigen::Vector4d& q, const Eigen::Vector3d& d_theta) {
  return 0.5 * alula::kernel::quat::xi(q) * d_theta;
}

}  // namespace

// A rotation error is weighed as an angle over atol_rotation + rtol * angle, whatever
// the orientation, the axis of the error and the (free) norm of q. With a weight per
// quaternion component (rtol |q_c| + atol, before this function) the same 1e-6 rad error
// weighed 10 times more about one axis than about another at a 90 degree rotation.
TEST(ErrorTest, RotationErrorsAreWeighedAsAnglesInTheTangentSpace) {
  alula::test::ModelFixture f({"test_recording"}, config("ggl", "none"));
  DynamicSettings s = f.built.analysis.get<DynamicSettings>();
  s.rtol = 1e-3;
  const DofMap d = DofMap::build(f.model(), Layout::DynamicGGL);
  const double err = 1e-6;
  for (const double angle : {0.0, 0.3, M_PI / 2, 3.0}) {
    for (const double norm : {1.0, 7.5}) {
      const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
      Eigen::Vector4d q;
      q << std::cos(angle / 2), std::sin(angle / 2) * axis;
      q *= norm;
      const double tol = s.rtol * angle + s.atol_rotation;
      for (const Eigen::Vector3d& dir :
           {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), axis}) {
        SCOPED_TRACE("angle " + std::to_string(angle) + ", |q| " + std::to_string(norm));
        const double w2 = weighted_square(d, s, q, error_of(q, err * dir));
        EXPECT_NEAR(std::sqrt(w2), err / tol, 1e-12 * err / tol);
      }
      // An error along q itself changes no rotation: weighed as its own size over the
      // tolerance, and only because a diagonal weight cannot leave it out.
      const double w2r = weighted_square(d, s, q, 1e-9 * q / q.norm());
      EXPECT_NEAR(std::sqrt(w2r), 2e-9 / norm / tol, 1e-12 / tol);
    }
  }
}

// IDA's norm with the quaternion blocks split (tangent_norm.hpp): a correction along q
// counts at the |q| weight, one across it at the angle weight, whatever ewt's quaternion
// entries say about the former.
TEST(ErrorTest, TheNormWeighsTheRotationAndTheNormOfQApart) {
  alula::test::ModelFixture f({"test_recording"}, config("ggl", "none"));
  DynamicSettings s = f.built.analysis.get<DynamicSettings>();
  s.rtol = 1e-3;
  const DofMap d = DofMap::build(f.model(), Layout::DynamicGGL);
  const std::size_t n = static_cast<std::size_t>(d.n);
  std::vector<double> id(n), atol(n), y(n, 0.0), ewt(n), x(n, 0.0);
  alula::kernel::error_test_vectors(d, s, id.data(), atol.data());
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -1, 2).normalized();
  const double angle = 1.1, norm = 3.0;
  Eigen::Vector4d q;
  q << std::cos(angle / 2), std::sin(angle / 2) * axis;
  q *= norm;
  for (const auto& nd : d.nodes)
    for (int c = 0; c < 4; ++c) y[static_cast<std::size_t>(nd.rot + c)] = q[c];
  alula::kernel::error_weights(d, s, atol.data(), y.data(), ewt.data());
  alula::kernel::TangentNorm tn(d);
  tn.update(s, y.data());
  const alula_index r = d.nodes[0].rot;
  const double tol = s.rtol * angle + s.atol_rotation;
  const double rms = std::sqrt(static_cast<double>(n));
  // Along q: 1e-6 of |q|, at w_norm = 1 / (|q| (rtol + atol_rotation)).
  const Eigen::Vector4d par = 1e-6 * q;
  for (int c = 0; c < 4; ++c) x[static_cast<std::size_t>(r + c)] = par[c];
  EXPECT_NEAR(tn.wrms(x.data(), ewt.data(), nullptr, d.n) * rms,
              1e-6 / (s.rtol + s.atol_rotation), 1e-9 / (s.rtol + s.atol_rotation));
  // Across q: a rotation of 1e-6 rad, at the angle weight.
  const Eigen::Vector4d perp = error_of(q, 1e-6 * Eigen::Vector3d(1, 2, -1).normalized());
  for (int c = 0; c < 4; ++c) x[static_cast<std::size_t>(r + c)] = perp[c];
  EXPECT_NEAR(tn.wrms(x.data(), ewt.data(), nullptr, d.n) * rms, 1e-6 / tol, 1e-9 / tol);
  // Masked out (id 0): nothing.
  std::vector<double> none(n, 0.0);
  EXPECT_EQ(tn.wrms(x.data(), ewt.data(), none.data(), d.n), 0.0);
}
