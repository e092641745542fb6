// ParallelChoice: assembly passes go to the faster mode by measured wall time, and the
// choice follows a change of the machine's load (the default thread count must never be
// much slower than one thread on a shared machine).
#include <gtest/gtest.h>

#include "alula/kernel/solver/parallel_choice.hpp"

namespace {

using alula::kernel::ParallelChoice;

// Runs n passes whose wall time is serial_s or parallel_s by mode; returns how many ran
// in parallel.
long passes_in_parallel(ParallelChoice& c, long n, double serial_s, double parallel_s) {
  const long before = c.parallel_passes();
  for (long k = 0; k < n; ++k) {
    const bool p = c.parallel_next();
    c.record(p, p ? parallel_s : serial_s);
  }
  return c.parallel_passes() - before;
}

TEST(ParallelChoice, ATeamThatIsSlowerRunsOnlyItsProbes) {
  // A busy machine: the team takes ten times as long as one thread.
  ParallelChoice c;
  const long n = 640;
  const long p = passes_in_parallel(c, n, 1e-3, 1e-2);
  // The two initial timings of the team, then one re-timing every kReprobe passes.
  EXPECT_LE(p, 2 + n / ParallelChoice::kReprobe);
  EXPECT_GE(p, 2);  // it did measure the team
}

TEST(ParallelChoice, ATeamThatIsFasterRunsAlmostEveryPass) {
  ParallelChoice c;
  const long n = 640;
  const long p = passes_in_parallel(c, n, 1e-2, 6e-3);
  // All but the warm-up, two initial serial timings and the serial re-timings.
  EXPECT_GE(p, n - 3 - n / ParallelChoice::kReprobe);
}

TEST(ParallelChoice, TheChoiceFollowsTheMachinesLoad) {
  ParallelChoice c;
  passes_in_parallel(c, 320, 1e-2, 6e-3);  // idle: the team wins
  // Another job starts: the team slows down to twice one thread. The re-timings of the
  // serial mode are still at 1e-2, the team's running mean rises within a few passes.
  passes_in_parallel(c, 64, 1e-2, 2e-2);
  const long p = passes_in_parallel(c, 320, 1e-2, 2e-2);
  EXPECT_LE(p, 1 + 320 / ParallelChoice::kReprobe);
}

TEST(ParallelChoice, AlwaysModeRunsEveryPassInParallel) {
  ParallelChoice c;
  c.set_mode(ParallelChoice::Mode::Always);
  EXPECT_EQ(passes_in_parallel(c, 100, 1e-3, 1e-2), 100);
}

}  // namespace
