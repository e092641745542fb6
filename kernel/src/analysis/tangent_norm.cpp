#include "alula/kernel/analysis/tangent_norm.hpp"

#include <cmath>

namespace alula::kernel {

namespace {

const TangentNorm* g_active = nullptr;

double wrms_norm(N_Vector x, N_Vector w) {
  return g_active->wrms(NV_DATA_S(x), NV_DATA_S(w), nullptr, NV_LENGTH_S(x));
}
double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return g_active->wrms(NV_DATA_S(x), NV_DATA_S(w), NV_DATA_S(id), NV_LENGTH_S(x));
}

}  // namespace

TangentNorm::TangentNorm(const DofMap& d)
    : d_(d),
      in_quaternion_(static_cast<std::size_t>(d.n), 0),
      direction_(4 * d.nodes.size(), 0.0),
      norm_weight_(d.nodes.size(), 0.0) {
  for (const NodeDofs& nd : d.nodes)
    for (int c = 0; c < 4; ++c) in_quaternion_[static_cast<std::size_t>(nd.rot + c)] = 1;
  for (std::size_t k = 0; k < d.nodes.size(); ++k) direction_[4 * k] = 1.0;
}

TangentNorm::~TangentNorm() {
  if (g_active == this) g_active = nullptr;
}

void TangentNorm::install(N_Vector y) {
  g_active = this;
  y->ops->nvwrmsnorm = &wrms_norm;
  y->ops->nvwrmsnormmask = &wrms_norm_mask;
}

void TangentNorm::update(const DynamicSettings& s, const double* y) {
  for (std::size_t k = 0; k < d_.nodes.size(); ++k) {
    const double* q = y + d_.nodes[k].rot;
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(n > 0.0) || !std::isfinite(n)) continue;  // keep the last direction
    for (int c = 0; c < 4; ++c)
      direction_[4 * k + static_cast<std::size_t>(c)] = q[c] / n;
    norm_weight_[k] = 1.0 / (n * (s.rtol + s.atol_rotation));
  }
}

double TangentNorm::wrms(const double* x, const double* w, const double* id,
                         long n) const {
  double sum = 0.0;
  for (long i = 0; i < n; ++i) {
    if (in_quaternion_[static_cast<std::size_t>(i)] != 0) continue;
    if (id != nullptr && !(id[i] > 0.0)) continue;
    const double e = x[i] * w[i];
    sum += e * e;
  }
  for (std::size_t k = 0; k < d_.nodes.size(); ++k) {
    const alula_index r = d_.nodes[k].rot;
    if (id != nullptr && !(id[r] > 0.0)) continue;
    const double* u = &direction_[4 * k];
    const double par = x[r] * u[0] + x[r + 1] * u[1] + x[r + 2] * u[2] + x[r + 3] * u[3];
    double perp2 = 0.0;
    for (int c = 0; c < 4; ++c) {
      const double p = x[r + c] - par * u[c];
      perp2 += p * p;
    }
    const double wt = w[r];  // the angle weight, the same for the four entries
    sum += wt * wt * perp2 + norm_weight_[k] * norm_weight_[k] * par * par;
  }
  return std::sqrt(sum / static_cast<double>(n));
}

}  // namespace alula::kernel
