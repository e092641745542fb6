#include "alula/kernel/solver/parallel_choice.hpp"

namespace alula::kernel {

namespace {
// The first passes: one warm-up (page faults, caches, the team's creation), then both
// modes alternately until each has been timed twice.
constexpr long kWarmup = 1;
constexpr long kInitial = kWarmup + 4;
// Weight of a new timing in the running mean: recent passes count, one outlier (a
// preempted pass) does not flip the choice on its own.
constexpr double kWeight = 0.25;
}  // namespace

bool ParallelChoice::parallel_next() const {
  if (mode_ == Mode::Always) return true;
  if (calls_ < kWarmup) return false;
  if (calls_ < kInitial) return (calls_ - kWarmup) % 2 == 1;
  const bool faster_parallel = mean_[1] < mean_[0];
  // Re-time the mode not in use now and then: the machine's load changes.
  if (calls_ % kReprobe == 0) return !faster_parallel;
  return faster_parallel;
}

void ParallelChoice::record(bool parallel, double seconds) {
  const auto k = static_cast<std::size_t>(parallel);
  if (calls_ >= kWarmup)
    mean_[k] = mean_[k] < 0.0 ? seconds : (1.0 - kWeight) * mean_[k] + kWeight * seconds;
  ++passes_[k];
  ++calls_;
}

}  // namespace alula::kernel
