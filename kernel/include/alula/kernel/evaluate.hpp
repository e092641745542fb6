// Calling one instance's hooks through the C boundary with the model's current state,
// turning a non-OK status into an error that names the instance.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "alula/kernel/error.hpp"
#include "alula/kernel/model.hpp"

namespace alula::kernel {

// Raised when a plugin hook returns ALULA_RECOVERABLE or ALULA_FATAL.
class HookError : public KernelError {
 public:
  HookError(alula_status s, const std::string& what) : KernelError(what), status(s) {}
  alula_status status;
};

// Gathers the node states and internal unknowns an instance sees.
struct InstanceEvalInput {
  std::vector<alula_node_state> nodes;
  std::vector<double> q, q_dot;
  alula_eval eval(double t, double lambda, int analysis, int level) const;
};
InstanceEvalInput gather(const Instance& inst, const Model& m);

// Residual of one instance (6 nn + ni entries).
void instance_residual(const Instance& inst, const alula_eval& ev, Eigen::VectorXd& f);

// Dense local Jacobian alpha dF/dy + beta dF/dy' (rows x 12 nn + ni). Entries outside
// the declared pattern or the local range are errors naming instance, row and column.
void instance_jacobian(const Instance& inst, const alula_eval& ev, double alpha,
                       double beta, Eigen::MatrixXd& J);

}  // namespace alula::kernel
