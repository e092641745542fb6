// Probes of time, power, work and reactions, their instance selection, frame and scale,
// through `alula run`: a rigid body spun up by a driven clamp (configs/mechanisms/
// driven_spin_up.json), where the clamp's work is the body's kinetic energy and the
// reactions its rates of momentum, and the refusals of probes that cannot be evaluated.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "run_alula.hpp"

namespace {

using namespace alula::test;

// beta = alpha t^2 / 2 about z through the origin; the centre of mass at radius
// 0.5 + 0.3 = 0.8: I = J_zz + m 0.8^2 = 0.03 + 1.28 = 1.31 kg m^2.
constexpr double kAlpha = 4.0, kInertia = 1.31;

// configs/mechanisms/driven_spin_up.json through `alula run` (101 rows), or empty.
std::map<std::string, std::vector<double>> run_spin_up(const std::string& name,
                                                       const std::string& extra = "") {
  const auto out = scratch_dir("energy_probes") / name;
  const RunResult r = run_alula("run " + config_path("mechanisms/driven_spin_up.json") +
                                " -o " + out.string() + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  auto p = read_probes(out);
  EXPECT_EQ(p.at("t").size(), 101u);
  return p;
}

TEST(EnergyProbes, DrivenSpinUpWorkIsTheKineticEnergy) {
  const auto p = run_spin_up("spin");
  ASSERT_FALSE(p.empty());
  const double alpha = kAlpha, I = kInertia;
  const auto& t = p.at("t");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double w = alpha * t[i];
    const double kinetic = 0.5 * I * w * w, power = I * w * alpha;
    // probes.csv holds 12 significant digits.
    EXPECT_NEAR(p.at("cycles")[i], t[i] * alpha / (4 * M_PI), 1e-11);
    // IDA at rtol 1e-9: the rates to ~1e-8 relative.
    EXPECT_NEAR(p.at("kinetic")[i], kinetic, 1e-7 * (1 + kinetic)) << "t = " << t[i];
    EXPECT_NEAR(p.at("twice_kinetic")[i], 2 * p.at("kinetic")[i],
                1e-11 * (1 + p.at("twice_kinetic")[i]));
    // The power reads the multipliers, which are algebraic (outside the error test)
    // and as accurate as the accelerations BDF differentiates: measured up to 1.4e-6
    // relative, growing with the centripetal acceleration.
    EXPECT_NEAR(p.at("power")[i], power, 1e-5 * (1 + power)) << "t = " << t[i];
    // The trapezoidal rule over the steps: P is linear in t here, so the rule is exact
    // but for the power's own error (above; measured 3e-7 relative on the work).
    EXPECT_NEAR(p.at("work")[i], kinetic, 1e-5 * (1 + kinetic)) << "t = " << t[i];
    const double beta = 0.5 * alpha * t[i] * t[i];
    EXPECT_NEAR(p.at("x_mm")[i], 500.0 * std::cos(beta), 1e-5);
    // Reactions: what the hub transmits to the body (its only contribution) is the
    // body's rate of momentum. In the hub frame (radial x, tangential y) the centre of
    // mass at radius 0.8 accelerates by (-0.8 w^2, 0.8 alpha): F = m (-0.8 w^2,
    // 0.8 alpha, 0). About the hub (c = 0.3 radial, hub acceleration (-0.5 w^2,
    // 0.5 alpha)): M_z = m c x a_hub + J_o,zz alpha = 0.3 alpha + (0.03 + 2 0.09) alpha
    // = 0.51 alpha; about the axis I alpha = 1.31 alpha. They are the residual rows of
    // the body at the state IDA reached: as accurate as its accelerations (measured
    // 1.7e-6 relative, like the power).
    const double m = 2.0;
    const auto near = [&](const char* column, double expected) {
      EXPECT_NEAR(p.at(column)[i], expected, 1e-5 * (1 + std::abs(expected)))
          << column << " at t = " << t[i];
    };
    near("reaction_x", -m * 0.8 * w * w);
    near("reaction_y", m * 0.8 * alpha);
    near("reaction_z", 0.0);
    near("moment_hub", 0.51 * alpha);
    near("moment_axis", I * alpha);
  }
}

// A config like the spin-up with one probe replaced; the run must fail with `message`.
void expect_refused(const std::string& probe, const std::string& analysis,
                    const std::string& message) {
  const auto dir = scratch_dir("energy_probes");
  const auto file = dir / "refused.json";
  std::ofstream(file) << R"({"alula": 1,
    "nodes": [{"label": "hub", "position": [0.5, 0, 0]}],
    "constraints": [{"type": "clamp", "label": "drive", "node": "hub"}],
    "contributions": [{"type": "rigid_body", "label": "body", "node": "hub", "mass": 1,
                       "inertia": [1, 1, 1]}],
    "analysis": )" << analysis
                      << R"(, "output": {"probes": [)" << probe << "]}}";
  const RunResult r = run_alula("run " + file.string() + " -o " + (dir / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/output/probes/0"), std::string::npos) << r.err;
}

TEST(EnergyProbes, RefusesWhatCannotBeEvaluated) {
  const std::string dynamic = R"({"type": "dynamic", "t_end": 0.1})";
  expect_refused(R"({"name": "p", "quantity": "power"})", R"({"type": "static"})",
                 "a probe of power needs a dynamic analysis (this one is 'static')");
  expect_refused(R"({"name": "w", "quantity": "work"})", R"({"type": "check"})",
                 "a probe of work needs a dynamic analysis");
  expect_refused(
      R"({"name": "x", "node": "hub", "quantity": "position", "instances": "body"})",
      dynamic, "a probe of position takes none");
  expect_refused(R"({"name": "k", "quantity": "kinetic_energy", "instances": "bod"})",
                 dynamic, "no instance is labelled 'bod' or 'bod.<...>'");
  expect_refused(R"({"name": "r", "quantity": "reaction_force"})", dynamic,
                 "probe of reaction_force needs a \"node\"");
  expect_refused(
      R"({"name": "r", "node": "hub", "quantity": "reaction_force", "about": "hub"})",
      dynamic, "\"about\" is the reference point of a reaction_moment");
  expect_refused(
      R"({"name": "r", "node": "hub", "quantity": "position", "frame": "hub"})", dynamic,
      "\"frame\" gives the components of a reaction");
  expect_refused(
      R"({"name": "x", "node": "hub", "quantity": "position", "integral": true})",
      R"({"type": "static"})", "a time integral needs a dynamic analysis");
  expect_refused(R"({"name": "w", "quantity": "work", "integral": true})", dynamic,
                 "a work probe is already the time integral of the power");
}

// Integral probes on the spin-up: of the time (t^2/2), of the kinetic energy
// (I alpha^2 t^3 / 6), of the body's velocity (its displacement) and of the power (the
// work probe), sampled every 1/100 of the run while the steps are finer.
TEST(EnergyProbes, IntegralProbesIntegrateTheirColumnsOverTheSteps) {
  const std::string probes =
      R"([{"name": "time", "quantity": "time"},
          {"name": "half_t2", "quantity": "time", "integral": true},
          {"name": "ke", "quantity": "kinetic_energy", "instances": "body"},
          {"name": "ke_int", "quantity": "kinetic_energy", "instances": "body",
           "integral": true, "scale": 2},
          {"name": "v_int", "node": "hub", "quantity": "velocity", "integral": true},
          {"name": "x", "node": "hub", "quantity": "displacement"},
          {"name": "p_int", "quantity": "power", "instances": "drive", "integral": true},
          {"name": "work", "quantity": "work", "instances": "drive"}])";
  const auto p = run_spin_up("integrals", " --set '/output/probes=" + probes + "'");
  ASSERT_FALSE(p.empty());
  const double alpha = kAlpha, I = kInertia;
  const auto& t = p.at("t");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ti = t[i];
    // The rule is exact for a linear integrand (t), up to the 12 printed digits.
    EXPECT_NEAR(p.at("half_t2")[i], 0.5 * ti * ti, 1e-11 * (1 + ti * ti)) << ti;
    // Kinetic energy I alpha^2 t^2 / 2: the trapezoids' error is sum h^3 f''/12 =
    // I alpha^2 T h^2 / 12 at most, h the largest step (IDA at rtol 1e-9 here: measured
    // below 1e-3 s, so below 2e-6 J s at T = 1); the energy itself is good to 1e-7.
    const double ke_int = 2.0 * I * alpha * alpha * ti * ti * ti / 6.0;
    EXPECT_NEAR(p.at("ke_int")[i], ke_int, 1e-5 * (1 + ke_int)) << ti;
    // The integral of the velocity is the displacement: both from the same state,
    // apart from the rule's error on a velocity turning at alpha t (h^2 / 12 of the
    // acceleration's scale, 1e-6 m at h = 1e-3 s).
    for (const char* c : {"_x", "_y", "_z"})
      EXPECT_NEAR(p.at(std::string("v_int") + c)[i], p.at(std::string("x") + c)[i], 1e-5)
          << c << " at t = " << ti;
    // An integrated power probe is the work probe: the same rule on the same values.
    EXPECT_NEAR(p.at("p_int")[i], p.at("work")[i], 1e-10 * (1 + p.at("work")[i])) << ti;
  }
}

}  // namespace
