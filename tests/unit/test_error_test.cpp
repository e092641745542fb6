// IDA's error-test vectors of a dynamic analysis, entry by entry against each unknown's
// kind: every kind gets its own configured tolerance (given distinct values here, so a
// tolerance handed to the wrong kind shows; the defaults of positions and rotations are
// equal and would hide it), and which unknowns are tested follows the formulation and
// rates_in_error_test. The settings come from a config through the builder, the path
// `alula run` takes.
#include <gtest/gtest.h>

#include <string>

#include "alula/kernel/analysis/error_test.hpp"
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
