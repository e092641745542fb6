// The cycle-mean thrust of the MAV wing in hover against its discretisation and the
// frequency, on the rigid wing (configs/mav_wing/hover_rigid.json, the lattice carried
// by the driven hinge) at the coarse CI resolution: a 4 x 8 lattice, 20 aerodynamic
// steps per cycle, one cycle of kept wake, three cycles from rest (the cycle means read
// from the air_impulse probe: tests/support/hover_cycles.hpp). The 6 x 16 lattice of the
// configs and the flexible wing are in test_hover_full.cpp (label full).
//
// - The periodic cycle: the third cycle's mean within 1% of the second's (the issue's
//   criterion for a converged cycle).
// - Halving the aerodynamic step and doubling the kept wake (in cycles; the core radius
//   is a fixed length growing with the vortex's age) each change the third cycle's mean
//   by less than 3% (the bound). Refining the lattice is reported here,
//   asserted at 6 x 16 (full): at 4 x 8 it is the largest error.
// - Similarity: with the kinematics fixed in t f, every length fixed (the core radius
//   too) and the core's growth viscosity proportional to f (the configs' nu_wake), the
//   flow at frequency f is the flow at f0 with time scaled, so the rigid wing's loads
//   scale exactly with f^2: T / f^2 is the same at 6 and 14 Hz.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "hover_cycles.hpp"
#include "run_alula.hpp"

using namespace alula::test;

namespace {

const std::string kCoarse =
    " --threads 1 --set /aerodynamics/0/surfaces/0/nc=4"
    " --set /aerodynamics/0/surfaces/0/ns=8 --set /constants/steps=20"
    " --set /constants/wake_cycles=1";

HoverProbes run_rigid(const std::string& name, const std::string& extra) {
  const auto out = scratch_dir("hover_convergence") / name;
  const RunResult r = run_alula("run " + config_path("mav_wing/hover_rigid.json") +
                                " -o " + out.string() + kCoarse + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_summary(out)["status"], "ok");
  return read_probes(out);
}

// Cycle means of the thrust over cycles 1..n at 10 Hz.
std::vector<double> thrust_means(const HoverProbes& p, int n, double f = 10.0) {
  std::vector<double> m;
  for (int k = 1; k <= n; ++k) m.push_back(cycle_mean(p, "y", f, k));
  return m;
}

}  // namespace

TEST(HoverConvergence, RigidCycleMeanThrustConvergesInStepAndWake) {
  const auto base = thrust_means(run_rigid("base", " --set /constants/cycles=3"), 3);
  const auto half_dt = thrust_means(
      run_rigid("half_dt", " --set /constants/cycles=3 --set /constants/steps=40"), 3);
  const auto wake2 = thrust_means(
      run_rigid("wake2", " --set /constants/cycles=3 --set /constants/wake_cycles=2"), 3);
  std::cout << "  cycle means (N): base " << base[0] << " " << base[1] << " " << base[2]
            << "; half dt " << half_dt[2] << "; kept wake doubled " << wake2[2] << "\n";
  // The periodic cycle (measured +0.03%, 0.07615 -> 0.07618 N: the kept wake of one
  // cycle is complete after the first; +0.76% before the core grew with age).
  EXPECT_LT(std::abs(base[2] - base[1]), 0.01 * base[1]);
  // Measured -2.3% (the shed rows' spacing, first order in dt) and -1.3% (the wake
  // beyond a cycle: the induced inflow grows as it is kept longer; -1.4% with a fixed
  // core).
  const double d_dt = (half_dt[2] - base[2]) / base[2],
               d_wake = (wake2[2] - base[2]) / base[2];
  std::cout << "  change: half dt " << 100 * d_dt << "%, kept wake doubled "
            << 100 * d_wake << "%\n";
  RecordProperty("change_half_dt", std::to_string(d_dt));
  RecordProperty("change_wake_doubled", std::to_string(d_wake));
  EXPECT_LT(std::abs(d_dt), 0.03);
  EXPECT_LT(std::abs(d_wake), 0.03);
  EXPECT_GT(base[2], 0.0);
}

TEST(HoverConvergence, RigidThrustScalesWithTheSquareOfTheFrequency) {
  const auto cycles = [&](double f) {
    const std::string fs = std::to_string(f);
    return thrust_means(
        run_rigid("f" + fs, " --set /constants/cycles=3 --set /constants/f=" + fs), 3, f);
  };
  const auto t6 = cycles(6.0), t14 = cycles(14.0);
  for (int k : {0, 2})
    std::cout << "  cycle " << k + 1 << " mean thrust: " << t6[k] << " N at 6 Hz, "
              << t14[k] << " N at 14 Hz; T / f^2: " << t6[k] / 36 << ", " << t14[k] / 196
              << "\n";
  RecordProperty("thrust_over_f2_6Hz", std::to_string(t6[2] / 36));
  RecordProperty("thrust_over_f2_14Hz", std::to_string(t14[2] / 196));
  // The flow is the same in t f; what differs is IDA's step sequence (rtol 1e-4 on
  // positions in metres, not self-similar), over which the impulse is integrated:
  // measured 4e-6 relative over the first cycle (7.73890e-4 and 7.73887e-4 at 6 and
  // 14 Hz) and 1e-5 over the third (7.61774e-4, 7.61781e-4), where the rolled-up wake
  // under the wing carries the step sequence's differences forward (0.5% there with a
  // fixed core, 6% at 6 x 16: docs/validation/hover.md, Fig. 11); the bound is 1e-3,
  // a fifth of the fixed core's 0.5%, as other step sequences may move it more.
  // Planted: the lattice's aerodynamic step fixed at 10 Hz ("frequency": 10 in the
  // config, whatever f): 5.1% apart; the growth viscosity fixed at 1e-3 m^2/s, not
  // proportional to f: 4.7e-3 apart in the first cycle, 8.5e-3 in the third. The test
  // fails on each.
  EXPECT_NEAR(t14[0] / 196, t6[0] / 36, 1e-4 * t6[0] / 36);
  EXPECT_NEAR(t14[2] / 196, t6[2] / 36, 1e-3 * t6[2] / 36);
}
