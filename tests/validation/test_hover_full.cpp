// The MAV wing in hover at the configs' resolution (label full: tens of CPU minutes;
// docs/validation/hover.md has the figures these tests assert).
//
// - The flexible wing (configs/mav_wing/hover_uvlm.json as it is: the 6 x 16 lattice,
//   40 aerodynamic steps per cycle, two kept cycles, strong coupling) over ten cycles,
//   output every 1/200 cycle. Its cycle is not periodic: over 19 cycles the cycle means
//   stay in an irregular band (standard deviation 1.7% from the third cycle, changes of
//   0.05 to 5.2% from cycle to cycle; docs/validation/hover.md, "over many cycles"), so
//   its converged state is the average over the cycles after the start (the third on):
//   the test asserts that average settled (cycles 3..10 against 3..8 within 1%) and the
//   seed's thrust shape on the phase average of cycles 3..10, with the interface power
//   and the whole wing's energy balance. Measured: 0.2757 N over cycles 3..10, +0.21%
//   from 3..8; second harmonic 0.199 N, maxima at t f = 0.205; energy 2.47%; 7 halved
//   steps of 11,811.
// - The rigid wing's cycle-mean thrust against the discretisation: halving the
//   aerodynamic step, refining the lattice once, doubling the kept wake (cycles; the
//   core radius a fixed length growing with the vortex's age by the configs' nu_wake),
//   each within 3% (the bound) on the third cycle. Measured -2.0%, -2.15% and
//   -0.36% (docs/validation/hover.md); with a fixed core +1.9%, +14.8% and +3.8%.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "hover_cycles.hpp"
#include "run_alula.hpp"

using namespace alula::test;

namespace {

constexpr double kF = 10.0;  // the configs' frequency

HoverProbes run(const std::string& config, const std::string& name,
                const std::string& extra, nlohmann::json* summary = nullptr) {
  const auto out = scratch_dir("hover_full") / name;
  const RunResult r = run_alula("run " + config_path(config) + " -o " + out.string() +
                                " --threads 1" + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto s = read_summary(out);
  EXPECT_EQ(s["status"], "ok") << s.dump();
  if (summary != nullptr) *summary = s;
  return read_probes(out);
}

}  // namespace

TEST(HoverFull, FlexibleAveragedCycleHasTheSeedsThrustShape) {
  nlohmann::json summary;
  const HoverProbes p = run("mav_wing/hover_uvlm.json", "flexible",
                            " --set /constants/cycles=10 --set /output/vtu=false"
                            " --set \"/output/interval=1/(200*f)\"",
                            &summary);
  const auto& st = summary["statistics"];
  const int cycles = static_cast<int>(std::lround(p.at("cycles").back()));
  ASSERT_GE(cycles, 10);
  std::cout << "  " << st["steps"] << " steps, " << st["convergence_failures"]
            << " convergence failures\n";
  // The bound on recoverable (Newton) failures: halved steps here.
  EXPECT_LT(st["convergence_failures"].get<double>(), 0.05 * st["steps"].get<double>());
  std::vector<double> mean;
  for (int k = 1; k <= cycles; ++k) mean.push_back(cycle_mean(p, "y", kF, k));
  for (int k = 1; k <= cycles; ++k)
    std::cout << "  cycle " << k << ": mean thrust " << mean[k - 1] << " N, lift "
              << cycle_mean(p, "z", kF, k) << " N\n";
  // The converged state: the average from the third cycle (the first two carry the
  // start from rest: -8% from the first to the second) has settled. With the cycles'
  // spread (1.7%), the mean of cycles 9 and 10 against that of 3..8 moves the average
  // by a quarter of their difference: 0.35% as one standard deviation, so 1% is three.
  auto average = [&](int from, int to) {
    double sum = 0.0;
    for (int k = from; k <= to; ++k) sum += mean[k - 1];
    return sum / (to - from + 1);
  };
  const double settled = average(3, cycles), earlier = average(3, cycles - 2);
  std::cout << "  mean thrust over cycles 3.." << cycles << ": " << settled << " N (3.."
            << cycles - 2 << ": " << earlier << " N)\n";
  EXPECT_LT(std::abs(settled - earlier), 0.01 * earlier);
  EXPECT_GT(settled, 0.0);
  // The seed's shape on the phase average of cycles 3..10. The raw thrust carries the
  // film's oscillations (+-0.5 N at 26 to 38 Hz after each reversal), so the shape is
  // read from the harmonics: the second (twice per cycle, one per half-stroke) is the
  // largest of the first four, with its maxima near beta = 0 (t f = 1/4, 3/4) and so
  // its minima near the stroke ends (t f = 0, 1/2): within 1/10 cycle (|beta| < 24 deg
  // at the maxima).
  Harmonic h[5];
  for (int n = 1; n <= 4; ++n) {
    h[n] = harmonic(p, "air_force_y", kF, 3, n, cycles);
    std::cout << "  thrust harmonic " << n << ": " << h[n].amplitude
              << " N, maximum at t f = " << h[n].peak_tf << "\n";
  }
  for (int n : {1, 3, 4}) EXPECT_GT(h[2].amplitude, h[n].amplitude) << n;
  EXPECT_NEAR(h[2].peak_tf, 0.25, 0.1);
  // Lift: reported (the seed's larger positive peak on the down-stroke). A model
  // symmetric about the stroke plane has odd lift harmonics only on a periodic cycle.
  for (int n = 1; n <= 2; ++n) {
    const Harmonic l = harmonic(p, "air_force_z", kF, 3, n, cycles);
    std::cout << "  lift harmonic " << n << ": " << l.amplitude
              << " N at t f = " << l.peak_tf << "\n";
    RecordProperty("lift_harmonic_" + std::to_string(n), std::to_string(l.amplitude));
  }
  RecordProperty("mean_thrust_N", std::to_string(settled));
  // The interface's virtual work (as in test_hover.cpp) and the whole wing's energy
  // balance over the run: hinge + aerodynamic + pitch-spring work = kinetic + strain
  // energy, within 3% of the largest hinge work (the integrator's damping of the film's
  // fast modes: 0.71% over the first cycle with the config's generalized-alpha, 2.0%
  // with IDA's BDF2).
  double largest_power = 0.0, power_mismatch = 0.0, largest_work = 0.0, imbalance = 0.0;
  for (std::size_t i = 0; i < p.at("t").size(); ++i) {
    largest_power = std::max(largest_power, std::abs(p.at("air_power")[i]));
    power_mismatch =
        std::max(power_mismatch, std::abs(p.at("aero_power")[i] - p.at("air_power")[i]));
    largest_work = std::max(largest_work, std::abs(p.at("flap_work")[i]));
    imbalance = std::max(imbalance, std::abs(p.at("flap_work")[i] + p.at("aero_work")[i] +
                                             p.at("spring_work")[i] - p.at("kinetic")[i] -
                                             p.at("strain")[i]));
  }
  std::cout << "  interface power mismatch " << power_mismatch << " W of "
            << largest_power << "; energy imbalance " << imbalance / largest_work
            << " of the largest hinge work " << largest_work << " J\n";
  EXPECT_LT(power_mismatch, 1e-9 * largest_power);
  EXPECT_LT(imbalance, 0.03 * largest_work);
}

TEST(HoverFull, RigidCycleMeanThrustConvergesAtTheConfigsResolution) {
  const auto third = [&](const std::string& name, const std::string& extra) {
    return cycle_mean(run("mav_wing/hover_rigid.json", name, extra), "y", kF, 3);
  };
  const double base = third("base", "");
  const double half_dt = third("half_dt", " --set /constants/steps=80");
  const double wake = third("wake4", " --set /constants/wake_cycles=4");
  const double fine = third("fine",
                            " --set /aerodynamics/0/surfaces/0/nc=12"
                            " --set /aerodynamics/0/surfaces/0/ns=32");
  std::cout << "  third-cycle mean thrust: " << base << " N; half dt " << half_dt
            << ", kept wake doubled " << wake << ", lattice refined " << fine << "\n";
  for (const auto& [what, v] : {std::pair{"half dt", half_dt}, std::pair{"wake", wake},
                                std::pair{"lattice", fine}}) {
    std::cout << "  " << what << ": " << 100 * (v - base) / base << "%\n";
    EXPECT_LT(std::abs(v - base), 0.03 * base) << what;
  }
}
