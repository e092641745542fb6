#include "alula/kernel/analysis/error_test.hpp"

#include <algorithm>
#include <cmath>

namespace alula::kernel {

void error_test_vectors(const DofMap& d, const DynamicSettings& s, double* id,
                        double* at) {
  using Rates = DynamicSettings::RatesInErrorTest;
  const bool index3 = d.layout == Layout::DynamicIndex3;
  const bool test_v = !index3 && s.rates_in_error_test != Rates::None;
  const bool test_w = !index3 && s.rates_in_error_test == Rates::All;
  for (alula_index i = 0; i < d.n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    switch (d.kind[k]) {
      case DofKind::Position:
        id[i] = 1;
        at[i] = s.atol_position;
        break;
      case DofKind::Quaternion:
        id[i] = 1;
        at[i] = s.atol_rotation;
        break;
      case DofKind::Velocity:
        id[i] = test_v ? 1 : 0;
        at[i] = s.atol_velocity;
        break;
      case DofKind::AngularVelocity:
        id[i] = test_w ? 1 : 0;
        at[i] = s.atol_angular_velocity;
        break;
      case DofKind::InternalDifferential:
        id[i] = 1;
        at[i] = s.atol_internal * d.scale[k];
        break;
      case DofKind::InternalAlgebraic:
        id[i] = 0;
        at[i] = s.atol_internal * d.scale[k];
        break;
      default:  // multipliers: excluded from the test
        id[i] = 0;
        at[i] = 1.0;
        break;
    }
  }
}

void error_weights(const DofMap& d, const DynamicSettings& s, const double* atol,
                   const double* y, double* ewt) {
  for (alula_index i = 0; i < d.n; ++i)
    if (d.kind[static_cast<std::size_t>(i)] != DofKind::Quaternion)
      ewt[i] = 1.0 / (s.rtol * std::abs(y[i]) + atol[i]);
  for (const NodeDofs& nd : d.nodes) {
    const double* q = y + nd.rot;
    const double u = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double norm = std::hypot(q[0], u);
    const double angle = 2.0 * std::atan2(u, std::abs(q[0]));  // in [0, pi]
    const double w = 2.0 / (std::max(norm, 1e-300) * (s.rtol * angle + s.atol_rotation));
    for (int c = 0; c < 4; ++c) ewt[nd.rot + c] = w;
  }
}

}  // namespace alula::kernel
