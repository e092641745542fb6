// The vectorised segment loop and the OpenMP loop over targets (biot_savart.hpp).
#include "biot_savart.hpp"

namespace uvlm {

namespace {

// always_inline: each target clone below gets its own copy of the loop, compiled for
// its instruction set (not inlined, one baseline copy would serve both clones).
template <Core C>
__attribute__((always_inline)) inline void segment_loop(const Segments& s, std::size_t s0,
                                                        std::size_t s1, double px,
                                                        double py, double pz, double& ux,
                                                        double& uy, double& uz) {
  const double* ax = s.ax.data();
  const double* ay = s.ay.data();
  const double* az = s.az.data();
  const double* bx = s.bx.data();
  const double* by = s.by.data();
  const double* bz = s.bz.data();
  const double* g = s.gamma.data();
  const double* c2 = s.core2.data();
  double sx = 0.0, sy = 0.0, sz = 0.0;
#pragma omp simd reduction(+ : sx, sy, sz)
  for (std::size_t i = s0; i < s1; ++i)
    segment_velocity<C, double>(ax[i], ay[i], az[i], bx[i], by[i], bz[i], g[i], c2[i], px,
                                py, pz, sx, sy, sz);
  ux += sx;
  uy += sy;
  uz += sz;
}

// One segment's velocity and its total time derivative at a target, by the chain rule
// through segment_velocity (biot_savart.hpp) term by term; "d" marks a rate. With
// r1 = p - a, r2 = p - b, r0 = b - a, c = r1 x r2, n_k = 1 / |r_k|, e = r1 n1 - r2 n2:
//   c'    = r1' x r2 + r1 x r2'              (c2 = c . c, l2 = r0 . r0, their rates 2 c .
//   c' n_k'  = -n_k^3 (r_k . r_k')               and 2 r0 . r0') proj' = r0' . e + r0 .
//   (r1' n1 + r1 n1' - r2' n2 - r2 n2') Vatistas:   q = core2 l2, factor = (c2^2 +
//   q^2)^(-1/2),
//               factor' = -factor^3 (c2 c2' + q q'),  q' = core2' l2 + core2 l2'
//   Lamb-Oseen: x = c2 / (core2 l2), factor = (1 - e^-x) / c2,
//               x' = (c2' - x (core2' l2 + core2 l2')) / (core2 l2),
//               factor' = (e^-x x' - factor c2') / c2
//   k = Gamma proj factor / (4 pi), k' = (Gamma' proj factor + Gamma (proj' factor +
//   proj factor')) / (4 pi), u += k c, u' += k' c + k c'.
// A segment of zero length (a == b: the new wake ring 0 at an event) induces nothing,
// and the formula's rate is 0/0 there (the lane's result is dropped by a select, so its
// 0/0 never reaches the sums); its limit, a growing vortex element, is
//   u' = Gamma / (4 pi) (r0' x r1) / |r1|^3 K(h),  h^2 = |r0' x r1|^2 / |r0'|^2
// (K the core factor of biot_savart.hpp), added by zero_length_rate.
template <Core C>
inline void segment_velocity_and_rate(double ax, double ay, double az, double bx,
                                      double by, double bz, double g, double core2,
                                      double adx, double ady, double adz, double bdx,
                                      double bdy, double bdz, double gd, double core2d,
                                      double px, double py, double pz, double pdx,
                                      double pdy, double pdz, double& ux, double& uy,
                                      double& uz, double& udx, double& udy, double& udz) {
  const double r1x = px - ax, r1y = py - ay, r1z = pz - az;
  const double r2x = px - bx, r2y = py - by, r2z = pz - bz;
  const double r0x = bx - ax, r0y = by - ay, r0z = bz - az;
  const double r1dx = pdx - adx, r1dy = pdy - ady, r1dz = pdz - adz;
  const double r2dx = pdx - bdx, r2dy = pdy - bdy, r2dz = pdz - bdz;
  const double r0dx = bdx - adx, r0dy = bdy - ady, r0dz = bdz - adz;
  const double cx = r1y * r2z - r1z * r2y;
  const double cy = r1z * r2x - r1x * r2z;
  const double cz = r1x * r2y - r1y * r2x;
  const double cdx = (r1dy * r2z + r1y * r2dz) - (r1dz * r2y + r1z * r2dy);
  const double cdy = (r1dz * r2x + r1z * r2dx) - (r1dx * r2z + r1x * r2dz);
  const double cdz = (r1dx * r2y + r1x * r2dy) - (r1dy * r2x + r1y * r2dx);
  const double c2 = cx * cx + cy * cy + cz * cz;
  const double c2d = 2.0 * (cx * cdx + cy * cdy + cz * cdz);
  const double l2 = r0x * r0x + r0y * r0y + r0z * r0z;
  const double l2d = 2.0 * (r0x * r0dx + r0y * r0dy + r0z * r0dz);
  const double n1 = 1.0 / std::sqrt(r1x * r1x + r1y * r1y + r1z * r1z + kTiny);
  const double n2 = 1.0 / std::sqrt(r2x * r2x + r2y * r2y + r2z * r2z + kTiny);
  const double n1d = -n1 * n1 * n1 * (r1x * r1dx + r1y * r1dy + r1z * r1dz);
  const double n2d = -n2 * n2 * n2 * (r2x * r2dx + r2y * r2dy + r2z * r2dz);
  const double ex = r1x * n1 - r2x * n2, ey = r1y * n1 - r2y * n2,
               ez = r1z * n1 - r2z * n2;
  const double edx = (r1dx * n1 + r1x * n1d) - (r2dx * n2 + r2x * n2d);
  const double edy = (r1dy * n1 + r1y * n1d) - (r2dy * n2 + r2y * n2d);
  const double edz = (r1dz * n1 + r1z * n1d) - (r2dz * n2 + r2z * n2d);
  const double proj = r0x * ex + r0y * ey + r0z * ez;
  const double projd =
      (r0dx * ex + r0dy * ey + r0dz * ez) + (r0x * edx + r0y * edy + r0z * edz);
  double factor, factord;
  if constexpr (C == Core::vatistas) {
    const double q = core2 * l2, qd = core2d * l2 + core2 * l2d;
    factor = 1.0 / std::sqrt(c2 * c2 + q * q + kTiny);
    factord = -factor * factor * factor * (c2 * c2d + q * qd);
  } else {
    const double den = l2 * core2 + kTiny;
    const double x = c2 / den;
    const double xd = (c2d - x * (l2d * core2 + l2 * core2d)) / den;
    const double cden = c2 + kTiny;
    factor = -std::expm1(-x) / cden;
    factord = (std::exp(-x) * xd - factor * c2d) / cden;
  }
  const double k = kInvFourPi * g * proj * factor;
  const double kd =
      kInvFourPi * (gd * proj * factor + g * (projd * factor + proj * factord));
  // A segment of zero length contributes here nothing: its rate is the limit below.
  const bool zero = ax == bx && ay == by && az == bz;
  ux += zero ? 0.0 : k * cx;
  uy += zero ? 0.0 : k * cy;
  uz += zero ? 0.0 : k * cz;
  udx += zero ? 0.0 : kd * cx + k * cdx;
  udy += zero ? 0.0 : kd * cy + k * cdy;
  udz += zero ? 0.0 : kd * cz + k * cdz;
}

// The rate of a segment of zero length at a (ends moving at ad, bd): the growing vortex
// element (see above). Scalar: such segments are a few per evaluation (the new wake
// ring 0 just after an event), so they are found by a scan rather than paid for in
// every lane of the vector loop.
template <Core C>
inline void zero_length_rate(double ax, double ay, double az, double adx, double ady,
                             double adz, double bdx, double bdy, double bdz, double g,
                             double core2, double px, double py, double pz, double& udx,
                             double& udy, double& udz) {
  const double r0dx = bdx - adx, r0dy = bdy - ady, r0dz = bdz - adz;
  const double g2 = r0dx * r0dx + r0dy * r0dy + r0dz * r0dz;
  const double r1x = px - ax, r1y = py - ay, r1z = pz - az;
  const double r1n2 = r1x * r1x + r1y * r1y + r1z * r1z;
  if (g2 == 0.0 || r1n2 == 0.0) return;
  const double wx = r0dy * r1z - r0dz * r1y, wy = r0dz * r1x - r0dx * r1z,
               wz = r0dx * r1y - r0dy * r1x;
  const double h2 = (wx * wx + wy * wy + wz * wz) / g2;
  double K;
  if constexpr (C == Core::vatistas)
    K = h2 / std::sqrt(h2 * h2 + core2 * core2 + kTiny);
  else
    K = -std::expm1(-h2 / (core2 + kTiny));
  const double r1n = std::sqrt(r1n2);
  const double kz = kInvFourPi * g * K / (r1n * r1n * r1n);
  udx += kz * wx;
  udy += kz * wy;
  udz += kz * wz;
}

template <Core C>
__attribute__((always_inline)) inline void rate_loop(const Segments& s, const Segments& r,
                                                     const double* p, const double* p_dot,
                                                     double* u, double* u_dot) {
  const double *ax = s.ax.data(), *ay = s.ay.data(), *az = s.az.data();
  const double *bx = s.bx.data(), *by = s.by.data(), *bz = s.bz.data();
  const double *g = s.gamma.data(), *c2 = s.core2.data();
  const double *adx = r.ax.data(), *ady = r.ay.data(), *adz = r.az.data();
  const double *bdx = r.bx.data(), *bdy = r.by.data(), *bdz = r.bz.data();
  const double *gd = r.gamma.data(), *c2d = r.core2.data();
  const double px = p[0], py = p[1], pz = p[2];
  const double pdx = p_dot[0], pdy = p_dot[1], pdz = p_dot[2];
  double sx = 0.0, sy = 0.0, sz = 0.0, sdx = 0.0, sdy = 0.0, sdz = 0.0;
  const std::size_t n = s.n;
#pragma omp simd reduction(+ : sx, sy, sz, sdx, sdy, sdz)
  for (std::size_t i = 0; i < n; ++i)
    segment_velocity_and_rate<C>(ax[i], ay[i], az[i], bx[i], by[i], bz[i], g[i], c2[i],
                                 adx[i], ady[i], adz[i], bdx[i], bdy[i], bdz[i], gd[i],
                                 c2d[i], px, py, pz, pdx, pdy, pdz, sx, sy, sz, sdx, sdy,
                                 sdz);
  for (std::size_t i = 0; i < n; ++i)
    if (ax[i] == bx[i] && ay[i] == by[i] && az[i] == bz[i])
      zero_length_rate<C>(ax[i], ay[i], az[i], adx[i], ady[i], adz[i], bdx[i], bdy[i],
                          bdz[i], g[i], c2[i], px, py, pz, sdx, sdy, sdz);
  u[0] += sx;
  u[1] += sy;
  u[2] += sz;
  u_dot[0] += sdx;
  u_dot[1] += sdy;
  u_dot[2] += sdz;
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v3", "default"))) void velocity_and_rate_at(
    Core c, const Segments& s, const Segments& rate, const double* p, const double* p_dot,
    double* u, double* u_dot) {
  if (c == Core::vatistas)
    rate_loop<Core::vatistas>(s, rate, p, p_dot, u, u_dot);
  else
    rate_loop<Core::lamb_oseen>(s, rate, p, p_dot, u, u_dot);
}

// Two clones: AVX2 + FMA (4 doubles a vector) and the x86-64 baseline (SSE2, 2).
__attribute__((target_clones("arch=x86-64-v3", "default"))) void velocity_at(
    Core c, const Segments& s, std::size_t s0, std::size_t s1, double px, double py,
    double pz, double& ux, double& uy, double& uz) {
  if (c == Core::vatistas)
    segment_loop<Core::vatistas>(s, s0, s1, px, py, pz, ux, uy, uz);
  else
    segment_loop<Core::lamb_oseen>(s, s0, s1, px, py, pz, ux, uy, uz);
}

void induce(Core c, const Segments& s, Targets& t) {
  const std::ptrdiff_t nt = static_cast<std::ptrdiff_t>(t.n);
  // Below ~2e4 segment evaluations a parallel region costs more than it saves.
#pragma omp parallel for schedule(static) if (nt * static_cast <std::ptrdiff_t>(s.n) > \
                                              20000)
  for (std::ptrdiff_t i = 0; i < nt; ++i)
    velocity_at(c, s, 0, s.n, t.x[i], t.y[i], t.z[i], t.ux[i], t.uy[i], t.uz[i]);
}

}  // namespace uvlm
