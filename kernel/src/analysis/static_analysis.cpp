// Statics: Newton on F(y, lambda) = 0 with load stepping on the kernel-owned load
// parameter lambda (0 to 1), a tangent predictor, and cut-back on failure. Rotations are
// updated multiplicatively (R <- exp(dtheta) R); every accepted step is committed and is
// an output point.
//
// Convergence (both must hold; multiplier increments also get the round-off floor):
//   |F|_inf <= max(residual_tolerance * F_scale, 16 eps |J|_max L),
//       F_scale = max(|dF/dlambda|_inf, |F(y0, 0)|_inf, 1e-300)  (the load scale),
//       the second term the round-off floor of the residual (largest Jacobian entry
//       times the model size L)
//   |dx|_inf <= increment_tolerance * L, L = size of the reference model (or 1),
//   |dtheta|_inf <= increment_tolerance, multipliers |dl_k| <= tol (|l_k| + F_scale),
//   internal unknowns |dq_k| <= tol (|q_k| + scale_k).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "alula/config/format.hpp"
#include "alula/kernel/analysis.hpp"
#include "alula/kernel/checkpoint.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/interrupt.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/recorder.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/condensed_lu.hpp"
#include "alula/kernel/solver/state_io.hpp"

namespace alula::kernel {
namespace {

// analysis.linear_solver: klu factors the matrix as assembled.
CondensedLUOptions linear_solver_options(LinearSolverChoice c) {
  CondensedLUOptions o;
  o.condense = c == LinearSolverChoice::Condensed;
  o.equilibrate = c != LinearSolverChoice::Klu;
  return o;
}

class StaticSolver {
 public:
  StaticSolver(BuiltModel& b, const StaticSettings& settings,
               const std::filesystem::path& dir)
      : b_(b),
        m_(*b.model),
        dofs_(DofMap::build(m_, Layout::Static)),
        A_(m_, dofs_),
        F_(A_.n()),
        J_(A_.nnz()),
        dF_(A_.n()),
        rec_(dir, b, "lambda", 0.0, 1.0),
        s_(settings),
        dir_(dir),
        checkpoints_(b.control.checkpoints, 1e-12) {
    make_lu();
    if (s_.path == StaticSettings::Path::Displacement) {
      const auto id = static_cast<std::size_t>(s_.control_node);
      control_dof_ = dofs_.nodes[id].x + s_.control_component;
    }
    L_ = m_.reference_size();
  }

  // The converged state at the end of the run (the last accepted point).
  const State& state() const { return y_; }

  AnalysisResult run() {
    AnalysisResult r;
    y_ = m_.reference_state();
    try {
      if (s_.linear) return linear(r);
      if (b_.control.resume) {
        resume();
      } else {
        load_scale(0.0);
        if (!newton(0.0)) return fail(r, "no equilibrium: " + last_failure_, 0.0);
        accept(0.0);
        dl_ = 1.0 / s_.steps;
      }
      checkpoints_.start(travel_, steps_done_);
      if (s_.path != StaticSettings::Path::Load) return follow_path(r);
      const double dl_max = 1.0 / s_.steps;
      while (lambda_ < 1.0) {
        const double target = (lambda_ + dl_ >= 1.0 - 1e-12) ? 1.0 : lambda_ + dl_;
        const State snap = y_;
        if (s_.predictor && have_factor_) {
          try {
            predict(lambda_, target);
          } catch (const HookError& e) {
            if (e.status != ALULA_RECOVERABLE) throw;
            y_ = snap;  // no prediction: Newton starts from the last step
          }
        }
        if (newton(target)) {
          lambda_ = travel_ = target;
          accept(lambda_);
          ++steps_done_;
          rec_.progress(lambda_, steps_done_);
          if (cutbacks_in_row_ == 0 && last_iterations_ <= 4)
            dl_ = std::min(2.0 * dl_, dl_max);
          cutbacks_in_row_ = 0;
          if (lambda_ < 1.0 && checkpoints_.due(travel_, steps_done_)) checkpoint();
          if (const int sig = interrupt_signal(); sig != 0 && lambda_ < 1.0)
            return interrupted(r, sig, lambda_);
        } else {
          y_ = snap;
          have_factor_ = false;
          ++cutbacks_;
          ++cutbacks_in_row_;
          dl_ *= 0.5;
          if (dl_ < kStalledIncrement / s_.steps)
            return fail(r, stopped_moving("load", dl_ * s_.steps), lambda_);
          log().debug("static: no convergence from lambda {} to {}; cut back to {}",
                      lambda_, target, dl_);
          if (cutbacks_in_row_ > s_.max_cutbacks)
            return fail(r,
                        "Newton failed to converge after " +
                            std::to_string(s_.max_cutbacks) +
                            " cut-backs: " + last_failure_,
                        lambda_);
        }
      }
      r.statistics = statistics();
      rec_.done();
    } catch (const HookError& e) {
      return fail(r, e, y_.lambda);
    }
    r.final_probes = rec_.final_values();
    return r;
  }

 private:
  // A hook's error: where it happened comes from its fields.
  AnalysisResult& fail(AnalysisResult& r, const HookError& e, double lambda) {
    fail(r, e.what(), lambda);
    r.where.update(e.where());
    r.where["lambda"] = lambda;
    return r;
  }
  // Stopped by SIGINT or SIGTERM after the step that reached lambda: every output row
  // up to it is written; the run ends "interrupted" (run.cpp).
  AnalysisResult& interrupted(AnalysisResult& r, int sig, double lambda) {
    fail(r, "interrupted", lambda);
    r.interrupted = sig;
    r.reason =
        fmt::format("interrupted by {} after the step to lambda = {:.9g} ({} steps)",
                    signal_name(sig), lambda, steps_done_);
    return r;
  }
  // The watchdog: a path whose increment has fallen to this fraction of the first
  // (step by step, each converging with many iterations, or cut back after every other
  // step) no longer moves; it would run on to max_steps.
  static constexpr double kStalledIncrement = 1e-10;
  static std::string stopped_moving(const char* path, double fraction) {
    return fmt::format(
        "the {} path stopped moving: its increment fell to {:.2g} of the first (a limit "
        "point or bifurcation the path cannot pass, or a load beyond the structure's?)",
        path, fraction);
  }

  AnalysisResult& fail(AnalysisResult& r, const std::string& why, double lambda) {
    r.ok = false;
    r.reason =
        "static analysis failed at lambda = " + config::short_number(lambda) + ": " + why;
    r.where = {{"lambda", lambda}, {"load_steps", steps_done_}};
    r.statistics = statistics();
    r.final_probes = rec_.final_values();
    return r;
  }

  // Linear analysis: the reference is the (unloaded) equilibrium, the response to the
  // full load is one solve with the reference tangent. Rotations take the increment as
  // their rotation vector, positions add it: exactly the linearised solution.
  AnalysisResult& linear(AnalysisResult& r) {
    accept(0.0);
    y_.lambda = 1.0;
    A_.residual(y_, ctx(), F_.data());
    if (!factor()) return fail(r, last_failure_, 1.0);
    Eigen::VectorXd d = -F_;
    lu_->solve(d.data());
    if (!d.allFinite()) return fail(r, "non-finite solution of the linear system", 1.0);
    apply_static_increment(dofs_, m_, d.data(), 1.0, y_);
    ++iterations_;
    ++steps_done_;
    accept(1.0);
    r.statistics = statistics();
    rec_.done();
    r.final_probes = rec_.final_values();
    return r;
  }

  // ------------------------------------------------------------ path following
  //
  // Both methods add lambda as an unknown and border the Newton system with one more
  // equation; every iteration solves J a = -F and J b = -dF/dlambda with one
  // factorisation and takes dy = a + dl b.
  //   arc length (Crisfield, cylindrical): |Dy|_w^2 = ds^2 over the step increment Dy
  //     of the node unknowns (positions / L, rotations in rad; multipliers and internal
  //     unknowns are excluded), a quadratic in dl whose root keeps Dy closest to its
  //     previous value; the predictor is the tangent b scaled to ds, its sign that of
  //     the last step's increment (so the path keeps going forward through limit
  //     points); ds adapts as sqrt(target_iterations / iterations), halves on failure.
  //     A step that would end beyond lambda = 1 is redone in load control to exactly 1.
  //   displacement control: the control DOF's step increment is fixed, Dy_c =
  //     control_value / steps, so dl = (Dy_c* - Dy_c - a_c) / b_c.
  double weight(alula_index i) const {
    switch (dofs_.kind[static_cast<std::size_t>(i)]) {
      case DofKind::Position:
        return 1.0 / L_;
      case DofKind::Rotation:
        return 1.0;
      default:
        return 0.0;
    }
  }
  double wnorm2(const Eigen::VectorXd& v) const {
    double s = 0.0;
    for (alula_index i = 0; i < v.size(); ++i) s += std::pow(weight(i) * v[i], 2);
    return s;
  }
  double wdot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    double s = 0.0;
    for (alula_index i = 0; i < a.size(); ++i) s += weight(i) * weight(i) * a[i] * b[i];
    return s;
  }

  // Tangent b = -J^{-1} dF/dlambda at the current state (factorises J).
  bool tangent(double lambda, Eigen::VectorXd& b) {
    y_.lambda = lambda;
    if (!factor()) return false;
    dF_dlambda(lambda);
    b = -dF_;
    lu_->solve(b.data());
    return b.allFinite();
  }

  // One path step from the converged (lambda) with increment size ds (arc length) or
  // control increment; on success lambda and the state are the new point and Dy the
  // step's increment.
  bool path_step(double& lambda, double ds, Eigen::VectorXd& Dy, double& dl_total) {
    const bool arc = s_.path == StaticSettings::Path::ArcLength;
    Eigen::VectorXd b(A_.n()), a(A_.n()), d(A_.n());
    if (!tangent(lambda, b)) {
      last_failure_ = "singular tangent at the start of the step (" + last_failure_ + ")";
      return false;
    }
    // Predictor.
    double dl;
    if (arc) {
      const double nb = std::sqrt(wnorm2(b));
      if (!(nb > 0.0)) {
        last_failure_ = "the load moves no node unknown (zero tangent)";
        return false;
      }
      const double sign = Dy.size() == A_.n() && wdot(Dy, b) < 0.0 ? -1.0 : 1.0;
      dl = sign * ds / nb;
    } else {
      if (b[control_dof_] == 0.0) {
        last_failure_ = "the load does not move the control DOF (zero tangent there)";
        return false;
      }
      dl = ds / b[control_dof_];
    }
    Dy = dl * b;
    dl_total = dl;
    apply_static_increment(dofs_, m_, Dy.data(), 1.0, y_);
    lambda += dl;
    for (int it = 1; it <= s_.max_iterations; ++it) {
      y_.lambda = lambda;
      A_.residual(y_, ctx(), F_.data());
      const double rn = F_.lpNorm<Eigen::Infinity>();
      if (!tangent(lambda, b)) return false;
      a = -F_;
      lu_->solve(a.data());
      double ddl;
      if (arc) {
        const Eigen::VectorXd u = Dy + a;
        const double qa = wnorm2(b), qb = 2.0 * wdot(u, b), qc = wnorm2(u) - ds * ds;
        const double disc = qb * qb - 4.0 * qa * qc;
        if (!(disc >= 0.0) || !(qa > 0.0)) {
          last_failure_ = "the arc-length equation has no real root";
          return false;
        }
        const double r1 = (-qb + std::sqrt(disc)) / (2.0 * qa);
        const double r2 = (-qb - std::sqrt(disc)) / (2.0 * qa);
        // The root whose increment stays closest to the step's direction so far.
        ddl = wdot(Dy, u + r1 * b) >= wdot(Dy, u + r2 * b) ? r1 : r2;
      } else {
        ddl = (ds - Dy[control_dof_] - a[control_dof_]) / b[control_dof_];
      }
      d = a + ddl * b;
      if (!d.allFinite()) {
        last_failure_ = "non-finite Newton increment";
        return false;
      }
      apply_static_increment(dofs_, m_, d.data(), 1.0, y_);
      Dy += d;
      lambda += ddl;
      dl_total += ddl;
      ++iterations_;
      if (s_.log_iterations)
        log().info(
            "static {} lambda = {:.6g} iteration {}: |F|_inf = {:.3e} (scale {:.3e}), "
            "|dy|_inf = {:.3e}, dlambda = {:.3e}",
            s_.path_name(), lambda, it, rn, F_scale_, d.lpNorm<Eigen::Infinity>(), ddl);
      if (converged(rn, d) &&
          std::abs(ddl) <= s_.increment_tolerance * (1.0 + std::abs(lambda))) {
        last_iterations_ = it;
        accepted_residual_ = rn;
        return true;
      }
      if (rn > 1e12 * F_scale_) {
        last_failure_ = "residual diverged";
        return false;
      }
    }
    last_failure_ =
        "no convergence in " + std::to_string(s_.max_iterations) + " iterations";
    return false;
  }

  AnalysisResult& follow_path(AnalysisResult& r) {
    const bool arc = s_.path == StaticSettings::Path::ArcLength;
    if (!b_.control.resume) {
      // Initial increment: arc length of the first load step of size 1/steps along the
      // tangent; displacement control: control_value / steps.
      if (arc) {
        Eigen::VectorXd b(A_.n());
        if (!tangent(0.0, b)) return fail(r, "singular tangent at lambda = 0", 0.0);
        ds_ = std::sqrt(wnorm2(b)) / s_.steps;
      } else {
        ds_ = s_.control_value / s_.steps;
      }
      // Arc length: a bound against runaway growth (default), or a sampling density.
      ds_max_ = (arc ? s_.max_increment : 1000.0) * std::abs(ds_);
      ds_first_ = std::abs(ds_);
    }
    double& lambda = lambda_;
    while (steps_done_ < s_.max_steps) {
      const State snap = y_;
      const double lambda0 = lambda;
      Eigen::VectorXd Dy_try = Dy_;
      double dl = 0.0;
      bool ok = false;
      try {
        ok = path_step(lambda, ds_, Dy_try, dl);
      } catch (const HookError& e) {
        if (e.status != ALULA_RECOVERABLE) throw;
        last_failure_ = e.what();
      }
      if (ok && arc && lambda > 1.0 && lambda0 < 1.0) {
        // Overshot lambda = 1: redo the step in load control to exactly 1 (with the
        // tangent predictor).
        y_ = snap;
        predict(lambda0, 1.0);
        ok = newton(1.0);
        lambda = 1.0;
        if (!ok) {
          y_ = snap;
          lambda = lambda0;
        }
      }
      if (!ok) {
        y_ = snap;
        lambda = lambda0;
        ++cutbacks_;
        ++cutbacks_in_row_;
        ds_ *= 0.5;
        log().debug("static {}: step from lambda {} failed ({}); increment halved to {}",
                    s_.path_name(), lambda0, last_failure_, ds_);
        if (std::abs(ds_) < kStalledIncrement * ds_first_)
          return fail(r, stopped_moving(s_.path_name(), std::abs(ds_) / ds_first_),
                      lambda);
        if (cutbacks_in_row_ > s_.max_cutbacks)
          return fail(r,
                      std::string(s_.path_name()) + " step failed after " +
                          std::to_string(s_.max_cutbacks) +
                          " cut-backs: " + last_failure_,
                      lambda);
        continue;
      }
      Dy_ = Dy_try;
      ++steps_done_;
      travel_ += std::abs(lambda - lambda0);
      accept(lambda);
      rec_.progress(std::min(lambda, 1.0), steps_done_);
      cutbacks_in_row_ = 0;
      if (arc && lambda >= 1.0) break;
      if (!arc) {
        control_done_ += ds_;
        if (std::abs(control_done_) >= std::abs(s_.control_value) * (1.0 - 1e-12)) break;
        // Last increment lands exactly on control_value.
        ds_ = std::copysign(
            std::min(std::abs(ds_), std::abs(s_.control_value - control_done_)), ds_);
      } else {
        // Adapt the arc length to the Newton effort of this step.
        const double f = std::sqrt(static_cast<double>(s_.target_iterations) /
                                   std::max(1, last_iterations_));
        ds_ = std::min(ds_max_, ds_ * std::clamp(f, 0.5, 2.0));
        if (ds_ < kStalledIncrement * ds_first_)
          return fail(r, stopped_moving(s_.path_name(), ds_ / ds_first_), lambda);
      }
      if (checkpoints_.due(travel_, steps_done_)) checkpoint();
      if (const int sig = interrupt_signal()) return interrupted(r, sig, lambda);
    }
    if (steps_done_ >= s_.max_steps && lambda < 1.0 && arc)
      return fail(r, "max_steps reached before lambda = 1", lambda);
    r.statistics = statistics();
    r.statistics["path"] = s_.path_name();
    rec_.done();
    r.final_probes = rec_.final_values();
    return r;
  }

  // ------------------------------------------------------------ checkpoints
  //
  // After an accepted step that is due (the load parameter's travel, sum |dlambda|, or
  // the step count): the outputs (the recorder), the instances' saved states, the
  // converged state, and where the path stands (lambda, the next increment, the last
  // step's increment Dy that orients the arc-length predictor, the counters). A resumed
  // run, and with restart an uninterrupted one, continues with a new factorisation
  // object and the tangent refactorised at the converged state.
  void checkpoint() {
    CheckpointData d;
    rec_.save(d);
    save_instance_states(m_, d);
    save_state(y_, d);
    for (double v : {lambda_, dl_, ds_, ds_max_, ds_first_, control_done_, travel_,
                     F_scale_, accepted_residual_})
      d.put(v);
    d.put(std::vector<double>(Dy_.data(), Dy_.data() + Dy_.size()));
    for (long v :
         {iterations_, steps_done_, cutbacks_, static_cast<long>(last_iterations_),
          factorisations_before_ + lu_->factorisations(),
          full_before_ + lu_->full_factorisations(),
          re_before_ + lu_->refactorisations()})
      d.put(static_cast<long long>(v));
    write_checkpoint(dir_, b_.control.config_hash, "static", d);
    checkpoints_.written(travel_, steps_done_);
    if (b_.control.checkpoints.restart) restart_solver();
  }

  // Reads the checkpoint in checkpoint()'s order (the recorder has read its part).
  void resume() {
    CheckpointData& d = *b_.control.resume;
    load_instance_states(m_, d);
    load_state(m_, d, y_);
    for (double* v : {&lambda_, &dl_, &ds_, &ds_max_, &ds_first_, &control_done_,
                      &travel_, &F_scale_, &accepted_residual_})
      *v = d.get_double();
    const std::vector<double> Dy = d.get_doubles();
    if (!Dy.empty() && static_cast<alula_index>(Dy.size()) != A_.n())
      throw KernelError("checkpoint " + d.source + ": its unknowns are not the model's");
    Dy_ = Eigen::Map<const Eigen::VectorXd>(Dy.data(),
                                            static_cast<Eigen::Index>(Dy.size()));
    iterations_ = static_cast<long>(d.get_long());
    steps_done_ = static_cast<long>(d.get_long());
    cutbacks_ = static_cast<long>(d.get_long());
    last_iterations_ = static_cast<int>(d.get_long());
    factorisations_before_ = static_cast<long>(d.get_long());
    full_before_ = static_cast<long>(d.get_long());
    re_before_ = static_cast<long>(d.get_long());
    restart_solver();
    log().info("resumed at lambda = {:.9g} ({} steps) from {}", lambda_, steps_done_,
               d.source);
  }

  // A new factorisation object (as a new process has), the tangent factorised at the
  // converged state for the next predictor.
  void restart_solver() {
    factorisations_before_ += lu_->factorisations();
    full_before_ += lu_->full_factorisations();
    re_before_ += lu_->refactorisations();
    make_lu();
    have_factor_ = false;
    y_.lambda = lambda_;
    factor();
  }

  void make_lu() {
    lu_ = std::make_unique<CondensedLU>(A_.n(), A_.col_ptr(), A_.row_idx(),
                                        s_.linear_solver == LinearSolverChoice::Condensed
                                            ? private_unknowns(m_, dofs_)
                                            : std::vector<std::vector<alula_index>>{},
                                        linear_solver_options(s_.linear_solver));
  }

  nlohmann::json statistics() const {
    return {{"load_steps", steps_done_},
            {"newton_iterations", iterations_},
            {"cutbacks", cutbacks_},
            {"residual_evaluations", A_.stats().residual_evaluations},
            {"parallel_assembly_passes", A_.parallel_passes()},
            {"jacobian_evaluations", A_.stats().jacobian_evaluations},
            {"factorizations", factorisations_before_ + lu_->factorisations()},
            {"linear_solver",
             {{"kind", kLinearSolverNames[static_cast<int>(s_.linear_solver)]},
              {"condensed_unknowns", lu_->condensed_unknowns()},
              {"full_factorizations", full_before_ + lu_->full_factorisations()},
              {"refactorizations", re_before_ + lu_->refactorisations()},
              {"last_rcond", lu_->rcond()}}},
            // |F|_inf the convergence test accepted at the last converged step, and the
            // load scale F_scale it was measured against (see the top of this file).
            {"final_residual", accepted_residual_},
            {"load_scale", F_scale_},
            {"unknowns", A_.n()},
            {"nonzeros", A_.nnz()},
            {"checkpoints", checkpoints_.count()}};
  }

  static EvalContext ctx() {
    EvalContext c;
    c.analysis = ALULA_ANALYSIS_STATIC;
    return c;
  }

  // dF/dlambda by a central residual difference (the kernel's, so no plugin has to):
  // the iterate with its load parameter moved by +-h.
  void dF_dlambda(double lambda) {
    const double h = 1e-6;
    Eigen::VectorXd Fp(A_.n()), Fm(A_.n());
    y_.lambda = lambda + h;
    A_.residual(y_, ctx(), Fp.data());
    y_.lambda = lambda - h;
    A_.residual(y_, ctx(), Fm.data());
    y_.lambda = lambda;
    dF_ = (Fp - Fm) / (2.0 * h);
  }

  void load_scale(double lambda) {
    dF_dlambda(lambda);
    y_.lambda = lambda;
    A_.residual(y_, ctx(), F_.data());
    F_scale_ =
        std::max({dF_.lpNorm<Eigen::Infinity>(), F_.lpNorm<Eigen::Infinity>(), 1e-300});
  }

  bool factor() {
    A_.jacobian(y_, ctx(), 1.0, 0.0, J_.data());
    // The residual cannot be computed more accurately than its largest stiffness times
    // the model size times eps: a load small against the stiffness (a linear-range
    // check) would otherwise ask for a residual below round-off.
    roundoff_floor_ =
        16.0 * std::numeric_limits<double>::epsilon() * J_.cwiseAbs().maxCoeff() * L_;
    if (!lu_->factor(J_.data())) {
      // A zero pivot at a multiplier: its constraint repeats others (the diagnosis of
      // the dynamic initial conditions); elsewhere: a free unknown or a limit point.
      const alula_index col = lu_->singular_column();
      const bool multiplier =
          col >= 0 && dofs_.kind[static_cast<std::size_t>(col)] == DofKind::Multiplier;
      last_failure_ = "singular Jacobian (zero pivot at " + A_.describe_dof(col) +
                      (multiplier ? ": redundant constraints, the constraint equations "
                                    "are not independent (two supports of the same "
                                    "unknowns?)"
                                  : ": nothing resists that unknown, or the model is at "
                                    "a limit point") +
                      ")";
      have_factor_ = false;
      return false;
    }
    have_factor_ = true;
    return true;
  }

  // Euler predictor along the tangent: J dy = -dF/dlambda (target - lambda).
  void predict(double lambda, double target) {
    dF_dlambda(lambda);
    Eigen::VectorXd d = -(target - lambda) * dF_;
    lu_->solve(d.data());
    if (d.allFinite()) apply_static_increment(dofs_, m_, d.data(), 1.0, y_);
  }

  bool converged_increment(const Eigen::VectorXd& d) const {
    for (alula_index i = 0; i < dofs_.n; ++i) {
      const double di = std::abs(d[i]);
      switch (dofs_.kind[static_cast<std::size_t>(i)]) {
        case DofKind::Position:
          if (di > s_.increment_tolerance * L_) return false;
          break;
        case DofKind::Rotation:
          if (di > s_.increment_tolerance) return false;
          break;
        case DofKind::Multiplier:  // a force: relative to itself and the load scale
          if (di > s_.increment_tolerance * (std::abs(internal_value(i)) + F_scale_) +
                       roundoff_floor_)
            return false;
          break;
        default:  // internal unknowns: relative to themselves and their declared scale
          if (di > s_.increment_tolerance * (std::abs(internal_value(i)) +
                                             dofs_.scale[static_cast<std::size_t>(i)]))
            return false;
      }
    }
    return true;
  }

  // The convergence test of one Newton iteration (residual norm rn, increment d).
  bool converged(double rn, const Eigen::VectorXd& d) const {
    return rn <= std::max(s_.residual_tolerance * F_scale_, roundoff_floor_) &&
           converged_increment(d);
  }

  double internal_value(alula_index g) const {
    for (std::size_t k = 0; k < m_.instances.size(); ++k) {
      const alula_index f = dofs_.first_internal[k];
      if (f >= 0 && g >= f && g < f + m_.instances[k]->info.n_internal)
        return y_.q_of(*m_.instances[k])[g - f];
    }
    return 0.0;
  }

  // Newton at lambda; false (cut back) on no convergence or when an element reports a
  // recoverable failure (e.g. a shell turned beyond what it can represent in one step).
  bool newton(double lambda) {
    try {
      return newton_iterations(lambda);
    } catch (const HookError& e) {
      if (e.status != ALULA_RECOVERABLE) throw;
      last_failure_ = e.what();
      have_factor_ = false;
      return false;
    }
  }

  bool newton_iterations(double lambda) {
    y_.lambda = lambda;
    Eigen::VectorXd d(A_.n());
    for (int it = 1; it <= s_.max_iterations; ++it) {
      A_.residual(y_, ctx(), F_.data());
      const double rn = F_.lpNorm<Eigen::Infinity>();
      if (!factor()) return false;
      d = -F_;
      lu_->solve(d.data());
      if (!d.allFinite()) {
        last_failure_ = "non-finite Newton increment";
        return false;
      }
      apply_static_increment(dofs_, m_, d.data(), 1.0, y_);
      ++iterations_;
      const double dn = d.lpNorm<Eigen::Infinity>();
      if (s_.log_iterations)
        log().info(
            "static lambda = {:.6g} iteration {}: |F|_inf = {:.3e} (scale {:.3e}), "
            "|dy|_inf = {:.3e}",
            lambda, it, rn, F_scale_, dn);
      if (converged(rn, d)) {
        last_iterations_ = it;
        accepted_residual_ = rn;
        return true;
      }
      if (rn > 1e12 * F_scale_) {
        last_failure_ = "residual diverged";
        return false;
      }
    }
    last_failure_ =
        "no convergence in " + std::to_string(s_.max_iterations) + " iterations";
    return false;
  }

  void accept(double lambda) {
    y_.lambda = lambda;
    commit_instances(m_, y_, ALULA_ANALYSIS_STATIC);
    if (rec_.due(lambda) || lambda >= 1.0) rec_.write(y_, lambda);
  }

  BuiltModel& b_;
  Model& m_;
  DofMap dofs_;
  Assembler A_;
  std::unique_ptr<CondensedLU> lu_;
  Eigen::VectorXd F_, J_, dF_;
  Recorder rec_;
  const StaticSettings s_;
  std::filesystem::path dir_;
  CheckpointSchedule checkpoints_;
  State y_;  // the iterate: the point being converged, or the last accepted one
  double L_ = 1.0, F_scale_ = 1.0, roundoff_floor_ = 0.0;
  double accepted_residual_ = 0.0;  // |F|_inf at the last convergence
  bool have_factor_ = false;
  alula_index control_dof_ = -1;
  long iterations_ = 0, steps_done_ = 0, cutbacks_ = 0;
  // Where the path stands (saved in checkpoints): the load parameter, the next load
  // increment (load control) or path increment ds (arc length: its bound and first
  // value; displacement control: the control distance done), the last step's increment
  // and the load parameter's travel sum |dlambda| (the checkpoints' abscissa).
  double lambda_ = 0.0, dl_ = 0.0, ds_ = 0.0, ds_max_ = 0.0, ds_first_ = 0.0;
  double control_done_ = 0.0, travel_ = 0.0;
  Eigen::VectorXd Dy_;  // empty before the first path step
  // Factorisation counts of the objects before a restart (and of the resumed run).
  long factorisations_before_ = 0, full_before_ = 0, re_before_ = 0;
  int last_iterations_ = 0, cutbacks_in_row_ = 0;
  std::string last_failure_;
};

}  // namespace

AnalysisResult run_static(BuiltModel& b, const std::filesystem::path& dir) {
  StaticSolver s(b, b.analysis.get<StaticSettings>(), dir);
  return s.run();
}

AnalysisResult run_static(BuiltModel& b, const StaticSettings& settings,
                          const std::filesystem::path& dir, State& final_state) {
  StaticSolver s(b, settings, dir);
  AnalysisResult r = s.run();
  final_state = s.state();
  return r;
}

}  // namespace alula::kernel
