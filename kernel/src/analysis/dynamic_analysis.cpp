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

#include "alula/kernel/analysis.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/recorder.hpp"
#include "alula/kernel/solver/aged_newton.hpp"
#include "alula/kernel/solver/assembler.hpp"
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
        layout_(b.analysis.params.value("formulation", std::string("ggl")) == "index3"
                    ? Layout::DynamicIndex3
                    : Layout::DynamicGGL),
        dofs_(DofMap::build(m_, layout_)),
        A_(m_, dofs_),
        rec_(dir, b, "t", 0.0, b.analysis.params.value("t_end", 1.0)) {}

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
    const auto& p = b_.analysis.params;
    const double t_end = p.value("t_end", 1.0);
    m_.reset_state_to_reference();
    m_.time = 0.0;
    m_.lambda = 1.0;
    try {
      const InitialConditionReport ic =
          consistent_initial_conditions(m_, 0.0, m_.reference_size());
      ic_ = {{"position_violation_before", ic.position_violation_before},
             {"position_violation_after", ic.position_violation_after},
             {"velocity_violation_before", ic.velocity_violation_before},
             {"velocity_violation_after", ic.velocity_violation_after},
             {"acceleration_residual", ic.acceleration_residual},
             {"iterations", ic.iterations}};
      setup(p, t_end);
      rec_.start_time_integrals();
      rec_.write(0.0);
      double t = 0.0;
      const long max_steps = static_cast<long>(p.value("max_steps", 10000000.0));
      long steps = 0;
      while (t < t_end) {
        if (steps >= max_steps)
          return fail(
              r, "reached max_steps (" + std::to_string(max_steps) + ") before t_end", t);
        const int flag = IDASolve(ida_, t_end, &t, y_, yp_, IDA_ONE_STEP);
        ++steps;
        if (flag < 0) {
          std::string why = hook_error_.empty() ? last_ida_message_ : hook_error_;
          return fail(r, std::string("IDA ") + IDAGetReturnFlagName(flag) + ": " + why,
                      t);
        }
        output_until(t);
        note_largest_local_error();
        note_newton_matrix_condition();
        load_dynamic(dofs_, NV_DATA_S(y_), NV_DATA_S(yp_), m_);
        m_.time = t;
        commit_instances(m_, t, 1.0, ALULA_ANALYSIS_DYNAMIC);
        rec_.commit_step();
        rec_.progress(t, steps);
      }
      rec_.done();
      if (rec_.rows() == 0 || last_output_ < t_end - 1e-12 * (1.0 + t_end)) {
        m_.time = t_end;
        rec_.write(t_end);
      }
    } catch (const std::exception& e) {
      return fail(r, e.what(), m_.time);
    }
    r.statistics = statistics();
    r.final_probes = rec_.final_values();
    r.details = {{"formulation", layout_name(layout_)}, {"initial_conditions", ic_}};
    return r;
  }

 private:
  AnalysisResult& fail(AnalysisResult& r, const std::string& why, double t) {
    r.ok = false;
    r.reason = "dynamic analysis failed at t = " + std::to_string(t) + ": " + why;
    r.where = {{"time", t}};
    if (!hook_instance_.empty()) r.where["instance"] = hook_instance_;
    if (ida_ != nullptr) r.statistics = statistics();
    r.final_probes = rec_.final_values();
    r.details = {{"formulation", layout_name(layout_)}, {"initial_conditions", ic_}};
    return r;
  }

  nlohmann::json statistics() const {
    long nst = 0, nre = 0, nje = 0, nni = 0, netf = 0, ncfn = 0, nsetups = 0;
    int order = 0;
    double h = 0.0;
    IDAGetNumSteps(ida_, &nst);
    IDAGetNumResEvals(ida_, &nre);
    IDAGetNumJacEvals(ida_, &nje);
    IDAGetNumNonlinSolvIters(ida_, &nni);
    IDAGetNumErrTestFails(ida_, &netf);
    IDAGetNumNonlinSolvConvFails(ida_, &ncfn);
    IDAGetNumLinSolvSetups(ida_, &nsetups);
    IDAGetLastOrder(ida_, &order);
    IDAGetLastStep(ida_, &h);
    return {{"steps", nst},
            {"residual_evaluations", A_.stats().residual_evaluations},
            {"jacobian_evaluations", nje},
            {"newton_iterations", nni},
            {"error_test_failures", netf},
            {"convergence_failures", ncfn},
            {"linear_solver_setups", nsetups},
            {"recoverable_failures", recoverable_failures_},
            {"step_size_set_by", step_size_set_by()},
            {"newton_matrix_rcond", newton_matrix_rcond()},
            {"last_order", order},
            {"last_step", h},
            {"unknowns", A_.n()},
            {"nonzeros", A_.nnz()}};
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

  void check(int flag, const char* what) {
    if (flag < 0) throw KernelError(std::string("IDA setup failed in ") + what);
  }

  void setup(const nlohmann::json& p, double t_end) {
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
    for (const auto& s : m_.state)
      quats.push_back(quat::from_rotation(Eigen::Map<const Eigen::Matrix3d>(s.R)));
    store_dynamic(dofs_, m_, quats, NV_DATA_S(y_), NV_DATA_S(yp_));

    const double ax = p.value("atol_position", 1e-8), ar = p.value("atol_rotation", 1e-8),
                 av = p.value("atol_velocity", 1e-6),
                 aw = p.value("atol_angular_velocity", 1e-6),
                 ai = p.value("atol_internal", 1e-8);
    const bool index3 = layout_ == Layout::DynamicIndex3;
    const std::string rates = p.value("rates_in_error_test", std::string("all"));
    const bool test_v = !index3 && rates != "none";
    const bool test_w = !index3 && rates == "all";
    double* id = NV_DATA_S(id_);
    double* at = NV_DATA_S(atol_);
    for (sunindextype i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      switch (dofs_.kind[k]) {
        case DofKind::Position:
          id[i] = 1;
          at[i] = ax;
          break;
        case DofKind::Quaternion:
          id[i] = 1;
          at[i] = ar;
          break;
        case DofKind::Velocity:
          id[i] = test_v ? 1 : 0;
          at[i] = av;
          break;
        case DofKind::AngularVelocity:
          id[i] = test_w ? 1 : 0;
          at[i] = aw;
          break;
        case DofKind::InternalDifferential:
          id[i] = 1;
          at[i] = ai * dofs_.scale[k];
          break;
        case DofKind::InternalAlgebraic:
          id[i] = 0;
          at[i] = ai * dofs_.scale[k];
          break;
        default:
          id[i] = 0;
          at[i] = 1.0;
          break;  // multipliers: excluded from the test
      }
    }

    ida_ = IDACreate(sun_);
    if (ida_ == nullptr) throw KernelError("IDACreate failed");
    check(IDASetErrHandlerFn(ida_, &DynamicSolver::on_ida_error, this),
          "IDASetErrHandlerFn");
    check(IDAInit(ida_, &DynamicSolver::residual, 0.0, y_, yp_), "IDAInit");
    check(IDASetUserData(ida_, this), "IDASetUserData");
    check(IDASVtolerances(ida_, p.value("rtol", 1e-6), atol_), "IDASVtolerances");
    check(IDASetId(ida_, id_), "IDASetId");
    check(IDASetSuppressAlg(ida_, SUNTRUE), "IDASetSuppressAlg");
    check(IDASetMaxOrd(ida_, p.value("max_order", 2)), "IDASetMaxOrd");
    check(IDASetStopTime(ida_, t_end), "IDASetStopTime");
    const double h0 = p.value("initial_step", 0.0), hmax = p.value("max_step", 0.0);
    if (h0 > 0.0) check(IDASetInitStep(ida_, h0), "IDASetInitStep");
    if (hmax > 0.0) check(IDASetMaxStep(ida_, hmax), "IDASetMaxStep");
    check(IDASetDeltaCjLSetup(ida_, p.value("jacobian_cj_change", 0.25)),
          "IDASetDeltaCjLSetup");

    J_ = SUNSparseMatrix(n, n, A_.nnz(), CSC_MAT, sun_);
    if (J_ == nullptr) throw KernelError("SUNSparseMatrix failed");
    copy_pattern();
    ls_ = SUNLinSol_KLU(y_, J_, sun_);
    if (ls_ == nullptr) throw KernelError("SUNLinSol_KLU failed");
    check(IDASetLinearSolver(ida_, ls_, J_), "IDASetLinearSolver");
    check(IDASetJacFn(ida_, &DynamicSolver::jacobian), "IDASetJacFn");
    nls_ = make_aged_newton(y_, sun_, p.value("jacobian_max_age", 0));
    if (nls_ == nullptr) throw KernelError("SUNNonlinSol_Newton failed");
    check(IDASetNonlinearSolver(ida_, nls_), "IDASetNonlinearSolver");
    check(IDASetMaxNonlinIters(ida_, p.value("max_newton_iterations", 4)),
          "IDASetMaxNonlinIters");
  }

  void copy_pattern() {
    sunindextype* ptr = SUNSparseMatrix_IndexPointers(J_);
    sunindextype* idx = SUNSparseMatrix_IndexValues(J_);
    for (std::size_t k = 0; k < A_.col_ptr().size(); ++k) ptr[k] = A_.col_ptr()[k];
    for (std::size_t k = 0; k < A_.row_idx().size(); ++k) idx[k] = A_.row_idx()[k];
  }

  EvalContext context(double t, const double* y, const double* yp) const {
    EvalContext c;
    c.t = t;
    c.lambda = 1.0;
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

  void output_until(double t) {
    while (rec_.next() <= t + 1e-12 * (1.0 + std::abs(t)) && b_.output.interval > 0.0) {
      const double to = rec_.next();
      IDAGetDky(ida_, to, 0, ytmp_);
      IDAGetDky(ida_, to, 1, yptmp_);
      load_dynamic(dofs_, NV_DATA_S(ytmp_), NV_DATA_S(yptmp_), m_);
      m_.time = to;
      rec_.write(to);
      last_output_ = to;
    }
    if (b_.output.interval <= 0.0) {
      load_dynamic(dofs_, NV_DATA_S(y_), NV_DATA_S(yp_), m_);
      m_.time = t;
      rec_.write(t);
      last_output_ = t;
    }
  }

  static int residual(double t, N_Vector y, N_Vector yp, N_Vector rr, void* user) {
    auto* self = static_cast<DynamicSolver*>(user);
    try {
      load_dynamic(self->dofs_, NV_DATA_S(y), NV_DATA_S(yp), self->m_);
      self->m_.time = t;
      self->A_.residual(self->context(t, NV_DATA_S(y), NV_DATA_S(yp)), NV_DATA_S(rr));
      return 0;
    } catch (const HookError& e) {
      self->remember(e.what());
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
      load_dynamic(self->dofs_, NV_DATA_S(y), NV_DATA_S(yp), self->m_);
      self->m_.time = t;
      self->copy_pattern();
      EvalContext c = self->context(t, NV_DATA_S(y), NV_DATA_S(yp));
      if (self->layout_ == Layout::DynamicIndex3) c.cj = cj;
      self->A_.jacobian(c, 1.0, cj, SUNSparseMatrix_Data(J));
      return 0;
    } catch (const HookError& e) {
      self->remember(e.what());
      if (e.status != ALULA_RECOVERABLE) return -1;
      ++self->recoverable_failures_;
      return 1;
    } catch (const std::exception& e) {
      self->remember(e.what());
      return -1;
    }
  }

  void remember(const std::string& what) {
    hook_error_ = what;
    const auto q = what.find('\'');
    const auto q2 = q == std::string::npos ? q : what.find('\'', q + 1);
    if (q2 != std::string::npos) hook_instance_ = what.substr(q + 1, q2 - q - 1);
  }

  static void on_ida_error(int code, const char* module, const char* function, char* msg,
                           void* user) {
    auto* self = static_cast<DynamicSolver*>(user);
    self->last_ida_message_ =
        std::string(function ? function : "") + ": " + (msg ? msg : "");
    log().debug("IDA {} ({}): {}", code, module ? module : "", self->last_ida_message_);
  }

  BuiltModel& b_;
  Model& m_;
  Layout layout_;
  DofMap dofs_;
  Assembler A_;
  Recorder rec_;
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
  std::string hook_error_, hook_instance_, last_ida_message_;
  nlohmann::json ic_ = nlohmann::json::object();
};

}  // namespace

AnalysisResult run_dynamic(BuiltModel& b, const std::filesystem::path& dir) {
  DynamicSolver s(b, dir);
  return s.run();
}

}  // namespace alula::kernel
