#include "alula/kernel/work_integrals.hpp"

namespace alula::kernel {

namespace {
bool is_work(const Probe& p) {
  return p.quantity() == "work";
}
}  // namespace

void WorkIntegrals::start(const Model& m, const State& s) {
  const EvaluationScope scope(m, s);
  integrals_.assign(probes_->size(), Integral{});
  for (std::size_t k = 0; k < probes_->size(); ++k)
    if (is_work((*probes_)[k]))
      integrals_[k] = {0.0, probe_power((*probes_)[k], m, s), s.t};
}

void WorkIntegrals::commit(const Model& m, const State& s) {
  const EvaluationScope scope(m, s);
  for (std::size_t k = 0; k < integrals_.size(); ++k) {
    if (!is_work((*probes_)[k])) continue;
    Integral& i = integrals_[k];
    const double p = probe_power((*probes_)[k], m, s);
    i.work += 0.5 * (i.power + p) * (s.t - i.time);
    i.power = p;
    i.time = s.t;
  }
}

double WorkIntegrals::value(std::size_t k, const Model& m, const State& s) const {
  if (k >= integrals_.size()) return 0.0;  // not started: the initial state
  const Integral& i = integrals_[k];
  if (s.t == i.time) return i.work;
  return i.work + 0.5 * (i.power + probe_power((*probes_)[k], m, s)) * (s.t - i.time);
}

}  // namespace alula::kernel
