// One point of an analysis: the time, the load parameter, every node's kinematics and
// every instance's internal unknowns (with their rates).
//
// The state is the solver's: an analysis owns its iterate (a static solver the point
// it is converging, IDA's callbacks the state unpacked from y, y'), and hands it to the
// assembler, the commit hooks and the output as a read-only view. The model holds no
// state of its own. While a plugin hook runs, the host services (node_state, time,
// load_parameter) read the state the hook was called with, bound by an EvaluationScope,
// so a plugin that reads a node that is not its own sees the same iterate as its own
// nodes, by construction.
#pragma once

#include <cstddef>
#include <vector>

#include "alula/abi.h"

namespace alula::kernel {

class Model;
struct Instance;

struct State {
  double t = 0.0;
  double lambda = 0.0;
  std::vector<alula_node_state> nodes;  // per model node
  // Internal unknowns of every instance, concatenated in instance order
  // (Instance::q_first), and their rates.
  std::vector<double> q, q_dot;

  double* q_of(const Instance& inst);
  const double* q_of(const Instance& inst) const;
  double* q_dot_of(const Instance& inst);
  const double* q_dot_of(const Instance& inst) const;
};

// Binds `s` as the state the host services report for the lifetime of the scope
// (scopes nest: the previous binding is restored). Every call of a plugin hook that
// reads the kinematics runs inside one.
class EvaluationScope {
 public:
  EvaluationScope(const Model& m, const State& s);
  ~EvaluationScope();
  EvaluationScope(const EvaluationScope&) = delete;
  EvaluationScope& operator=(const EvaluationScope&) = delete;

 private:
  const Model& m_;
  const State* previous_;
};

}  // namespace alula::kernel
