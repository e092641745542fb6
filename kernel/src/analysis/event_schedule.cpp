#include "alula/kernel/analysis/event_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "alula/config/format.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"

namespace alula::kernel {

EventSchedule::EventSchedule(const Model& m, double t_end)
    : t_end_(t_end), tol_(1e-9 * std::max(std::abs(t_end), 1e-300)) {
  for (std::size_t k = 0; k < m.instances.size(); ++k)
    if (m.instances[k]->vt().next_event != nullptr) instances_.push_back(k);
  next_.assign(instances_.size(), std::numeric_limits<double>::infinity());
}

double EventSchedule::ask(const Model& m, std::size_t k, const State& s) const {
  const Instance& inst = *m.instances[instances_[k]];
  double te = std::numeric_limits<double>::infinity();
  alula_message msg{};
  check_hook(inst, inst.vt().next_event(inst.self, s.t, &te, &msg), msg, "next_event",
             &s);
  if (std::isnan(te) || te <= s.t + tol_)
    throw HookError(ALULA_FATAL, inst, "next_event",
                    "next_event(" + config::short_number(s.t) + ") returned " +
                        config::short_number(te) +
                        ": an event time must lie strictly after t (by more than " +
                        config::short_number(tol_) + " s, 1e-9 of the run)",
                    &s);
  return te;
}

void EventSchedule::call_event(const Model& m, std::size_t k, const State& s) const {
  const Instance& inst = *m.instances[k];
  if (inst.vt().event == nullptr) return;
  const InstanceEvalInput in = gather(inst, s);
  const alula_eval ev = in.eval(s.t, s.lambda, ALULA_ANALYSIS_DYNAMIC, 0);
  alula_message msg{};
  check_hook(inst, inst.vt().event(inst.self, &ev, &msg), msg, "event", &s);
}

void EventSchedule::start(const Model& m, const State& s) {
  const EvaluationScope scope(m, s);
  for (std::size_t k = 0; k < m.instances.size(); ++k) call_event(m, k, s);
  for (std::size_t k = 0; k < instances_.size(); ++k) next_[k] = ask(m, k, s);
}

double EventSchedule::next_stop(double next_output) const {
  double stop = t_end_;
  for (double te : next_) stop = std::min(stop, te);
  if (next_output < stop - tol_) return next_output;
  return stop;  // an output time within tol of an event merges into the event
}

int EventSchedule::reached(const Model& m, const State& s) {
  const EvaluationScope scope(m, s);
  int called = 0;
  for (std::size_t k = 0; k < instances_.size(); ++k) {
    if (next_[k] > s.t + tol_) continue;
    call_event(m, instances_[k], s);
    next_[k] = ask(m, k, s);
    ++called;
  }
  if (called > 0) ++reached_;
  return called;
}

void EventSchedule::save(CheckpointData& d) const {
  d.put(next_);
  d.put(static_cast<long long>(reached_));
}

void EventSchedule::load(CheckpointData& d) {
  std::vector<double> next = d.get_doubles();
  if (next.size() != next_.size())
    throw KernelError("checkpoint " + d.source + ": its event instances are not the model's");
  next_ = std::move(next);
  reached_ = static_cast<long>(d.get_long());
}

}  // namespace alula::kernel
