// The linear axial spring between two nodes that the spring test plugins share
// (wrong_jacobian.cpp, scaled_jacobian.cpp): its force on node 2 and the exact position
// block K = dF/dx2 (no damping), as in sdk/examples/example_spring.cpp.
#pragma once

#include <alula/sdk.hpp>

namespace alula_test {

struct AxialSpring {
  alula::Vec3 F;  // force on node 2 (node 1 gets -F)
  alula::Mat3 K;  // dF/dx2 = -dF/dx1
};

inline AxialSpring axial_spring(const alula::Eval& e, double k, double L0) {
  const alula::Vec3 d = e.nodes[1].x - e.nodes[0].x;
  const double l = d.norm();
  const alula::Vec3 u = d / l;
  const alula::Mat3 P = (alula::Mat3::Identity() - u * u.transpose()) / l;
  return {k * (l - L0) * u, k * u * u.transpose() + k * (l - L0) * P};
}

// Adds the residual rows of F (node 1: -F, node 2: +F) in the residual convention of
// alula/abi.h (a row holds what the instance subtracts from the node's balance).
inline void add_spring_rows(std::span<double> f, const alula::Vec3& F) {
  alula::map3(f, alula::row_of(0, 0)) -= F;
  alula::map3(f, alula::row_of(1, 0)) += F;
}

// Adds alpha * [K -K; -K K] into the position columns.
inline void add_spring_block(const alula::JacobianWriter& jw, double alpha,
                             const alula::Mat3& K) {
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c)
      jw.add_block(alula::row_of(r, 0), alula::col_of(c, alula::kColX),
                   ((r == c) ? alpha : -alpha) * K);
}

}  // namespace alula_test
