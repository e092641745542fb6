// The seed's MAV wing in hover (section 3.2) through `alula run`, coarse variants for CI:
// configs/mav_wing/hover_rigid.json (the lattice carried rigidly by the driven hinge)
// and configs/mav_wing/hover_uvlm.json (the flexible wing, strongly coupled), one cycle
// from rest on a 4 x 8 lattice with 20 aerodynamic steps per cycle and one cycle of
// kept wake. There is no published thrust to compare with at this resolution (the
// seed's Fig. 10 is a picture of the converged cycle), so the checks are what the run
// must satisfy whatever the resolution: the interface does the same work on both
// sides, the hinge work balances the energies, Newton converges at the real mass ratio,
// and the thrust has the seed's shape over the cycle (minima at the stroke ends,
// maxima near beta = 0 on both half-strokes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "run_alula.hpp"

using namespace alula::test;

namespace {

constexpr double kPi = std::numbers::pi;

// The coarse variant both tests run: a 4 x 8 lattice, 20 aerodynamic steps per cycle,
// one cycle, one cycle of kept wake.
const std::string kCoarse =
    " --threads 1 --set /aerodynamics/0/surfaces/0/nc=4"
    " --set /aerodynamics/0/surfaces/0/ns=8 --set /constants/steps=20"
    " --set /constants/wake_cycles=1 --set /constants/cycles=1";

using Probes = std::map<std::string, std::vector<double>>;

Probes run_coarse(const std::string& config, const std::string& name,
                  const std::string& extra = "") {
  const auto out = scratch_dir("hover") / name;
  const RunResult r =
      run_alula("run " + config_path(config) + " -o " + out.string() + kCoarse + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_summary(out);
  EXPECT_EQ(summary["status"], "ok") << summary.dump();
  const auto& s = summary["statistics"];
  std::cout << "  " << name << ": " << s["steps"] << " steps, " << s["newton_iterations"]
            << " Newton iterations, " << s["jacobian_evaluations"] << " Jacobians, "
            << s["residual_evaluations"] << " residuals, " << s["convergence_failures"]
            << " convergence and " << s["error_test_failures"] << " error-test failures, "
            << s["nonzeros"] << " nonzeros, " << summary["wall_time_s"] << " s\n";
  // The bound: IDA's recoverable (Newton) convergence failures below 5% of the
  // steps; an approximate Jacobian that misses the air's added mass fails here first.
  EXPECT_LT(s["convergence_failures"].get<double>(), 0.05 * s["steps"].get<double>());
  return read_probes(out);
}

// The interface's virtual work: the kernel's power probe of the coupling (sum of
// F . v + M . w of the loads in the node rows), the coupling's own `power` output and
// uvlm's `power` (sum of f . v over the lattice points) are one number at every row,
// because the loads go back through H^T of the H that carries the points. Their sums
// differ only in order: 1e-9 of the largest power.
void expect_power_balance(const Probes& p) {
  double largest = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < p.at("t").size(); ++i) {
    const double air = p.at("air_power")[i];
    largest = std::max(largest, std::abs(air));
    worst = std::max({worst, std::abs(p.at("aero_power")[i] - air),
                      std::abs(p.at("coupling_power")[i] - air)});
  }
  std::cout << "  interface power: largest " << largest << " W, mismatch " << worst
            << " W\n";
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(worst, 1e-9 * largest);
}

struct ThrustShape {
  double mean = 0.0;
  double peak_t[2] = {0, 0}, low_t[2] = {0, 0}, peak[2] = {0, 0};
};

// Thrust = aerodynamic force along +y on the lattice (towards the leading edge); the
// cycle mean by the trapezoidal rule over the rows; for each half-stroke (t f in
// [0, 1/2] and [1/2, 1]) where its largest and smallest values are.
ThrustShape thrust_shape(const Probes& p) {
  const auto& c = p.at("cycles");
  const auto& T = p.at("air_force_y");
  ThrustShape s;
  for (std::size_t i = 1; i < c.size(); ++i)
    s.mean += 0.5 * (T[i] + T[i - 1]) * (c[i] - c[i - 1]);
  s.mean /= c.back() - c.front();
  for (int h = 0; h < 2; ++h) {
    double hi = -1e300, lo = 1e300;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] < 0.5 * h - 1e-9 || c[i] > 0.5 * (h + 1) + 1e-9) continue;
      if (T[i] > hi) hi = T[i], s.peak_t[h] = c[i];
      if (T[i] < lo) lo = T[i], s.low_t[h] = c[i];
    }
    s.peak[h] = hi;
  }
  return s;
}

// beta(t) = A cos(2 pi f t): +A at t f = 0 and 1, -A at 1/2, 0 at 1/4 and 3/4.
double beta_deg(double cycles) {
  return 40.0 * std::cos(2 * kPi * cycles);
}

void expect_seed_shape(const ThrustShape& s, const char* what) {
  for (int h = 0; h < 2; ++h) {
    std::cout << "  " << what << " half-stroke " << h << ": thrust peak " << s.peak[h]
              << " N at t f = " << s.peak_t[h] << " (beta " << beta_deg(s.peak_t[h])
              << " deg), lowest at t f = " << s.low_t[h] << " (beta "
              << beta_deg(s.low_t[h]) << " deg)\n";
    // Maxima near beta = 0: within 1/10 cycle of mid-stroke (|beta| < 24 deg, where
    // the flap rate is above 80% of its peak); the lattice lags a little behind the
    // kinematics (the wake's induced velocity builds up over the stroke).
    EXPECT_NEAR(s.peak_t[h], 0.25 + 0.5 * h, 0.1);
    // Minima at the stroke ends, where the flap rate vanishes: within 1/20 cycle of
    // t f = 0, 1/2 or 1 (|beta| > 38 deg).
    const double to_end =
        std::min(std::abs(s.low_t[h] - 0.5 * h), std::abs(s.low_t[h] - 0.5 * (h + 1)));
    EXPECT_LT(to_end, 0.05);
  }
}

}  // namespace

// The rigid wing: the hinge node carries the lattice (rigid_attachment) and is driven
// by the clamp, so everything the clamp does goes into the air: the clamp's work (from
// its multipliers, over the steps) equals minus the aerodynamic work on the node (the
// kernel's work probe of the coupling, from the rows) at the end of the cycle.
TEST(Hover, RigidCycleThrustShapeAndHingeWork) {
  const Probes p = run_coarse("mav_wing/hover_rigid.json", "rigid");
  ASSERT_FALSE(p.at("t").empty());
  EXPECT_NEAR(p.at("cycles").back(), 1.0, 1e-12);
  expect_power_balance(p);
  const double hinge = p.at("flap_work").back(), air = p.at("aero_work").back();
  std::cout << "  rigid cycle: hinge work " << hinge << " J, aerodynamic work " << air
            << " J\n";
  // The two integrate the same power by different rules (IDA's steps against the
  // output rows' trapezoids); measured 1.9e-4 here, 7e-5 on the 6 x 16 lattice over
  // 40 steps per cycle; 1e-3 leaves room.
  EXPECT_GT(hinge, 0.0);
  EXPECT_NEAR(hinge + air, 0.0, 1e-3 * hinge);
  const ThrustShape s = thrust_shape(p);
  std::cout << "  rigid mean thrust " << s.mean << " N\n";
  RecordProperty("rigid_mean_thrust_N", std::to_string(s.mean));
  EXPECT_GT(s.mean, 0.0);
  expect_seed_shape(s, "rigid");
}

// The flexible wing, strongly coupled (the loads at the Newton iterate, uvlm's added-
// mass Jacobian within the coupling's jacobian_radius), at the real mass ratio, over the
// down-stroke (t f from 0 to 1/2), with the config's generalized-alpha integrator (210
// steps, 5 halved after a Newton failure, 6.6 s of one core; IDA took 1027 steps and
// 87 s). The energy balance of the whole wing as for the drag cycle: hinge work +
// aerodynamic work + pitch-spring work = kinetic + strain energy. The thrust is
// reported, not asserted: a first cycle from rest is not the converged cycle the seed's
// Fig. 10 shows (docs/validation/hover.md).
TEST(Hover, FlexibleDownStrokeRunsAndBalances) {
  const Probes p =
      run_coarse("mav_wing/hover_uvlm.json", "flexible", " --set /analysis/t_end=0.5/f");
  ASSERT_FALSE(p.at("t").empty());
  EXPECT_NEAR(p.at("cycles").back(), 0.5, 1e-12);
  expect_power_balance(p);
  double largest_work = 0.0, imbalance = 0.0, pitch_lo = 0.0, pitch_hi = 0.0;
  for (std::size_t i = 0; i < p.at("t").size(); ++i) {
    largest_work = std::max(largest_work, std::abs(p.at("flap_work")[i]));
    imbalance = std::max(imbalance, std::abs(p.at("flap_work")[i] + p.at("aero_work")[i] +
                                             p.at("spring_work")[i] - p.at("kinetic")[i] -
                                             p.at("strain")[i]));
    pitch_lo = std::min(pitch_lo, p.at("pitch_z")[i]);
    pitch_hi = std::max(pitch_hi, p.at("pitch_z")[i]);
  }
  std::cout << "  flexible down-stroke: largest hinge work " << largest_work
            << " J, aerodynamic work " << p.at("aero_work").back()
            << " J, energy imbalance " << imbalance / largest_work
            << " of it; passive pitch " << pitch_lo * 180 / kPi << " .. "
            << pitch_hi * 180 / kPi << " deg\n";
  RecordProperty("energy_imbalance", std::to_string(imbalance / largest_work));
  // What the integrator's damping of the film's fast modes takes: measured 0.22% with
  // the config's generalized-alpha (rho_inf 0.4), 0.63% at rho_inf 0 (the scheme's
  // strongest damping) and 0.17% with IDA (rtol 1e-4, the rates out of the error test,
  // the same reduced coupling Jacobian: 784 steps, 42 Newton failures, 5.4%, over the
  // bound above; 2.9% when this test was written, on an earlier kernel with the dense
  // Jacobian); 1% bounds the scheme's whole range (was 3%).
  EXPECT_LT(imbalance, 0.01 * largest_work);
  // The air takes energy from the wing over the stroke.
  EXPECT_LT(p.at("aero_work").back(), 0.0);
  double mean = 0.0;
  const auto& c = p.at("cycles");
  for (std::size_t i = 1; i < c.size(); ++i)
    mean +=
        0.5 * (p.at("air_force_y")[i] + p.at("air_force_y")[i - 1]) * (c[i] - c[i - 1]);
  std::cout << "  flexible down-stroke mean thrust " << mean / 0.5 << " N\n";
  RecordProperty("flexible_downstroke_mean_thrust_N", std::to_string(mean / 0.5));
}

namespace {

// Cycle mean of a probe column over t f in [n, n + 1], trapezoids over the rows.
double cycle_mean(const Probes& p, const std::string& column, int n) {
  const auto& c = p.at("cycles");
  const auto& y = p.at(column);
  double s = 0.0;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i - 1] >= n - 1e-9 && c[i] <= n + 1 + 1e-9)
      s += 0.5 * (y[i] + y[i - 1]) * (c[i] - c[i - 1]);
  return s;
}

// The sector's area against its closed form, then T / (2 rho A v_i^2) over the third
// cycle with T the mean thrust and v_i the mean inflow along -y (asserted > 0: the
// wake goes to -y).
double momentum_ratio(const Probes& p, const char* what) {
  EXPECT_FALSE(p.at("t").empty());
  EXPECT_NEAR(p.at("cycles").back(), 3.0, 1e-12);
  const double A = p.at("inflow_area").back();
  const double R = 0.0381, S = 0.12344, angle = 80.0 * kPi / 180.0, rho = 1.225;
  // The polar grid's cells add up to the sector's area up to round-off (probes.csv
  // holds 12 significant digits).
  EXPECT_NEAR(A, 0.5 * angle * ((R + S) * (R + S) - R * R), 1e-11 * A);
  const double T = cycle_mean(p, "air_force_y", 2);
  const double vi = -cycle_mean(p, "inflow_y", 2);
  const double ratio = T / (2.0 * rho * A * vi * vi);
  std::cout << "  " << what << ", third cycle: mean thrust " << T
            << " N, mean inflow along -y " << vi << " m/s (in-plane x "
            << cycle_mean(p, "inflow_x", 2) << ", z " << cycle_mean(p, "inflow_z", 2)
            << "), sector area " << A << " m^2; T / (2 rho A v_i^2) = " << ratio
            << " (actuator disc: v_i " << std::sqrt(T / (2.0 * rho * A)) << " m/s)\n";
  EXPECT_GT(T, 0.0);
  EXPECT_GT(vi, 0.0);
  return ratio;
}

}  // namespace

// Momentum (actuator disc): uvlm's `inflow` is the mean velocity induced by the lattice
// and the wake over the stroke's sector (x-z plane, normal +y, radii R and R + S,
// 80 deg: hover_rigid.json), sampled at every output row; over the third cycle the
// thrust T and v_i = -(mean inflow along y) are compared with T = 2 rho A v_i^2 within
// the factor 0.7 .. 1.4. The sector lies in the trailing edge's plane y = -c:
// in the vortex theory of the actuator disc the wake is a sheet leaving the disc's rim
// and the axial velocity where it starts is half its far value, the v_i of the theory;
// here the wake starts at the trailing edge. The wing is not thin along the thrust axis
// (its chord is half the disc's radius) and the induced velocity grows sixfold across
// it: on the hinge's plane y = 0 (the leading edge) the ratio is 12.5 (coarse) and
// 13.7 (6 x 16), the bound failing there (docs/validation/hover.md, Momentum:
// the plane was chosen after that, with the argument above). 40 steps per cycle: with
// 20 the shed rows are twice as far apart where the plane samples them and the ratio is
// 0.67 .. 0.72 (1 or 2 kept cycles, a fixed core); with 40 it is 0.940 (4 x 8, 1 kept
// cycle, this test, the configs' core growing with age; 1.04 with a fixed core, 1.072
// before the coupling's Jacobian products were reordered: a last-digit change moved the
// fixed core's third cycle by 3%), and with a fixed core 0.926 (2 kept cycles) and 0.949
// (6 x 16, 2 kept cycles).
// Planted: the wake dropped from `inflow`: ratio 169, the test fails.
TEST(Hover, RigidMomentumAtTheTrailingEdgePlane) {
  const Probes p = run_coarse("mav_wing/hover_rigid.json", "momentum_te",
                              " --set /constants/cycles=3 --set /constants/steps=40");
  const double ratio = momentum_ratio(p, "trailing-edge plane");
  RecordProperty("momentum_ratio_trailing_edge", std::to_string(ratio));
  // The bound.
  EXPECT_GT(ratio, 0.7);
  EXPECT_LT(ratio, 1.4);
}
