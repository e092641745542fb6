// The harness's own lumped body (smoke_ida): a kernel-side contribution, not a plugin,
// so a smoke run's child still loads only the plugin under test. One instance per node
// of the conformance model gives it mass m and an isotropic rotary inertia j:
//   F = m a,  M = j w_dot   (w x (j w) = 0 for an isotropic body)
// and its commit hook records what the accepted steps did to the node (finite, how far
// it moved, how fast), which the smoke check reads back after the run.
#pragma once

#include <Eigen/Core>

#include "alula/kernel/model.hpp"
#include "alula/kernel/registry.hpp"

namespace alula::kernel::conformance {

// The type ("conformance_lumped_body": node, mass, inertia) and the plugin record it
// claims to come from ("<conformance harness>").
const TypeEntry& lumped_body_type();

struct BodyTrack {
  long commits = 0;
  double t = 0.0;                 // of the last accepted step
  bool finite = true;             // every committed node state finite
  double max_displacement = 0.0;  // |x - x0|, m
  double max_speed = 0.0;         // |v|, m/s
};

// The record of a lumped body instance; nullptr for an instance of another type.
const BodyTrack* body_track(const Instance& inst);

}  // namespace alula::kernel::conformance
