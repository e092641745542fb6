#include "alula/kernel/probe_integrals.hpp"

#include "alula/kernel/evaluate.hpp"

namespace alula::kernel {

namespace {
bool integrated(const Probe& p) {
  return p.integral || p.quantity() == "work";
}
}  // namespace

std::vector<double> ProbeIntegrals::integrand(std::size_t k, const Model& m,
                                              const State& s) const {
  const Probe& p = (*probes_)[k];
  if (p.quantity() == "work") return {probe_power(p, m, s)};
  return probe_columns_at(p, ProbeContext{m, s, nullptr, k});
}

void ProbeIntegrals::start(const Model& m, const State& s) {
  const EvaluationScope scope(m, s);
  integrals_.assign(probes_->size(), Integral{});
  for (std::size_t k = 0; k < probes_->size(); ++k) {
    if (!integrated((*probes_)[k])) continue;
    Integral& i = integrals_[k];
    i.integrand = integrand(k, m, s);
    i.sum.assign(i.integrand.size(), 0.0);
    i.time = s.t;
  }
}

void ProbeIntegrals::commit(const Model& m, const State& s) {
  const EvaluationScope scope(m, s);
  for (std::size_t k = 0; k < integrals_.size(); ++k) {
    if (!integrated((*probes_)[k])) continue;
    Integral& i = integrals_[k];
    const std::vector<double> f = integrand(k, m, s);
    for (std::size_t c = 0; c < f.size(); ++c)
      i.sum[c] += 0.5 * (i.integrand[c] + f[c]) * (s.t - i.time);
    i.integrand = f;
    i.time = s.t;
  }
}

std::vector<double> ProbeIntegrals::value(std::size_t k, const Model& m,
                                          const State& s) const {
  const Probe& p = (*probes_)[k];
  if (k >= integrals_.size())  // not started: the initial state
    return std::vector<double>(p.quantity() == "work" ? 1 : p.width(), 0.0);
  const Integral& i = integrals_[k];
  if (s.t == i.time) return i.sum;
  std::vector<double> v = i.sum;
  const std::vector<double> f = integrand(k, m, s);
  for (std::size_t c = 0; c < f.size(); ++c)
    v[c] += 0.5 * (i.integrand[c] + f[c]) * (s.t - i.time);
  return v;
}

void ProbeIntegrals::save(CheckpointData& d) const {
  d.put(static_cast<long long>(integrals_.size()));
  for (const auto& i : integrals_) {
    d.put(i.sum);
    d.put(i.integrand);
    d.put(i.time);
  }
}

void ProbeIntegrals::load(CheckpointData& d) {
  integrals_.resize(static_cast<std::size_t>(d.get_long()));
  for (auto& i : integrals_) {
    i.sum = d.get_doubles();
    i.integrand = d.get_doubles();
    i.time = d.get_double();
  }
}

}  // namespace alula::kernel
