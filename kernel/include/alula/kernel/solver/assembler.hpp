// Residual and Jacobian assembly of one analysis, through a sparsity pattern and a
// scatter map computed once; no heap allocation per evaluation.
//
// Each instance contributes one block (a GGL constraint two: level 0 with its
// multipliers lambda, level 1 with mu). A block evaluates the instance's local residual
// and dense local Jacobian through the C boundary, then
//   chains its columns to the analysis unknowns (rotation columns theta_delta ->
//   quaternion columns by (2/|q|^2) E(q) in dynamics; velocity columns dropped in
//   statics),
//   transforms its rows (GGL level 1: moment rows -> quaternion kinematic rows by
//   1/2 Xi(q); index 3: constraint rows times cj),
// and adds the result at precomputed CSC slots. The kernel's own kinematic rows are
// added the same way.
//
// Threads: the blocks of types declaring ALULA_FLAG_CONCURRENT may be evaluated in
// parallel (OpenMP, omp_get_max_threads() threads), each into its own buffers; the
// scatter that follows is serial and in block order, so F and J are bitwise the same
// for any number of threads. Whether a pass runs in parallel is decided by its measured
// wall time (ParallelChoice, separately for residual and Jacobian passes), so a team
// never makes assembly much slower than one thread.
#pragma once

#include <Eigen/Core>
#include <exception>
#include <string>
#include <vector>

#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/model.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/kernel/solver/parallel_choice.hpp"

namespace alula::kernel {

// How an analysis evaluates: the state itself (t, lambda, nodes, internal unknowns)
// comes as a State, the solver's iterate.
struct EvalContext {
  int analysis = ALULA_ANALYSIS_STATIC;
  double cj = 1.0;             // index-3 row scale (IDA's current cj)
  const double* y = nullptr;   // dynamic: unknowns (for mu and kinematic rows)
  const double* yp = nullptr;  // dynamic: their derivatives
  int constraint_level = 0;    // static layout: level of the constraints' rows
};

// Which blocks an assembler holds.
enum class BlockFilter { All, ConstraintsOnly };

struct AssemblyStats {
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
};

// Estimated work of one Jacobian pass over the blocks that may run in parallel (local
// Jacobian entries, rows x columns, summed): what decides whether a team can pay at all.
long concurrent_assembly_work(const Model& m);

class Assembler {
 public:
  Assembler(const Model& m, const DofMap& d, BlockFilter filter = BlockFilter::All);
  Assembler(const Assembler&) = delete;
  Assembler& operator=(const Assembler&) = delete;

  alula_index n() const { return dofs_.n; }
  alula_index nnz() const { return static_cast<alula_index>(row_idx_.size()); }
  const std::vector<alula_index>& col_ptr() const { return col_ptr_; }
  const std::vector<alula_index>& row_idx() const { return row_idx_; }
  const DofMap& dofs() const { return dofs_; }

  // F at state s (dynamic: the kinematic rows and mu from ctx.y/yp, of which s is the
  // unpacked view). The host services report s while the hooks run. Throws HookError
  // naming the instance, also for a non-finite residual.
  void residual(const State& s, const EvalContext& ctx, double* F);
  // CSC values of alpha dF/dy + beta dF/dy' at s (nnz entries, overwritten).
  void jacobian(const State& s, const EvalContext& ctx, double alpha, double beta,
                double* values);
  // Static layout, for consistent initial accelerations: the node columns are the
  // accelerations (contributions' d/da, constraints' G), internal columns the
  // multipliers, algebraic internals (d/dq) and differential internals' rates (d/dq').
  void acceleration_jacobian(const State& s, const EvalContext& ctx, double* values);
  // CSC slot of the diagonal entry of each unknown.
  const std::vector<alula_index>& diagonal_slots() const { return diagonal_; }

  // What a global unknown is, for messages: "node 'tip' rotation z", "multiplier 2 of
  // constraint 'c1'".
  std::string describe_dof(alula_index i) const;
  const AssemblyStats& stats() const { return stats_; }
  void set_parallel_mode(ParallelChoice::Mode m) {
    residual_choice_.set_mode(m);
    jacobian_choice_.set_mode(m);
  }
  // Passes run in parallel, residual and Jacobian (summary.json statistics).
  long parallel_passes() const {
    return residual_choice_.parallel_passes() + jacobian_choice_.parallel_passes();
  }

 private:
  struct Block {
    const Instance* inst = nullptr;
    std::size_t index = 0;                // instance index in the model
    int level = 0;                        // 0, or 1 for the GGL mu block
    bool scale_internal_rows = false;     // index 3: constraint rows times cj
    alula_index multiplier_first = -1;    // global index of the q the instance sees
    std::vector<alula_index> row_target;  // per transformed row
    std::vector<alula_index> col_target;  // per chained column
    std::vector<alula_index> slot;        // transformed rows x chained cols, col-major
    // The instance's declared sparsity (alula_instance_info::n_pattern >= 0) carried to
    // the transformed rows and chained columns, col-major like slot: entries outside it
    // are neither in the global pattern nor scattered (slot -1). Empty: dense.
    std::vector<char> mask;
    InstanceEvalInput in;
    Eigen::MatrixXd J2;  // second Jacobian call (acceleration_jacobian)
    Eigen::VectorXd f, f_tr;
    Eigen::MatrixXd J, J_chain, J_tr;
  };
  void build_blocks(BlockFilter filter);
  // work(block) for every block: the concurrent ones in parallel, then the others.
  // The first exception (in block order among the parallel ones) is rethrown.
  template <class Work>
  void for_each_block(ParallelChoice& choice, Work&& work);
  void block_residual(Block& b, const State& s, const EvalContext& ctx);
  void block_jacobian(Block& b, const State& s, const EvalContext& ctx, double alpha,
                      double beta);
  void build_pattern();
  void build_mask(Block& b) const;
  void load_inputs(Block& b, const State& s, const EvalContext& ctx);
  void chain_columns(Block& b, bool velocity_columns = false);
  void call_jacobian(Block& b, const alula_eval& ev, double alpha, double beta,
                     const State& s);
  void scatter(const Block& b, double* values) const;
  void transform_rows(Block& b, const EvalContext& ctx, bool jacobian);

  const Model& m_;
  DofMap dofs_;
  std::vector<Block> blocks_;
  std::vector<std::size_t> parallel_, serial_;  // block indices
  std::vector<std::exception_ptr> errors_;      // per parallel block
  std::vector<alula_index> col_ptr_, row_idx_, diagonal_;
  // Kernel kinematic entries (dynamic), per node: slots of the 3x3 (x,x), (x,v), the
  // 4x4 (q,q) and 4x3 (q,w) blocks, col-major.
  struct NodeSlots {
    alula_index xx[9], xv[9], qq[16], qw[12];
  };
  std::vector<NodeSlots> node_slots_;
  AssemblyStats stats_;
  ParallelChoice residual_choice_, jacobian_choice_;
};

}  // namespace alula::kernel
