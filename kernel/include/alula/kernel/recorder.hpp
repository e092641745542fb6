// What an analysis writes at its output points: probe rows (and, when present, VTU
// frames), decimated by the output interval of the config.
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "alula/kernel/builder.hpp"
#include "alula/kernel/output.hpp"
#include "alula/kernel/probe_integrals.hpp"
#include "alula/kernel/progress.hpp"
#include "alula/kernel/vtu_series.hpp"

namespace alula::kernel {

class Recorder {
 public:
  // Resuming (b.control.resume set): the recorder's part of the checkpoint is read here
  // (it comes first), probes.csv is cut back to the checkpoint's rows and appended to,
  // and the VTU series continues its collections.
  Recorder(const std::filesystem::path& dir, BuiltModel& b, const std::string& abscissa,
           double start, double end);
  // Checkpoints: where the outputs stand (written before the rest of the analysis's
  // state); the rows so far are made durable (fsync).
  void save(CheckpointData& d);
  // Next abscissa at which output is due (interval 0: every call is due).
  double next() const { return next_; }
  bool due(double x) const {
    return interval_ <= 0.0 || x >= next_ - 1e-12 * (1.0 + std::abs(x));
  }
  // Writes state s as the output point x and advances next() past x + tol (tol < 0:
  // 1e-12 (1 + |x|); a dynamic run with events passes its merge tolerance, since its
  // rows may stand for output times that far away).
  void write(const State& s, double x, double tol = -1.0);
  std::size_t rows() const { return probes_.rows(); }
  // Dynamics: the work probes start at the initial state s, and advance with every
  // accepted step (s its end state).
  void start_time_integrals(const State& s) { work_.start(*b_.model, s); }
  void commit_step(const State& s) { work_.commit(*b_.model, s); }
  // The probe values of the last output point, by column, for summary.json (empty
  // before the first).
  nlohmann::json final_values() const;
  // The progress line on stderr (simulated time or lambda, steps, rate, ETA).
  void progress(double x, long steps) { progress_.update(x, steps); }
  void done() { progress_.done(); }

 private:
  BuiltModel& b_;
  ProbeWriter probes_;
  ProbeIntegrals work_;
  std::unique_ptr<VtuSeries> vtu_;  // when output.vtu
  Progress progress_;
  double interval_, next_, vtu_next_;
};

}  // namespace alula::kernel
