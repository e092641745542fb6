// How many threads a run's assembly gets, and why (summary.json: threads,
// threads_source).
//
//   --threads N         N (the user's choice)
//   OMP_NUM_THREADS     OpenMP's own (the environment's choice)
//   otherwise           automatic: one thread for a model whose parallel assembly work
//                       is too small for a team ever to pay, every core otherwise; the
//                       Assembler then times serial against parallel passes and keeps the
//                       faster (solver/parallel_choice.hpp), so the default is never much
//                       slower than one thread, on an idle machine or a shared one.
#pragma once

#include <string>

#include "alula/kernel/model.hpp"

namespace alula::kernel {

struct ThreadCount {
  int threads = 1;
  std::string source;  // "--threads", "OMP_NUM_THREADS" or "automatic"
};

// Local Jacobian entries per pass below which the automatic count is one thread. A
// pass that small (about ten shell4 elements, a few milliseconds at most) costs less
// than one time slice of the OS scheduler, which is what a team waits for on a busy
// machine.
constexpr long kSmallModelWork = 20000;

// The largest --threads accepted. Far above the cores of any machine this kernel runs
// on (a team larger than the cores only waits), far below where starting threads fails
// (libgomp crashed at 100000).
constexpr int kMaxThreads = 1024;

// Decides, and applies with omp_set_num_threads. requested <= 0: not given.
ThreadCount choose_thread_count(int requested, const Model& m);

}  // namespace alula::kernel
