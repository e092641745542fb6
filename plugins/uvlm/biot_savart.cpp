// The vectorised segment loop and the OpenMP loop over targets (biot_savart.hpp).
#include "biot_savart.hpp"

namespace uvlm {

namespace {

template <Core C>
inline void segment_loop(const Segments& s, std::size_t s0, std::size_t s1, double px,
                         double py, double pz, double& ux, double& uy, double& uz) {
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

}  // namespace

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
