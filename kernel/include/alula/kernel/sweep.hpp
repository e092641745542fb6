// `alula sweep` (docs/sweeps.md): a parameter study of independent `alula run` cases,
// run by one of several engines behind one interface (a pool of local worker processes,
// MPI ranks handed cases by rank 0, or one case per batch-system array task), and one
// table of the collected results (sweep.csv).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace alula::kernel::sweep {

// What an engine is asked: run these cases (indices into the study), each by calling
// run_case(index), which starts the case's own `alula run` process and waits for it.
// done(index) is called when a case has ended, in the process that ran it.
class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string name() const = 0;
  // Runs every index of `todo`; returns when all have ended. run_case is thread-safe
  // with respect to other cases (each writes its own directory only).
  virtual void run(const std::vector<std::size_t>& todo,
                   const std::function<void(std::size_t)>& run_case) = 0;
  // Whether this process writes sweep.json and the table (MPI: rank 0 only).
  virtual bool writes_table() const { return true; }
};

// N cases at a time as child processes of this one.
std::unique_ptr<Engine> local_engine(int workers);

struct Options {
  std::string sweep_file;
  std::filesystem::path output_dir;  // empty: out/<sweep file stem>
  int workers = 0;                   // local engine; 0: the number of cores
  long case_index = -1;              // >= 0: run that case only (job arrays)
  std::filesystem::path collect;     // non-empty: build the table of DIR, run nothing
  Engine* engine = nullptr;          // set by the caller (MPI); null: local
};

int command_sweep(const Options& o);

}  // namespace alula::kernel::sweep
