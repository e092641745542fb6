// The sparse eigen solver at the size it is for: Sze 3.6's pinched cylinder on 40x40
// shells (configs/sze2004/sze36_40x40_modes.json, 23333 unknowns, four times the dense
// solver's limit). Label "full": the static solve to the prestressed state takes
// minutes. The coarse variant, sparse against dense, is in test_eigen.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

nlohmann::json modes_of(const std::string& name, const std::string& extra) {
  const fs::path out = scratch_dir("eigen_full") / name;
  const RunResult r = run_alula("run " + config_path("sze2004/sze36_40x40_modes.json") +
                                " -o " + out.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_summary(out);
  EXPECT_EQ(s["status"], "ok") << s.value("reason", "");
  EXPECT_EQ(s["eigen"]["method"], "sparse");
  EXPECT_GT(s["statistics"]["unknowns"].get<long>(), 6000);  // beyond the dense solver
  nlohmann::json e = s["eigen"];
  e["statistics"] = s["statistics"];
  return e;
}

// The lowest eigenvalue of a symmetric 3x3 matrix, by the trigonometric solution of
// its characteristic cubic (Smith, Comm. ACM 4(4), 1961).
double lowest_eigenvalue(const double (&a)[3][3]) {
  const double q = (a[0][0] + a[1][1] + a[2][2]) / 3;
  const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  double p2 = 0.0;
  for (int i = 0; i < 3; ++i) p2 += (a[i][i] - q) * (a[i][i] - q);
  const double p = std::sqrt((p2 + 2 * p1) / 6);
  double b[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b[i][j] = (a[i][j] - (i == j ? q : 0.0)) / p;
  const double det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                     b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                     b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
  const double phi = std::acos(std::clamp(det / 2, -1.0, 1.0)) / 3;
  return q + 2 * p * std::cos(phi + 2 * std::numbers::pi / 3);
}

// omega^2 of the lowest mode (m axial half-waves, n circumferential waves) of a thin
// cylinder with shear-diaphragm ends, by Donnell-Mushtari theory: u = A cos(l s) cos(n
// theta), v = B sin(l s) sin(n theta), w = C sin(l s) cos(n theta), s = x / R,
// l = m pi R / L, k = h^2 / (12 R^2); Omega^2 = rho (1 - nu^2) R^2 omega^2 / E is the
// lowest eigenvalue of the symmetric 3x3 operator below (Leissa, Vibration of Shells,
// 1973, ch. 2).
double donnell_omega2(int m, int n) {
  const double R = 100, L = 200, h = 1, E = 3e4, nu = 0.3, rho = 1;
  const double l = m * std::numbers::pi * R / L, k = h * h / (12 * R * R);
  const double a[3][3] = {{l * l + (1 - nu) / 2 * n * n, -(1 + nu) / 2 * l * n, -nu * l},
                          {-(1 + nu) / 2 * l * n, (1 - nu) / 2 * l * l + n * n, 1.0 * n},
                          {-nu * l, 1.0 * n, 1 + k * std::pow(l * l + n * n, 2)}};
  const double O2 = lowest_eigenvalue(a);
  return O2 * E / (rho * (1 - nu * nu) * R * R);
}

double omega2(const nlohmann::json& e, std::size_t k) {
  const double f = e["frequencies_hz"][k].get<double>();
  return std::pow(2 * std::numbers::pi * f, 2);
}

}  // namespace

// About the unloaded reference: the one-eighth model with its symmetry planes has the
// modes with m odd and n even; the lowest two are (1, 6) and (1, 4) by Donnell's
// theory, omega^2 = 0.05145 and 0.05882. Donnell's shell theory neglects the
// tangential displacements in the curvature changes and overestimates the frequencies
// of low n by O(1/n^2) (a few percent at n = 4-6); the 12x12 mesh gives -3.0% and
// -1.6% in frequency. Tolerance 5% in frequency.
// The shift: about sigma halfway between the third and fourth omega^2, the modes
// nearest it include those two, found again to 1e-8 (a different factorisation and
// Krylov run: the shift's transformation back, lambda = sigma + 1 / nu).
TEST(EigenFull, PinchedCylinder40x40AboutTheReferenceMatchesShellTheory) {
  const auto e = modes_of("reference", "--set /analysis/about=reference");
  const double f1 = std::sqrt(omega2(e, 0) / donnell_omega2(1, 6));
  const double f2 = std::sqrt(omega2(e, 1) / donnell_omega2(1, 4));
  std::cout << "  40x40 about the reference: f / f_Donnell (1,6) " << f1 << ", (1,4) "
            << f2 << "\n";
  EXPECT_NEAR(f1, 1.0, 0.05);
  EXPECT_NEAR(f2, 1.0, 0.05);
  const double sigma = 0.5 * (omega2(e, 2) + omega2(e, 3));
  const auto s = modes_of("shifted",
                          "--set /analysis/about=reference --set /analysis/modes=2 "
                          "--set /analysis/shift=" +
                              std::to_string(sigma));
  ASSERT_EQ(s["frequencies_hz"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_NEAR(
        s["frequencies_hz"][k].get<double>() / e["frequencies_hz"][k + 2].get<double>(),
        1.0, 1e-8)
        << "mode " << k + 3;
}

// The demonstration: about the equilibrium at 0.15 P_max, below the snap-through near
// 0.16, by load stepping. The compressive membrane state softens the shell: the 12x12
// mesh has its lowest omega^2 fall from 0.048 unloaded to 0.0079 (a factor six). On
// 40x40 the state must be stable (omega^2 > 0: a real equilibrium on the rising
// branch) and the lowest omega^2 below a third of the unloaded one.
TEST(EigenFull, PinchedCylinder40x40NearTheSnapThrough) {
  const auto e = modes_of("prestressed", "");
  EXPECT_EQ(e["about"], "static");
  ASSERT_EQ(e["frequencies_hz"].size(), 6u);
  EXPECT_GT(omega2(e, 0), 0.0);
  EXPECT_LT(omega2(e, 0), donnell_omega2(1, 6) / 3);
  for (std::size_t k = 0; k < 6; ++k)
    std::cout << "  mode " << k + 1 << ": omega^2 " << omega2(e, k) << "\n";
  RecordProperty("omega2_1", std::to_string(omega2(e, 0)));
}
