// Calling one instance's hooks through the C boundary at a given state (the caller binds
// it with an EvaluationScope for the host services), turning a non-OK status into an
// error that names the instance.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "alula/kernel/error.hpp"
#include "alula/kernel/model.hpp"

namespace alula::kernel {

// Raised when a plugin hook returns ALULA_RECOVERABLE or ALULA_FATAL, or gives what
// the kernel cannot use (a non-finite residual, an entry outside its range). what() is
// "<instance description>: <detail>"; the fields say where, for summary.json's
// "where", without parsing the message.
class HookError : public KernelError {
 public:
  // `at`: the state of the evaluation (its time and load parameter), if any.
  HookError(alula_status s, const Instance& inst, std::string hook,
            const std::string& detail, const State* at = nullptr);
  alula_status status;
  std::string instance;  // label
  std::string pointer;   // JSON pointer of the instance's config object
  std::string hook;      // residual, jacobian, commit, energy, ...
  std::optional<double> t, lambda;
  // {"instance", "pointer", "hook", "time", "lambda"} (those known).
  nlohmann::json where() const;
};

// Throws HookError when `s` is not ALULA_OK: "<hook> returned recoverable|fatal
// [(t = .., lambda = ..)]: <the plugin's message>".
void check_hook(const Instance& inst, alula_status s, const alula_message& msg,
                const char* hook, const State* at = nullptr);

// Gathers the node states and internal unknowns an instance sees in state `s`.
struct InstanceEvalInput {
  std::vector<alula_node_state> nodes;
  std::vector<double> q, q_dot;
  alula_eval eval(double t, double lambda, int analysis, int level) const;
};
InstanceEvalInput gather(const Instance& inst, const State& s);

// Residual of one instance (6 nn + ni entries).
void instance_residual(const Instance& inst, const alula_eval& ev, Eigen::VectorXd& f);

// Dense local Jacobian alpha dF/dy + beta dF/dy' (rows x 12 nn + ni). Entries outside
// the declared pattern or the local range are errors naming instance, row and column.
void instance_jacobian(const Instance& inst, const alula_eval& ev, double alpha,
                       double beta, Eigen::MatrixXd& J);

}  // namespace alula::kernel
