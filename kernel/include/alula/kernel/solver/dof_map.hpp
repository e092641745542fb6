// Numbering of the unknowns and equations of one analysis.
//
// Every unknown owns one equation row of the same index, so the Jacobian has a
// structurally natural diagonal:
//
//   dynamic (IDA), per node   x (3)  kinematics  x' - v [+ reactions of mu] = 0
//                             q (4)  kinematics  q' - 1/2 (0, w) (x) q [+ mu] = 0
//                             v (3)  force balance (sum of the instances' rows)
//                             w (3)  moment balance
//   static, per node          x (3)      force balance
//                             theta (3)  moment balance (a rotation increment)
//   per contribution          its internal unknowns and equations
//   per constraint            multipliers lambda, rows g = 0 (index 3 scaled by cj)
//   per constraint, GGL only  multipliers mu, rows dg/dt = 0
#pragma once

#include <cstdint>
#include <vector>

#include "alula/abi.h"
#include "alula/kernel/model.hpp"

namespace alula::kernel {

enum class Layout { Static, DynamicGGL, DynamicIndex3 };

enum class DofKind : std::uint8_t {
  Position,
  Quaternion,
  Rotation,  // static rotation increment
  Velocity,
  AngularVelocity,
  InternalDifferential,
  InternalAlgebraic,
  Multiplier,
};

struct NodeDofs {
  alula_index x = -1, rot = -1, v = -1, w = -1;  // first index of each group
};

struct DofMap {
  Layout layout = Layout::Static;
  alula_index n = 0;
  std::vector<NodeDofs> nodes;
  std::vector<alula_index> first_internal;  // per instance (-1 if none)
  std::vector<alula_index> first_mu;        // per instance, GGL constraints only
  std::vector<DofKind> kind;                // per unknown
  std::vector<double> scale;  // per unknown: tolerance scale (internal_scale)

  bool dynamic() const { return layout != Layout::Static; }
  static DofMap build(const Model& m, Layout layout);
};

const char* layout_name(Layout l);

}  // namespace alula::kernel
