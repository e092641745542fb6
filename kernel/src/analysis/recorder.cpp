#include "alula/kernel/recorder.hpp"

#include <cmath>

namespace alula::kernel {

Recorder::Recorder(const std::filesystem::path& dir, BuiltModel& b, const std::string& abscissa,
                   double start)
    : b_(b),
      probes_(dir / "probes.csv", abscissa, b.output.probes),
      interval_(b.output.interval),
      next_(start) {}

void Recorder::write(double x) {
  probes_.row(x, *b_.model);
  if (probes_.rows() % 64 == 0) probes_.flush();
  if (interval_ > 0.0) {
    while (next_ <= x + 1e-12 * (1.0 + std::abs(x))) next_ += interval_;
  }
}

nlohmann::json Recorder::final_values() const {
  nlohmann::json j = nlohmann::json::object();
  const auto cols = probe_columns(b_.output.probes);
  const auto vals = probe_values(b_.output.probes, *b_.model);
  for (std::size_t i = 0; i < cols.size(); ++i) j[cols[i]] = vals[i];
  return j;
}

}  // namespace alula::kernel
