// The beam3 element through `alula run` against beam theory: a linear cantilever
// (Timoshenko tip deflection and rotation, and the root reactions from the element
// forces), the first three bending frequencies of a cantilever (Euler-Bernoulli), the
// twist of a circle and a rectangle under an end torque (Saint-Venant), and a free rod
// spinning about its axis (a rigid motion: unstrained). The Sze 3.1 and 3.2
// strips with beams run in test_shells.cpp beside their shell versions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "run_alula.hpp"

using namespace alula::test;

namespace {

struct BeamRun {
  nlohmann::json summary;
  std::map<std::string, std::vector<double>> probes;
};

BeamRun run_beam(const std::string& config, const std::string& name) {
  const auto out = scratch_dir("beams") / name;
  const RunResult r = run_alula("run " + config_path(config) + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  BeamRun run{read_summary(out), read_probes(out)};
  EXPECT_EQ(run.summary["status"], "ok") << run.summary.dump();
  return run;
}

constexpr double kPi = std::numbers::pi;

}  // namespace

// configs/beams/cantilever_linear.json: a solid circle d = 0.05 m, L = 1 m, tip force
// P = 1000 N along -z. Timoshenko: w = P L^3 / (3 EI) + P L / (k G A), and the tip
// section turns by P L^2 / (2 EI) about +y (which takes x towards -z), with k = 6/7
// for a solid circle (beam3's README). Root reactions: the clamp
// gives the rod +P z and the moment -P L y (so that the tip load's moment P L y about
// the root is balanced).
TEST(Beams, LinearCantileverMatchesTimoshenkoTheory) {
  const BeamRun r = run_beam("beams/cantilever_linear.json", "cantilever_linear");
  const double L = 1.0, d = 0.05, E = 2.1e11, G = 8.0e10, P = 1000.0, k = 6.0 / 7.0;
  const double A = kPi * d * d / 4, I = kPi * std::pow(d, 4) / 64;
  const double bending = P * L * L * L / (3 * E * I), shear = P * L / (k * G * A);
  const double w = bending + shear;
  const auto& p = r.probes;
  std::cout << "  tip deflection " << -p.at("tip_z").back() << " m, theory " << w
            << " (shear part " << shear / w * 100 << " %)\n";
  // The three-node element with two-point (reduced) integration represents the
  // linear moment and constant shear of this load exactly, so only round-off and the
  // solver tolerance remain: 1e-6 relative.
  EXPECT_NEAR(p.at("tip_z").back(), -w, 1e-6 * w);
  EXPECT_NEAR(p.at("tip_rotation_y").back(), P * L * L / (2 * E * I),
              1e-6 * P * L * L / (2 * E * I));
  EXPECT_NEAR(p.at("tip_x").back(), 0.0, 1e-9);
  // Reactions, from the rod's rows at the root at the linear solution (the residual
  // there is nonlinear in the displacement: tip rotation 0.008 rad, so terms of
  // relative size 1e-4 remain).
  EXPECT_NEAR(p.at("root_force_z").back(), P, 1e-4 * P);
  EXPECT_NEAR(p.at("root_moment_y").back(), -P * L, 1e-4 * P * L);
}

// configs/beams/cantilever_eigen.json: solid circle d = 0.01 m, L = 1 m, 16 elements,
// consistent mass. Each bending frequency twice (two planes).
TEST(Beams, CantileverBendingFrequenciesMatchEulerBernoulli) {
  const BeamRun r = run_beam("beams/cantilever_eigen.json", "cantilever_eigen");
  const double L = 1.0, d = 0.01, E = 2.1e11, rho = 7850;
  const double A = kPi * d * d / 4, I = kPi * std::pow(d, 4) / 64;
  const double lambdas[3] = {1.875104068711961, 4.694091132974175, 7.854757438237613};
  const auto& f = r.summary["eigen"]["frequencies_hz"];
  ASSERT_GE(f.size(), 6u);
  for (int n = 0; n < 3; ++n) {
    const double expected =
        lambdas[n] * lambdas[n] / (2 * kPi * L * L) * std::sqrt(E * I / (rho * A));
    for (int plane = 0; plane < 2; ++plane) {
      const double fn = f[static_cast<std::size_t>(2 * n + plane)].get<double>();
      std::cout << "  mode " << 2 * n + plane + 1 << ": " << fn << " Hz, theory "
                << expected << " (" << (fn / expected - 1) * 100 << " %)\n";
      // Issue limit 0.5%. Shear and rotary inertia lower them by (lambda r / L)^2 ~
      // 4e-6 at L/d = 100: the limit measures the discretisation.
      EXPECT_NEAR(fn, expected, 0.005 * expected) << "bending mode " << n + 1;
    }
  }
}

// configs/beams/rigid_spin.json: a free rod spinning at 200 rad/s about its axis. The
// motion is rigid, so the strain energy stays at round-off (relative to the kinetic
// energy, 1e-12: the strains are differences of rotations turned by up to 20 rad),
// the kinetic energy and the spin are constant, and the rod stays on its axis.
TEST(Beams, RodSpinningAboutItsAxisStaysUnstrained) {
  const BeamRun r = run_beam("beams/rigid_spin.json", "rigid_spin");
  const auto& p = r.probes;
  const double d = 0.01, L = 0.5, rho = 7850, w = 200;
  // Polar moment of the section rho (pi d^4 / 32) per length: T = 1/2 J L w^2.
  const double kinetic = 0.5 * rho * kPi * std::pow(d, 4) / 32 * L * w * w;
  ASSERT_EQ(p.at("t").size(), 21u);
  for (std::size_t i = 0; i < p.at("t").size(); ++i) {
    EXPECT_LE(std::abs(p.at("strain")[i]), 1e-12 * kinetic) << "t = " << p.at("t")[i];
    EXPECT_NEAR(p.at("kinetic")[i], kinetic, 1e-9 * kinetic);
    EXPECT_NEAR(p.at("tip_spin_x")[i], w, 1e-7 * w);
    for (const char* c : {"tip_x", "tip_y", "tip_z"})
      EXPECT_NEAR(p.at(c)[i], 0.0, 1e-10) << c << " at t = " << p.at("t")[i];
  }
}

// configs/beams/cantilever_torsion.json: two cantilevers L = 1 m twisted by an end torque
// T = 1000 N m about their axis, linear. Saint-Venant: phi = T x / (G J), with
// J = pi d^4 / 32 for the solid circle (d = 0.05 m) and, for the 2:1 rectangle
// (0.05 x 0.025 m), Roark's J = a c^3 (1/3 - 0.21 (c/a)(1 - c^4 / (12 a^4))), the value
// beam3 uses (within 0.5% of the series solution, 0.229 a c^3 at a/c = 2: checked
// below). The twist is linear in x, which the three-node element represents exactly, so
// only round-off and the solver tolerance remain: 1e-6 relative (a 10% error in G J
// moves it by 9%). The root reaction is the torque.
TEST(Beams, CantileverTwistMatchesSaintVenant) {
  const BeamRun r = run_beam("beams/cantilever_torsion.json", "cantilever_torsion");
  const double L = 1.0, d = 0.05, a = 0.05, c = 0.025, G = 8.0e10, T = 1000.0;
  const double J_circle = kPi * std::pow(d, 4) / 32;
  const double J_rect =
      a * c * c * c * (1.0 / 3 - 0.21 * (c / a) * (1 - std::pow(c / a, 4) / 12));
  EXPECT_NEAR(J_rect / (0.229 * a * c * c * c), 1.0, 0.005) << "Roark against the series";
  const auto& p = r.probes;
  const double phi_rod = T * L / (G * J_circle), phi_bar = T * L / (G * J_rect);
  std::cout << "  circle: tip twist " << p.at("rod_tip_x").back() << " rad, theory "
            << phi_rod << "; rectangle: " << p.at("bar_tip_x").back() << ", theory "
            << phi_bar << "\n";
  EXPECT_NEAR(p.at("rod_tip_x").back(), phi_rod, 1e-6 * phi_rod) << "circle, G J";
  EXPECT_NEAR(p.at("rod_mid_x").back(), phi_rod / 2, 1e-6 * phi_rod) << "circle, midspan";
  EXPECT_NEAR(p.at("bar_tip_x").back(), phi_bar, 1e-6 * phi_bar) << "rectangle, G J";
  for (const char* q : {"rod_tip_y", "rod_tip_z", "bar_tip_y", "bar_tip_z"})
    EXPECT_NEAR(p.at(q).back(), 0.0, 1e-9 * phi_bar) << q << ": pure twist";
  EXPECT_NEAR(p.at("rod_root_x").back(), -T, 1e-6 * T) << "root torque";
}
