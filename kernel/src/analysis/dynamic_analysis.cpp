// Dynamics: SUNDIALS IDA (variable-order, variable-step BDF) with the KLU sparse direct
// solver on the pattern computed once by the Assembler; run one step at a time so the
// plugins commit state only on accepted steps.
//
// Constraint formulations (analysis.formulation):
//   ggl     stabilised index 2: rows g = 0 and dg/dt = 0 with multipliers lambda and mu;
//           mu enters the kinematic rows; multipliers excluded from the error test.
//   index3  rows g = 0 scaled by cj; velocities and multipliers excluded from the error
//           test.
// Absolute tolerances per kind of unknown; the BDF order capped (max_order).
//
// Events (ABI 1.1 next_event, an aerodynamic model's time step): when an instance names
// event times, every IDA step ends on the merged event and output times (IDA's stop
// time, re-armed after each stop), output rows are exact states instead of
// interpolations, and at each stop the order is: output rows, commit, event hooks.
// Without events IDA steps freely to t_end and rows are interpolated, as before.
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "alula/config/format.hpp"
#include "alula/kernel/analysis.hpp"
#include "alula/kernel/analysis/dynamic_reports.hpp"
#include "alula/kernel/analysis/error_test.hpp"
#include "alula/kernel/analysis/event_schedule.hpp"
#include "alula/kernel/analysis/tangent_norm.hpp"
#include "alula/kernel/interrupt.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/recorder.hpp"
#include "alula/kernel/solver/aged_newton.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/ida_linear_solver.hpp"
#include "alula/kernel/solver/initial_conditions.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "alula/kernel/solver/state_io.hpp"

namespace alula::kernel {
namespace {

class DynamicSolver {
 public:
  DynamicSolver(BuiltModel& b, const std::filesystem::path& dir)
      : b_(b),
        m_(*b.model),
        s_(b.analysis.get<DynamicSettings>()),
        layout_(s_.formulation == DynamicSettings::Formulation::Index3
                    ? Layout::DynamicIndex3
                    : Layout::DynamicGGL),
        dofs_(DofMap::build(m_, layout_)),
        A_(m_, dofs_),
        norm_(dofs_),
        dir_(dir),
        rec_(dir, b, "t", 0.0, s_.t_end),
        events_(m_, s_.t_end),
        refresh_outputs_(rows_need_a_residual(m_)),
        checkpoints_(b.control.checkpoints, events_.tolerance()) {}

  ~DynamicSolver() {
    if (ida_ != nullptr) IDAFree(&ida_);
    if (ls_ != nullptr) SUNLinSolFree(ls_);
    if (nls_ != nullptr) SUNNonlinSolFree(nls_);
    if (J_ != nullptr) SUNMatDestroy(J_);
    for (N_Vector v : {y_, yp_, id_, atol_, ytmp_, yptmp_})
      if (v != nullptr) N_VDestroy(v);
    if (sun_ != nullptr) SUNContext_Free(&sun_);
  }

  AnalysisResult run() {
    AnalysisResult r;
    const double t_end = s_.t_end;
    state_ = m_.reference_state();
    state_.t = 0.0;
    state_.lambda = 1.0;
    iterate_ = out_ = state_;  // sized once: the callbacks unpack into them
    try {
      double t = 0.0;
      long steps = 0;
      if (b_.control.resume) {
        setup(t_end);
        t = resume(steps);
      } else {
        const InitialConditionReport ic =
            consistent_initial_conditions(m_, state_, m_.reference_size());
        ic_ = initial_conditions_json(ic);
        setup(t_end);
        events_.start(m_, state_);
        rec_.start_time_integrals(state_);
        refresh(state_, NV_DATA_S(y_), NV_DATA_S(yp_));
        rec_.write(state_, 0.0);
      }
      checkpoints_.start(t, steps);
      const long max_steps = s_.max_steps;
      while (t < t_end) {
        if (steps >= max_steps)
          return fail(
              r, "reached max_steps (" + std::to_string(max_steps) + ") before t_end", t);
        arm_stop_time();
        const int flag = IDASolve(ida_, t_end, &t, y_, yp_, IDA_ONE_STEP);
        ++steps;
        if (flag < 0) {
          std::string why = hook_error_.empty() ? last_ida_message_ : hook_error_;
          return fail(r, std::string("IDA ") + IDAGetReturnFlagName(flag) + ": " + why,
                      t);
        }
        if (stalled(flag, t))
          return fail(r,
                      "the time step fell below the resolution of t: the last " +
                          std::to_string(kStallSteps) + " steps were each under " +
                          std::to_string(kStallUlps) +
                          " ulps of t (a drive or load that becomes singular, or a "
                          "model whose time scale is far below t?)",
                      t);
        note_error_test_failures_after_event();
        output_until(t);
        note_largest_local_error();
        note_newton_matrix_condition();
        load_dynamic(dofs_, m_, t, NV_DATA_S(y_), NV_DATA_S(yp_), state_);
        commit_instances(m_, state_, ALULA_ANALYSIS_DYNAMIC);
        rec_.commit_step(state_);
        const bool at_event = !events_.empty() && flag == IDA_TSTOP_RETURN &&
                              events_.reached(m_, state_) > 0;
        if (at_event) IDAGetNumErrTestFails(ida_, &netf_at_event_);
        rec_.progress(t, steps);
        if (checkpoint_due(t, steps, at_event)) checkpoint(t, steps);
        if (const int sig = interrupt_signal()) return interrupted(r, sig, t, steps);
      }
      rec_.done();
      if (rec_.rows() == 0 || last_output_ < t_end - 1e-12 * (1.0 + t_end)) {
        state_.t = t_end;
        refresh(state_, NV_DATA_S(y_), NV_DATA_S(yp_));
        rec_.write(state_, t_end);
      }
    } catch (const HookError& e) {
      remember(e);
      return fail(r, e.what(), state_.t);
    } catch (const std::exception& e) {
      return fail(r, e.what(), state_.t);
    }
    r.statistics = statistics();
    r.final_probes = rec_.final_values();
    r.details = {{"formulation", layout_name(layout_)}, {"initial_conditions", ic_}};
    return r;
  }

 private:
  // Stopped by SIGINT or SIGTERM after the step that ended at t: every row up to t is
  // written; the run ends "interrupted" (run.cpp).
  AnalysisResult& interrupted(AnalysisResult& r, int sig, double t, long steps) {
    fail(r, "interrupted", t);
    r.interrupted = sig;
    r.reason = fmt::format("interrupted by {} after the step to t = {:.9g} ({} steps)",
                           signal_name(sig), t, steps);
    return r;
  }

  // The watchdog: IDA takes steps h with t + h == t (or nearly) when the solution's
  // time scale collapses (a drive with an infinite slope, an absurd stiffness); it
  // would step on until max_steps without advancing. Steps IDA shortened to land on a
  // stop time (an event or output time) do not count.
  static constexpr int kStallSteps = 10;
  static constexpr int kStallUlps = 16;
  bool stalled(int flag, double t) {
    double h = 0.0;
    IDAGetLastStep(ida_, &h);
    const double ulp = std::nextafter(std::abs(t), HUGE_VAL) - std::abs(t);
    if (flag != IDA_TSTOP_RETURN && std::abs(h) <= kStallUlps * ulp)
      ++stalled_steps_;
    else
      stalled_steps_ = 0;
    return stalled_steps_ >= kStallSteps;
  }

  AnalysisResult& fail(AnalysisResult& r, const std::string& why, double t) {
    r.ok = false;
    r.reason = "dynamic analysis failed at t = " + config::short_number(t) + ": " + why;
    r.where = hook_where_.is_object() ? hook_where_ : nlohmann::json::object();
    r.where["time"] = t;
    if (ida_ != nullptr) r.statistics = statistics();
    r.final_probes = rec_.final_values();
    r.details = {{"formulation", layout_name(layout_)}, {"initial_conditions", ic_}};
    return r;
  }

  // IDA's counters since it was (re)started: steps, Jacobians, Newton iterations,
  // error-test failures, convergence failures, linear solver setups.
  std::array<long, 6> ida_counters() const {
    std::array<long, 6> c{};
    if (ida_ == nullptr) return c;
    IDAGetNumSteps(ida_, &c[0]);
    IDAGetNumJacEvals(ida_, &c[1]);
    IDAGetNumNonlinSolvIters(ida_, &c[2]);
    IDAGetNumErrTestFails(ida_, &c[3]);
    IDAGetNumNonlinSolvConvFails(ida_, &c[4]);
    IDAGetNumLinSolvSetups(ida_, &c[5]);
    return c;
  }

  nlohmann::json statistics() const {
    std::array<long, 6> c = ida_counters();
    for (std::size_t k = 0; k < c.size(); ++k) c[k] += counters_before_[k];
    const long nst = c[0], nje = c[1], nni = c[2], netf = c[3], ncfn = c[4],
               nsetups = c[5];
    int order = 0;
    double h = 0.0;
    IDAGetLastOrder(ida_, &order);
    IDAGetLastStep(ida_, &h);
    return {{"steps", nst},
            {"residual_evaluations", A_.stats().residual_evaluations},
            {"parallel_assembly_passes", A_.parallel_passes()},
            {"jacobian_evaluations", nje},
            {"newton_iterations", nni},
            {"error_test_failures", netf},
            {"convergence_failures", ncfn},
            {"linear_solver_setups", nsetups},
            {"recoverable_failures", recoverable_failures_},
            {"step_size_set_by", step_size_set_by()},
            {"events", events_.events_reached()},
            {"error_test_failures_after_events", netf_after_events_},
            {"newton_matrix_rcond", newton_matrix_rcond()},
            {"linear_solver", linear_solver_statistics()},
            {"last_order", order},
            {"last_step", h},
            {"unknowns", A_.n()},
            {"nonzeros", A_.nnz()},
            {"checkpoints", checkpoints_.count()}};
  }

  // Which kind of unknown had the largest weighted local error estimate of the step
  // just accepted: the kind that sets the step size (summary.json
  // statistics.step_size_set_by).
  void note_largest_local_error() {
    if (IDAGetErrWeights(ida_, ytmp_) < 0 || IDAGetEstLocalErrors(ida_, yptmp_) < 0)
      return;
    const double* w = NV_DATA_S(ytmp_);
    const double* e = NV_DATA_S(yptmp_);
    const double* id = NV_DATA_S(id_);
    double worst = -1.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(A_.n()); ++i) {
      if (id[i] == 0.0) continue;  // algebraic: not in the error test
      const double v = std::abs(e[i] * w[i]);
      if (v > worst) {
        worst = v;
        at = i;
      }
    }
    if (worst >= 0.0) ++largest_error_kind_[static_cast<std::size_t>(dofs_.kind[at])];
  }

  // KLU's estimate of the reciprocal condition number, min |u_ii| / max |u_ii| of the
  // row-scaled factor (SUNLinSol_KLU keeps KLU's default scaling of each row by its
  // largest entry), after every factorization: how well the scaled Newton matrix
  // dF/dy + cj dF/dy' is conditioned over the run (summary.json
  // statistics.newton_matrix_rcond). Cheap: one pass over the diagonal of U.
  void note_newton_matrix_condition() {
    long setups = 0;
    IDAGetNumLinSolvSetups(ida_, &setups);
    if (setups == last_setups_) return;
    last_setups_ = setups;
    if (const CondensedLU* lu = condensed_lu_of(ls_)) {  // the scaled S it factors
      rcond_min_ = std::min(rcond_min_, lu->rcond());
      rcond_max_ = std::max(rcond_max_, lu->rcond());
      return;
    }
    sun_klu_common* c = SUNLinSol_KLUGetCommon(ls_);
    sun_klu_symbolic* sym = SUNLinSol_KLUGetSymbolic(ls_);
    sun_klu_numeric* num = SUNLinSol_KLUGetNumeric(ls_);
    if (c == nullptr || sym == nullptr || num == nullptr) return;
    if (sun_klu_rcond(sym, num, c) != 1) return;
    rcond_min_ = std::min(rcond_min_, c->rcond);
    rcond_max_ = std::max(rcond_max_, c->rcond);
  }

  nlohmann::json newton_matrix_rcond() const {
    if (rcond_max_ < 0.0) return nullptr;
    return {{"smallest", rcond_min_}, {"largest", rcond_max_}};
  }

  nlohmann::json step_size_set_by() const {
    static const char* names[] = {"position",           "quaternion",       "rotation",
                                  "velocity",           "angular_velocity", "internal",
                                  "internal_algebraic", "multiplier"};
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t k = 0; k < largest_error_kind_.size(); ++k)
      if (largest_error_kind_[k] > 0) j[names[k]] = largest_error_kind_[k];
    return j;
  }

  // With events, IDA's stop time is the next merged event or output time, re-armed
  // before every step (IDA clears it once reached).
  void arm_stop_time() {
    if (events_.empty()) return;
    const double next_output =
        b_.output.interval > 0.0 ? rec_.next() : std::numeric_limits<double>::infinity();
    const double stop = events_.next_stop(next_output);
    if (stop != armed_stop_) {
      check(IDASetStopTime(ida_, stop), "IDASetStopTime");
      armed_stop_ = stop;
    }
  }

  // Error-test failures of the first step after an event (the aerodynamic state changes
  // its rate there): summary.json statistics.error_test_failures_after_events.
  void note_error_test_failures_after_event() {
    if (netf_at_event_ < 0) return;
    long netf = 0;
    IDAGetNumErrTestFails(ida_, &netf);
    netf_after_events_ += netf - netf_at_event_;
    netf_at_event_ = -1;
  }

  // An aerodynamic model reports its most recent loads evaluation in its output fields,
  // so before a row is written the residual is evaluated at the row's state.
  void refresh(const State& s, const double* y, const double* yp) {
    if (!refresh_outputs_) return;
    scratch_.resize(static_cast<std::size_t>(A_.n()));
    A_.residual(s, context(y, yp), scratch_.data());
  }

  void check(int flag, const char* what) {
    if (flag < 0) throw KernelError(std::string("IDA setup failed in ") + what);
  }

  void setup(double /*t_end: create_integrator sets the stop*/) {
    if (SUNContext_Create(nullptr, &sun_) != 0)
      throw KernelError("SUNContext_Create failed");
    const sunindextype n = A_.n();
    y_ = N_VNew_Serial(n, sun_);
    yp_ = N_VNew_Serial(n, sun_);
    id_ = N_VNew_Serial(n, sun_);
    atol_ = N_VNew_Serial(n, sun_);
    ytmp_ = N_VNew_Serial(n, sun_);
    yptmp_ = N_VNew_Serial(n, sun_);

    std::vector<Eigen::Vector4d> quats;
    for (const auto& ns : state_.nodes)
      quats.push_back(quat::from_rotation(Eigen::Map<const Eigen::Matrix3d>(ns.R)));
    store_dynamic(dofs_, m_, state_, quats, NV_DATA_S(y_), NV_DATA_S(yp_));
    error_test_vectors(dofs_, s_, NV_DATA_S(id_), NV_DATA_S(atol_));

    norm_.install(y_);  // before IDAInit, which clones y_
    create_integrator(0.0, s_.initial_step);
  }

  // IDA, its matrix, linear and nonlinear solvers, started at (t0, y_, yp_) with the
  // first step h0 (0: IDA's own estimate). A checkpoint restart and a resumed run both
  // start here, with nothing kept from before (history, factorisation, pivots).
  void create_integrator(double t0, double h0) {
    const sunindextype n = A_.n();
    const double t_end = s_.t_end;
    ida_ = IDACreate(sun_);
    if (ida_ == nullptr) throw KernelError("IDACreate failed");
    check(IDASetErrHandlerFn(ida_, &DynamicSolver::on_ida_error, this),
          "IDASetErrHandlerFn");
    check(IDAInit(ida_, &DynamicSolver::residual, t0, y_, yp_), "IDAInit");
    check(IDASetUserData(ida_, this), "IDASetUserData");
    check(IDAWFtolerances(ida_, &DynamicSolver::weights), "IDAWFtolerances");
    check(IDASetId(ida_, id_), "IDASetId");
    check(IDASetSuppressAlg(ida_, SUNTRUE), "IDASetSuppressAlg");
    check(IDASetMaxOrd(ida_, s_.max_order), "IDASetMaxOrd");
    check(IDASetStopTime(ida_, t_end), "IDASetStopTime");
    const double hmax = s_.max_step;
    if (h0 > 0.0) check(IDASetInitStep(ida_, h0), "IDASetInitStep");
    if (hmax > 0.0) check(IDASetMaxStep(ida_, hmax), "IDASetMaxStep");
    check(IDASetDeltaCjLSetup(ida_, s_.jacobian_cj_change), "IDASetDeltaCjLSetup");

    J_ = SUNSparseMatrix(n, n, A_.nnz(), CSC_MAT, sun_);
    if (J_ == nullptr) throw KernelError("SUNSparseMatrix failed");
    copy_pattern();
    // IDA zeroes the matrix before every Jacobian call; SUNMatZero_Sparse clears the
    // pattern too (4.5% of the flapping plate's run). The Assembler writes every value
    // (jacobian() starts from zeros of its own), and the pattern is the Assembler's for
    // the whole run: the zero operation has nothing to do.
    J_->ops->zero = [](SUNMatrix) { return 0; };
    ls_ = make_linear_solver();
    if (ls_ == nullptr) throw KernelError("the linear solver's creation failed");
    check(IDASetLinearSolver(ida_, ls_, J_), "IDASetLinearSolver");
    check(IDASetJacFn(ida_, &DynamicSolver::jacobian), "IDASetJacFn");
    nls_ = make_aged_newton(y_, sun_, s_.jacobian_max_age);
    if (nls_ == nullptr) throw KernelError("SUNNonlinSol_Newton failed");
    check(IDASetNonlinearSolver(ida_, nls_), "IDASetNonlinearSolver");
    check(IDASetMaxNonlinIters(ida_, s_.max_newton_iterations), "IDASetMaxNonlinIters");
    armed_stop_ = std::numeric_limits<double>::quiet_NaN();
  }

  void destroy_integrator() {
    // The counters carry over (summary.json counts the whole run); the ones compared
    // step by step start again with the new integrator.
    const std::array<long, 6> c = ida_counters();
    for (std::size_t k = 0; k < c.size(); ++k) counters_before_[k] += c[k];
    last_setups_ = 0;
    netf_at_event_ = -1;
    if (ida_ != nullptr) IDAFree(&ida_);
    if (ls_ != nullptr) SUNLinSolFree(ls_);
    if (nls_ != nullptr) SUNNonlinSolFree(nls_);
    if (J_ != nullptr) SUNMatDestroy(J_);
    ida_ = nullptr;
    ls_ = nullptr;
    nls_ = nullptr;
    J_ = nullptr;
  }

  // A checkpoint is due at the first accepted step at or past the scheduled time (or
  // step count), one that ends on an aerodynamic event when the model has events (the
  // wake then stands at the step's end).
  bool checkpoint_due(double t, long steps, bool at_event) const {
    return (events_.empty() || at_event) && checkpoints_.due(t, steps);
  }

  // The whole state after the step to t, in the order resume() reads it: the outputs
  // (the recorder), the events, the instances, then IDA's y, y' and last step. IDA's
  // history cannot be saved: a resumed run starts IDA again at t (order 1, the last
  // step as its first), and with restart an uninterrupted run does the same here.
  void checkpoint(double t, long steps) {
    double h = 0.0;
    IDAGetLastStep(ida_, &h);
    CheckpointData d;
    rec_.save(d);
    events_.save(d);
    save_instance_states(m_, d);
    d.put(t);
    const auto n = static_cast<std::size_t>(A_.n());
    d.put(std::vector<double>(NV_DATA_S(y_), NV_DATA_S(y_) + n));
    d.put(std::vector<double>(NV_DATA_S(yp_), NV_DATA_S(yp_) + n));
    d.put(h);
    d.put(static_cast<long long>(steps));
    d.put(ic_.dump());
    write_checkpoint(dir_, b_.control.config_hash, "dynamic/ida", d);
    checkpoints_.written(t, steps);
    if (b_.control.checkpoints.restart) {
      destroy_integrator();
      create_integrator(t, restart_step(h));
    }
  }

  // The first step of IDA started again at a checkpoint: at order 1 the last step
  // (sized for up to order max_order) is too long for the accuracy asked (measured on
  // the double pendulum: a restart with it moved the run by twice what rtol / 10 does);
  // IDA's own estimate from y' and the tolerances, as at t = 0, unless the config sets
  // initial_step. The saved last step stays in the checkpoint (statistics).
  double restart_step(double /*last*/) const { return s_.initial_step; }

  // Reads the checkpoint in checkpoint()'s order (the recorder has read its part) and
  // starts IDA at its t; returns t, and the steps so far in steps.
  double resume(long& steps) {
    CheckpointData& d = *b_.control.resume;
    events_.load(d);
    load_instance_states(m_, d);
    const double t = d.get_double();
    const auto n = static_cast<std::size_t>(A_.n());
    const std::vector<double> y = d.get_doubles(), yp = d.get_doubles();
    if (y.size() != n || yp.size() != n)
      throw KernelError("checkpoint " + d.source + ": its unknowns are not the model's");
    std::copy(y.begin(), y.end(), NV_DATA_S(y_));
    std::copy(yp.begin(), yp.end(), NV_DATA_S(yp_));
    const double h = d.get_double();
    steps = static_cast<long>(d.get_long());
    ic_ = nlohmann::json::parse(d.get_string());
    destroy_integrator();
    create_integrator(t, restart_step(h));
    load_dynamic(dofs_, m_, t, NV_DATA_S(y_), NV_DATA_S(yp_), state_);
    log().info("resumed at t = {:.9g} ({} steps) from {}", t, steps, d.source);
    return t;
  }

  // analysis.linear_solver: SUNDIALS' KLU solver, or CondensedLU (ida_linear_solver.hpp).
  SUNLinearSolver make_linear_solver() {
    if (s_.linear_solver == LinearSolverChoice::Klu) return SUNLinSol_KLU(y_, J_, sun_);
    CondensedLUOptions o;
    o.condense = s_.linear_solver == LinearSolverChoice::Condensed;
    // condensed: x, q eliminated through the kinematic rows, the EAS parameters
    // condensed (condensed_lu.hpp).
    return make_condensed_linear_solver(
        sun_, A_.n(), A_.col_ptr(), A_.row_idx(),
        o.condense ? private_unknowns(m_, dofs_)
                   : std::vector<std::vector<alula_index>>{},
        o, o.condense ? kinematic_blocks(dofs_) : std::vector<KinematicBlock>{});
  }

  nlohmann::json linear_solver_statistics() const {
    nlohmann::json j = {{"kind", kLinearSolverNames[static_cast<int>(s_.linear_solver)]}};
    if (const CondensedLU* lu = condensed_lu_of(ls_)) {
      add_condensed_lu_statistics(*lu, j);
    }
    return j;
  }

  void copy_pattern() {
    sunindextype* ptr = SUNSparseMatrix_IndexPointers(J_);
    sunindextype* idx = SUNSparseMatrix_IndexValues(J_);
    for (std::size_t k = 0; k < A_.col_ptr().size(); ++k) ptr[k] = A_.col_ptr()[k];
    for (std::size_t k = 0; k < A_.row_idx().size(); ++k) idx[k] = A_.row_idx()[k];
  }

  EvalContext context(const double* y, const double* yp) const {
    EvalContext c;
    c.analysis = ALULA_ANALYSIS_DYNAMIC;
    c.y = y;
    c.yp = yp;
    if (layout_ == Layout::DynamicIndex3 && ida_ != nullptr) {
      double cj = 0.0;
      IDAGetCurrentCj(ida_, &cj);
      c.cj = cj > 0.0 ? cj : 1.0;
    }
    return c;
  }

  // Rows due up to t: interpolated by IDA's polynomial, except with events, where
  // every row time is a stop and the row is the step's end state (a time within the
  // events' merge tolerance of t is written at t).
  void output_until(double t) {
    const double tol =
        events_.empty() ? 1e-12 * (1.0 + std::abs(t)) : events_.tolerance();
    while (rec_.next() <= t + tol && b_.output.interval > 0.0) {
      double to = rec_.next();
      if (!events_.empty() && to >= t - tol) to = t;
      IDAGetDky(ida_, to, 0, ytmp_);
      IDAGetDky(ida_, to, 1, yptmp_);
      load_dynamic(dofs_, m_, to, NV_DATA_S(ytmp_), NV_DATA_S(yptmp_), out_);
      refresh(out_, NV_DATA_S(ytmp_), NV_DATA_S(yptmp_));
      rec_.write(out_, to, events_.empty() ? -1.0 : tol);
      last_output_ = to;
    }
    if (b_.output.interval <= 0.0) {
      load_dynamic(dofs_, m_, t, NV_DATA_S(y_), NV_DATA_S(yp_), out_);
      refresh(out_, NV_DATA_S(y_), NV_DATA_S(yp_));
      rec_.write(out_, t);
      last_output_ = t;
    }
  }

  // Error weights: per kind of unknown, the rotations in the tangent space
  // (error_test.hpp).
  static int weights(N_Vector y, N_Vector ewt, void* user) {
    auto* self = static_cast<DynamicSolver*>(user);
    error_weights(self->dofs_, self->s_, NV_DATA_S(self->atol_), NV_DATA_S(y),
                  NV_DATA_S(ewt));
    self->norm_.update(self->s_, NV_DATA_S(y));
    return 0;
  }

  static int residual(double t, N_Vector y, N_Vector yp, N_Vector rr, void* user) {
    auto* self = static_cast<DynamicSolver*>(user);
    try {
      load_dynamic(self->dofs_, self->m_, t, NV_DATA_S(y), NV_DATA_S(yp), self->iterate_);
      self->A_.residual(self->iterate_, self->context(NV_DATA_S(y), NV_DATA_S(yp)),
                        NV_DATA_S(rr));
      return 0;
    } catch (const HookError& e) {
      self->remember(e);
      if (e.status != ALULA_RECOVERABLE) return -1;
      ++self->recoverable_failures_;
      return 1;
    } catch (const std::exception& e) {
      self->remember(e.what());
      return -1;
    }
  }

  static int jacobian(double t, double cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix J,
                      void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<DynamicSolver*>(user);
    try {
      load_dynamic(self->dofs_, self->m_, t, NV_DATA_S(y), NV_DATA_S(yp), self->iterate_);
      EvalContext c = self->context(NV_DATA_S(y), NV_DATA_S(yp));
      if (self->layout_ == Layout::DynamicIndex3) c.cj = cj;
      self->A_.jacobian(self->iterate_, c, 1.0, cj, SUNSparseMatrix_Data(J));
      return 0;
    } catch (const HookError& e) {
      self->remember(e);
      if (e.status != ALULA_RECOVERABLE) return -1;
      ++self->recoverable_failures_;
      return 1;
    } catch (const std::exception& e) {
      self->remember(e.what());
      return -1;
    }
  }

  // The last error of a hook inside IDA's callbacks: its message for the failure's
  // reason, its fields for summary.json's "where".
  void remember(const HookError& e) {
    hook_error_ = e.what();
    hook_where_ = e.where();
  }
  void remember(const std::string& what) { hook_error_ = what; }

  static void on_ida_error(int code, const char* module, const char* function, char* msg,
                           void* user) {
    auto* self = static_cast<DynamicSolver*>(user);
    self->last_ida_message_ =
        std::string(function ? function : "") + ": " + (msg ? msg : "");
    log().debug("IDA {} ({}): {}", code, module ? module : "", self->last_ida_message_);
  }

  BuiltModel& b_;
  Model& m_;
  const DynamicSettings s_;
  Layout layout_;
  DofMap dofs_;
  Assembler A_;
  TangentNorm norm_;
  int stalled_steps_ = 0;  // consecutive steps below kStallUlps of t
  std::filesystem::path dir_;
  Recorder rec_;
  EventSchedule events_;
  const bool refresh_outputs_;  // an aerodynamic model is present
  std::vector<double> scratch_;
  double armed_stop_ = std::numeric_limits<double>::quiet_NaN();
  CheckpointSchedule checkpoints_;
  std::array<long, 6> counters_before_{};  // of integrators before a restart
  long netf_at_event_ = -1, netf_after_events_ = 0;
  SUNContext sun_ = nullptr;
  N_Vector y_ = nullptr, yp_ = nullptr, id_ = nullptr, atol_ = nullptr, ytmp_ = nullptr,
           yptmp_ = nullptr;
  SUNMatrix J_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  void* ida_ = nullptr;
  double last_output_ = 0.0;
  long last_setups_ = 0;
  double rcond_min_ = 1.0, rcond_max_ = -1.0;  // over the factorizations
  long recoverable_failures_ = 0;  // residual or Jacobian evaluations a hook refused
  std::array<long, 8> largest_error_kind_{};  // per DofKind, see step_size_set_by()
  // The state of the last accepted step, IDA's current iterate (unpacked in the
  // callbacks) and the state of an interpolated output point.
  State state_, iterate_, out_;
  std::string hook_error_, last_ida_message_;
  nlohmann::json hook_where_;
  nlohmann::json ic_ = nlohmann::json::object();
};

}  // namespace

AnalysisResult run_dynamic(BuiltModel& b, const std::filesystem::path& dir) {
  if (b.analysis.get<DynamicSettings>().integrator ==
      DynamicSettings::Integrator::GeneralizedAlpha)
    return run_dynamic_generalized_alpha(b, dir);
  DynamicSolver s(b, dir);
  return s.run();
}

}  // namespace alula::kernel
