// Event times of a dynamic run: the times at which instances need an accepted step to
// end (ABI 1.1 next_event), merged with the output times, and the event hooks called
// when they are reached.
//
// An instance names its own grid (uvlm: n dt from an integer n); the kernel never adds
// up intervals. Times closer than 1e-9 of the run's length are one stop (no sliver
// step), and where an event time and an output time merge the event's time is kept.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "alula/kernel/checkpoint.hpp"
#include "alula/kernel/model.hpp"

namespace alula::kernel {

class EventSchedule {
 public:
  EventSchedule(const Model& m, double t_end);
  // No instance names events: the run keeps IDA's free stepping and interpolated rows.
  bool empty() const { return instances_.empty(); }
  // Two times closer than this are the same stop.
  double tolerance() const { return tol_; }
  // The start of the run at the consistent initial state s: every event hook once, then
  // each instance's first event.
  void start(const Model& m, const State& s);
  // The next time an accepted step must end: the earliest of t_end, the instances'
  // next events and `next_output` (infinity when rows are not on a grid).
  double next_stop(double next_output = std::numeric_limits<double>::infinity()) const;
  // An accepted step ended at s.t: calls the event hooks of the instances whose event
  // it is (after the caller's output rows and commit) and asks them for the next one.
  // Returns how many hooks it called.
  int reached(const Model& m, const State& s);
  long events_reached() const { return reached_; }
  // Checkpoints: the instances' next event times (resume does not call start()).
  void save(CheckpointData& d) const;
  void load(CheckpointData& d);

 private:
  double ask(const Model& m, std::size_t k, const State& s) const;
  void call_event(const Model& m, std::size_t k, const State& s) const;
  std::vector<std::size_t> instances_;  // indices into Model::instances with next_event
  std::vector<double> next_;            // their next event times
  double t_end_, tol_;
  long reached_ = 0;
};

}  // namespace alula::kernel
