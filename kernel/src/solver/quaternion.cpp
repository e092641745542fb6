#include "alula/kernel/solver/quaternion.hpp"

#include "alula/rotation.hpp"

namespace alula::kernel::quat {

Vec4 from_rotation(const Mat3& R) {
  const auto q = so3::from_matrix(R);
  return {q.s, q.v[0], q.v[1], q.v[2]};
}

Vec4 rotate(const Vec4& q, const Vec3& theta) {
  const auto e = so3::from_rotation_vector(theta);
  const double s = e.s;
  const Vec3 u = e.v;
  const double q0 = q[0];
  const Vec3 qv = q.tail<3>();
  Vec4 r;
  r[0] = s * q0 - u.dot(qv);
  r.tail<3>() = s * qv + q0 * u + u.cross(qv);
  return r;
}

}  // namespace alula::kernel::quat
