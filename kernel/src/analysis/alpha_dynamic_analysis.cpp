// Dynamics with the generalized-alpha method (analysis.integrator = generalized_alpha;
// generalized_alpha.hpp has the scheme): fixed steps of analysis.step, shortened to land
// on every output time and every event, the whole residual at the end of the step (the
// constraints there too, as Arnold and Bruls 2007), and a modified Newton whose matrix,
// dF/dy + c dF/dy' (the Assembler's, as IDA's), is factored by CondensedLU and kept
// across steps while Newton converges with it.
//
// Why a second integrator: BDF2 (IDA's order cap) damps every mode by an amount that
// grows with h omega, the structure's own response included. On the flapping plate the
// step its error test needs for 1e-5 is ~800 steps a cycle, and its damping is the
// energy balance's error (docs/solvers.md). Generalized-alpha damps only what the step
// does not resolve (to rho_inf per step), at a step chosen by the user for the
// frequencies wanted; with no error estimate, rtol and atol_* set Newton's tolerance.
//
// Newton: from the predictor (the derivatives extrapolated linearly from the last two
// steps, the algebraic unknowns too), iterate y += dy, y' += c dy with
// (dF/dy + c dF/dy') dy = -F. Converged when the WRMS norm of dy (the error test's
// weights, each quaternion split into rotation and norm, tangent_norm.hpp) times
// r / (1 - r), r the contraction rate of the last two corrections, is below
// newton_tolerance (0.33, IDA's). Unlike IDA, never on the first correction and the
// last step's rate: with no error test behind it, that let corrections of several
// tolerances through, which excited the flapping plate's unresolved modes (one cycle at
// h = 1e-3 with atol_velocity 1e-4: 1357 steps, 300 of them halved, and an energy error
// of 0.19, against 218 steps and 0.0013). Matrices: one is kept across steps while it
// converges; a kept one slower than rate 0.5, or any diverging one, is replaced at the
// current iterate and Newton goes on (at most twice a step), and after a kept matrix
// failed the next steps start with new ones (see needs_jacobian). A failure
// (max_newton_iterations reached, divergence after that, a recoverable hook failure)
// halves the step (up to 20 times); after 4 good steps it doubles back towards
// analysis.step.
//
// Quaternions: the linear update keeps |q| only to O(h^3) per step; after each step q,
// its derivative and its w are divided by |q| (the kinematic rows are linear in q, so
// the scaled history solves them as well).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "alula/config/format.hpp"
#include "alula/kernel/analysis.hpp"
#include "alula/kernel/analysis/dynamic_reports.hpp"
#include "alula/kernel/analysis/error_test.hpp"
#include "alula/kernel/analysis/event_schedule.hpp"
#include "alula/kernel/analysis/generalized_alpha.hpp"
#include "alula/kernel/analysis/tangent_norm.hpp"
#include "alula/kernel/interrupt.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/recorder.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/condensed_lu.hpp"
#include "alula/kernel/solver/initial_conditions.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "alula/kernel/solver/state_io.hpp"

namespace alula::kernel {
namespace {

constexpr int kMaxHalvings = 20;        // h down to analysis.step / 2^20
constexpr int kGoodStepsToGrow = 4;     // after a halving, steps before doubling back
constexpr double kDivergingRate = 0.9;  // a Newton contraction rate beyond this fails
constexpr double kSlowRate = 0.5;       // a kept matrix converging slower is replaced
constexpr int kMaxRefreshes = 2;        // new matrices within one step

bool is_differential(DofKind k) {
  return k != DofKind::InternalAlgebraic && k != DofKind::Multiplier;
}

class AlphaSolver {
 public:
  AlphaSolver(BuiltModel& b, const std::filesystem::path& dir)
      : b_(b),
        m_(*b.model),
        s_(b.analysis.get<DynamicSettings>()),
        ga_(GeneralizedAlpha::from_spectral_radius(s_.rho_infinity)),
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

  AnalysisResult run() {
    AnalysisResult r;
    state_ = m_.reference_state();
    state_.t = 0.0;
    state_.lambda = 1.0;
    iterate_ = state_;
    try {
      double t = 0.0;
      if (b_.control.resume) {
        setup();
        t = resume();
      } else {
        initial_conditions();
        setup();
        events_.start(m_, state_);
        rec_.start_time_integrals(state_);
        refresh(state_, y_.data(), yp_.data());
        rec_.write(state_, 0.0);
      }
      checkpoints_.start(t, steps_);
      while (t < s_.t_end - events_.tolerance()) {
        if (steps_ >= s_.max_steps)
          return fail(
              r, "reached max_steps (" + std::to_string(s_.max_steps) + ") before t_end",
              t);
        const double stop = next_stop();
        const double h = step_towards(t, stop);
        const double t1 = (stop - t <= h * (1.0 + 1e-9)) ? stop : t + h;
        if (!(t1 > t))  // the watchdog: a step that no longer moves t
          return fail(r,
                      "the time step h = " + fmt::format("{:.3g}", h) +
                          " s no longer advances t (below its resolution)",
                      t);
        if (!advance(t, t1)) {
          log().debug("generalized-alpha: step {:.6e} -> {:.6e} failed: {}", t, t1,
                      last_failure_);
          if (!cut_step())
            return fail(r,
                        "Newton did not converge with the step cut " +
                            std::to_string(kMaxHalvings) + " times (h = " +
                            config::short_number(h) + " s): " + last_failure_,
                        t);
          continue;
        }
        t = t1;
        ++steps_;
        last_h_ = h;
        accepted(t);
        if (s_.step_control == DynamicSettings::StepControl::Newton) control_step(h);
        // After the step controller: the checkpoint holds the next step's size.
        if (checkpoint_due(t, at_event_)) checkpoint(t);
        if (const int sig = interrupt_signal()) return interrupted(r, sig, t);
      }
      rec_.done();
      if (rec_.rows() == 0 || last_output_ < s_.t_end - events_.tolerance()) {
        refresh(state_, y_.data(), yp_.data());
        rec_.write(state_, state_.t);
      }
    } catch (const HookError& e) {
      where_ = e.where();
      return fail(r, e.what(), state_.t);
    } catch (const std::exception& e) {
      return fail(r, e.what(), state_.t);
    }
    r.statistics = statistics();
    r.final_probes = rec_.final_values();
    r.details = details();
    return r;
  }

 private:
  // Stopped by SIGINT or SIGTERM after the step that ended at t: every row up to t is
  // written; the run ends "interrupted" (run.cpp).
  AnalysisResult& interrupted(AnalysisResult& r, int sig, double t) {
    fail(r, "interrupted", t);
    r.interrupted = sig;
    r.reason = fmt::format("interrupted by {} after the step to t = {:.9g} ({} steps)",
                           signal_name(sig), t, steps_);
    return r;
  }

  AnalysisResult& fail(AnalysisResult& r, const std::string& why, double t) {
    r.ok = false;
    r.reason = "dynamic analysis failed at t = " + config::short_number(t) + ": " + why;
    r.where = where_.is_object() ? where_ : nlohmann::json::object();
    r.where["time"] = t;
    r.statistics = statistics();
    r.final_probes = rec_.final_values();
    r.details = details();
    return r;
  }

  nlohmann::json details() const {
    return {{"formulation", layout_name(layout_)},
            {"initial_conditions", ic_},
            {"integrator",
             {{"kind", "generalized_alpha"},
              {"rho_infinity", ga_.rho_inf},
              {"alpha_m", ga_.alpha_m},
              {"alpha_f", ga_.alpha_f},
              {"gamma", ga_.gamma}}}};
  }

  nlohmann::json statistics() const {
    nlohmann::json lin = {
        {"kind", kLinearSolverNames[static_cast<int>(s_.linear_solver)]}};
    nlohmann::json rcond = nullptr;
    if (lu_) {
      add_condensed_lu_statistics(*lu_, lin);
      if (rcond_max_ >= 0.0) rcond = {{"smallest", rcond_min_}, {"largest", rcond_max_}};
    }
    return {{"integrator", "generalized_alpha"},
            {"steps", steps_},
            {"residual_evaluations", A_.stats().residual_evaluations},
            {"parallel_assembly_passes", A_.parallel_passes()},
            {"jacobian_evaluations", A_.stats().jacobian_evaluations},
            {"newton_iterations", newton_iterations_},
            {"convergence_failures", convergence_failures_},
            {"step_halvings", halvings_total_},
            {"linear_solver_setups", factorisations_},
            {"recoverable_failures", recoverable_failures_},
            {"events", events_.events_reached()},
            {"newton_matrix_rcond", rcond},
            {"linear_solver", lin},
            {"last_step", last_h_},
            {"unknowns", A_.n()},
            {"nonzeros", A_.nnz()},
            {"checkpoints", checkpoints_.count()}};
  }

  void initial_conditions() {
    const InitialConditionReport ic =
        consistent_initial_conditions(m_, state_, m_.reference_size());
    ic_ = initial_conditions_json(ic);
  }

  void setup() {
    const std::size_t n = static_cast<std::size_t>(A_.n());
    for (auto* v :
         {&y_, &y_prev_, &yp_, &yp_prev_, &w_, &y1_, &yp1_, &dy_, &ewt_, &atol_, &id_})
      v->assign(n, 0.0);
    values_.assign(static_cast<std::size_t>(A_.nnz()), 0.0);
    std::vector<Eigen::Vector4d> quats;
    for (const auto& ns : state_.nodes)
      quats.push_back(quat::from_rotation(Eigen::Map<const Eigen::Matrix3d>(ns.R)));
    store_dynamic(dofs_, m_, state_, quats, y_.data(), yp_.data());
    differential_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      differential_[i] = is_differential(dofs_.kind[i]) ? 1 : 0;
      if (!differential_[i]) yp_[i] = 0.0;
    }
    w_ = yp_;  // w_0 = y'_0 (Arnold and Bruls' start)
    error_test_vectors(dofs_, s_, id_.data(), atol_.data());
    make_lu();
  }

  void make_lu() {
    CondensedLUOptions o;
    o.condense = s_.linear_solver == LinearSolverChoice::Condensed;
    o.equilibrate = s_.linear_solver != LinearSolverChoice::Klu;
    // condensed: x, q eliminated through the kinematic rows, the EAS parameters
    // condensed (condensed_lu.hpp).
    lu_ = std::make_unique<CondensedLU>(
        A_.n(), A_.col_ptr(), A_.row_idx(),
        o.condense ? private_unknowns(m_, dofs_)
                   : std::vector<std::vector<alula_index>>{},
        o, o.condense ? kinematic_blocks(dofs_) : std::vector<KinematicBlock>{});
  }

  // The next time a step must end: an event, an output time or t_end.
  double next_stop() const {
    const double next_output =
        b_.output.interval > 0.0 ? rec_.next() : std::numeric_limits<double>::infinity();
    return events_.next_stop(next_output);
  }

  // The step towards `stop`: the current step size, evened out over the steps left
  // before the stop (no sliver step in front of an output or event time).
  double step_towards(double t, double stop) const {
    const double left = stop - t;
    const double k = std::ceil(left / h_ - 1e-9);
    return k <= 1.0 ? left : left / k;
  }

  // step_control "newton": the next step from this one's Newton iterations, towards
  // target_newton_iterations (h sqrt(target / iterations), within [h/2, 3h/2], at most
  // analysis.step): the step shrinks where Newton labours before it fails. On the
  // coarse hover (one cycle, 200 steps a cycle at most): 564 steps, 9 failures, 19.9 s,
  // against 430 steps, 81 failures, 30.0 s with the step fixed.
  void control_step(double h) {
    const double its =
        static_cast<double>(std::max(newton_iterations_ - its_before_, 1L));
    its_before_ = newton_iterations_;
    const double f = std::clamp(
        std::sqrt(static_cast<double>(s_.target_newton_iterations) / its), 0.5, 1.5);
    h_ = std::clamp(h * f, s_.step * std::ldexp(1.0, -kMaxHalvings), s_.step);
    halvings_ = 0;  // the controller grows the step back, not the doubling rule
  }

  bool cut_step() {
    ++convergence_failures_;
    if (halvings_ >= kMaxHalvings) return false;
    ++halvings_;
    ++halvings_total_;
    h_ *= 0.5;
    good_steps_ = 0;
    return true;
  }

  // One step from (t, y_, yp_, w_) to t1 into y1_, yp1_; false if Newton failed.
  bool advance(double t, double t1) {
    const double h = t1 - t;
    const double c = ga_.c(h);
    error_weights(dofs_, s_, atol_.data(), y_.data(), ewt_.data());
    norm_.update(s_, y_.data());
    predict(h);
    const int outcome = newton(t1, c, needs_jacobian(c));
    if (outcome == kFatal) throw KernelError(last_failure_);
    return outcome == kConverged;
  }

  // The derivatives extrapolated linearly from the last two steps (held on the first),
  // and the unknowns that go with them.
  void predict(double h) {
    const std::size_t n = y_.size();
    const double slope = last_h_ > 0.0 ? h / last_h_ : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (differential_[i]) {
        yp1_[i] = yp_[i] + slope * (yp_[i] - yp_prev_[i]);
        y1_[i] = ga_.predict(y_[i], yp_[i], w_[i], h, yp1_[i]);
      } else {  // extrapolated too (shell4's EAS parameters follow the strains)
        y1_[i] = y_[i] + slope * (y_[i] - y_prev_[i]);
        yp1_[i] = 0.0;
      }
    }
  }

  // Whether the step starts with a new matrix: none yet, too old, c moved too far, or a
  // kept matrix failed lately (then kept ones are skipped for 1, 3, 7, ... up to 31
  // steps: on the flapping plate a matrix one step old nearly always fails, and trying
  // it first costs two residuals a step).
  bool needs_jacobian(double c) const {
    if (!have_factor_) return true;
    if (s_.jacobian_max_age > 0 && age_ >= s_.jacobian_max_age) return true;
    if (steps_ < keep_again_at_) return true;
    return std::abs(c / c_factored_ - 1.0) > s_.jacobian_cj_change;
  }

  enum { kConverged, kFailed, kFatal };

  // A new matrix at the current iterate (y1_, yp1_); false if singular.
  bool new_matrix(double t1, double c, const EvalContext& ctx) {
    load_dynamic(dofs_, m_, t1, y1_.data(), yp1_.data(), iterate_);
    A_.jacobian(iterate_, ctx, 1.0, c, values_.data());
    if (!lu_->factor(values_.data())) {
      last_failure_ = "the Newton matrix is singular (unknown " +
                      A_.describe_dof(lu_->singular_column()) + ")";
      return false;
    }
    note_condition();
    ++factorisations_;
    have_factor_ = true;
    c_factored_ = c;
    age_ = 0;
    return true;
  }

  // Newton from the predictor. A kept matrix that converges slower than kSlowRate, or
  // any matrix that diverges, is replaced by one at the current iterate (after undoing
  // a diverging correction) and the iteration goes on from there, at most
  // kMaxRefreshes times a step: Newton with a fresh matrix converges quadratically from
  // a point closer than the predictor, where restarting from the predictor or halving
  // the step would both cost more (a halving also changes c, hence a new matrix, and
  // adds steps).
  int newton(double t1, double c, bool start_with_new_matrix) {
    EvalContext ctx;
    ctx.analysis = ALULA_ANALYSIS_DYNAMIC;
    ctx.cj = layout_ == Layout::DynamicIndex3 ? c : 1.0;
    ctx.y = y1_.data();
    ctx.yp = yp1_.data();
    const std::size_t n = y1_.size();
    bool fresh = false;  // the matrix was made in this step
    bool refresh = start_with_new_matrix;
    bool kept_failed = false;
    int refreshes = 0;
    double previous = -1.0;  // the last norm with the current matrix
    for (int k = 0; k < s_.max_newton_iterations; ++k) {
      try {
        if (refresh) {
          if (!new_matrix(t1, c, ctx)) return kFailed;
          fresh = true;
          refresh = false;
          previous = -1.0;
        }
        load_dynamic(dofs_, m_, t1, y1_.data(), yp1_.data(), iterate_);
        A_.residual(iterate_, ctx, dy_.data());
      } catch (const HookError& e) {
        where_ = e.where();
        last_failure_ = e.what();
        if (e.status != ALULA_RECOVERABLE) return kFatal;
        ++recoverable_failures_;
        return kFailed;
      }
      for (std::size_t i = 0; i < n; ++i) dy_[i] = -dy_[i];
      lu_->solve(dy_.data());
      // A matrix factored for another c solves for the wrong y' weight; rescaling the
      // correction by 2 / (1 + c / c_factored) (IDA's cj ratio) restores the leading
      // behaviour.
      if (c != c_factored_) {
        const double ratio = 2.0 / (1.0 + c / c_factored_);
        for (std::size_t i = 0; i < n; ++i) dy_[i] *= ratio;
      }
      apply_correction(c, 1.0);
      ++newton_iterations_;
      const double norm =
          norm_.wrms(dy_.data(), ewt_.data(), nullptr, static_cast<long>(n));
      if (log().should_log(spdlog::level::trace)) trace_iteration(k, norm, fresh);
      if (!std::isfinite(norm)) {
        last_failure_ = "the Newton correction is not finite";
        return kFailed;
      }
      bool converged = norm <= 1e-3 * s_.newton_tolerance;  // the predictor was it
      if (previous > 0.0) {
        const double rate = norm / previous;
        const bool diverging = rate > kDivergingRate;
        if (diverging || (!fresh && rate > kSlowRate)) {
          if (!fresh) kept_failed = true;
          if (refreshes >= kMaxRefreshes) {
            last_failure_ = "Newton diverged (contraction rate " + std::to_string(rate) +
                            ", after " + std::to_string(refreshes) + " new matrices)";
            return kFailed;
          }
          if (diverging) apply_correction(c, -1.0);  // back to the better iterate
          ++refreshes;
          refresh = true;
          continue;
        }
        converged = converged || rate / (1.0 - rate) * norm <= s_.newton_tolerance;
      }
      if (converged) {
        ++age_;
        if (kept_failed) {
          kept_backoff_ = std::min(2 * kept_backoff_ + 1, 31L);
          keep_again_at_ = steps_ + 1 + kept_backoff_;
        } else if (!start_with_new_matrix) {
          kept_backoff_ = 0;  // a kept matrix served: keep trying them
        }
        return kConverged;
      }
      previous = norm;
    }
    last_failure_ = "Newton did not converge in " +
                    std::to_string(s_.max_newton_iterations) + " iterations";
    return kFailed;
  }

  // y1 += sign dy, y1' += sign c dy (the derivatives of the differential unknowns).
  void apply_correction(double c, double sign) {
    for (std::size_t i = 0; i < y1_.size(); ++i) {
      y1_[i] += sign * dy_[i];
      if (differential_[i]) yp1_[i] += sign * c * dy_[i];
    }
  }

  // --log-level trace: each Newton iteration's weighted norm and the unknown with the
  // largest weighted correction (what keeps Newton from converging).
  void trace_iteration(int k, double norm, bool new_matrix) const {
    double worst = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < dy_.size(); ++i)
      if (std::abs(dy_[i] * ewt_[i]) > worst) {
        worst = std::abs(dy_[i] * ewt_[i]);
        at = i;
      }
    log().trace(
        "generalized-alpha: Newton {} norm {:.3e} ({} matrix), largest {:.3e} at {}", k,
        norm, new_matrix ? "new" : "kept", worst,
        A_.describe_dof(static_cast<alula_index>(at)));
  }

  // The step to t is accepted in y1_, yp1_: the method's history moves on, the
  // quaternions are normalised, and the plugins commit; then rows, events.
  void accepted(double t) {
    const std::size_t n = y_.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (differential_[i]) w_[i] = ga_.next_w(yp1_[i], yp_[i], w_[i]);
      yp_prev_[i] = yp_[i];
      y_prev_[i] = y_[i];
      y_[i] = y1_[i];
      yp_[i] = yp1_[i];
    }
    for (const NodeDofs& nd : dofs_.nodes) {
      double* q = &y_[static_cast<std::size_t>(nd.rot)];
      const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(len > 0.0)) continue;
      for (int c = 0; c < 4; ++c) {
        const std::size_t i = static_cast<std::size_t>(nd.rot + c);
        y_[i] /= len;
        yp_[i] /= len;
        yp_prev_[i] /= len;
        w_[i] /= len;
      }
    }
    if (halvings_ > 0 && ++good_steps_ >= kGoodStepsToGrow) {
      h_ = std::min(2.0 * h_, s_.step);
      --halvings_;
      good_steps_ = 0;
    }
    load_dynamic(dofs_, m_, t, y_.data(), yp_.data(), state_);
    if (b_.output.interval <= 0.0 ||
        rec_.next() <= t + events_.tolerance()) {  // a row at every step, or due
      refresh(state_, y_.data(), yp_.data());
      rec_.write(state_, t, events_.tolerance());
      last_output_ = t;
    }
    commit_instances(m_, state_, ALULA_ANALYSIS_DYNAMIC);
    rec_.commit_step(state_);
    at_event_ = !events_.empty() && events_.reached(m_, state_) > 0;
    rec_.progress(t, steps_);
  }

  // A checkpoint is due at the first accepted step at or past the scheduled time (or
  // step count) that ends on an aerodynamic event when the model has events (the wake
  // then stands at the step's end).
  bool checkpoint_due(double t, bool at_event) const {
    return (events_.empty() || at_event) && checkpoints_.due(t, steps_);
  }

  // The whole state after the step to t, in the order resume() reads it: the outputs
  // (the recorder), the events, the instances, then the method's own vectors and
  // counters. With restart, the integrator then starts again from it as a resumed run
  // does: a new matrix and a new factorisation at the next step.
  void checkpoint(double t) {
    CheckpointData d;
    rec_.save(d);
    events_.save(d);
    save_instance_states(m_, d);
    d.put(t);
    for (const auto* v : {&y_, &yp_, &y_prev_, &yp_prev_, &w_}) d.put(*v);
    d.put(h_);
    d.put(last_h_);
    d.put(last_output_);
    for (long long v :
         {static_cast<long long>(halvings_), static_cast<long long>(good_steps_),
          static_cast<long long>(its_before_), static_cast<long long>(kept_backoff_),
          static_cast<long long>(keep_again_at_), static_cast<long long>(steps_),
          static_cast<long long>(newton_iterations_),
          static_cast<long long>(convergence_failures_),
          static_cast<long long>(halvings_total_),
          static_cast<long long>(factorisations_),
          static_cast<long long>(recoverable_failures_)})
      d.put(v);
    d.put(ic_.dump());
    write_checkpoint(dir_, b_.control.config_hash, "dynamic/generalized_alpha", d);
    checkpoints_.written(t, steps_);
    if (b_.control.checkpoints.restart) restart_solver();
  }

  // What a resumed process starts with: no kept matrix, a fresh factorisation object.
  void restart_solver() {
    have_factor_ = false;
    age_ = 0;
    make_lu();
  }

  // Reads the checkpoint in checkpoint()'s order (the recorder has read its part);
  // returns its t.
  double resume() {
    CheckpointData& d = *b_.control.resume;
    events_.load(d);
    load_instance_states(m_, d);
    const double t = d.get_double();
    for (auto* v : {&y_, &yp_, &y_prev_, &yp_prev_, &w_}) {
      std::vector<double> x = d.get_doubles();
      if (x.size() != v->size())
        throw KernelError("checkpoint " + d.source +
                          ": its unknowns are not the model's");
      *v = std::move(x);
    }
    h_ = d.get_double();
    last_h_ = d.get_double();
    last_output_ = d.get_double();
    halvings_ = static_cast<int>(d.get_long());
    good_steps_ = static_cast<int>(d.get_long());
    its_before_ = static_cast<long>(d.get_long());
    kept_backoff_ = static_cast<long>(d.get_long());
    keep_again_at_ = static_cast<long>(d.get_long());
    steps_ = static_cast<long>(d.get_long());
    newton_iterations_ = static_cast<long>(d.get_long());
    convergence_failures_ = static_cast<long>(d.get_long());
    halvings_total_ = static_cast<long>(d.get_long());
    factorisations_ = static_cast<long>(d.get_long());
    recoverable_failures_ = static_cast<long>(d.get_long());
    ic_ = nlohmann::json::parse(d.get_string());
    load_dynamic(dofs_, m_, t, y_.data(), yp_.data(), state_);
    state_.t = t;
    log().info("resumed at t = {:.9g} ({} steps) from {}", t, steps_, d.source);
    return t;
  }

  // An aerodynamic model reports its most recent loads evaluation in its output fields,
  // so before a row is written the residual is evaluated at the row's state.
  void refresh(const State& s, const double* y, const double* yp) {
    if (!refresh_outputs_) return;
    EvalContext ctx;
    ctx.analysis = ALULA_ANALYSIS_DYNAMIC;
    ctx.y = y;
    ctx.yp = yp;
    if (layout_ == Layout::DynamicIndex3) ctx.cj = c_factored_ > 0.0 ? c_factored_ : 1.0;
    dy_.resize(y_.size());
    A_.residual(s, ctx, dy_.data());
  }

  void note_condition() {
    rcond_min_ = std::min(rcond_min_, lu_->rcond());
    rcond_max_ = std::max(rcond_max_, lu_->rcond());
  }

  BuiltModel& b_;
  Model& m_;
  const DynamicSettings s_;
  const GeneralizedAlpha ga_;
  Layout layout_;
  DofMap dofs_;
  Assembler A_;
  TangentNorm norm_;
  std::filesystem::path dir_;
  Recorder rec_;
  EventSchedule events_;
  const bool refresh_outputs_;
  std::unique_ptr<CondensedLU> lu_;
  // The accepted step (y, y', w), the step being solved (y1, y1'), Newton's correction,
  // the weights and the per-unknown vectors of the error test.
  std::vector<double> y_, y_prev_, yp_, yp_prev_, w_, y1_, yp1_, dy_, ewt_, atol_, id_,
      values_;
  std::vector<char> differential_;
  double h_ = s_.step, last_h_ = 0.0, last_output_ = 0.0;
  double c_factored_ = 0.0;
  bool have_factor_ = false;
  long kept_backoff_ = 0, keep_again_at_ = 0, its_before_ = 0;
  long age_ = 0;
  int halvings_ = 0, good_steps_ = 0;
  long steps_ = 0, newton_iterations_ = 0, convergence_failures_ = 0, halvings_total_ = 0,
       factorisations_ = 0, recoverable_failures_ = 0;
  double rcond_min_ = 1.0, rcond_max_ = -1.0;
  CheckpointSchedule checkpoints_;
  bool at_event_ = false;  // the last accepted step ended on an aerodynamic event
  State state_, iterate_;
  std::string last_failure_;
  nlohmann::json where_;
  nlohmann::json ic_ = nlohmann::json::object();
};

}  // namespace

AnalysisResult run_dynamic_generalized_alpha(BuiltModel& b,
                                             const std::filesystem::path& dir) {
  AlphaSolver s(b, dir);
  return s.run();
}

}  // namespace alula::kernel
