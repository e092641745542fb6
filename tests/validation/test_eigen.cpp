// Eigenanalysis through `alula run`: the seed's cantilever (section 2.4.1), the Sze 3.1
// strip with density 3.13142e-4 and the seed's lumped inertia on 8x1 shells, whose first
// bending frequency is 10 Hz by Euler-Bernoulli beam theory; the seed reports 10.0355 Hz
// with its 8x1 mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

TEST(Eigen, CantileverFirstBendingFrequency) {
  const fs::path out = scratch_dir("eigen") / "cantilever";
  const RunResult r = run_alula("run " + config_path("eigen/cantilever_8x1.json") +
                                " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_summary(out);
  ASSERT_EQ(s["status"], "ok");
  const auto& f = s["eigen"]["frequencies_hz"];
  ASSERT_GE(f.size(), 3u);
  const double f1 = f[0].get<double>();
  std::cout << "  first frequency " << f1 << " Hz (seed 10.0355, beam theory 10)\n";
  RecordProperty("first_frequency_hz", std::to_string(f1));
  // Issue limit 0.5% of the beam value. The 8x1 lumped model is stiffer than the beam by
  // its discretisation (the seed's own 8x1 result is +0.355%).
  EXPECT_NEAR(f1 / 10.0, 1.0, 0.005);
  // Frequencies ascend, and eigen.csv holds the same values.
  for (std::size_t k = 1; k < f.size(); ++k)
    EXPECT_GT(f[k].get<double>(), f[k - 1].get<double>());
  std::ifstream csv(out / "eigen.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header, "mode,frequency_hz,omega2");
  EXPECT_NEAR(std::stod(row.substr(row.find(',') + 1)), f1, 1e-9 * f1);
  // Mode shapes: one probe row per mode. Mode 1 bends out of plane (the tip moves along
  // z); mode 3 is the first in-plane bending, at (b / h) = 10 times the out-of-plane
  // frequency by beam theory (I scales with the square of the bending depth), 100 Hz,
  // within the same 0.5%.
  const auto p = read_probes(out);
  ASSERT_EQ(p.at("mode").size(), f.size());
  EXPECT_GT(std::abs(p.at("tip_z")[0]), 100.0 * std::abs(p.at("tip_y")[0]));
  EXPECT_GT(std::abs(p.at("tip_y")[2]), 10.0 * std::abs(p.at("tip_z")[2]));
  EXPECT_NEAR(f[2].get<double>() / 100.0, 1.0, 0.005);
}
