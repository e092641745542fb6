// Checkpoints of a run (issue 19; docs/output.md, Checkpoints): the whole state of an
// analysis at a scheduled point (its unknowns and their rates, the integrator's own
// state, the saved state of every instance, the aerodynamic wake among them, and where
// the outputs stood), written atomically to DIR/checkpoint.bin, from which `alula run
// --resume DIR` continues and appends to the same outputs.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "alula/kernel/model.hpp"

namespace alula::kernel {

// A checkpoint's bytes, written and read back in the same order (native byte order:
// a checkpoint is resumed on the machine kind that wrote it).
class CheckpointData {
 public:
  void put(double v) { put_raw(&v, sizeof v); }
  void put(long long v) { put_raw(&v, sizeof v); }
  void put(const std::vector<double>& v) {
    put(static_cast<long long>(v.size()));
    put_raw(v.data(), v.size() * sizeof(double));
  }
  void put(const std::string& s) {
    put(static_cast<long long>(s.size()));
    put_raw(s.data(), s.size());
  }
  void put_raw(const void* p, std::size_t n) {
    bytes_.append(static_cast<const char*>(p), n);
  }

  double get_double() {
    double v = 0.0;
    get_raw(&v, sizeof v);
    return v;
  }
  long long get_long() {
    long long v = 0;
    get_raw(&v, sizeof v);
    return v;
  }
  std::vector<double> get_doubles();
  std::string get_string();
  void get_raw(void* p, std::size_t n);

  const std::string& bytes() const { return bytes_; }
  std::string& bytes() { return bytes_; }
  // Where the data came from (errors name it).
  std::string source;

 private:
  std::string bytes_;
  std::size_t pos_ = 0;
};

// When checkpoints are written: every `every` of the abscissa (t, lambda) or every
// `every_steps` accepted steps (0: not by that measure). restart: an uninterrupted run
// restarts its integrator at each checkpoint exactly as a resumed run does, so the two
// can be compared to round-off.
struct CheckpointPolicy {
  double every = 0.0;
  long long every_steps = 0;
  bool restart = false;
  bool on() const { return every > 0.0 || every_steps > 0; }
};

// What `alula run` hands the analysis besides the model: the checkpoint policy, and the
// checkpoint to continue from (null: start at the beginning).
struct RunControl {
  CheckpointPolicy checkpoints;
  std::shared_ptr<CheckpointData> resume;
  std::string config_hash;  // recorded in each checkpoint, checked on resume
};

// DIR/checkpoint.bin, written atomically and durably (fsync) after a header naming the
// config hash and the analysis; the previous one stays until the rename.
void write_checkpoint(const std::filesystem::path& dir, const std::string& config_hash,
                      const std::string& analysis, const CheckpointData& body);
// Reads DIR/checkpoint.bin, checks its header against the config hash and analysis;
// returns the body (positioned after the header). KernelError naming the file
// otherwise.
std::shared_ptr<CheckpointData> read_checkpoint(const std::filesystem::path& dir,
                                                const std::string& config_hash,
                                                const std::string& analysis);

// The saved state of every instance that has one (state_size/save_state), in model
// order; load_instance_states restores them (load_state), checking the sizes.
void save_instance_states(const Model& m, CheckpointData& d);
void load_instance_states(const Model& m, CheckpointData& d);

// A whole State (t, lambda, every node's state, the internal unknowns and their rates),
// the static analyses' unknowns; load_state checks it has the model's sizes.
void save_state(const State& s, CheckpointData& d);
void load_state(const Model& m, CheckpointData& d, State& s);

// When the next checkpoint is due, for every analysis: the first accepted step at or
// past the next multiple of `every` of the abscissa x (time, or the load parameter's
// travel in statics), or `every_steps` accepted steps after the last checkpoint.
class CheckpointSchedule {
 public:
  // tol: how far before a scheduled point a step still counts as reaching it (a
  // dynamic run with events passes its merge tolerance).
  CheckpointSchedule(const CheckpointPolicy& p, double tol) : p_(p), tol_(tol) {}
  // From the abscissa x and step count the run starts or resumes at.
  void start(double x, long steps);
  bool due(double x, long steps) const;
  // A checkpoint was written after the step to x.
  void written(double x, long steps) {
    ++count_;
    start(x, steps);
  }
  long count() const { return count_; }  // written by this process

 private:
  CheckpointPolicy p_;
  double tol_;
  double next_ = 0.0;
  long steps_at_last_ = 0, count_ = 0;
};

}  // namespace alula::kernel
