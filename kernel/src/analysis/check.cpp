#include <cmath>

#include "alula/kernel/analysis.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/output.hpp"

using nlohmann::json;

namespace alula::kernel {

AnalysisResult run_analysis(BuiltModel& b, const std::filesystem::path& dir) {
  if (b.analysis.type == "check") return run_check(b, dir);
  if (b.analysis.type == "static") return run_static(b, dir);
  if (b.analysis.type == "dynamic") return run_dynamic(b, dir);
  if (b.analysis.type == "eigen") return run_eigen(b, dir);
  throw KernelError("internal: analysis type '" + b.analysis.type + "' has no solver");
}

AnalysisResult run_check(BuiltModel& b, const std::filesystem::path& dir) {
  const Model& m = *b.model;
  AnalysisResult r;
  const CheckSettings& settings = b.analysis.get<CheckSettings>();
  State st = m.reference_state();
  st.t = settings.time;
  st.lambda = settings.lambda;
  const EvaluationScope scope(m, st);

  ProbeWriter probes(dir / "probes.csv", "lambda", b.output.probes);
  json per = json::array();
  long residual_calls = 0, jacobian_calls = 0;
  Eigen::VectorXd f;
  Eigen::MatrixXd J;
  for (const auto& inst : m.instances) {
    if (inst->kind() != ALULA_KIND_CONTRIBUTION && inst->kind() != ALULA_KIND_CONSTRAINT)
      continue;
    const InstanceEvalInput in = gather(*inst, st);
    const alula_eval ev = in.eval(st.t, st.lambda, ALULA_ANALYSIS_CHECK, 0);
    try {
      instance_residual(*inst, ev, f);
      ++residual_calls;
      instance_jacobian(*inst, ev, 1.0, 0.0, J);
      ++jacobian_calls;
    } catch (const HookError& e) {
      r.ok = false;
      r.reason = e.what();
      r.where = e.where();
      r.where["time"] = st.t;
      r.where["lambda"] = st.lambda;
      break;
    }
    if (!f.allFinite()) {
      r.ok = false;
      r.reason = inst->describe() + ": residual is not finite at the reference state";
      r.where = {{"instance", inst->label}, {"pointer", inst->pointer}};
      break;
    }
    per.push_back({{"label", inst->label},
                   {"type", inst->type_name()},
                   {"residual_norm", f.norm()},
                   {"jacobian_norm", J.norm()}});
  }
  const std::vector<double>& vals = probes.row(st.lambda, m, st);
  r.statistics = {{"residual_evaluations", residual_calls},
                  {"jacobian_evaluations", jacobian_calls}};
  const auto cols = probe_columns(b.output.probes);
  for (std::size_t i = 0; i < cols.size(); ++i) r.final_probes[cols[i]] = vals[i];
  r.details = {{"instances", per}};
  return r;
}

}  // namespace alula::kernel
