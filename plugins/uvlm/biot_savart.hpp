// Biot-Savart kernels of straight vortex segments: structure-of-arrays data, a segment
// loop innermost that the compiler vectorises, OpenMP over targets.
//
// The velocity induced at p by a straight segment from a to b of circulation Gamma
// (Katz and Plotkin, eq. 10.115), with r1 = p - a, r2 = p - b, r0 = b - a:
//     u = Gamma / (4 pi) (r1 x r2) / |r1 x r2|^2 r0 . (r1 / |r1| - r2 / |r2|).
// |r1 x r2|^2 = h^2 |r0|^2 with h the distance of p from the segment's line, so a core
// enters as a factor K(h) on the singular 1/h^2 profile:
//   Vatistas n = 2:  K = h^2 / sqrt(r_c^4 + h^4), so the factor (r1 x r2) / |r1 x r2|^2 K
//                    is (r1 x r2) / sqrt(|r1 x r2|^4 + (r_c^2 |r0|^2)^2);
//   Lamb-Oseen:      K = 1 - exp(-h^2 / r_c^2), h^2 = |r1 x r2|^2 / |r0|^2.
// Every segment carries its squared core radius core2. A bound segment carries only the
// numerical cut-off core2 = kCutoff |r0|^2 (r_c = 1e-3 of the segment length): at a
// quarter panel away the factor differs from the singular one by (4e-3)^4 / 2 ~ 1e-10,
// so the lattice coefficients are not biased, while a target that sits on a segment's
// line up to the round-off of its coordinates (1e-16 |x|, e.g. the midpoint of the
// collinear neighbour of a wing far from the origin) sees ~Gamma 1e-16 |x| / (2 pi
// r_c^2), negligible (README: a cut-off of 1e-10 |r0|^2 made this 1e-4 of the stream). On
// the line of the segment (h = 0) the velocity is exactly zero, as the singular formula's
// principal value. kTiny keeps 1 / |r1| finite when p is an end point (r1 = 0; then r1 x
// r2 = 0 and the contribution is exactly 0), and the core factor finite on a segment of
// zero length (the new wake ring 0 at an event: r0 = 0, so its contribution is 0).
//
// Operation count of one segment evaluation (Vatistas, counted from the code below, an
// FMA as 2): differences 9, cross product 9, |r1 x r2|^2 5, |r0|^2 5, |r1|^2 and |r2|^2
// 10, two sqrt and two divisions 4 (counted as one flop each, as a peak figure does),
// r0 . (r1 n1 - r2 n2) 11, the core denominator 5 (sqrt, division as 1), the factor 2,
// the accumulation 6: kFlopsPerSegment = 66.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include <alula/autodiff.hpp>

namespace uvlm {

enum class Core { vatistas, lamb_oseen };

inline constexpr double kCutoff = 1e-6;  // bound segments: core2 = kCutoff |r0|^2
inline constexpr double kTiny = 1e-200;  // keeps 1/|r| finite at an end point
inline constexpr double kInvFourPi = 0.07957747154594767;  // 1 / (4 pi)
inline constexpr int kFlopsPerSegment = 66;
// Bound segments in the local velocity of the loads: core r_c = kLoadCore |r0|
// (uvlm.cpp).
inline constexpr double kLoadCore = 0.05;

// Segments, one array per coordinate (the layout the vectoriser wants).
struct Segments {
  std::vector<double> ax, ay, az, bx, by, bz, gamma, core2;
  std::size_t n = 0;  // in use (capacity = ax.size())

  void reserve(std::size_t cap) {
    for (auto* v : {&ax, &ay, &az, &bx, &by, &bz, &gamma, &core2}) v->assign(cap, 0.0);
    n = 0;
  }
  void clear() { n = 0; }
  // Appends (no allocation once reserved; the caller reserves the maximum).
  void push(const double* a, const double* b, double g, double c2) {
    const std::size_t i = n++;
    ax[i] = a[0];
    ay[i] = a[1];
    az[i] = a[2];
    bx[i] = b[0];
    by[i] = b[1];
    bz[i] = b[2];
    gamma[i] = g;
    core2[i] = c2;
  }
};

// Target points (and their induced velocities), one array per coordinate.
struct Targets {
  std::vector<double> x, y, z, ux, uy, uz;
  std::size_t n = 0;
  void reserve(std::size_t cap) {
    for (auto* v : {&x, &y, &z, &ux, &uy, &uz}) v->assign(cap, 0.0);
    n = 0;
  }
  void clear() { n = 0; }
  void push(const double* p) {
    x[n] = p[0];
    y[n] = p[1];
    z[n] = p[2];
    ++n;
  }
};

// One segment at one target, in any scalar type (double here and in the vector loop,
// a dual number for the time derivative of the lattice coefficients). Adds Gamma
// times the unit-circulation velocity to (ux, uy, uz).
template <Core C, class S>
inline void segment_velocity(const S& ax, const S& ay, const S& az, const S& bx,
                             const S& by, const S& bz, const S& gamma, const S& core2,
                             const S& px, const S& py, const S& pz, S& ux, S& uy, S& uz) {
  using std::sqrt;
  const S r1x = px - ax, r1y = py - ay, r1z = pz - az;
  const S r2x = px - bx, r2y = py - by, r2z = pz - bz;
  const S r0x = bx - ax, r0y = by - ay, r0z = bz - az;
  const S cx = r1y * r2z - r1z * r2y;
  const S cy = r1z * r2x - r1x * r2z;
  const S cz = r1x * r2y - r1y * r2x;
  const S c2 = cx * cx + cy * cy + cz * cz;
  const S l2 = r0x * r0x + r0y * r0y + r0z * r0z;
  const S n1 = 1.0 / sqrt(r1x * r1x + r1y * r1y + r1z * r1z + kTiny);
  const S n2 = 1.0 / sqrt(r2x * r2x + r2y * r2y + r2z * r2z + kTiny);
  const S proj = r0x * (r1x * n1 - r2x * n2) + r0y * (r1y * n1 - r2y * n2) +
                 r0z * (r1z * n1 - r2z * n2);
  S factor;
  if constexpr (C == Core::vatistas) {
    const S q = core2 * l2;
    factor = 1.0 / sqrt(c2 * c2 + q * q + kTiny);  // kTiny: zero-length segments
  } else {
    const S x = c2 / (l2 * core2 + kTiny);
    using std::expm1;
    factor = -expm1(-x) / (c2 + kTiny);
  }
  const S k = kInvFourPi * gamma * proj * factor;
  ux += k * cx;
  uy += k * cy;
  uz += k * cz;
}

// Velocity induced at one target by segments [s0, s1), ADDED to (ux, uy, uz): the
// vectorised inner loop (biot_savart.cpp; built twice, for x86-64-v3 = AVX2 + FMA and
// for the baseline, the loader picks the one the CPU runs).
void velocity_at(Core c, const Segments& s, std::size_t s0, std::size_t s1, double px,
                 double py, double pz, double& ux, double& uy, double& uz);

// Velocity induced at every target by every segment, ADDED to the targets' (ux, uy,
// uz). OpenMP over targets: each thread writes only its own targets, no reduction
// across threads, so the result does not depend on the thread count.
void induce(Core c, const Segments& s, Targets& t);

// Velocity u induced at target p moving at p_dot, and its total time derivative u_dot,
// with every segment datum (end points, circulation, squared core) changing at the rate
// given in `rate` (the same layout: rate.ax[i] = d ax[i] / dt, ...), ADDED to u and
// u_dot. The derivative of the formula above written out in double (biot_savart.cpp:
// the chain rule term by term, README "Implementation"), the segment loop vectorised
// like velocity_at's. Serial over segments; OpenMP over targets in the caller.
void velocity_and_rate_at(Core c, const Segments& s, const Segments& rate,
                          const double* p, const double* p_dot, double* u, double* u_dot);

// The reference of velocity_and_rate_at (the tests compare the two): forward-mode
// differentiation through segment_velocity, one dual number per datum, serial. It
// SETS u and u_dot.
template <Core C>
inline void velocity_and_rate_at_dual(const Segments& s, const Segments& rate,
                                      const double* p, const double* p_dot, double* u,
                                      double* u_dot) {
  using D = alula::ad::Dual<1>;
  auto d = [](double v, double r) {
    D x(v);
    x.grad[0] = r;
    return x;
  };
  const D px = d(p[0], p_dot[0]), py = d(p[1], p_dot[1]), pz = d(p[2], p_dot[2]);
  D ux(0.0), uy(0.0), uz(0.0);
  for (std::size_t i = 0; i < s.n; ++i) {
    if (s.ax[i] == s.bx[i] && s.ay[i] == s.by[i] && s.az[i] == s.bz[i]) {
      // A segment of zero length (the new wake ring 0 at an event) induces nothing,
      // but its rate does: the 0/0 of the formula has the limit of a growing vortex
      // element, u_dot = Gamma / (4 pi) (r0' x r1) / |r1|^3 K(h), h the distance of p
      // from the line along r0' (derived from the same regularised formula).
      const double gx = rate.bx[i] - rate.ax[i], gy = rate.by[i] - rate.ay[i],
                   gz = rate.bz[i] - rate.az[i];
      const double g2 = gx * gx + gy * gy + gz * gz;
      if (g2 == 0.0) continue;
      const double r1x = p[0] - s.ax[i], r1y = p[1] - s.ay[i], r1z = p[2] - s.az[i];
      const double cx = gy * r1z - gz * r1y, cy = gz * r1x - gx * r1z,
                   cz = gx * r1y - gy * r1x;
      const double r1n = std::sqrt(r1x * r1x + r1y * r1y + r1z * r1z);
      if (r1n == 0.0) continue;
      const double h2 = (cx * cx + cy * cy + cz * cz) / g2, c2 = s.core2[i];
      const double K = C == Core::vatistas ? h2 / std::sqrt(h2 * h2 + c2 * c2 + kTiny)
                                           : -std::expm1(-h2 / (c2 + kTiny));
      const double k = kInvFourPi * s.gamma[i] * K / (r1n * r1n * r1n);
      ux.grad[0] += k * cx;
      uy.grad[0] += k * cy;
      uz.grad[0] += k * cz;
      continue;
    }
    segment_velocity<C, D>(d(s.ax[i], rate.ax[i]), d(s.ay[i], rate.ay[i]),
                           d(s.az[i], rate.az[i]), d(s.bx[i], rate.bx[i]),
                           d(s.by[i], rate.by[i]), d(s.bz[i], rate.bz[i]),
                           d(s.gamma[i], rate.gamma[i]), d(s.core2[i], rate.core2[i]), px,
                           py, pz, ux, uy, uz);
  }
  u[0] = ux.val;
  u[1] = uy.val;
  u[2] = uz.val;
  u_dot[0] = ux.grad[0];
  u_dot[1] = uy.grad[0];
  u_dot[2] = uz.grad[0];
}

}  // namespace uvlm
