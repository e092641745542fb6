#include "alula/kernel/thread_count.hpp"

#include <omp.h>

#include <cstdlib>

#include "alula/kernel/solver/assembler.hpp"

namespace alula::kernel {

ThreadCount choose_thread_count(int requested, const Model& m) {
  ThreadCount c;
  const char* env = std::getenv("OMP_NUM_THREADS");
  if (requested > 0) {
    c = {requested, "--threads"};
  } else if (env != nullptr && *env != '\0') {
    c = {omp_get_max_threads(), "OMP_NUM_THREADS"};  // OpenMP parsed it at start-up
  } else {
    const bool small = concurrent_assembly_work(m) < kSmallModelWork;
    c = {small ? 1 : omp_get_num_procs(), "automatic"};
  }
  omp_set_num_threads(c.threads);
  return c;
}

}  // namespace alula::kernel
