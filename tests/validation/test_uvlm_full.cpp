// The configs/uvlm sudden starts at their own step (Katz & Plotkin: U dt / c = 1/16,
// 160 wake rows, free wake), label "full": about 50 s each on one core.
#include <gtest/gtest.h>

#include "run_alula.hpp"
#include "uvlm_cases.hpp"

TEST(UvlmSuddenStartFull, RisesMonotonicallyToTheSteadyValue) {
  alula::test::uvlm::check_sudden_starts("");
}
