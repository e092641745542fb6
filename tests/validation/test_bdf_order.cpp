// The BDF order cap of the dynamic analysis (docs/solvers.md, "BDF order cap"): its
// default is 2, and the reason for it. BDF of orders 3 to 5 is not A-stable: on the
// imaginary axis z = i h omega (an undamped oscillation of frequency omega, step h) the
// largest root of rho(zeta) - z zeta^k has modulus above 1 in a band, so such an
// oscillation grows by that factor per step: BDF5 1.135 at h omega = 1, 1.369 at 2 (band
// 0.6 to 9.5), BDF4 1.106 at 1, BDF3 1.044 at 1 (from the characteristic polynomials).
// BDF1 and BDF2 damp every such oscillation (BDF2: 0.933 at 1). IDA's error test only
// bounds each step's local error, so within it the energy of a lightly damped, coarsely
// resolved mode can grow step after step at orders above 2.
#include <gtest/gtest.h>

#include <algorithm>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

struct Energy {
  double initial = 0.0, largest = 0.0, last = 0.0;
};

// tests/data/solvers/lightly_damped_oscillator.json: a 1 kg mass on a 1 Hz spring
// (zeta = 0.001), released 0.05 m from rest; rtol 3e-4 (of |x| ~ 1 m), velocities out
// of the error test, 5 s. IDA takes about 14 steps a period (h omega ~ 0.45 on
// average, larger between error-test failures): inside BDF5's unstable band at times,
// always damped at order 2.
Energy run_oscillator(const std::string& name, const std::string& extra) {
  const fs::path out = scratch_dir("bdf_order") / name;
  const RunResult r = run_alula("run " + std::string(ALULA_SOURCE_DIR) +
                                "/tests/data/solvers/lightly_damped_oscillator.json -o " +
                                out.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_summary(out)["status"], "ok");
  const auto p = read_probes(out);
  const auto& E = p.at("energy");
  Energy e;
  if (E.empty()) return e;
  e.initial = E.front();
  e.largest = *std::max_element(E.begin(), E.end());
  e.last = E.back();
  return e;
}

}  // namespace

// The default as a user sees it: the JSON Schema of the dynamic analysis.
TEST(BdfOrder, DefaultCapIsTwo) {
  const RunResult r = run_alula("schema");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto schema = nlohmann::json::parse(r.out);
  const nlohmann::json* dynamic = nullptr;
  for (const auto& a : schema["properties"]["analysis"]["oneOf"])
    if (a["properties"]["type"].value("const", "") == "dynamic") dynamic = &a;
  ASSERT_NE(dynamic, nullptr) << "no dynamic analysis in `alula schema`";
  const auto& max_order = (*dynamic)["properties"]["max_order"];
  EXPECT_EQ(max_order["default"], 2) << max_order.dump();
}

// Measured (this config, this IDA): order 2 (the default): largest energy 1.00009 E0
// (the first steps, at order 1, from rest), 0.00058 E0 at 5 s: BDF1/2 damp the coarsely
// resolved oscillation far more than its zeta = 0.001 (which alone leaves 0.94 E0).
// Order 5: largest 2.13 E0, 2.04 E0 at 5 s. Nearby settings (rtol 2e-4 to 6e-4, 5 or
// 10 s) gave largest energies from 1.34 to 2.8 E0 at order 5, never above 1.0001 E0 at
// order 2. The bounds below: 1e-3 E0 for order 2 (well above the start-up 9e-5), 1.3 E0
// for order 5.
TEST(BdfOrder, OrderFivePumpsEnergyIntoALightlyDampedOscillationOrderTwoDoesNot) {
  const Energy two = run_oscillator("order2", "");
  ASSERT_GT(two.initial, 0.0);
  EXPECT_NEAR(two.initial, 0.5 * 4.0 * M_PI * M_PI * 0.05 * 0.05, 1e-12);  // k A^2 / 2
  EXPECT_LE(two.largest, 1.001 * two.initial)
      << "the energy grew under the default order";
  EXPECT_LT(two.last, two.initial);

  const Energy five = run_oscillator("order5", "--set /analysis/max_order=5");
  EXPECT_DOUBLE_EQ(five.initial, two.initial);
  EXPECT_GE(five.largest, 1.3 * five.initial)
      << "largest energy at order 5 " << five.largest / five.initial << " E0";
  EXPECT_GT(five.last, five.initial);
  RecordProperty("energy_growth_order5", std::to_string(five.largest / five.initial));
}
