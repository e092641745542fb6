#include "alula/kernel/recorder.hpp"

#include <cmath>

namespace alula::kernel {

Recorder::Recorder(const std::filesystem::path& dir, BuiltModel& b,
                   const std::string& abscissa, double start, double end)
    : b_(b),
      probes_(dir / "probes.csv", abscissa, b.output.probes),
      work_(b.output.probes),
      progress_(abscissa, start, end),
      interval_(b.output.interval),
      next_(start),
      vtu_next_(start) {
  if (b.output.vtu) vtu_ = std::make_unique<VtuSeries>(dir, *b.model, abscissa);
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
