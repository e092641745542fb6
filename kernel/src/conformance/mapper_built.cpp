#include "mapper_built.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "alula/kernel/error.hpp"

namespace alula::kernel::conformance {

BuiltMapper build_on(const TypeEntry& e, const MapperCloud& c) {
  BuiltMapper b{make_fixture(e), c, "", {}};
  try {
    mapper_build(b.mapper(), c.x_s, c.x_a);
  } catch (const std::exception& ex) {
    // The mapper's own words: without the kernel's prefix naming the instance, type
    // and plugin file (the report line names the type already).
    b.refused = ex.what();
    const std::string marker = "mapper_build returned ";
    const std::size_t at = b.refused.find(marker);
    if (at != std::string::npos) {
      const std::size_t colon = b.refused.find(": ", at);
      if (colon != std::string::npos) b.refused = b.refused.substr(colon + 2);
    }
    if (b.refused.empty()) b.refused = "(an empty message)";
  }
  if (b.refused.empty()) b.order = mapper_order(b.mapper());
  return b;
}

Eigen::MatrixXd matrix_of_apply(Instance& m, const MapperCloud& c) {
  Eigen::MatrixXd H(c.n_a(), c.n_s());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(c.x_s.size());
  for (Eigen::Index j = 0; j < c.n_s(); ++j) {
    u[3 * j] = 1.0;
    const Eigen::VectorXd col = mapper_apply(m, u, c.n_a());
    u[3 * j] = 0.0;
    for (Eigen::Index p = 0; p < c.n_a(); ++p) {
      // (A non-finite weight times a zero is NaN: left for the caller to report.)
      const bool mixed = (std::isfinite(col[3 * p + 1]) && col[3 * p + 1] != 0.0) ||
                         (std::isfinite(col[3 * p + 2]) && col[3 * p + 2] != 0.0);
      if (mixed)
        throw KernelError(
            "apply mixes coordinates: a unit x field on support point " +
            std::to_string(j) + " moves aero point " + std::to_string(p) +
            " in y or z (the weights must be scalar, the same for x, y, z)");
      H(p, j) = col[3 * p];
    }
  }
  return H;
}

int declared_order(const BuiltMapper& b) {
  return b.order.has ? b.order.declared : 0;
}

int tested_order(const BuiltMapper& b) {
  const int d = declared_order(b);
  if (b.cloud.tag != "beam" || !b.order.has) return d;
  return std::min(d, std::max(b.order.built, std::min(d, 1)));
}

}  // namespace alula::kernel::conformance
