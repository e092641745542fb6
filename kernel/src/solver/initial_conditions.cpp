// Consistent initial conditions, computed by the kernel before the first IDA step
// (IDA's own initial-condition solver covers only semi-explicit index 1):
//   1. positions projected onto g(x, R, t0) = 0: the smallest correction (Newton on
//      [I G^T; G 0] [d; nu] = -[0; g]), rotations multiplicatively;
//   2. velocities projected onto dg/dt = G u + g_t = 0 the same way;
//   3. accelerations, multipliers, algebraic internal unknowns and the rates of
//      differential ones from the dynamic equations together with d2g/dt2 = 0
//      (Newton; one step when they are affine, as in mechanics).
#include "alula/kernel/solver/initial_conditions.hpp"

#include <cmath>
#include <string>

#include "alula/config/format.hpp"
#include "alula/kernel/error.hpp"

#include "alula/kernel/log.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/sparse_lu.hpp"
#include "alula/kernel/solver/state_io.hpp"

namespace alula::kernel {
namespace {

EvalContext context(int level) {
  EvalContext c;
  c.analysis = ALULA_ANALYSIS_DYNAMIC;
  c.constraint_level = level;
  return c;
}

double constraint_norm(const DofMap& d, const Eigen::VectorXd& F) {
  double n = 0.0;
  for (alula_index i = 0; i < d.n; ++i)
    if (d.kind[static_cast<std::size_t>(i)] == DofKind::Multiplier)
      n = std::max(n, std::abs(F[i]));
  return n;
}

// Newton step of the weighted projection at the given constraint level.
// Zeroes the multipliers of every constraint (their rates too, with `rates`).
void zero_multipliers(const Model& m, State& s, bool rates) {
  for (const auto& inst : m.instances) {
    const auto ni = static_cast<std::size_t>(inst->info.n_internal);
    if (rates) std::fill(s.q_dot_of(*inst), s.q_dot_of(*inst) + ni, 0.0);
    if (inst->kind() == ALULA_KIND_CONSTRAINT)
      std::fill(s.q_of(*inst), s.q_of(*inst) + ni, 0.0);
  }
}

void project(const Model& m, State& s, int level, double tolerance, int max_iterations,
             InitialConditionReport& rep) {
  const DofMap d = DofMap::build(m, Layout::Static);
  Assembler A(m, d, BlockFilter::ConstraintsOnly);
  SparseLU lu(A.n(), A.col_ptr(), A.row_idx());
  Eigen::VectorXd F(A.n()), J(A.nnz()), dx(A.n());
  zero_multipliers(m, s, false);
  double& before =
      level == 0 ? rep.position_violation_before : rep.velocity_violation_before;
  double& after =
      level == 0 ? rep.position_violation_after : rep.velocity_violation_after;
  for (int it = 0; it <= max_iterations; ++it) {
    A.residual(s, context(level), F.data());
    const double g = constraint_norm(d, F);
    if (it == 0) before = g;
    after = g;
    if (g <= tolerance) return;
    if (it == max_iterations) break;
    A.jacobian(s, context(0), 1.0, 0.0, J.data());
    for (alula_index i = 0; i < d.n; ++i) {
      const DofKind k = d.kind[static_cast<std::size_t>(i)];
      if (k == DofKind::Position || k == DofKind::Rotation)
        J[A.diagonal_slots()[static_cast<std::size_t>(i)]] += 1.0;
    }
    if (!lu.factor(J.data()))
      throw KernelError(
          "initial conditions: the constraints are redundant or singular at " +
          A.describe_dof(lu.singular_column()));
    dx = -F;
    lu.solve(dx.data());
    for (alula_index i = 0; i < d.n; ++i)
      if (d.kind[static_cast<std::size_t>(i)] == DofKind::Multiplier) dx[i] = 0.0;
    if (level == 0)
      apply_static_increment(d, m, dx.data(), 1.0, s);
    else
      apply_velocity_increment(d, dx.data(), s);
    ++rep.iterations;
  }
  throw KernelError("initial conditions: cannot satisfy the constraints at level " +
                    std::to_string(level) + " (largest |g| = " + std::to_string(after) +
                    ")");
}

// Beyond this magnitude a value of the initial state is an overflow in disguise: no
// quantity in SI units comes near it (the physical range spans about 1e-35 .. 1e61),
// and IDA's error norm squares value / tolerance (atol down to 1e-15 and below), which
// overflows past ~1e154 and stalls the first step at h = 0 ("tstop = 3 is behind
// current t = 0"). 1e100 keeps that norm finite for any tolerance above 1e-50.
constexpr double kLargestInitialValue = 1e100;

bool overflowed(double x) {
  return !(std::abs(x) <= kLargestInitialValue);
}

// The first value of the state that is not finite or beyond kLargestInitialValue,
// named ("acceleration x of node 'mass' is 2.5e+306"), or "" if there is none.
std::string first_overflow(const Model& m, const State& s) {
  const auto value = [](double x) { return config::short_number(x); };
  static const char* const axis[] = {"x", "y", "z"};
  for (std::size_t k = 0; k < s.nodes.size(); ++k) {
    const alula_node_state& n = s.nodes[k];
    const struct {
      const char* name;
      const double* v;
      int count;
    } fields[] = {{"position", n.x, 3},     {"orientation matrix", n.R, 9},
                  {"velocity", n.v, 3},     {"angular velocity", n.w, 3},
                  {"acceleration", n.a, 3}, {"angular acceleration", n.w_dot, 3}};
    for (const auto& f : fields)
      for (int c = 0; c < f.count; ++c)
        if (overflowed(f.v[c]))
          return std::string(f.name) + " " +
                 (f.count == 3 ? axis[c] : "entry " + std::to_string(c)) + " of node '" +
                 m.nodes[k].label + "' is " + value(f.v[c]);
  }
  for (const auto& inst : m.instances) {
    const auto ni = static_cast<std::size_t>(inst->info.n_internal);
    for (std::size_t j = 0; j < ni; ++j) {
      if (overflowed(s.q_of(*inst)[j]))
        return "internal unknown " + std::to_string(j) + " of " + inst->describe() +
               " is " + value(s.q_of(*inst)[j]);
      if (overflowed(s.q_dot_of(*inst)[j]))
        return "the rate of internal unknown " + std::to_string(j) + " of " +
               inst->describe() + " is " + value(s.q_dot_of(*inst)[j]);
    }
  }
  return {};
}

}  // namespace

InitialConditionReport consistent_initial_conditions(const Model& m, State& s,
                                                     double length_scale) {
  InitialConditionReport rep;
  bool constrained = false;
  for (const auto& inst : m.instances)
    constrained = constrained || inst->kind() == ALULA_KIND_CONSTRAINT;
  for (auto& ns : s.nodes)
    for (int c = 0; c < 3; ++c) ns.a[c] = ns.w_dot[c] = 0.0;
  if (constrained) {
    project(m, s, 0, 1e-13 * length_scale, 30, rep);
    project(m, s, 1, 1e-13 * length_scale, 3, rep);
  }

  // Accelerations and multipliers.
  const DofMap d = DofMap::build(m, Layout::Static);
  Assembler A(m, d);
  SparseLU lu(A.n(), A.col_ptr(), A.row_idx());
  Eigen::VectorXd F(A.n()), J(A.nnz()), dz(A.n());
  zero_multipliers(m, s, true);
  double scale = 0.0;
  for (int it = 0; it < 12; ++it) {
    A.residual(s, context(2), F.data());
    const double r = F.lpNorm<Eigen::Infinity>();
    if (it == 0) scale = std::max(r, 1e-300);
    rep.acceleration_residual = r;
    if (r <= 1e-12 * scale || r == 0.0) break;
    A.acceleration_jacobian(s, context(2), J.data());
    if (!lu.factor(J.data()))
      throw KernelError("initial accelerations: singular at " +
                        A.describe_dof(lu.singular_column()) +
                        " (a node without inertia or support, or redundant constraints)");
    dz = -F;
    lu.solve(dz.data());
    apply_acceleration_increment(d, m, dz.data(), s);
    ++rep.iterations;
  }
  // Checked here, where the unknown can be named: IDA would only stall at h = 0.
  if (const std::string bad = first_overflow(m, s); !bad.empty())
    throw KernelError("initial conditions: the initial state overflows: " + bad +
                      " (not finite or beyond " +
                      config::short_number(kLargestInitialValue) +
                      "; check the magnitudes and units of the inputs)");
  log().debug(
      "initial conditions: |g| {:.3e} -> {:.3e}, |dg/dt| {:.3e} -> {:.3e}, "
      "acceleration residual {:.3e}, {} iterations",
      rep.position_violation_before, rep.position_violation_after,
      rep.velocity_violation_before, rep.velocity_violation_after,
      rep.acceleration_residual, rep.iterations);
  return rep;
}

}  // namespace alula::kernel
