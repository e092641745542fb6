// Serial or parallel, decided by the clock: one assembly pass (all residuals, or all
// Jacobians) runs on one thread or on the OpenMP team, whichever has been faster lately.
//
// Why measured rather than decided once: on a machine shared with other jobs a parallel
// pass waits for its slowest thread, and a thread the OS has descheduled holds its chunk
// for a time slice (milliseconds), so a pass that takes a millisecond alone can take ten
// with a team; on an idle machine the same pass is faster with the team. The choice
// keeps a running mean of each mode's wall time, uses the faster, and re-times the
// other mode once every kReprobe passes, so the default thread count is never much
// slower than one thread (within about 1/kReprobe of a pass) and follows the machine's
// load during a run.
#pragma once

#include <array>
#include <chrono>

namespace alula::kernel {

class ParallelChoice {
 public:
  // Passes between two timings of the mode not in use.
  static constexpr long kReprobe = 32;
  // Measured: as above. Always: every pass on the team (tests and benchmarks of the
  // parallel path itself).
  enum class Mode { Measured, Always };

  void set_mode(Mode m) { mode_ = m; }

  // Whether the next pass should run in parallel.
  bool parallel_next() const;
  // The wall time of a pass just made in the given mode.
  void record(bool parallel, double seconds);

  long parallel_passes() const { return passes_[1]; }
  long serial_passes() const { return passes_[0]; }

 private:
  std::array<double, 2> mean_{-1.0, -1.0};  // s per pass, serial / parallel; -1 unknown
  std::array<long, 2> passes_{0, 0};
  long calls_ = 0;
  Mode mode_ = Mode::Measured;
};

// Times one pass: ParallelTimer t(choice); ...work...; (records on destruction).
class ParallelTimer {
 public:
  ParallelTimer(ParallelChoice& c, bool parallel)
      : c_(c), parallel_(parallel), t0_(std::chrono::steady_clock::now()) {}
  ParallelTimer(const ParallelTimer&) = delete;
  ParallelTimer& operator=(const ParallelTimer&) = delete;
  ~ParallelTimer() {
    c_.record(
        parallel_,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count());
  }

 private:
  ParallelChoice& c_;
  bool parallel_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace alula::kernel
