#include "alula/kernel/evaluate.hpp"

#include <set>

#include "alula/config/format.hpp"

namespace alula::kernel {

alula_eval InstanceEvalInput::eval(double t, double lambda, int analysis,
                                   int level) const {
  alula_eval e{};
  e.t = t;
  e.lambda = lambda;
  e.analysis = analysis;
  e.level = level;
  e.n_nodes = static_cast<alula_index>(nodes.size());
  e.nodes = nodes.data();
  e.n_internal = static_cast<alula_index>(q.size());
  e.q = q.data();
  e.q_dot = q_dot.data();
  return e;
}

InstanceEvalInput gather(const Instance& inst, const State& s) {
  InstanceEvalInput in;
  for (alula_index k = 0; k < inst.info.n_nodes; ++k)
    in.nodes.push_back(s.nodes[static_cast<std::size_t>(inst.info.nodes[k])]);
  const std::size_t ni = static_cast<std::size_t>(inst.info.n_internal);
  in.q.assign(s.q_of(inst), s.q_of(inst) + ni);
  in.q_dot.assign(s.q_dot_of(inst), s.q_dot_of(inst) + ni);
  return in;
}

HookError::HookError(alula_status s, const Instance& inst, std::string hook_name,
                     const std::string& detail, const State* at)
    : KernelError(inst.describe() + ": " + detail),
      status(s),
      instance(inst.label),
      pointer(inst.pointer),
      hook(std::move(hook_name)) {
  if (at != nullptr) {
    t = at->t;
    lambda = at->lambda;
  }
}

nlohmann::json HookError::where() const {
  nlohmann::json w = {{"instance", instance}, {"pointer", pointer}, {"hook", hook}};
  if (t) w["time"] = *t;
  if (lambda) w["lambda"] = *lambda;
  return w;
}

void check_hook(const Instance& inst, alula_status s, const alula_message& msg,
                const char* hook, const State* at) {
  if (s == ALULA_OK) return;
  std::string when;
  if (at != nullptr)
    when = " (t = " + config::short_number(at->t) +
           ", lambda = " + config::short_number(at->lambda) + ")";
  throw HookError(s, inst, hook,
                  std::string(hook) + " returned " +
                      (s == ALULA_RECOVERABLE ? "recoverable" : "fatal") + when + ": " +
                      (msg.text[0] != '\0' ? msg.text : "no message"),
                  at);
}

namespace {

struct DenseWriter {
  const Instance* inst;
  Eigen::MatrixXd* J;
  const std::set<std::pair<alula_index, alula_index>>* pattern;  // null: dense
  std::string error;

  void put(alula_index r, alula_index c, double v) {
    if (!error.empty()) return;
    if (r < 0 || r >= J->rows() || c < 0 || c >= J->cols()) {
      error = "Jacobian entry (" + std::to_string(r) + ", " + std::to_string(c) +
              ") outside the local range " + std::to_string(J->rows()) + " x " +
              std::to_string(J->cols());
      return;
    }
    if (pattern != nullptr && v != 0.0 && pattern->count({r, c}) == 0) {
      error = "Jacobian entry (" + std::to_string(r) + ", " + std::to_string(c) +
              ") outside the declared sparsity pattern";
      return;
    }
    (*J)(r, c) += v;
  }
  static void add(void* ctx, alula_index r, alula_index c, alula_real v) {
    static_cast<DenseWriter*>(ctx)->put(r, c, v);
  }
  static void add_block(void* ctx, alula_index r0, alula_index c0, alula_index nr,
                        alula_index nc, const alula_real* values, alula_index ld) {
    auto* w = static_cast<DenseWriter*>(ctx);
    for (alula_index j = 0; j < nc; ++j)
      for (alula_index i = 0; i < nr; ++i) w->put(r0 + i, c0 + j, values[i + j * ld]);
  }
};

}  // namespace

void instance_residual(const Instance& inst, const alula_eval& ev, Eigen::VectorXd& f) {
  f.setZero(inst.n_rows());
  alula_message msg{};
  check_hook(inst, inst.vt().residual(inst.self, &ev, f.data(), &msg), msg, "residual");
}

void instance_jacobian(const Instance& inst, const alula_eval& ev, double alpha,
                       double beta, Eigen::MatrixXd& J) {
  J.setZero(inst.n_rows(), inst.n_cols());
  std::set<std::pair<alula_index, alula_index>> pattern;
  if (inst.info.n_pattern >= 0)
    for (alula_index k = 0; k < inst.info.n_pattern; ++k)
      pattern.insert({inst.info.pattern_rows[k], inst.info.pattern_cols[k]});
  DenseWriter w{&inst, &J, inst.info.n_pattern >= 0 ? &pattern : nullptr, {}};
  alula_jacobian_writer jw{&w, &DenseWriter::add, &DenseWriter::add_block};
  alula_message msg{};
  check_hook(inst, inst.vt().jacobian(inst.self, &ev, alpha, beta, &jw, &msg), msg,
             "jacobian");
  if (!w.error.empty()) throw HookError(ALULA_FATAL, inst, "jacobian", w.error);
}

}  // namespace alula::kernel
