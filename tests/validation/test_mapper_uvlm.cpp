// The meshless mappers in place of rigid_attachment on the rigid-wing UVLM configs (the
// lattice's corner grid as aerodynamic points, one carrying node with its triad): a
// mapper of degree >= 1 reproduces the finite rigid motion of the triad exactly, so the
// lattice moves as with rigid_attachment and the lattice loads (C_L, C_T) and the node
// totals (the coupling's force and moment, or its power) are the same at every row.
// The per-support-point loads differ by design (other weights on the node and its
// offsets), their resultant on the node does not. Each case is the config as a user runs
// it, the mapper changed with --set.
//
// Where the node's motion is exact whatever steps IDA takes (held, or a constant
// velocity, which BDF reproduces exactly) the agreement is round-off: 1e-8 asserted.
// Where IDA integrates an oscillation (pitch, plunge), round-off in the loads changes
// IDA's step sequence (538 against 563 steps for pitch_k05), and the rows then differ by
// the integration error of the node's accelerations, which the unsteady term sees. At
// the config's default tolerance that error depends on the step sequence: 6.7e-4 of the
// largest C_T once, then 9.5e-3 with rbf_global after a reordering of the coupling's
// Jacobian products changed one Jacobian entry in its last digit (the same steps until
// then). So the comparison runs at rtol 1e-8 (measured 2.4e-5 with mls_rbf, 2.9e-5 with
// rbf_global; 2.3e-6 at 1e-10): bounded by the integration tolerance, not the mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "uvlm_cases.hpp"

namespace {

using alula::test::uvlm::Case;
using alula::test::uvlm::run_case;

// The coupling's resultant on the node as probes (the configs probe the lattice's
// coefficients only).
const std::string kTotals =
    "--set '/output/probes/-={\"name\":\"F\",\"quantity\":\"output\",\"instance\":"
    "\"coupling\",\"field\":\"force\",\"component\":\"all\"}' "
    "--set '/output/probes/-={\"name\":\"M\",\"quantity\":\"output\",\"instance\":"
    "\"coupling\",\"field\":\"moment\",\"component\":\"all\"}'";

// Every row of every compared column of b against a, relative to the column's largest
// magnitude in a.
double worst_relative(const Case& a, const Case& b,
                      const std::vector<std::string>& cols) {
  double worst = 0.0;
  for (const std::string& col : cols) {
    const auto &x = a.p.at(col), &y = b.p.at(col);
    EXPECT_EQ(x.size(), y.size()) << col;
    double scale = 0.0;
    for (double v : x) scale = std::max(scale, std::abs(v));
    if (scale == 0.0) continue;  // (a steady wing's side force and rolling moment)
    for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
      worst = std::max(worst, std::abs(x[i] - y[i]) / scale);
  }
  return worst;
}

const std::vector<std::string> kLoads = {"CL",  "CT",  "F_x", "F_y",
                                         "F_z", "M_x", "M_y", "M_z"};

void expect_same_as_rigid_attachment(const std::string& config, const std::string& extra,
                                     const std::vector<std::string>& cols, double limit) {
  const Case ref = run_case(config, extra);
  ASSERT_FALSE(ref.p.empty());
  ASSERT_GT(ref.p.at("CL").size(), 5u);
  for (const char* mapper : {"mls_rbf", "rbf_global"}) {
    SCOPED_TRACE(mapper);
    const Case c = run_case(config, extra + " --set /mappers/0/type=" + mapper);
    ASSERT_FALSE(c.p.empty());
    const double worst = worst_relative(ref, c, cols);
    std::printf("%-18s with %-10s: within %.1e of rigid_attachment (%zu rows)\n",
                config.c_str(), mapper, worst, ref.p.at("CL").size());
    EXPECT_LT(worst, limit);
  }
}

}  // namespace

// Round-off of the mapping (1e-12 of the lattice, the conformance limits) through the
// lattice solve and the loads: well inside the 1e-8.
TEST(MapperUvlm, HeldWingSteadyAndSuddenStartAsWithRigidAttachment) {
  expect_same_as_rigid_attachment("steady_ar8", kTotals, kLoads, 1e-8);
  expect_same_as_rigid_attachment("sudden_start_ar100",
                                  kTotals + " --set /constants/chords=3", kLoads, 1e-8);
}

// Flying through still air at constant velocity (free wake): loads and the coupling's
// power (the node total the config probes) as with rigid_attachment.
TEST(MapperUvlm, FlyingWingAsWithRigidAttachment) {
  expect_same_as_rigid_attachment("galilean_flying", "", {"CL", "CT", "coupling_power"},
                                  1e-8);
}

// Pitching about the quarter chord (the finite rotation carried by the triad): the
// integration tolerance bounds the difference (header comment); at rtol 1e-8, 2e-4 is
// about seven times the 2.9e-5 measured. (With `nearest`, degree 0, the 70 lattice
// points collapse onto the 4 support points and the run ends at t = 0 with non-finite
// loads, named.)
TEST(MapperUvlm, PitchingWingAsWithRigidAttachmentToTheIntegrationTolerance) {
  expect_same_as_rigid_attachment("pitch_k05", kTotals + " --set /analysis/rtol=1e-8",
                                  kLoads, 2e-4);
}
