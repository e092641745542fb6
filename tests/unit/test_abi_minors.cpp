// A plugin of ABI 1.0 under this 1.1 kernel: it loads, the hooks 1.1 appended read as
// NULL in the kernel's copy of its function table (its own table is followed by poison
// bytes, so reading them as hooks would call garbage), and a dynamic run through it
// gives the analytic answer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "alula/kernel/analysis.hpp"
#include "model_fixture.hpp"

namespace {

// A 2 kg body on a 200 N/m spring to a clamped node, released 0.01 m from rest length:
// x(t) = 0.01 cos(10 t). The spring is the ABI 1.0 plugin's.
const char* kOscillator = R"({"alula": 1,
  "nodes": [{"label": "g", "position": [0, 0, 0]}, {"label": "m", "position": [1.01, 0, 0]}],
  "contributions": [
    {"type": "test_minor0_spring", "label": "spring", "node1": "g", "node2": "m",
     "stiffness": 200, "length": 1},
    {"type": "rigid_body", "label": "body", "node": "m", "mass": 2,
     "inertia": [1, 0, 0, 0, 1, 0, 0, 0, 1]}],
  "constraints": [{"type": "clamp", "label": "ground", "node": "g"},
    {"type": "total_joint", "label": "line", "node2": "m", "position_axes": "yz"}],
  "analysis": {"type": "dynamic", "t_end": 0.3141592653589793, "rtol": 1e-8},
  "output": {"interval": 0, "probes": [
    {"name": "x", "quantity": "position", "node": "m", "component": "x"}]}})";

}  // namespace

TEST(AbiMinors, AMinorZeroPluginLoadsWithTheNewHooksNull) {
  alula::test::ModelFixture f({"test_abi_minor0", "rigid_body", "clamp", "total_joint"},
                              kOscillator);
  const alula::kernel::Instance& s = f.instance("spring");
  EXPECT_EQ(s.type->plugin->manifest->abi_minor, 0u);
  EXPECT_NE(s.vt().residual, nullptr);
  EXPECT_EQ(s.vt().aero_loads_rates, nullptr);
  EXPECT_EQ(s.vt().aero_jacobian, nullptr);
  EXPECT_EQ(s.vt().next_event, nullptr);
  EXPECT_EQ(s.vt().event, nullptr);
  EXPECT_EQ(s.vt().mapper_order, nullptr);
}

// A mapper of minor 1 (before mapper_order): it loads, its missing hook is NULL (not the
// poison after its table), and it builds and applies.
TEST(AbiMinors, AMinorOneMapperLoadsWithoutMapperOrder) {
  alula::test::ModelFixture f({"test_abi_minor1"}, R"({"alula": 1,
    "nodes": [{"label": "a", "position": [0, 0, 0]}],
    "mappers": [{"type": "test_minor1_nearest", "label": "map"}],
    "analysis": {"type": "check"}})");
  alula::kernel::Instance& m = f.instance("map");
  EXPECT_EQ(m.type->plugin->manifest->abi_minor, 1u);
  EXPECT_EQ(m.vt().mapper_order, nullptr);
  EXPECT_NE(m.vt().mapper_apply, nullptr);
  const double xs[6] = {0, 0, 0, 1, 0, 0}, xa[3] = {0.9, 0.1, 0};
  double out[3] = {0, 0, 0};
  alula_message msg{};
  ASSERT_EQ(m.vt().mapper_build(m.self, 2, xs, 1, xa, &msg), ALULA_OK) << msg.text;
  ASSERT_EQ(m.vt().mapper_apply(m.self, xs, out, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ(out[0], 1.0);  // the nearest support point, (1, 0, 0)
}

TEST(AbiMinors, AMinorZeroPluginRunsAnOscillatorToItsAnalyticHalfPeriod) {
  alula::test::ModelFixture f({"test_abi_minor0", "rigid_body", "clamp", "total_joint"},
                              kOscillator);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("alula_abi_minor0_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const alula::kernel::AnalysisResult r = alula::kernel::run_dynamic(f.built, dir);
  ASSERT_TRUE(r.ok) << r.reason;
  // omega = sqrt(200 / 2) = 10 rad/s: at t = pi / 10 the body is at -0.01 m from the
  // rest length. BDF2 at rtol 1e-8 is well inside 1e-5 m (1e-3 of the amplitude).
  EXPECT_NEAR(r.final_probes["x"].get<double>() - 1.0, -0.01, 1e-5);
}
