// Validation of spatial rigid-body mechanisms through `alula run`: the configs under
// configs/mechanisms/ run as a user runs them, and the probes are checked against
// analytic results and invariants.
//
//  - flipping_body.json: torque-free body spun near its intermediate axis (Dzhanibekov);
//    flip period against the Jacobi elliptic-function solution of Euler's equations,
//    kinetic energy and angular momentum conserved.
//  - double_pendulum.json: chaotic double pendulum; total energy conserved, both
//    formulations.
//  - four_bar.json: four-bar linkage (revolute + spherical + spherical + revolute) under
//    gravity; constraints held at solver tolerance, both formulations; it really moves.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "run_alula.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;  // row-major: m[i][j]

using alula::test::read_probes;
using alula::test::RunResult;
using alula::test::scratch_dir;

fs::path scratch() {
  return scratch_dir("mech_spatial");
}

// Runs `alula run CONFIG -o OUT extra` on a config of configs/mechanisms/.
RunResult alula_run(const std::string& config, const fs::path& out,
                    const std::string& extra = "") {
  return alula::test::run_alula("run " +
                                alula::test::config_path("mechanisms/" + config) +
                                " -o " + out.string() + " " + extra);
}

nlohmann::json read_summary(const fs::path& out) {
  std::ifstream s(out / "summary.json");
  return nlohmann::json::parse(s);
}

// Runs a config, expects success, returns its output directory.
fs::path run_ok(const std::string& config, const std::string& tag,
                const std::string& extra = "") {
  const fs::path out = scratch() / tag;
  const RunResult r = alula_run(config, out, extra);
  EXPECT_FALSE(r.signalled) << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto s = read_summary(out);
  EXPECT_EQ(s.at("status"), "ok") << s.dump(1);
  std::printf("[ %s ] steps %s, newton_iterations %s, wall %.2f s\n", tag.c_str(),
              s["statistics"].value("steps", nlohmann::json()).dump().c_str(),
              s["statistics"].value("newton_iterations", nlohmann::json()).dump().c_str(),
              s.value("wall_time_s", -1.0));
  return out;
}

// R = exp([phi x]) (Rodrigues).
Mat3 expmap(const Vec3& p) {
  const double th = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  const double a = th < 1e-8 ? 1.0 - th * th / 6 : std::sin(th) / th;
  const double b = th < 1e-8 ? 0.5 - th * th / 24 : (1.0 - std::cos(th)) / (th * th);
  const Mat3 K{{{0, -p[2], p[1]}, {p[2], 0, -p[0]}, {-p[1], p[0], 0}}};
  Mat3 R{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double kk = 0;
      for (int l = 0; l < 3; ++l) kk += K[i][l] * K[l][j];
      R[i][j] = (i == j ? 1.0 : 0.0) + a * K[i][j] + b * kk;
    }
  return R;
}

// Complete elliptic integral of the first kind K(k) = pi / (2 AGM(1, sqrt(1 - k^2))).
double elliptic_K(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 60 && std::abs(a - b) > 1e-16 * a; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return M_PI / (2.0 * a);
}

// Times where f changes sign, by cubic (4-point Lagrange) interpolation between samples.
std::vector<double> sign_changes(const std::vector<double>& t,
                                 const std::vector<double>& f) {
  std::vector<double> roots;
  for (std::size_t i = 1; i + 2 < t.size(); ++i) {
    if ((f[i] < 0) == (f[i + 1] < 0)) continue;
    const std::size_t i0 = i - 1;
    auto p = [&](double x) {
      double s = 0;
      for (std::size_t j = i0; j < i0 + 4; ++j) {
        double l = f[j];
        for (std::size_t m = i0; m < i0 + 4; ++m)
          if (m != j) l *= (x - t[m]) / (t[j] - t[m]);
        s += l;
      }
      return s;
    };
    double lo = t[i], hi = t[i + 1];
    const bool neg_lo = p(lo) < 0;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((p(mid) < 0) == neg_lo ? lo : hi) = mid;
    }
    roots.push_back(0.5 * (lo + hi));
  }
  return roots;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// ---------------------------------------------------------------------------------------
// Flipping body (Dzhanibekov effect).
//
// Euler's equations in the principal body frame, I1 < I2 < I3, no moment:
//   I1 w1' = (I2 - I3) w2 w3,  I2 w2' = (I3 - I1) w3 w1,  I3 w3' = (I1 - I2) w1 w2.
// Two integrals: 2T = sum I_i w_i^2 and |L|^2 = sum I_i^2 w_i^2. Solving them for w1^2
// and w3^2 in terms of w2,
//   I1 (I3 - I1) w1^2 = (2T I3 - L^2) - I2 (I3 - I2) w2^2,
//   I3 (I3 - I1) w3^2 = (L^2 - 2T I1) - I2 (I2 - I1) w2^2,
// and squaring the second Euler equation, (I2 w2')^2 = (I3 - I1)^2 w1^2 w3^2, gives
//   w2'^2 = (1/(I1 I2^2 I3)) [(2T I3 - L^2) - I2 (I3 - I2) w2^2] [(L^2 - 2T I1) - I2 (I2
//   - I1) w2^2].
// With w2 = A sn(u, k), u = omega (t - t0), sn'^2 = (1 - sn^2)(1 - k^2 sn^2), this holds
// for the case L^2 > 2T I2 (the body-frame w traces a polhode around the 3-axis) with
//   A^2    = (2T I3 - L^2) / (I2 (I3 - I2)),
//   omega^2 = (I3 - I2)(L^2 - 2T I1) / (I1 I2 I3),
//   k^2    = (I2 - I1)(2T I3 - L^2) / ((I3 - I2)(L^2 - 2T I1))   (< 1),
// and w1 = B cn u, w3 = C dn u (Landau & Lifshitz, Mechanics, section 37). For L^2 < 2T
// I2 (polhode around the 1-axis) exchange the indices 1 and 3:
//   omega^2 = (I2 - I1)(2T I3 - L^2) / (I1 I2 I3),
//   k^2    = (I3 - I2)(L^2 - 2T I1) / ((I2 - I1)(2T I3 - L^2)).
// sn(u, k) has period 4K(k) and zeros spaced 2K(k) apart, so the intermediate-axis
// component w2 changes sign (the body flips over) every
//   Delta t = 2 K(k) / omega,      period of the whole motion 4 K(k) / omega.
// Near the separatrix (k -> 1) sn is a square-ish wave: long dwells at +-A with quick
// flips, the Dzhanibekov effect. Config: I = (1, 2, 3), w0 = (0.1, 2, 0.1) rad/s at R =
// I: 2T = 8.04, L^2 = 16.1 > 2T I2 = 16.08, k^2 = 0.99504, Delta t = 6.9765 s.
// ---------------------------------------------------------------------------------------

// Time between sign changes of w2, 2 K(k) / omega, for the integrals 2T and L^2 (above).
double flip_interval(const Vec3& I, double T2, double L2) {
  double k2, omega2;
  if (L2 > T2 * I[1]) {
    k2 = (I[1] - I[0]) * (T2 * I[2] - L2) / ((I[2] - I[1]) * (L2 - T2 * I[0]));
    omega2 = (I[2] - I[1]) * (L2 - T2 * I[0]) / (I[0] * I[1] * I[2]);
  } else {
    k2 = (I[2] - I[1]) * (L2 - T2 * I[0]) / ((I[1] - I[0]) * (T2 * I[2] - L2));
    omega2 = (I[1] - I[0]) * (T2 * I[2] - L2) / (I[0] * I[1] * I[2]);
  }
  EXPECT_LT(k2, 1.0);
  return 2.0 * elliptic_K(std::sqrt(k2)) / std::sqrt(omega2);
}

TEST(FlippingBody, FlipPeriodMatchesEllipticSolutionAndInvariantsHold) {
  const fs::path out = run_ok("flipping_body.json", "flipping_body");
  auto c = read_probes(out);
  const auto& t = c["t"];
  ASSERT_GT(t.size(), 1000u);
  const double t_end = 160.0, rtol = 1e-9;
  EXPECT_NEAR(t.back(), t_end, 1e-9);

  const Vec3 I{1.0, 2.0, 3.0};
  const std::size_t n = t.size();
  std::vector<double> wb2(n), T(n);
  std::vector<Vec3> L(n);
  for (std::size_t i = 0; i < n; ++i) {
    // The probes are global: R = exp(rotation_vector) (R0 = I), w_b = R^T w, L = R J w_b.
    const Mat3 R = expmap({c["rot_x"][i], c["rot_y"][i], c["rot_z"][i]});
    const Vec3 w{c["omega_x"][i], c["omega_y"][i], c["omega_z"][i]};
    Vec3 wb{}, l{};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) wb[a] += R[b][a] * w[b];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) l[a] += R[a][b] * I[b] * wb[b];
    wb2[i] = wb[1];
    L[i] = l;
    T[i] = 0.5 * (I[0] * wb[0] * wb[0] + I[1] * wb[1] * wb[1] + I[2] * wb[2] * wb[2]);
  }

  // Analytic flip interval from the initial state.
  const Vec3 w0{0.1, 2.0, 0.1};
  double T2 = 0, L2 = 0;
  for (int a = 0; a < 3; ++a) {
    T2 += I[a] * w0[a] * w0[a];
    L2 += I[a] * I[a] * w0[a] * w0[a];
  }
  const double dt_exact = flip_interval(I, T2, L2);

  // Initial state as probed: the kernel starts where the config says.
  EXPECT_NEAR(wb2[0], w0[1], 1e-12);
  EXPECT_NEAR(2 * T[0], T2, 1e-12);

  const auto flips = sign_changes(t, wb2);
  ASSERT_GE(flips.size(), 21u) << "at least 20 flip intervals";
  const double dt_mean = (flips.back() - flips.front()) / double(flips.size() - 1);
  const double err_mean = std::abs(dt_mean - dt_exact) / dt_exact;
  // Each interval also against the analytic interval of the integrals the numerical
  // solution actually has over that interval (2T and |L|^2 at its two ends, averaged):
  // this separates the phase accuracy from the slow drift of the integrals.
  auto at = [&](const std::vector<double>& f, double x) {
    std::size_t i = std::upper_bound(t.begin(), t.end(), x) - t.begin() - 1;
    const double s = (x - t[i]) / (t[i + 1] - t[i]);
    return (1 - s) * f[i] + s * f[i + 1];
  };
  std::vector<double> L2n(n);
  for (std::size_t i = 0; i < n; ++i)
    L2n[i] = L[i][0] * L[i][0] + L[i][1] * L[i][1] + L[i][2] * L[i][2];
  double err_max = 0, err_local = 0;
  for (std::size_t i = 1; i < flips.size(); ++i) {
    const double dt = flips[i] - flips[i - 1];
    err_max = std::max(err_max, std::abs(dt - dt_exact) / dt_exact);
    const double T2i = at(T, flips[i]) + at(T, flips[i - 1]);  // 2T, averaged
    const double L2i = 0.5 * (at(L2n, flips[i]) + at(L2n, flips[i - 1]));
    const double dti = flip_interval(I, T2i, L2i);
    err_local = std::max(err_local, std::abs(dt - dti) / dti);
  }
  std::printf(
      "flips %zu, exact interval %.10f s, measured mean %.10f s: rel err %.2e; "
      "worst single interval %.2e; against the interval of its own integrals %.2e\n",
      flips.size(), dt_exact, dt_mean, err_mean, err_max, err_local);
  // Near the separatrix (k'^2 = 1 - k^2 = 0.005) the interval, ~ ln(4/k')/omega, is
  // sensitive to the integrals: a relative change eps of 2T or L^2 moves
  // L^2 - 2T I2 = 0.02 (out of 16.1) by ~800 eps and the interval by ~800 eps / (2
  // ln(4/k')) ~ 100 eps. The drift of the integrals at rtol 1e-9 over 160 s is ~3e-7
  // (below), so the interval from the initial state is good to ~3e-5 at the end of the
  // run, ~2e-5 on average: bound 5e-5 for the mean and 1e-4 for the worst interval.
  // Against the interval of the integrals the solution actually carries, the error is the
  // phase error of the integration alone: bound 1e-5. A wrong gyroscopic term or the
  // inertia in the wrong frame gives O(1) errors (or no flips at all).
  EXPECT_LT(err_mean, 5e-5);
  EXPECT_LT(err_max, 1e-4);
  EXPECT_LT(err_local, 1e-5);

  // Invariants: kinetic energy and the global angular momentum vector. The integrator
  // controls the local error of each step to ~rtol of the state; those errors add up,
  // so the drift of an invariant grows at most linearly in time. Bound:
  // relative drift <= 100 rtol per second (the rate of the body is ~2 rad/s).
  double dT = 0, dL = 0;
  const double L0n = std::sqrt(L[0][0] * L[0][0] + L[0][1] * L[0][1] + L[0][2] * L[0][2]);
  double worst_T_rate = 0, worst_L_rate = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double eT = std::abs(T[i] - T[0]) / T[0];
    const double eL =
        std::sqrt(std::pow(L[i][0] - L[0][0], 2) + std::pow(L[i][1] - L[0][1], 2) +
                  std::pow(L[i][2] - L[0][2], 2)) /
        L0n;
    dT = std::max(dT, eT);
    dL = std::max(dL, eL);
    const double tt = std::max(t[i], 1.0);
    worst_T_rate = std::max(worst_T_rate, eT / tt);
    worst_L_rate = std::max(worst_L_rate, eL / tt);
    // The energy probe is the kernel's own kinetic energy: same value.
    ASSERT_NEAR(c["energy"][i], T[i], 1e-9 * T[0]);
  }
  std::printf(
      "max rel drift: energy %.2e, angular momentum %.2e (per second %.2e, %.2e)\n", dT,
      dL, worst_T_rate, worst_L_rate);
  EXPECT_LT(worst_T_rate, 100 * rtol);
  EXPECT_LT(worst_L_rate, 100 * rtol);
}

// ---------------------------------------------------------------------------------------
// Double pendulum: no analytic solution (chaotic), but T + V is conserved. The energy
// error of an integration controlled to rtol per step accumulates with the number of
// steps, roughly linearly in time; chaos does not amplify it (energy is a function of the
// state, not of its history) even though it amplifies the trajectory error. Scale:
// E_scale = (m1 + m2) g L1 + m2 g L2 = 29.43 J, the range of the potential energy.
//  - ggl (positions and velocities under error control):
//      |E(t) - E(0)| <= 200 rtol E_scale (1 + t/1 s)        (measured: 38 rtol at worst).
//  - index3 (velocities excluded from the error test, docs/solvers.md): the energy,
//    quadratic in the velocities, is only as good as the velocities the BDF formula
//    differentiates out of the positions; bound |E(t) - E(0)| <= 1e-4 E_scale over the
//    10 s (measured 3e-5).
// Constraints (positions, m): Newton and the error test hold them to the position
// tolerance atol_position + rtol |x|, |x| <= L1 + L2 = 2 m, i.e. 2.0e-9 m, which is
// 200 atol_position: rtol, not atol, dominates. Bound 10 (atol_position + rtol 2 m).
// ---------------------------------------------------------------------------------------

void check_double_pendulum(const std::string& tag, bool index3) {
  const fs::path out = run_ok("double_pendulum.json", tag,
                              index3 ? "--set /analysis/formulation=index3" : "");
  auto c = read_probes(out);
  const auto& t = c["t"];
  ASSERT_GT(t.size(), 1000u);
  EXPECT_NEAR(t.back(), 10.0, 1e-9);
  const double rtol = 1e-9, scale = 2 * 9.81 * 1.0 + 9.81 * 1.0;
  const auto& E = c["energy"];
  // V(0) = m2 g (-L2 cos 150 deg) (the first bob is level with the pivot), at rest.
  EXPECT_NEAR(E[0], 9.81 * std::sqrt(3.0) / 2, 1e-9);
  double worst = 0, drift = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double e = std::abs(E[i] - E[0]);
    drift = std::max(drift, e);
    worst = std::max(worst, e / (scale * (1 + t[i])));
    // probes.csv carries 12 significant digits.
    ASSERT_NEAR(E[i], c["kinetic"][i] + c["potential"][i], 1e-10 * scale);
  }
  double v = 0;
  for (double x : c["drift"]) v = std::max(v, std::abs(x));
  std::printf(
      "[ %s ] max |E - E0| = %.2e J (%.2e of E_scale; %.2e rtol per (1 + t)), "
      "max constraint violation %.2e m\n",
      tag.c_str(), drift, drift / scale, worst / rtol, v);
  if (index3)
    EXPECT_LT(drift, 1e-4 * scale);
  else
    EXPECT_LT(worst, 200 * rtol);
  const double atol_position = 1e-11, tol_x = atol_position + rtol * 2.0;
  EXPECT_LT(v, 10 * tol_x);
  // It is a large-amplitude motion: the second link goes over the top at least once or
  // swings through more than 90 degrees relative to the start.
  double a2 = 0;
  for (double x : c["angle2"]) a2 = std::max(a2, std::abs(x));
  EXPECT_GT(a2, M_PI / 2);
}

TEST(DoublePendulum, EnergyConservedGGL) {
  check_double_pendulum("double_pendulum_ggl", false);
}
TEST(DoublePendulum, EnergyConservedIndex3) {
  check_double_pendulum("double_pendulum_index3", true);
}

// ---------------------------------------------------------------------------------------
// Four-bar linkage: ground 4 m, crank 1 m, coupler 3.5 m, rocker 3 m (crank-rocker by
// Grashof: 1 + 4 < 3.5 + 3), uniform bars released at rest with the crank at 100 deg.
// Revolute + spherical + spherical + revolute: 22 independent equations on 24 unknowns,
// 1 DOF plus the idle spin of the coupler about BC (symmetric about its axis and
// torque-free about it, so it stays at rest).
// The constraint equations are positions (m). Both formulations solve them with Newton
// and hold the positions to IDA's tolerance atol_position + rtol |x|; with |x| up to
// d = 4 m that is tol_x = 1e-11 + 4e-9 m = 401 atol_position (rtol dominates). Bound:
// max |g| <= 10 tol_x = 4e-8 m (measured 0.5 tol_x with ggl, 1.2 tol_x with index3),
// throughout the run, and likewise for |AB| - a computed from the probed crank tip.
// Energy, E_scale = g (ma a + mb b + mc c) = 122.6 J, bounds as for the double pendulum:
// ggl 200 rtol E_scale (1 + t/1 s), index3 1e-4 E_scale.
// ---------------------------------------------------------------------------------------

void check_four_bar(const std::string& tag, bool index3) {
  const fs::path out =
      run_ok("four_bar.json", tag, index3 ? "--set /analysis/formulation=index3" : "");
  auto c = read_probes(out);
  const auto& t = c["t"];
  ASSERT_GT(t.size(), 1000u);
  EXPECT_NEAR(t.back(), 5.0, 1e-9);
  const double atol_position = 1e-11, rtol = 1e-9, tol_x = atol_position + rtol * 4.0;
  const double g_max = max_abs(c["drift"]);
  // Crank angle from the crank tip B (the coupler node), unwrapped.
  double prev = std::atan2(c["B_y"][0], c["B_x"][0]), ang = prev, lo = ang, hi = ang;
  double r_err = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double a = std::atan2(c["B_y"][i], c["B_x"][i]);
    double d = a - prev;
    if (d > M_PI) d -= 2 * M_PI;
    if (d < -M_PI) d += 2 * M_PI;
    ang += d;
    prev = a;
    lo = std::min(lo, ang);
    hi = std::max(hi, ang);
    r_err = std::max(r_err, std::abs(std::hypot(c["B_x"][i], c["B_y"][i]) - 1.0));
  }
  // Energy and the idle spin.
  double dE = 0, w_inplane = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    dE = std::max(dE, std::abs(c["energy"][i] - c["energy"][0]));
    w_inplane =
        std::max(w_inplane, std::hypot(c["coupler_omega_x"][i], c["coupler_omega_y"][i]));
  }
  std::printf(
      "[ %s ] max |g| %.2e m (%.1f atol_position), crank angle range %.3f rad "
      "(%.1f .. %.1f deg), |AB| - 1 <= %.1e, max |E - E0| %.2e J, "
      "max in-plane coupler w %.1e rad/s\n",
      tag.c_str(), g_max, g_max / atol_position, hi - lo, lo * 180 / M_PI,
      hi * 180 / M_PI, r_err, dE, w_inplane);
  EXPECT_LT(g_max, 10 * tol_x);
  EXPECT_LT(r_err, 10 * tol_x);
  EXPECT_GT(hi - lo, 1.0) << "the crank swings through more than a radian";
  const double scale = 9.81 * (1.0 * 1.0 + 2.0 * 3.5 + 1.5 * 3.0);
  if (index3)
    EXPECT_LT(dE, 1e-4 * scale);
  else
    EXPECT_LT(dE, 200 * rtol * scale * (1 + 5.0));
  // Idle spin stays at rest (at the tolerance on angular velocities, atol 1e-9 rad/s).
  EXPECT_LT(w_inplane, 1e-6);
}

TEST(FourBar, ConstraintsHeldGGL) {
  check_four_bar("four_bar_ggl", false);
}
TEST(FourBar, ConstraintsHeldIndex3) {
  check_four_bar("four_bar_index3", true);
}

}  // namespace
