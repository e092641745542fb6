// Time integrals the probes record in dynamics: the work of a "work" probe and the
// integral of any probe with "integral": true.
//
// Work. An instance's node rows hold what it subtracts from the balance of each node
// (the residual convention of alula/abi.h: a force F applied to the node is -F in its
// force row), so the power it delivers is
//     P = - sum over its nodes of (f_force . v + f_moment . w)
// evaluated at level 0 with the current state. For a constraint these rows are its
// reactions G^T lambda: P is the power of the prescribed motion (a driven clamp) or
// zero (a workless joint, up to the constraint drift). For a load it is the load's
// power; for an element with inertia it includes the inertial forces. The work is the
// integral of P (before the probe's scale).
//
// Integral probes integrate their own columns (after the scale): a cycle mean of a
// force is the difference of its integral over the cycle divided by the period, read
// exactly from two rows, however coarse the output interval (output rows sample an
// oscillating force; the integral sees every accepted step).
//
// Both integrate over the accepted steps by the trapezoidal rule, second order like the
// default BDF order cap; between steps (an interpolated output point) the last step's
// value is extended by the same rule to the output time.
#pragma once

#include <cstddef>
#include <vector>

#include "alula/kernel/checkpoint.hpp"
#include "alula/kernel/model.hpp"
#include "alula/kernel/probes.hpp"

namespace alula::kernel {

class ProbeIntegrals {
 public:
  explicit ProbeIntegrals(const std::vector<Probe>& probes) : probes_(&probes) {}
  // Integrals 0 at state s (t = 0, consistent).
  void start(const Model& m, const State& s);
  // An accepted step ended at state s.
  void commit(const Model& m, const State& s);
  // The integrals of probe k (a "work" probe: one value; an integral probe: one per
  // column) at state s, at or after the last committed step; zeros before start.
  std::vector<double> value(std::size_t k, const Model& m, const State& s) const;
  // Checkpoints: the integrals and integrands so far.
  void save(CheckpointData& d) const;
  void load(CheckpointData& d);

 private:
  struct Integral {
    std::vector<double> sum, integrand;  // the integral and the integrand at `time`
    double time = 0.0;
  };
  // The integrand of probe k at s: the power of a work probe, the columns of another.
  std::vector<double> integrand(std::size_t k, const Model& m, const State& s) const;
  const std::vector<Probe>* probes_;
  std::vector<Integral> integrals_;  // one per probe (empty for the others)
};

}  // namespace alula::kernel
