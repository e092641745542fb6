// The flapping plate of seed 2.4.2 (Chimakurthi et al. 2009, Case 4), run through
// `alula run` on configs/flap_plate, and the measures its tests assert on.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "run_alula.hpp"
#include "table_interpolation.hpp"

namespace alula::test::flap_plate {

struct PlateRun {
  std::map<std::string, std::vector<double>> probes;
  nlohmann::json summary;
};

// Runs configs/flap_plate/<config>.json; fails the test unless it ran to t_end.
inline PlateRun run(const std::string& config, const std::string& extra = "") {
  const auto out = scratch_dir("flap_plate") / config;
  const RunResult r =
      run_alula("run " + config_path("flap_plate/" + config + ".json") + " -o " +
                out.string() + " --set /output/vtu=false " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  PlateRun run{read_probes(out), read_summary(out)};
  EXPECT_EQ(run.summary["status"], "ok") << run.summary.dump(2);
  const auto& st = run.summary["statistics"];
  std::cout << "  " << config << ": " << st["steps"] << " steps, "
            << st["newton_iterations"] << " Newton iterations, "
            << st["jacobian_evaluations"] << " Jacobian evaluations, "
            << st["error_test_failures"] << " error-test failures, "
            << run.summary["wall_time_s"] << " s\n";
  return run;
}

struct ReferenceError {
  double rms = 0.0, largest = 0.0;
  std::size_t points = 0;
};

// The tip's z/L against the digitised 5 Hz reference, at the reference's t*f.
inline ReferenceError against_reference(const PlateRun& r) {
  std::ifstream in(std::string(ALULA_SOURCE_DIR) +
                   "/tests/data/chimakurthi2009/case4_5hz_tip.dat");
  ReferenceError e;
  double sum = 0.0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double tf = 0.0, z = 0.0;
    ls >> tf >> z;
    const double d =
        interpolate(r.probes.at("cycles"), r.probes.at("tip_z_over_span"), tf) - z;
    sum += d * d;
    e.largest = std::max(e.largest, std::abs(d));
    ++e.points;
  }
  e.rms = e.points > 0 ? std::sqrt(sum / static_cast<double>(e.points)) : 0.0;
  return e;
}

// Largest |clamp work - (kinetic + strain energy change)| over the run, relative to the
// largest clamp work.
inline double energy_balance_error(const PlateRun& r) {
  const auto& W = r.probes.at("clamp_work");
  const auto& K = r.probes.at("kinetic");
  const auto& U = r.probes.at("strain");
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < W.size(); ++i) {
    worst = std::max(worst, std::abs(W[i] - (K[i] - K[0] + U[i] - U[0])));
    scale = std::max(scale, std::abs(W[i]));
  }
  return worst / scale;
}

inline double largest(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

// The 5 Hz checks: four cycles ran, the tip against the reference within the given
// RMS and largest differences, the energy balance within the given fraction (no
// dissipation in the model: what is left is the integrator's numerical damping of the
// excited plate modes, and the trapezoidal rule of the work over the steps).
inline void expect_five_hertz(const PlateRun& r, double rms, double largest_difference,
                              double energy_fraction) {
  EXPECT_NEAR(r.probes.at("cycles").back(), 4.0, 1e-9);
  const ReferenceError e = against_reference(r);
  std::cout << "  tip z/L against Chimakurthi et al.: RMS " << e.rms << ", largest "
            << e.largest << " over " << e.points << " points\n";
  EXPECT_EQ(e.points, 197u);
  EXPECT_LE(e.rms, rms);
  EXPECT_LE(e.largest, largest_difference);
  const double balance = energy_balance_error(r);
  std::cout << "  energy balance: |W - dE| / max W = " << balance << "\n";
  EXPECT_LE(balance, energy_fraction);
}

// The 30 Hz checks: four cycles ran through the roll-up; validation.md: the tip turns
// well past 90 deg (the clamp itself turns at most 2 A = 34 deg).
inline void expect_thirty_hertz(const PlateRun& r) {
  EXPECT_NEAR(r.probes.at("cycles").back(), 4.0, 1e-9);
  const double rotation = largest(r.probes.at("tip_rotation_angle"));
  std::cout << "  largest tip rotation " << rotation * 180.0 / M_PI << " deg\n";
  EXPECT_GT(rotation, M_PI / 2);
}

}  // namespace alula::test::flap_plate
