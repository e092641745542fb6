#include "alula/kernel/work_integrals.hpp"

#include <Eigen/Core>

#include "alula/kernel/evaluate.hpp"

namespace alula::kernel {
namespace {

double instance_power(const Instance& inst, const Model& m) {
  const InstanceEvalInput in = gather(inst, m);
  Eigen::VectorXd f;
  instance_residual(inst, in.eval(m.time, m.lambda, ALULA_ANALYSIS_DYNAMIC, 0), f);
  double p = 0.0;
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    const alula_node_state& s = in.nodes[n];
    const Eigen::Index r = 6 * static_cast<Eigen::Index>(n);
    for (int i = 0; i < 3; ++i) p -= f[r + i] * s.v[i] + f[r + 3 + i] * s.w[i];
  }
  return p;
}

}  // namespace

double probe_power(const Probe& p, const Model& m) {
  double sum = 0.0;
  for (std::size_t k : p.instances) sum += instance_power(*m.instances[k], m);
  return sum;
}

void WorkIntegrals::start(const Model& m) {
  integrals_.assign(probes_->size(), Integral{});
  for (std::size_t k = 0; k < probes_->size(); ++k)
    if ((*probes_)[k].quantity == "work")
      integrals_[k] = {0.0, probe_power((*probes_)[k], m), m.time};
}

void WorkIntegrals::commit(const Model& m) {
  for (std::size_t k = 0; k < integrals_.size(); ++k) {
    if ((*probes_)[k].quantity != "work") continue;
    Integral& i = integrals_[k];
    const double p = probe_power((*probes_)[k], m);
    i.work += 0.5 * (i.power + p) * (m.time - i.time);
    i.power = p;
    i.time = m.time;
  }
}

double WorkIntegrals::value(std::size_t k, const Model& m) const {
  if (k >= integrals_.size()) return 0.0;  // not started: the initial state
  const Integral& i = integrals_[k];
  if (m.time == i.time) return i.work;
  return i.work + 0.5 * (i.power + probe_power((*probes_)[k], m)) * (m.time - i.time);
}

}  // namespace alula::kernel
