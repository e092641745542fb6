// uvlm: the two parts of Delta p (circulatory and added-mass) against the loads and
// the exact cases (a steady plate, a sudden acceleration from rest, a pitching and
// heaving plate), and the inflow sector's mean against a quadrature of a vortex ring's
// closed-form field, through the plugin's C hooks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "uvlm_fixture.hpp"

namespace {

// Runs a wing at rest in U along x to a steady state with a prescribed wake (n_steps
// advances) and returns the outputs at the last event.
Vec steady(Aero& w, double dt, int n_steps) {
  const Vec x = w.reference(), zero(x.size(), 0.0);
  for (int k = 0; k <= n_steps; ++k) w.advance(k * dt, x, zero);
  w.loads(n_steps * dt, x, zero, zero);
  return w.outputs();
}

// ------------------------------------------------------------------ Delta p parts

// Sum of the first `panels` cells of a field, each times its area.
double area_sum(const Vec& field, std::size_t panels, double area) {
  double s = 0.0;
  for (std::size_t p = 0; p < panels; ++p) s += field[p] * area;
  return s;
}

TEST(UvlmPressure, SteadyPlateHasNoAddedMassPartAndItsCirculatoryPartIsTheForce) {
  // A flat plate at 5 deg in a steady state (prescribed wake of 40 chords, at an
  // event): Gamma does not change, so delta_p_added_mass = -rho dGamma/dt vanishes but
  // for the far end of the wake moving away (40 chords downstream: the rate of its
  // induced velocity at the plate is ~(c / 40 c)^3 = 1.6e-5 of the bound vortices'
  // U Gamma / c; measured 4.8e-6 of the circulatory part, checked to 2e-5), and the
  // circulatory part integrated over the plate is the normal force up to that:
  // -sum dp_c A = F . n (measured 7.3e-6, checked to 2e-5), -sum dp A = F . n to
  // round-off (1e-12), F the total load.
  const double alpha = 5.0 * M_PI / 180.0;
  Aero w(R"("surfaces": [)" + rectangle(1.0, 8.0, 4, 16, alpha) +
         R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 80)");
  const Vec o = steady(w, 0.05, 80);
  const std::size_t np = 64;
  const double area = 0.25 * 0.5;  // uniform 4 x 16 panels of a 1 x 8 plate
  const Vec dp = w.cell_field(kCellDp), dpc = w.cell_field(kCellDpCirc),
            dpa = w.cell_field(kCellDpAm);
  double am = 0.0, circ = 0.0;
  for (std::size_t p = 0; p < np; ++p) {
    am = std::max(am, std::abs(dpa[p]));
    circ = std::max(circ, std::abs(dpc[p]));
    EXPECT_EQ(dpa[np + p], 0.0);  // wake cells carry no pressure
  }
  const Vector3d n(std::sin(alpha), 0.0, std::cos(alpha));  // the plate's normal
  const Vector3d F(o[kForce], o[kForce + 1], o[kForce + 2]);
  std::printf(
      "steady plate: max |dp_am| %.3e Pa, max |dp_c| %.6g Pa, -sum dp_c A %.12g N,"
      " F . n %.12g N\n",
      am, circ, -area_sum(dpc, np, area), F.dot(n));
  EXPECT_GT(circ, 1.0);
  EXPECT_LT(am, 2e-5 * circ);
  EXPECT_NEAR(-area_sum(dpc, np, area), F.dot(n), 2e-5 * std::abs(F.dot(n)));
  EXPECT_NEAR(-area_sum(dp, np, area), F.dot(n), 1e-12 * std::abs(F.dot(n)));
}

TEST(UvlmPressure, SuddenNormalAccelerationFromRestIsAllAddedMass) {
  // A plate at rest in still air given a normal acceleration a at the first
  // evaluation (no wake, no velocity): Gamma = 0 exactly (zero right-hand side), so the
  // circulatory part is exactly 0 on every panel and delta_p is the added-mass part
  // alone; its integral is the whole normal force (round-off, 1e-12), which opposes
  // a. Not asserted: its size against strip theory (the 2D plate's rho pi c^2 / 4 per
  // span): measured 1.06 of it on this 8 x 32 lattice of A = 8, where a finite plate
  // without circulation has less; the lattice's first evaluation is not that
  // non-circulatory problem (its Kutta row closes the trailing-edge rings a quarter
  // panel behind the edge, a starting vortex already in place).
  const double chord = 1.0, span = 8.0, rho = 1.225;
  Aero w(R"("surfaces": [)" + rectangle(chord, span, 8, 32, 0.0) +
         R"(], "dt": 0.05, "wake_rows": 10)");
  const Vec x = w.reference(), zero(x.size(), 0.0);
  Vec a(x.size(), 0.0);
  for (std::size_t q = 0; q < a.size() / 3; ++q) a[3 * q + 2] = 2.0;
  const Vec f = w.loads(0.0, x, zero, a);
  const std::size_t np = 8 * 32;
  const double area = chord / 8 * span / 32;
  const Vec dp = w.cell_field(kCellDp), dpc = w.cell_field(kCellDpCirc),
            dpa = w.cell_field(kCellDpAm);
  for (std::size_t p = 0; p < np; ++p) {
    EXPECT_EQ(dpc[p], 0.0) << "panel " << p;
    EXPECT_NE(dpa[p], 0.0) << "panel " << p;
    EXPECT_EQ(dp[p], dpa[p]) << "panel " << p;
  }
  const double Fz = total(f)[2];
  const double strip = rho * M_PI * chord * chord / 4.0 * span * 2.0;
  std::printf(
      "sudden acceleration: F_z %.6g N, -sum dp A %.6g N, strip theory -%.6g N"
      " (ratio %.4f)\n",
      Fz, -area_sum(dp, np, area), strip, -Fz / strip);
  EXPECT_NEAR(-area_sum(dpa, np, area), Fz, 1e-12 * std::abs(Fz));
  EXPECT_LT(Fz, 0.0);
}

TEST(UvlmPressure, PartsAddUpOnAPitchingHeavingPlate) {
  // A pitching and heaving plate with a free wake, between events: both parts are of
  // the same order; delta_p is their sum to round-off on every panel, the added-mass
  // part of a trailing-edge panel is -rho dGamma/dt (the row's sum against the
  // circulation_rate output, summed by keep_record from the same solve), and
  // -sum delta_p A is the normal force of the rigid plate.
  const double rho = 1.225;
  Aero w(R"("surfaces": [)" + rectangle(1.0, 3.0, 3, 5, 0.0) +
         R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 20, "wake": "free",
            "core_radius": 0.02)");
  const Vec x0 = w.reference();
  const std::size_t n = x0.size() / 3;
  const double om = 20.0;
  Vec X(3 * n), V(3 * n), A(3 * n);
  double th = 0.0;
  auto motion = [&](double t) { th = pitch_heave(x0, om, t, X, V, A); };
  for (int k = 0; k <= 6; ++k) {
    motion(0.05 * k);
    w.advance(0.05 * k, X, V);
  }
  const std::size_t np = 15;
  const double area = 1.0 / 3 * 3.0 / 5;
  for (double t : {0.31, 0.335}) {
    motion(t);
    const Vec f = w.loads(t, X, V, A);
    const Vec o = w.outputs();
    const Vec dp = w.cell_field(kCellDp), dpc = w.cell_field(kCellDpCirc),
              dpa = w.cell_field(kCellDpAm);
    double big = 0.0, mc = 0.0, ma = 0.0, worst = 0.0, te = 0.0;
    for (std::size_t p = 0; p < np; ++p) {
      big = std::max(big, std::abs(dp[p]));
      mc = std::max(mc, std::abs(dpc[p]));
      ma = std::max(ma, std::abs(dpa[p]));
      worst = std::max(worst, std::abs(dp[p] - dpc[p] - dpa[p]));
      if (p >= 10) te += dpa[p];  // the trailing-edge row (i = 2)
    }
    const Vector3d nrm(std::sin(th), 0.0, std::cos(th));
    const double Fn = total(f).dot(nrm);
    std::printf(
        "t = %g: max |dp| %.6g, |dp_c| %.6g, |dp_am| %.6g Pa, sum mismatch %.2e;"
        " TE row dp_am %.10g, -rho dGamma/dt %.10g; -sum dp A %.10g, F . n "
        "%.10g\n",
        t, big, mc, ma, worst, te, -rho * o[kCirculationRate], -area_sum(dp, np, area),
        Fn);
    EXPECT_GT(mc, 0.1 * big);
    EXPECT_GT(ma, 0.1 * big);
    // Two dot products against one of their sum: a few ulps of the parts.
    EXPECT_LT(worst, 1e-13 * (mc + ma));
    EXPECT_NEAR(te, -rho * o[kCirculationRate], 1e-12 * std::abs(te));
    EXPECT_NEAR(-area_sum(dp, np, area), Fn, 1e-12 * (mc + ma) * np * area);
  }
}

// ------------------------------------------------------------------ inflow sector

// Velocity of the square ring of unit circulation with corners c[0..3] (in order) at
// p, by the closed form of each side (written independently of the kernel).
Vector3d ring_closed_form(const std::vector<Vector3d>& c, const Vector3d& p,
                          double gamma) {
  Vector3d u = Vector3d::Zero();
  for (int k = 0; k < 4; ++k) u += segment_closed_form(c[k], c[(k + 1) % 4], p, gamma);
  return u;
}

TEST(UvlmInflow, SectorMeanIsTheIntegralOfTheRingFieldAndItsAreaIsExact) {
  // One panel (a single vortex ring, no wake before the first advance) heaving at
  // 1 m/s in still air: Gamma from the circulation output, the ring's corners from the
  // ring-vertex rule (quarter panel downstream). The inflow output is the mean of the
  // induced velocity over an annular sector above the ring; the reference is a 24 x 24
  // Gauss-Legendre integral of the closed-form field over the same sector (exact to
  // ~1e-12 for this smooth field), the sampler is the centroid rule of a 16 x 32 grid,
  // second order, ~(dr / 0.4)^2 / 24 = 1.3e-4 with dr = 0.35 / 16: measured 1.24e-4
  // relative, checked to 3e-4.
  const std::string sector =
      R"(, "inflow_radii": [0.1, 0.45], "inflow_centre": [0.75, 0.0, 0.4],)"
      R"( "inflow_normal": [0, 0, 2], "inflow_bisector": [1, 1, 3],)"
      R"( "inflow_angle": 1.3962634015954636)";
  Aero w(R"("surfaces": [)" + rectangle(1.0, 1.0, 1, 1, 0.0) +
         R"(], "dt": 0.05, "wake_rows": 4)" + sector);
  const Vec x = w.reference();
  Vec v(x.size(), 0.0), zero(x.size(), 0.0);
  for (std::size_t q = 0; q < v.size() / 3; ++q) v[3 * q + 2] = 1.0;
  w.loads(0.0, x, v, zero);
  const Vec o = w.outputs();
  const double gamma = o[kCirculation];
  // Ring vertices: R(0, j) = P(0, j) + (P(1, j) - P(0, j)) / 4, R(1, j) = 1.25 P(1, j)
  // - 0.25 P(0, j); point (i, j) at index i (ns + 1) + j; ring order (0,0) (0,1) (1,1)
  // (1,0).
  auto P = [&](int i, int j) {
    const std::size_t k = 3 * static_cast<std::size_t>(i * 2 + j);
    return Vector3d(x[k], x[k + 1], x[k + 2]);
  };
  auto R = [&](int i, int j) {
    return i == 0 ? Vector3d(P(0, j) + 0.25 * (P(1, j) - P(0, j)))
                  : Vector3d(1.25 * P(1, j) - 0.25 * P(0, j));
  };
  const std::vector<Vector3d> ring = {R(0, 0), R(0, 1), R(1, 1), R(1, 0)};
  // The sector's frame as the plugin builds it.
  const Vector3d centre(0.75, 0.0, 0.4), nrm(0, 0, 1);
  Vector3d e1(1, 1, 3);
  e1 = (e1 - nrm * nrm.dot(e1)).normalized();
  const Vector3d e2 = nrm.cross(e1);
  const double r_in = 0.1, r_out = 0.45, angle = 80.0 * M_PI / 180.0;
  // Gauss-Legendre nodes and weights on [-1, 1] by Newton on P_n (Golub-Welsch not
  // needed for 24 points).
  const int ng = 24;
  std::vector<double> gx(ng), gw(ng);
  for (int i = 0; i < ng; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (ng + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= ng; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = ng * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    gx[i] = z;
    gw[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  Vector3d integral = Vector3d::Zero();
  double area = 0.0;
  for (int i = 0; i < ng; ++i)
    for (int j = 0; j < ng; ++j) {
      const double r = r_in + 0.5 * (r_out - r_in) * (gx[i] + 1.0);
      const double th = 0.5 * angle * gx[j];
      const double wgt = gw[i] * gw[j] * 0.25 * (r_out - r_in) * angle * r;
      integral +=
          wgt * ring_closed_form(
                    ring, centre + r * (std::cos(th) * e1 + std::sin(th) * e2), gamma);
      area += wgt;
    }
  const Vector3d mean = integral / area;
  const Vector3d inflow(o[kInflow], o[kInflow + 1], o[kInflow + 2]);
  const double exact_area = 0.5 * angle * (r_out * r_out - r_in * r_in);
  std::printf(
      "Gamma %.10g; inflow %.10g %.10g %.10g; Gauss %.10g %.10g %.10g; area %.15g"
      " (exact %.15g)\n",
      gamma, inflow[0], inflow[1], inflow[2], mean[0], mean[1], mean[2], o[kInflowArea],
      exact_area);
  EXPECT_GT(std::abs(gamma), 0.1);
  EXPECT_NEAR(o[kInflowArea], exact_area, 1e-14 * exact_area);
  EXPECT_LT((inflow - mean).norm(), 3e-4 * mean.norm());
  // The free stream is not part of the inflow: the same plate at zero incidence in a
  // stream along its plane carries no circulation, and the inflow is exactly 0.
  Aero still(R"("surfaces": [)" + rectangle(1.0, 1.0, 1, 1, 0.0) +
             R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 4)" + sector);
  still.loads(0.0, x, zero, zero);
  const Vec os = still.outputs();
  EXPECT_EQ(os[kInflow] * os[kInflow] + os[kInflow + 1] * os[kInflow + 1] +
                os[kInflow + 2] * os[kInflow + 2],
            0.0);
  // Without a sector the inflow and its area are 0.
  Aero none(R"("surfaces": [)" + rectangle(1.0, 1.0, 1, 1, 0.0) +
            R"(], "dt": 0.05, "wake_rows": 4)");
  none.loads(0.0, x, v, zero);
  EXPECT_EQ(none.outputs()[kInflowArea], 0.0);
}

}  // namespace
