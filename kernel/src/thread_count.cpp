#include "alula/kernel/thread_count.hpp"

#include <omp.h>

#include <cstdlib>
#include <string>

#include "alula/kernel/error.hpp"
#include "alula/kernel/solver/assembler.hpp"

namespace alula::kernel {

ThreadCount choose_thread_count(int requested, const Model& m) {
  ThreadCount c;
  const char* env = std::getenv("OMP_NUM_THREADS");
  if (requested > 0) {
    c = {requested, "--threads"};
  } else if (env != nullptr && *env != '\0') {
    c = {omp_get_max_threads(), "OMP_NUM_THREADS"};  // OpenMP parsed it at start-up
    // The bound of --threads: a team of 100000 crashed inside libgomp.
    if (c.threads > kMaxThreads)
      throw KernelError("OMP_NUM_THREADS=" + std::string(env) + " asks for " +
                        std::to_string(c.threads) + " threads; at most " +
                        std::to_string(kMaxThreads) +
                        " (set a smaller OMP_NUM_THREADS, or --threads N)");
  } else {
    const bool small = concurrent_assembly_work(m) < kSmallModelWork;
    c = {small ? 1 : omp_get_num_procs(), "automatic"};
  }
  omp_set_num_threads(c.threads);
  return c;
}

}  // namespace alula::kernel
