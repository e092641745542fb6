#include "readers.hpp"

#include <Eigen/Geometry>

namespace alula::kernel::detail {

Eigen::Vector3d read_vec3(const nlohmann::json& j, const config::Where& at,
                          const config::Constants& c) {
  if (!j.is_array() || j.size() != 3) at.fail("expected an array of 3 numbers");
  Eigen::Vector3d v;
  for (std::size_t k = 0; k < 3; ++k)
    v[static_cast<Eigen::Index>(k)] = c.number(j[k], at.child(k));
  return v;
}

Eigen::Matrix3d frame_from_x_y(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                               const config::Where& at) {
  const Eigen::Vector3d z = x.cross(y);
  // Relative test: nearly parallel axes would give a frame dominated by rounding.
  if (x.norm() == 0.0 || z.norm() <= 1e-12 * x.norm() * y.norm())
    at.fail("x and y must be non-zero and not parallel");
  Eigen::Matrix3d R;
  R.col(0) = x.normalized();
  R.col(2) = z.normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

}  // namespace alula::kernel::detail
