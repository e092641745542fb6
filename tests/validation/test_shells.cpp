// Shell benchmarks through `alula run`: Sze, Liu & Lo (2004) tests 3.1 and 3.2 against
// ../shared/reference/sze2004 (copied to tests/data/sze2004), on the 16x1 and 8x1
// meshes, Newton's quadratic convergence shown from the iteration log; the 3.1 strip
// imported from Gmsh against the structured mesh; shear locking of a thin strip; the
// transverse shear of a thick one; the linear obstacle course.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

struct RunOutput {
  nlohmann::json summary;
  std::map<std::string, std::vector<double>> probes;
  RunResult result;
  double wall = 0.0;
};

RunOutput run(const std::string& config, const std::string& name,
              const std::string& extra = "") {
  const fs::path out = scratch_dir("shells") / name;
  RunOutput r;
  r.result = run_alula("run " + config + " -o " + out.string() + " " + extra);
  r.summary = read_summary(out);
  r.probes = read_probes(out);
  return r;
}

// Whitespace-separated rows of a reference file, '#' lines skipped.
std::vector<std::vector<double>> read_table(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream s(line);
    std::vector<double> row;
    for (double v; s >> v;) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

std::string reference(const std::string& file) {
  return std::string(ALULA_SOURCE_DIR) + "/tests/data/sze2004/" + file;
}

// Value of column `y` at lambda = l, by linear interpolation between output rows (the
// configs output at every load step; the tabulated levels are steps, so this is exact
// unless a cut-back moved a step).
double at_lambda(const RunOutput& r, const std::string& y, double l) {
  const auto& L = r.probes.at("lambda");
  const auto& Y = r.probes.at(y);
  for (std::size_t i = 1; i < L.size(); ++i)
    if (L[i] >= l - 1e-12) {
      const double s = (l - L[i - 1]) / (L[i] - L[i - 1]);
      return Y[i - 1] + s * (Y[i] - Y[i - 1]);
    }
  return Y.back();
}

struct Deviation {
  double worst = 0.0, at = 0.0, largest = 0.0;
};

// Worst deviation of (-u, w) at the tip from the reference columns (cu, cw), relative to
// the largest reference displacement of the test.
Deviation compare(const RunOutput& r, const std::vector<std::vector<double>>& ref, int cu,
                  int cw) {
  Deviation d;
  for (const auto& row : ref)
    d.largest = std::max({d.largest, std::abs(row[static_cast<std::size_t>(cu)]),
                          std::abs(row[static_cast<std::size_t>(cw)])});
  for (const auto& row : ref) {
    const double l = row[0];
    const double du = -at_lambda(r, "tip_x", l) - row[static_cast<std::size_t>(cu)];
    const double dw = at_lambda(r, "tip_z", l) - row[static_cast<std::size_t>(cw)];
    const double e = std::max(std::abs(du), std::abs(dw)) / d.largest;
    if (e > d.worst) {
      d.worst = e;
      d.at = l;
    }
  }
  return d;
}

// Residual norms of the Newton iterations of the step that ends at lambda = l.
std::vector<double> residual_history(const std::string& log, double l) {
  std::vector<double> r;
  const std::regex re(
      R"(static lambda = ([0-9.e+-]+) iteration (\d+): \|F\|_inf = ([0-9.e+-]+))");
  std::istringstream s(log);
  for (std::string line; std::getline(s, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, re)) continue;
    if (std::abs(std::stod(m[1]) - l) > 1e-9) continue;
    if (std::stoi(m[2]) == 1) r.clear();  // the last attempt (after any cut-back)
    r.push_back(std::stod(m[3]));
  }
  return r;
}

void record(const RunOutput& r, const Deviation& d) {
  const auto& st = r.summary["statistics"];
  ::testing::Test::RecordProperty("worst_deviation_of_max", std::to_string(d.worst));
  ::testing::Test::RecordProperty("worst_at_lambda", std::to_string(d.at));
  ::testing::Test::RecordProperty("load_steps", st["load_steps"].dump());
  ::testing::Test::RecordProperty("newton_iterations", st["newton_iterations"].dump());
  ::testing::Test::RecordProperty("wall_time_s", r.summary["wall_time_s"].dump());
  std::cout << "  worst deviation " << d.worst * 100 << " % of " << d.largest
            << " at lambda " << d.at << "; steps " << st["load_steps"] << ", Newton "
            << st["newton_iterations"] << ", wall " << r.summary["wall_time_s"] << " s\n";
}

class Sze31 : public ::testing::TestWithParam<std::string> {};

// Issue limit: below 1% of the largest displacement at every tabulated level. The
// reference is Sze's own 16x1 S4R solution, digitised to 3 decimals (0.001 of 6.7 is
// 0.015%), so the limit measures the element, not the table.
TEST_P(Sze31, EndShearMatchesTheReference) {
  const std::string mesh = GetParam();
  RunOutput r = run(config_path("sze2004/sze31_" + mesh + ".json"), "sze31_" + mesh);
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  ASSERT_EQ(r.summary["status"], "ok");
  const Deviation d = compare(r, read_table(reference("sze31_ref.dat")), 1, 2);
  record(r, d);
  EXPECT_LT(d.worst, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Meshes, Sze31, ::testing::Values("16x1", "8x1", "beam8"));

// Issue: "A Gmsh import of the 3.1 strip gives the structured-mesh result to 1e-10".
// strip_16x1_v41.msh and _v22.msh are the 16x1 rectangle with Gmsh's numbering, so the
// model differs only in the order of its nodes (and so of the unknowns): the tip path
// must agree to round-off at every load step, in both formats.
TEST(GmshImport, Sze31StripGivesTheStructuredResult) {
  RunOutput structured = run(config_path("sze2004/sze31_16x1.json"), "sze31_structured");
  ASSERT_EQ(structured.result.exit_code, 0) << structured.result.err;
  const auto& ref = structured.probes;
  for (const std::string file : {"strip_16x1_v41.msh", "strip_16x1_v22.msh"}) {
    SCOPED_TRACE(file);
    RunOutput r = run(config_path("sze2004/sze31_16x1_gmsh.json"), "sze31_" + file,
                      "--set /meshes/strip/file=" + file);
    ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
    ASSERT_EQ(r.summary["status"], "ok");
    ASSERT_EQ(r.probes.at("lambda"), ref.at("lambda"));
    double worst = 0.0;
    for (std::size_t i = 0; i < ref.at("lambda").size(); ++i) {
      // Relative to the row's largest component: tip_y stays at round-off level.
      double scale = 0.0;
      for (const char* c : {"tip_x", "tip_y", "tip_z"})
        scale = std::max(scale, std::abs(ref.at(c)[i]));
      for (const char* c : {"tip_x", "tip_y", "tip_z"}) {
        const double d = std::abs(r.probes.at(c)[i] - ref.at(c)[i]);
        EXPECT_LE(d, 1e-10 * scale) << c << " at lambda " << ref.at("lambda")[i];
        if (scale > 0.0) worst = std::max(worst, d / scale);
      }
    }
    std::cout << "  " << file << ": worst relative deviation " << worst << " over "
              << ref.at("lambda").size() << " rows\n";
    RecordProperty("worst_relative_deviation_" + file.substr(11, 3),
                   std::to_string(worst));
  }
}

class Sze32 : public ::testing::TestWithParam<std::string> {};

// Against the exact solution (columns 2 and 4) at every tabulated level, to the full
// moment: the strip closes into a circle and the tip returns to the root.
TEST_P(Sze32, EndMomentRollsTheStripIntoACircle) {
  const std::string mesh = GetParam();
  RunOutput r = run(config_path("sze2004/sze32_" + mesh + ".json"), "sze32_" + mesh);
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  ASSERT_EQ(r.summary["status"], "ok");
  const auto ref = read_table(reference("sze32_ref.dat"));
  const Deviation d = compare(r, ref, 2, 4);
  record(r, d);
  EXPECT_LT(d.worst, 0.01);
  // Full load reached: the tip is back at the root (x = 0, z = 0 up to the mesh error).
  ASSERT_DOUBLE_EQ(r.probes["lambda"].back(), 1.0);
  EXPECT_LT(std::hypot(r.probes["tip_x"].back() + 12.0, r.probes["tip_z"].back()),
            0.01 * 12.0);
  // Quadratic convergence in the last step: the order estimate
  // p = log(r_{k+1}/r_k) / log(r_k/r_{k-1}) over consecutive residuals above the
  // round-off floor (1e-13 of the first: forces ~ E h eps lose their digits there)
  // reaches 2 for Newton with an exact Jacobian once in its quadratic basin (the first
  // iterations of a step are not); 1.8 allows for the pre-asymptotic constant.
  const auto h = residual_history(r.result.err, 1.0);
  std::cout << "  Newton residuals of the step to lambda = 1:";
  for (double v : h) std::cout << " " << v;
  std::cout << "\n";
  std::vector<double> above;
  for (double v : h)
    if (v > 1e-13 * h.front()) above.push_back(v);
  ASSERT_GE(above.size(), 3u);
  double p = 0.0;
  for (std::size_t k = 1; k + 1 < above.size(); ++k)
    p = std::max(p,
                 std::log(above[k + 1] / above[k]) / std::log(above[k] / above[k - 1]));
  RecordProperty("newton_order_last_step", std::to_string(p));
  std::cout << "  convergence order " << p << "\n";
  EXPECT_GE(p, 1.8) << "convergence order of the last Newton iterations";
}

INSTANTIATE_TEST_SUITE_P(Meshes, Sze32, ::testing::Values("16x1", "8x1", "beam8"));

// Shear locking: a thin strip (h/L = 1e-3) on 8x1 elements under a small end load
// against Euler-Bernoulli, w = P L^3 / (3 E I) (shear deflection P L / (alpha G A) is
// 6e-7 of it). Limit 1% (issue). The displacement formulation (no ANS) locks: its
// deflection is a small fraction of the beam's, which shows what ANS removes.
TEST(ShellLocking, ThinCantileverMatchesBeamTheory) {
  const double L = 10, b = 1, h = 0.01, E = 1.2e6, P = 1e-6;
  const double w_beam = P * L * L * L / (3.0 * E * b * h * h * h / 12.0);
  RunOutput r = run(config_path("shells/thin_cantilever_8x1.json"), "thin");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  const double w = r.probes["tip_w"].back();
  RecordProperty("w_over_beam", std::to_string(w / w_beam));
  std::cout << "  eas_ans: w / w_beam = " << w / w_beam << "\n";
  EXPECT_NEAR(w / w_beam, 1.0, 0.01);
  RunOutput locked = run(config_path("shells/thin_cantilever_8x1.json"), "thin_locked",
                         "--set /contributions/0/formulation=displacement");
  ASSERT_EQ(locked.result.exit_code, 0) << locked.result.err;
  const double wl = locked.probes["tip_w"].back();
  std::cout << "  displacement (no ANS): w / w_beam = " << wl / w_beam << "\n";
  RecordProperty("locked_w_over_beam", std::to_string(wl / w_beam));
  EXPECT_LT(wl / w_beam, 0.5);
}

// Transverse shear: a short strip (L/h = 2) under an end shear force, linear, against
// Timoshenko, w = P L^3 / (3 E I) + P L / (alpha G b h) with shell4's alpha = 5/6. With
// nu = 0 the Reissner-Mindlin strip is that beam exactly (no anticlastic bending, so E I
// = E b h^3 / 12 and G = E / 2); the shear part is 13% of w, so alpha = 1 would lower w
// by 2.2% and 2/3 raise it by 3.3%. Mesh error (measured on nx x 1: -1.36% at 4, -0.34%
// at 8, -0.085% at 16, -0.021% at 32; it is -1/(4 nx^2) of the bending part, the
// bilinear element's constant curvature under a linear moment, the shear part exact):
// 0.5% on 16x1 is six times the mesh error and a quarter of what a wrong factor moves.
TEST(ShellShear, ThickCantileverMatchesTimoshenko) {
  const double L = 1, b = 0.5, h = 0.5, E = 1.2e6, P = 1, alpha = 5.0 / 6.0;
  const double G = E / 2, I = b * h * h * h / 12;
  const double bending = P * L * L * L / (3 * E * I), shear = P * L / (alpha * G * b * h);
  RunOutput r = run(config_path("shells/thick_cantilever_16x1.json"), "thick");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  ASSERT_EQ(r.summary["status"], "ok");
  const double w = r.probes.at("tip_w").back();
  std::cout << "  tip deflection " << w << ", Timoshenko " << bending + shear
            << " (shear part " << 100 * shear / (bending + shear)
            << " %): " << 100 * (w / (bending + shear) - 1) << " %\n";
  RecordProperty("w_over_timoshenko", std::to_string(w / (bending + shear)));
  EXPECT_NEAR(w / (bending + shear), 1.0, 0.005)
      << "against Timoshenko with alpha = 5/6; Euler-Bernoulli alone would be "
      << bending / (bending + shear);
}

// The linear obstacle course (MacNeal & Harder 1985, classic converged values), linear
// analyses. Limit 2% (issue); the meshes are in the configs: Scordelis-Lo 16x16 on the
// quarter, pinched cylinder 32x32 and hemisphere 32x32 on the eighth / quarter. Those
// last two are the hard cases for bilinear elements (the hemisphere's inextensional
// bending on warped facets with the seed's full drilling penalty: 16x16 gives 0.0835, 11%
// stiff; README.md of shell4 has the drilling-penalty study).
struct Obstacle {
  const char* config;
  const char* probe;
  double reference;
};

// gtest prints a parameter with this (instead of its bytes).
[[maybe_unused]] void PrintTo(const Obstacle& o, std::ostream* os) {
  *os << o.config;
}

class ObstacleCourse : public ::testing::TestWithParam<Obstacle> {};

TEST_P(ObstacleCourse, MatchesTheClassicValueWithin2Percent) {
  const Obstacle& o = GetParam();
  RunOutput r = run(config_path(std::string("shells/") + o.config + ".json"), o.config);
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  ASSERT_EQ(r.summary["status"], "ok");
  const double v = std::abs(r.probes.at(o.probe).back());
  std::cout << "  " << o.config << ": " << v << " against " << o.reference << " ("
            << 100.0 * (v / o.reference - 1.0) << " %), wall " << r.summary["wall_time_s"]
            << " s, " << r.summary["statistics"]["unknowns"] << " unknowns\n";
  RecordProperty("relative_deviation", std::to_string(v / o.reference - 1.0));
  EXPECT_NEAR(v / o.reference, 1.0, 0.02);
}

INSTANTIATE_TEST_SUITE_P(
    Shells, ObstacleCourse,
    ::testing::Values(Obstacle{"scordelis_lo_roof", "free_edge_mid_z", 0.3024},
                      Obstacle{"pinched_cylinder", "load_point_y", 1.8248e-5},
                      Obstacle{"pinched_hemisphere", "load_x_x", 0.094}),
    [](const auto& info) { return std::string(info.param.config); });

}  // namespace
