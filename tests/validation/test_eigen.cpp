// Eigenanalysis through `alula run`: the seed's cantilever (section 2.4.1), the Sze 3.1
// strip with density 3.13142e-4 and the seed's lumped inertia on 8x1 shells, whose first
// bending frequency is 10 Hz by Euler-Bernoulli beam theory; the seed reports 10.0355 Hz
// with its 8x1 mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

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

// The seed's other route to the same frequency (2.4.1): the response of the struck
// cantilever integrated by IDA (configs/eigen/cantilever_8x1_free_vibration.json: a
// smooth tip pulse of 0.05 s, then free vibration). The frequency is the number of
// periods between the first and last downward zero crossings of the tip after the
// pulse, over their time span (10 periods, crossing times interpolated linearly
// between steps of at most 1 ms). Issue limit: 0.1% of the direct value; BDF2's period
// error at the steps IDA takes (~0.6 ms, 170 per period) is about 0.03%.
TEST(Eigen, FreeVibrationFrequencyMatchesTheDirectEigenanalysis) {
  const fs::path direct = scratch_dir("eigen") / "direct";
  const fs::path response = scratch_dir("eigen") / "response";
  ASSERT_EQ(run_alula("run " + config_path("eigen/cantilever_8x1.json") + " -o " +
                      direct.string())
                .exit_code,
            0);
  const RunResult r =
      run_alula("run " + config_path("eigen/cantilever_8x1_free_vibration.json") +
                " -o " + response.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(read_summary(response)["status"], "ok");
  const double f_direct =
      read_summary(direct)["eigen"]["frequencies_hz"][0].get<double>();
  const auto p = read_probes(response);
  const auto& t = p.at("t");
  const auto& z = p.at("tip");
  std::vector<double> crossings;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > 0.1 && z[i - 1] > 0.0 && z[i] <= 0.0)
      crossings.push_back(t[i - 1] + z[i - 1] / (z[i - 1] - z[i]) * (t[i] - t[i - 1]));
  ASSERT_GE(crossings.size(), 10u);
  const double f_response =
      static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
  std::cout << "  from the response " << f_response << " Hz, direct " << f_direct
            << " Hz (seed: 10.0315 and 10.0355)\n";
  RecordProperty("response_frequency_hz", std::to_string(f_response));
  EXPECT_NEAR(f_response / f_direct, 1.0, 1e-3);
  // The amplitude stays in the linear range the comparison assumes (below 1e-3 of L).
  double amplitude = 0.0;
  for (double v : z) amplitude = std::max(amplitude, std::abs(v));
  EXPECT_LT(amplitude, 1e-3 * 10.0);
  EXPECT_GT(amplitude, 1e-5);
}

namespace {

nlohmann::json eigen_of(const std::string& config, const std::string& name,
                        const std::string& extra) {
  const fs::path out = scratch_dir("eigen") / name;
  const RunResult r = run_alula("run " + config_path("eigen/" + config) + " -o " +
                                out.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_summary(out);
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["eigen"]["about"], "static");
  return s["eigen"];
}

}  // namespace

// Modes about a static equilibrium: the simply supported strip under an axial end load
// T has f1^2 = f0^2 (1 + T / P_cr) by beam theory (the mode stays a half sine). The
// ratio to the unloaded frequency cancels the mass and bending discretisation; what is
// left is the geometric stiffness's, which converges as h^2 (measured: -0.25% on 16x1,
// -0.07% on 32x1 under T = P_cr): 0.3% on 32x1.
TEST(Eigen, AxialPrestressShiftsTheBendingFrequencyAsBeamTheory) {
  const std::string cfg = "prestressed_strip_32x1.json";
  const double f0 =
      eigen_of(cfg, "strip0", "--set /constants/ratio=0")["frequencies_hz"][0]
          .get<double>();
  const double ft =
      eigen_of(cfg, "strip_t", "--set /constants/ratio=1")["frequencies_hz"][0]
          .get<double>();
  const double fc =
      eigen_of(cfg, "strip_c", "--set /constants/ratio=-0.5")["frequencies_hz"][0]
          .get<double>();
  std::cout << "  simply supported strip: f0 " << f0 << " Hz, tension P_cr " << ft
            << " Hz, compression P_cr/2 " << fc << " Hz\n";
  // Unloaded: the simply supported beam, (pi / 1.8751)^2 times the 10 Hz cantilever.
  EXPECT_NEAR(f0 / (10.0 * std::pow(std::numbers::pi / 1.8751, 2)), 1.0, 0.005);
  EXPECT_NEAR(ft / f0, std::sqrt(2.0), 0.003 * std::sqrt(2.0));
  EXPECT_NEAR(fc / f0, std::sqrt(0.5), 0.003 * std::sqrt(0.5));
}

// A non-symmetric prestressed problem: Beck's column (cantilever under a compressive
// tangential follower force). The straight state stays an equilibrium; the two lowest
// bending frequencies approach each other and merge into a complex (flutter) pair at
// P_f = 20.05 E I / L^2 (Beck 1952). Bracket: real and distinct at 0.95 P_f, a complex
// pair at 1.05 P_f (the 32x1 mesh and its lumped rotary inertia move P_f by well under
// 5%).
TEST(Eigen, BecksColumnFluttersAtTheClassicalLoad) {
  const std::string cfg = "beck_column_32x1.json";
  const auto below = eigen_of(cfg, "beck_below", "--set /constants/ratio=0.95");
  const auto above = eigen_of(cfg, "beck_above", "--set /constants/ratio=1.05");
  EXPECT_EQ(below["solver"], "general");  // the follower load makes K non-symmetric
  EXPECT_GT(below["stiffness_asymmetry"].get<double>(), 1e-6);
  EXPECT_LT(below["largest_imaginary_part"].get<double>(), 1e-8);
  const double b1 = below["frequencies_hz"][0].get<double>(),
               b2 = below["frequencies_hz"][1].get<double>();
  EXPECT_GT(b2 - b1, 0.1 * b1);  // still two distinct bending modes
  EXPECT_GT(above["largest_imaginary_part"].get<double>(), 1e-2);
  const double a1 = above["frequencies_hz"][0].get<double>(),
               a2 = above["frequencies_hz"][1].get<double>();
  EXPECT_NEAR(a1, a2, 1e-9 * a1);  // the pair shares its real part
  std::cout << "  Beck's column: " << b1 << ", " << b2 << " Hz at 0.95 P_f; pair at "
            << a1 << " Hz at 1.05 P_f\n";
}

namespace {

// Beck's column below flutter: EI w'''' + P w'' + m w_tt = 0, clamped at x = 0, and at
// the free end w'' = 0 and w''' = 0 (the follower force stays tangent, so it has no
// transverse component). With L = 1, p = P L^2 / EI and W^2 = m omega^2 L^4 / EI, a mode
// is w = A cosh a x + B sinh a x + C cos b x + D sin b x, a^2 = (-p + s) / 2,
// b^2 = (p + s) / 2, s = sqrt(p^2 + 4 W^2). The clamp gives A = -C and B = -(b / a) D;
// the frequencies are the zeros of the determinant of the free end's two conditions.
double beck_determinant(double p, double W) {
  const double s = std::sqrt(p * p + 4 * W * W), a = std::sqrt((-p + s) / 2),
               b = std::sqrt((p + s) / 2);
  const double ch = std::cosh(a), sh = std::sinh(a), c = std::cos(b), sn = std::sin(b);
  // Rows w''(1), w'''(1); columns C, D.
  const double m00 = -a * a * ch - b * b * c, m01 = -b * a * sh - b * b * sn;
  const double m10 = -a * a * a * sh + b * b * b * sn,
               m11 = -b * a * a * ch - b * b * b * c;
  return m00 * m11 - m01 * m10;
}

// The lowest `count` roots W, by a scan in steps of 0.01 and bisection to round-off.
std::vector<double> beck_roots(double p, std::size_t count) {
  std::vector<double> roots;
  for (double lo = 0.5; roots.size() < count && lo < 100; lo += 0.01) {
    double a = lo, b = lo + 0.01;
    if ((beck_determinant(p, a) < 0) == (beck_determinant(p, b) < 0)) continue;
    for (int i = 0; i < 100; ++i) {
      const double m = 0.5 * (a + b);
      ((beck_determinant(p, a) < 0) == (beck_determinant(p, m) < 0) ? a : b) = m;
    }
    roots.push_back(0.5 * (a + b));
  }
  return roots;
}

}  // namespace

// configs/eigen/beck_column_32x1.json as it is (P = 0.5 P_f): the two lowest bending
// frequencies against the roots of Beck's frequency equation (above; at p = 0 they are
// 1.8751^2 and 4.6941^2, and they merge at p = 20.05). The strip: L = 10, b = 1,
// h = 0.1, E = 1.2e6, nu = 0, rho = 3.13142e-4 (10 Hz unloaded). Tolerance 0.5%: the
// mesh error, measured against the equation, is +0.026% / +0.95% (f1 / f2) on 16x1,
// +0.006% / +0.19% on 32x1 and +0.002% / -0.001% on 64x1; the follower load moves f1 by
// +47% (from 10 Hz) and f2 by -16% (from 62.7 Hz).
TEST(Eigen, BecksColumnBelowFlutterMatchesTheFrequencyEquation) {
  const auto e = eigen_of("beck_column_32x1.json", "beck_half", "");
  const double L = 10, b = 1, h = 0.1, E = 1.2e6, rho = 3.13142e-4;
  const double EI = E * b * h * h * h / 12, m = rho * b * h;
  const double p = 0.5 * 20.05;
  const auto W = beck_roots(p, 2);
  ASSERT_EQ(W.size(), 2u);
  const double scale = std::sqrt(EI / (m * std::pow(L, 4))) / (2 * std::numbers::pi);
  const auto& f = e["frequencies_hz"];
  ASSERT_GE(f.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const double expected = W[k] * scale, fk = f[k].get<double>();
    std::cout << "  Beck's column at P_f / 2: mode " << k + 1 << " " << fk
              << " Hz, frequency equation " << expected << " ("
              << 100 * (fk / expected - 1) << " %)\n";
    EXPECT_NEAR(fk / expected, 1.0, 0.005) << "bending mode " << k + 1;
  }
  // The follower load's stiffness is non-symmetric; below flutter the modes are real.
  EXPECT_EQ(e["solver"], "general");
  EXPECT_LT(e.value("largest_imaginary_part", 1.0), 1e-8);
  // The unloaded roots, as a check of the equation itself: Euler-Bernoulli.
  const auto W0 = beck_roots(0.0, 2);
  ASSERT_EQ(W0.size(), 2u);
  EXPECT_NEAR(W0[0], 1.875104068711961 * 1.875104068711961, 1e-9);
  EXPECT_NEAR(W0[1], 4.694091132974175 * 4.694091132974175, 1e-9);
}

namespace {

struct Eigen2 {
  nlohmann::json dense, sparse;
  std::map<std::string, std::vector<double>> dense_probes, sparse_probes;
};

// The same config by both solvers (`method` set on the command line).
Eigen2 both_methods(const std::string& config, const std::string& name,
                    const std::string& extra) {
  Eigen2 e;
  for (const char* m : {"dense", "sparse"}) {
    const fs::path out = scratch_dir("eigen") / (name + "_" + m);
    const RunResult r = run_alula("run " + config_path(config) + " -o " + out.string() +
                                  " --set /analysis/method=" + m + " " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json s = read_summary(out);
    EXPECT_EQ(s["status"], "ok") << s.value("reason", "");
    (m[0] == 'd' ? e.dense : e.sparse) = s["eigen"];
    (m[0] == 'd' ? e.dense_probes : e.sparse_probes) = read_probes(out);
  }
  return e;
}

// Both solvers solve the same reduced problem K u = omega^2 M u: the dense one every
// eigenpair to rounding, the sparse one the modes nearest the shift with Ritz residuals
// below 1e-10 of |nu| (sparse_eigen.cpp). Measured: at most 8e-11 relative on these
// cases; 1e-8 is the brief's bound and leaves two decades. The solver choice
// (symmetric / general) must be the same too.
void expect_same_frequencies(const Eigen2& e, const std::string& what) {
  EXPECT_EQ(e.dense["method"], "dense");
  EXPECT_EQ(e.sparse["method"], "sparse");
  EXPECT_EQ(e.dense["solver"], e.sparse["solver"]) << what;
  const auto& fd = e.dense["frequencies_hz"];
  const auto& fs = e.sparse["frequencies_hz"];
  ASSERT_EQ(fd.size(), fs.size()) << what;
  for (std::size_t k = 0; k < fd.size(); ++k)
    EXPECT_NEAR(fs[k].get<double>() / fd[k].get<double>(), 1.0, 1e-8)
        << what << ", mode " << k + 1;
}

// The mode shapes recovered through each solver's condensations: each probe column,
// per mode, the same up to the sign of the mode (both are scaled to a largest node
// displacement of a tenth of the model size). Entries below 1e-3 of the column's
// largest are rounding-level and left out; 1e-6 relative: the eigenvectors' error is
// about the Ritz residual over the gap to the next eigenvalue, ~1e-9 here.
void expect_same_shapes(const Eigen2& e, const std::string& probe) {
  const auto& d = e.dense_probes.at(probe);
  const auto& s = e.sparse_probes.at(probe);
  ASSERT_EQ(d.size(), s.size());
  double largest = 0.0;
  for (double v : d) largest = std::max(largest, std::abs(v));
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (std::abs(d[k]) <= 1e-3 * largest) continue;
    EXPECT_NEAR(std::abs(s[k]) / std::abs(d[k]), 1.0, 1e-6)
        << probe << ", mode " << k + 1;
  }
}

}  // namespace

// The sparse shift-invert solver on the cases of the dense one: the seed's cantilever
// (symmetric), the axially loaded strip in tension and compression (prestressed,
// symmetric tangent) and Beck's column below and above flutter (non-symmetric: the
// Arnoldi path; above flutter a complex pair).
TEST(Eigen, SparseShiftInvertGivesTheDenseFrequencies) {
  const Eigen2 c = both_methods("eigen/cantilever_8x1.json", "m_cantilever", "");
  expect_same_frequencies(c, "cantilever");
  for (const char* comp : {"tip_y", "tip_z"}) expect_same_shapes(c, comp);
  // In two halves joined rigidly: each joint row couples two nodes' unknowns, a block
  // with a null space (the clamps' blocks have none). The same cantilever: its
  // frequencies are the one-piece model's (the halves' lumped bodies at the joined
  // nodes add up to the merged node's), to the solvers' 1e-8.
  const Eigen2 j = both_methods("eigen/cantilever_8x1_jointed.json", "m_jointed", "");
  expect_same_frequencies(j, "jointed cantilever");
  for (std::size_t k = 0; k < c.dense["frequencies_hz"].size(); ++k)
    EXPECT_NEAR(j.sparse["frequencies_hz"][k].get<double>() /
                    c.dense["frequencies_hz"][k].get<double>(),
                1.0, 1e-8)
        << "jointed against one piece, mode " << k + 1;
  for (const char* comp : {"tip_y", "tip_z"}) expect_same_shapes(j, comp);
  const Eigen2 t = both_methods("eigen/prestressed_strip_32x1.json", "m_tension",
                                "--set /constants/ratio=1");
  expect_same_frequencies(t, "strip in tension");
  expect_same_shapes(t, "mid_z");
  const Eigen2 k = both_methods("eigen/prestressed_strip_32x1.json", "m_compression",
                                "--set /constants/ratio=-0.5");
  expect_same_frequencies(k, "strip in compression");
  const Eigen2 b = both_methods("eigen/beck_column_32x1.json", "m_beck", "");
  expect_same_frequencies(b, "Beck's column at P_f / 2");
  EXPECT_EQ(b.sparse["solver"], "general");
  expect_same_shapes(b, "tip_z");
  const Eigen2 f = both_methods("eigen/beck_column_32x1.json", "m_flutter",
                                "--set /constants/ratio=1.05");
  expect_same_frequencies(f, "Beck's column at 1.05 P_f");
  // The complex pair's |Im omega^2| / |omega^2| (0.363): the same eigenvalues.
  EXPECT_NEAR(f.sparse["largest_imaginary_part"].get<double>() /
                  f.dense["largest_imaginary_part"].get<double>(),
              1.0, 1e-8);
}

// The demonstration's path on a coarse mesh (configs/sze2004/sze36_40x40_modes.json on
// 12x12, 2305 unknowns, within the dense solver's reach): the pinched cylinder's modes
// about its equilibrium at 0.15 P_max, below the snap-through, by both solvers. Here the
// tangent is symmetric (dead load), 1152 EAS unknowns are condensed and the symmetry
// planes and diaphragms eliminated. Five load steps instead of the config's 15, for
// time: the same equilibrium (its frequencies agree to 4e-12). Tolerance:
// expect_same_frequencies.
TEST(Eigen, PinchedCylinderModesNearTheSnapThroughSparseMatchesDense) {
  const std::string mesh12 =
      "--set /constants/n=12 --set /contributions/1/node=cyl.12.12 "
      "--set /output/probes/0/node=cyl.12.12 --set /output/probes/1/node=cyl.12.0 "
      "--set /analysis/steps=5";
  const Eigen2 e = both_methods("sze2004/sze36_40x40_modes.json", "m_sze36", mesh12);
  expect_same_frequencies(e, "Sze 3.6 12x12 at 0.15 P_max");
  EXPECT_EQ(e.sparse["about"], "static");
  EXPECT_EQ(e.sparse["frequencies_hz"].size(), 6u);
}

// method auto: the dense solver up to 6000 unknowns (every case above), the sparse one
// above; method dense refuses a model beyond its limit (the 40x40 cylinder, 23333
// unknowns) with a message that names the way out. About the reference, two modes: a
// few seconds.
TEST(Eigen, AutoMethodTakesTheSparseSolverBeyondTheDenseLimit) {
  const std::string cfg = config_path("sze2004/sze36_40x40_modes.json");
  const std::string ref = " --set /analysis/about=reference --set /analysis/modes=2";
  const fs::path a = scratch_dir("eigen") / "auto_40x40";
  ASSERT_EQ(
      run_alula("run " + cfg + " -o " + a.string() + ref + " --set /analysis/method=auto")
          .exit_code,
      0);
  const nlohmann::json sa = read_summary(a);
  EXPECT_EQ(sa["status"], "ok");
  EXPECT_EQ(sa["eigen"]["method"], "sparse");
  EXPECT_EQ(sa["statistics"]["unknowns"], 23333);
  const fs::path d = scratch_dir("eigen") / "dense_40x40";
  run_alula("run " + cfg + " -o " + d.string() + ref + " --set /analysis/method=dense");
  const nlohmann::json sd = read_summary(d);
  EXPECT_EQ(sd["status"], "failed");
  EXPECT_NE(sd.value("reason", "").find("set method sparse or auto"), std::string::npos)
      << sd.value("reason", "");
}
