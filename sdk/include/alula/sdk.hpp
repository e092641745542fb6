// The Alula plugin SDK: include this one header.
//   alula/abi.h           the plain-C boundary (what actually crosses)
//   alula/node.hpp        node state views and their frames
//   alula/params.hpp      parameter declarations and validated values
//   alula/host.hpp        the kernel's services
//   alula/jacobian.hpp    local numbering, Jacobian writer
//   alula/rotation.hpp    SO(3) exp/log, tangent operator and derivatives
//   alula/autodiff.hpp    forward-mode dual numbers
//   alula/ad_jacobian.hpp exact Jacobians of templated residuals
//   alula/register.hpp    registration macros and the exception shim
#pragma once

#include <algorithm>
#include <cstring>
#include <span>

#include "alula/abi.h"
#include "alula/ad_jacobian.hpp"
#include "alula/autodiff.hpp"
#include "alula/errors.hpp"
#include "alula/host.hpp"
#include "alula/instance_info.hpp"
#include "alula/jacobian.hpp"
#include "alula/node.hpp"
#include "alula/params.hpp"
#include "alula/register.hpp"
#include "alula/rigid_inertia.hpp"
#include "alula/rotation.hpp"
#include "alula/version.hpp"

namespace alula {

// The 3 entries of a residual span starting at `offset`, as an Eigen vector.
inline Eigen::Map<Vec3> map3(std::span<double> f, alula_index offset) {
  return Eigen::Map<Vec3>(f.data() + offset);
}

}  // namespace alula
