// The seed's flexible MAV wing (section 3.1) through `alula run`: one flapping cycle
// under pure drag loads (configs/mav_wing/structure_drag.json) and its first modes
// (structure_eigen.json). There is no published response to compare with (the seed
// shows pictures), so the checks are balances the run must satisfy: every step
// converged; the work of the driven hinge equals the wing's kinetic and strain energy
// plus what the drag and the pitch damper took; the root moment, read from the wing's
// element forces, delivers that same work through the flap rate; the first mode
// against a Rayleigh bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "run_alula.hpp"

using namespace alula::test;

namespace {

constexpr double kPi = std::numbers::pi;
// The config's constants.
constexpr double kA = 40.0 * kPi / 180.0, kF = 10.0;

}  // namespace

TEST(MavWing, DragCycleBalancesTheHingeWork) {
  const auto out = scratch_dir("mav_wing") / "drag";
  const RunResult r = run_alula("run " + config_path("mav_wing/structure_drag.json") +
                                " -o " + out.string() + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_summary(out);
  ASSERT_EQ(summary["status"], "ok") << summary.dump();
  const auto& s = summary["statistics"];
  std::cout << "  wing cycle: " << s["steps"] << " steps, " << s["newton_iterations"]
            << " Newton iterations, " << s["jacobian_evaluations"] << " Jacobians, "
            << s["convergence_failures"] << " convergence failures, "
            << summary["wall_time_s"] << " s\n";
  const auto p = read_probes(out);
  const auto& t = p.at("t");
  ASSERT_EQ(t.size(), 201u);
  EXPECT_NEAR(t.back(), 1.0 / kF, 1e-12);

  double largest_work = 0.0, imbalance = 0.0, through_moment = 0.0, moment_error = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    largest_work = std::max(largest_work, std::abs(p.at("flap_work")[i]));
    // Hinge work + drag work + pitch-spring work (its elastic energy and damping, with
    // a minus sign) = kinetic + strain energy of the wing.
    imbalance = std::max(imbalance, std::abs(p.at("flap_work")[i] + p.at("drag_work")[i] +
                                             p.at("spring_work")[i] - p.at("kinetic")[i] -
                                             p.at("strain")[i]));
    // The drag only dissipates.
    if (i > 0) {
      EXPECT_LE(p.at("drag_work")[i], p.at("drag_work")[i - 1] + 1e-12);
    }
    // The hinge node is massless and fixed in space, so the clamp delivers its power
    // through the moment about the flap axis it transmits to the wing:
    // P = M_y beta_dot (hinge frame; the flap axis is its y axis), with the root
    // moment from the wing's element rows, not from the clamp's multipliers.
    if (i > 0) {
      const auto rate = [](double tt) {
        return kA * 2 * kPi * kF * std::sin(2 * kPi * kF * tt);
      };
      through_moment += 0.5 *
                        (p.at("root_moment_y")[i] * rate(t[i]) +
                         p.at("root_moment_y")[i - 1] * rate(t[i - 1])) *
                        (t[i] - t[i - 1]);
      moment_error =
          std::max(moment_error, std::abs(through_moment - p.at("flap_work")[i]));
    }
  }
  std::cout << "  largest hinge work " << largest_work << " J, energy imbalance "
            << imbalance / largest_work << ", root-moment work error "
            << moment_error / largest_work << " (of the largest work)\n";
  RecordProperty("energy_imbalance", std::to_string(imbalance / largest_work));
  // Measured 0.011: BDF2's numerical damping of the film's fast modes at rtol 1e-4
  // (the flapping plate's is 0.1 over four cycles at 5 Hz); 0.03 leaves room.
  EXPECT_LT(imbalance, 0.03 * largest_work);
  // Measured 0.0018: the trapezoidal rule over the output rows (1/200 cycle) against
  // the clamp's own power integrated over the steps, with the root moment's fast
  // oscillations (the film snapping through at the stroke's end) between rows; 0.01.
  EXPECT_LT(moment_error, 0.01 * largest_work);
  // The hinge turned the wing to the bottom of the stroke and back: 2A about +y at
  // half a cycle (rotation vector of the hinge node), 0 at the end.
  const std::size_t half = t.size() / 2;
  EXPECT_NEAR(p.at("hinge_rotation_y")[half], 2 * kA, 1e-9);
  EXPECT_NEAR(p.at("hinge_rotation_y").back(), 0.0, 1e-9);
}

// The first mode is the wing's twist about its spar: the carbon spar (G = 5 GPa,
// d = 1.5 mm) gives GJ / S = 0.0201 N m/rad, fifty times softer than the pitch spring,
// against the ribs' inertia about the spar. Rayleigh quotient of a linear twist
// theta(x) = theta_tip x / S with the root held (an admissible shape, so an upper
// bound of the first frequency up to the inertias it leaves out, which would only
// lower it): ribs of mass 1.57 g, I = m c^2 / 3 = 3.04e-6 kg m^2 at x / S = 0.033,
// 0.355, 0.678, 1 (sum of squares 1.586), film m c^2 / 9 = 2.1e-7:
// omega^2 = 0.0201 / 5.03e-6, f = 10.07 Hz. Mass off the spar couples the twist with
// bending, which lowers it further.
TEST(MavWing, FirstModeIsTheTwistBelowItsRayleighBound) {
  const auto out = scratch_dir("mav_wing") / "eigen";
  const RunResult r = run_alula("run " + config_path("mav_wing/structure_eigen.json") +
                                " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_summary(out);
  const auto& f = summary["eigen"]["frequencies_hz"];
  ASSERT_EQ(f.size(), 8u);
  for (std::size_t k = 0; k < f.size(); ++k)
    std::cout << "  mode " << k + 1 << ": " << f[k].get<double>() << " Hz\n";
  const double f1 = f[0].get<double>();
  EXPECT_LT(f1, 10.07);
  EXPECT_GT(f1, 0.8 * 10.07);
  // Twist: the trailing-edge tip moves far more than the leading-edge tip on the spar.
  const auto p = read_probes(out);
  const double te = std::hypot(p.at("tip_te_x")[0], p.at("tip_te_z")[0]);
  const double le = std::hypot(p.at("tip_le_x")[0], p.at("tip_le_z")[0]);
  EXPECT_GT(te, 10 * le);
}
