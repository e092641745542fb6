// The MPI engine of `alula sweep` (docs/sweeps.md): `mpirun -n P alula sweep S.json`.
// Rank 0 hands out case indices one at a time to whichever rank asks, so a slow case
// does not hold back the rest; ranks 1..P-1 run each case as a child `alula run`
// process (so a case that crashes loses only itself) and ask again. Rank 0 writes
// sweep.json and the table; every rank writes only the directories of its own cases.
// A rank killed outright aborts the whole MPI job (MPI's rule): for long studies job
// arrays are the robust engine.
#include "mpi_engine.hpp"

#include <mpi.h>

#include <cstdlib>

namespace alula::app {
namespace {

constexpr int kAsk = 1, kGive = 2;

class MpiEngine : public kernel::sweep::Engine {
 public:
  MpiEngine(int rank, int size) : rank_(rank), size_(size) {}
  std::string name() const override {
    return "mpi (" + std::to_string(size_ - 1) + " worker ranks)";
  }
  bool writes_table() const override { return rank_ == 0; }
  void run(const std::vector<std::size_t>& todo,
           const std::function<void(std::size_t)>& run_case) override {
    if (rank_ == 0) {
      std::size_t next = 0;
      int stopped = 0;
      while (stopped < size_ - 1) {
        long last = 0;
        MPI_Status st;
        MPI_Recv(&last, 1, MPI_LONG, MPI_ANY_SOURCE, kAsk, MPI_COMM_WORLD, &st);
        long give = next < todo.size() ? static_cast<long>(todo[next++]) : -1;
        if (give < 0) ++stopped;
        MPI_Send(&give, 1, MPI_LONG, st.MPI_SOURCE, kGive, MPI_COMM_WORLD);
      }
    } else {
      long last = -1;
      for (;;) {
        MPI_Send(&last, 1, MPI_LONG, 0, kAsk, MPI_COMM_WORLD);
        long k = -1;
        MPI_Recv(&k, 1, MPI_LONG, 0, kGive, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (k < 0) break;
        run_case(static_cast<std::size_t>(k));
        last = k;
      }
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }

 private:
  int rank_, size_;
};

}  // namespace

bool under_mpirun() {
  // Open MPI's and the PMI launchers' environment: a plain `alula sweep` never
  // initialises MPI.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

int run_sweep_under_mpi(kernel::sweep::Options o) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  if (size < 2) {
    code = kernel::sweep::command_sweep(o);  // one rank: the local engine
  } else {
    MpiEngine engine(rank, size);
    o.engine = &engine;
    code = kernel::sweep::command_sweep(o);
  }
  // Every rank's status, so mpirun's own exit status says whether a case failed.
  int worst = code;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}

}  // namespace alula::app
