// Power of the forces an instance applies to its nodes, and its time integral (the
// work) for the probes of quantity "power" and "work".
//
// An instance's node rows hold what it subtracts from the balance of each node (the
// residual convention of alula/abi.h: a force F applied to the node is -F in its force
// row), so the power it delivers is
//     P = - sum over its nodes of (f_force . v + f_moment . w)
// evaluated at level 0 with the current state. For a constraint these rows are its
// reactions G^T lambda: P is the power of the prescribed motion (a driven clamp) or
// zero (a workless joint, up to the constraint drift). For a load it is the load's
// power; for an element with inertia it includes the inertial forces.
//
// The work integrates P over the accepted steps by the trapezoidal rule, second order
// like the default BDF order cap; between steps (an interpolated output point) the
// last step's value is extended by the same rule to the output time.
#pragma once

#include <cstddef>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/probes.hpp"

namespace alula::kernel {

class WorkIntegrals {
 public:
  explicit WorkIntegrals(const std::vector<Probe>& probes) : probes_(&probes) {}
  // Work 0 at state s (t = 0, consistent).
  void start(const Model& m, const State& s);
  // An accepted step ended at state s.
  void commit(const Model& m, const State& s);
  // Work of probe k (a "work" probe) at state s, at or after the last committed step.
  double value(std::size_t k, const Model& m, const State& s) const;

 private:
  struct Integral {
    double work = 0.0, power = 0.0, time = 0.0;
  };
  const std::vector<Probe>* probes_;
  std::vector<Integral> integrals_;  // one per probe (used for "work" probes only)
};

}  // namespace alula::kernel
