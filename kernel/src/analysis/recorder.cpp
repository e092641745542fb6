#include "alula/kernel/recorder.hpp"

#include <cmath>

#include "alula/kernel/error.hpp"

namespace alula::kernel {

namespace {

// The probe writer of a fresh run, or of a resumed one from the checkpoint's first
// fields (bytes, rows, last values).
ProbeWriter make_probes(const std::filesystem::path& file, BuiltModel& b,
                        const std::string& abscissa) {
  if (!b.control.resume) return ProbeWriter(file, abscissa, b.output.probes);
  CheckpointData& d = *b.control.resume;
  const auto bytes = static_cast<std::uint64_t>(d.get_long());
  const auto rows = static_cast<std::size_t>(d.get_long());
  return ProbeWriter(file, b.output.probes, bytes, rows, d.get_doubles());
}

}  // namespace

Recorder::Recorder(const std::filesystem::path& dir, BuiltModel& b,
                   const std::string& abscissa, double start, double end)
    : b_(b),
      probes_(make_probes(dir / "probes.csv", b, abscissa)),
      work_(b.output.probes),
      progress_(abscissa, start, end),
      interval_(b.output.interval),
      next_(start),
      vtu_next_(start) {
  if (b.output.vtu) vtu_ = std::make_unique<VtuSeries>(dir, *b.model, abscissa);
  if (b.control.resume) {
    CheckpointData& d = *b.control.resume;
    next_ = d.get_double();
    vtu_next_ = d.get_double();
    work_.load(d);
    const bool had_vtu = d.get_long() != 0;
    if (had_vtu != (vtu_ != nullptr))
      throw KernelError("checkpoint " + d.source + ": VTU output was " +
                        (had_vtu ? "on" : "off") + " in the checkpointed run");
    if (vtu_) vtu_->load(d);
  }
}

void Recorder::save(CheckpointData& d) {
  probes_.sync();
  d.put(static_cast<long long>(probes_.bytes()));
  d.put(static_cast<long long>(probes_.rows()));
  d.put(probes_.last());
  d.put(next_);
  d.put(vtu_next_);
  work_.save(d);
  d.put(static_cast<long long>(vtu_ != nullptr));
  if (vtu_) vtu_->save(d);
}

void Recorder::write(const State& s, double x, double tol) {
  if (tol < 0.0) tol = 1e-12 * (1.0 + std::abs(x));
  probes_.row(x, *b_.model, s, &work_);
  const double vi = b_.output.vtu_interval;
  if (vtu_ && (vi <= 0.0 || x >= vtu_next_ - 1e-12 * (1.0 + std::abs(x)))) {
    vtu_->write(*b_.model, s, x);
    if (vi > 0.0)
      while (vtu_next_ <= x + 1e-12 * (1.0 + std::abs(x))) vtu_next_ += vi;
  }
  if (interval_ > 0.0) {
    while (next_ <= x + tol) next_ += interval_;
  }
}

nlohmann::json Recorder::final_values() const {
  nlohmann::json j = nlohmann::json::object();
  const auto cols = probe_columns(b_.output.probes);
  const auto& vals = probes_.last();
  for (std::size_t i = 0; i < cols.size() && i < vals.size(); ++i) j[cols[i]] = vals[i];
  return j;
}

}  // namespace alula::kernel
