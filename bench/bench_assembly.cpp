// The static Newton iteration's pieces on Sze 3.6 (the pinched cylinder, 48x48 shell4
// elements with their EAS unknowns, total_joint supports and symmetry planes, one dead
// load), one thread, at a deformed state:
//   Residual         one residual assembly of the whole model (Assembler::residual)
//   Jacobian         one Newton matrix assembly into the CSC pattern through the
//                    scatter map (Assembler::jacobian, alpha = 1, beta = 0)
//   Refactor/<lu>    one numeric refactorisation of that matrix after one full
//                    factorisation outside the timed loop: CondensedLU::factor as the
//                    static driver calls it, `condensed` (its default: EAS unknowns
//                    condensed, Ruiz-equilibrated, KLU refactor) or `klu`
//                    (analysis.linear_solver klu: KLU's refactor of the matrix as
//                    assembled)
//   Solve/<lu>       one solve with that factorisation
// The model is the one `plot_scaling.py run sze36 --sizes 48` runs: the 40x40 config
// with its constants and load and probe nodes overridden the way `alula run --set` does
// (config::apply_override on the loaded file). Each benchmark reports the unknowns and
// the nonzeros of the Newton matrix as counters.
//
// Checked once, outside the timed loops: the assembled residual equals the sum of every
// instance's own residual (kernel::instance_residual) at its rows; the assembled matrix
// equals every instance's checking-path Jacobian (kernel::instance_jacobian) chained to
// the static columns and summed; the refactorised LU solves A x = b to 1e-10 relative
// and the timed factorisations stay refactorisations (no fresh pivoting).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "alula/config/overrides.hpp"
#include "alula/config/source.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/condensed_lu.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/rotation.hpp"
#include "model_fixture.hpp"

namespace {

using alula::kernel::Assembler;
using alula::kernel::CondensedLU;
using alula::kernel::DofMap;
using alula::kernel::EvalContext;
using alula::kernel::Instance;
using alula::kernel::Layout;
using alula::kernel::State;
using Index = alula_index;
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, Index>;

constexpr int kDivisions = 48;

// Sze 3.6 48x48 in the static layout, its assembler, a deformed state and the Newton
// matrix there; built once and shared by the benchmarks (building takes a second).
struct Sze36 {
  alula::kernel::Loader loader;
  alula::kernel::Registry registry;
  alula::kernel::BuiltModel built;
  std::unique_ptr<DofMap> dofs;
  std::unique_ptr<Assembler> A;
  State state;
  EvalContext ctx;  // static, constraint rows at level 0, as StaticSolver::ctx()
  std::vector<double> F, J;

  Sze36() {
    for (const char* p : {"shell4", "total_joint", "nodal_force"})
      registry.add(loader.load(alula::test::plugin_file(p)));
    alula::config::Source src =
        alula::config::load_file(ALULA_SOURCE_DIR "/configs/sze2004/sze36_40x40.json");
    // bench/end_to_end/plot_scaling.py, sze36_point(48).
    const std::string n = std::to_string(kDivisions);
    alula::config::apply_overrides(
        src, {"/constants/n=" + n, "/contributions/1/node=cyl." + n + "." + n,
              "/output/probes/0/node=cyl." + n + "." + n,
              "/output/probes/1/node=cyl." + n + ".0"});
    built = alula::kernel::build_model(src, registry);
    dofs = std::make_unique<DofMap>(DofMap::build(*built.model, Layout::Static));
    A = std::make_unique<Assembler>(*built.model, *dofs);
    ctx.analysis = ALULA_ANALYSIS_STATIC;
    state = built.model->reference_state();
    // Half the load on, every node moved by up to 5% of the thickness (R = 100, h = 1)
    // and rotated by up to 0.01 rad: every block has non-trivial entries, the matrix
    // stays the tangent of a nearby, well-posed state.
    state.lambda = 0.5;
    for (std::size_t k = 0; k < state.nodes.size(); ++k) {
      const double s = static_cast<double>(k);
      for (int c = 0; c < 3; ++c)
        state.nodes[k].x[c] += 0.05 * std::sin(0.7 * s + 2.1 * c);
      Eigen::Map<Eigen::Matrix3d> R(state.nodes[k].R);
      R = (alula::so3::exp(Eigen::Vector3d(0.01 * std::sin(1.3 * s),
                                           0.01 * std::cos(0.9 * s),
                                           0.005 * std::sin(0.4 * s))) *
           R)
              .eval();
    }
    F.resize(static_cast<std::size_t>(A->n()));
    J.resize(static_cast<std::size_t>(A->nnz()));
    A->residual(state, ctx, F.data());
    A->jacobian(state, ctx, 1.0, 0.0, J.data());
  }

  SparseMatrix matrix() const {
    return Eigen::Map<const SparseMatrix>(A->n(), A->n(), A->nnz(), A->col_ptr().data(),
                                          A->row_idx().data(), J.data());
  }
  void count(benchmark::State& st) const {
    st.counters["unknowns"] = static_cast<double>(A->n());
    st.counters["nonzeros"] = static_cast<double>(A->nnz());
  }

  // Global rows of an instance's local rows (and static columns of its local position,
  // rotation and internal columns; its velocity columns have none: -1).
  Index row(const Instance& inst, std::size_t i, Index r) const {
    const Index nn = inst.info.n_nodes;
    if (r >= 6 * nn) return dofs->first_internal[i] + (r - 6 * nn);
    const auto& nd = dofs->nodes[static_cast<std::size_t>(inst.info.nodes[r / 6])];
    return (r % 6 < 3 ? nd.x : nd.rot - 3) + r % 6;
  }
  Index col(const Instance& inst, std::size_t i, Index c) const {
    const Index nn = inst.info.n_nodes;
    if (c >= 12 * nn) return dofs->first_internal[i] + (c - 12 * nn);
    if (c % 12 >= 6) return -1;
    return row(inst, i, 6 * (c / 12) + c % 12);
  }

  // |assembled - sum of the instances'| / max |sum|, residual and matrix, by the
  // kernel's per-instance evaluation (the path the conformance harness checks).
  std::pair<double, double> against_instances() const {
    const alula::kernel::EvaluationScope scope(*built.model, state);
    Eigen::VectorXd ref = Eigen::VectorXd::Zero(A->n());
    std::vector<Eigen::Triplet<double, Index>> entries;
    Eigen::VectorXd f;
    Eigen::MatrixXd Jl;
    const auto& instances = built.model->instances;
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const Instance& inst = *instances[i];
      if (inst.kind() != ALULA_KIND_CONTRIBUTION && inst.kind() != ALULA_KIND_CONSTRAINT)
        continue;
      const auto in = alula::kernel::gather(inst, state);
      const alula_eval ev = in.eval(state.t, state.lambda, ALULA_ANALYSIS_STATIC, 0);
      alula::kernel::instance_residual(inst, ev, f);
      for (Index r = 0; r < f.size(); ++r) ref(row(inst, i, r)) += f(r);
      alula::kernel::instance_jacobian(inst, ev, 1.0, 0.0, Jl);
      for (Index c = 0; c < Jl.cols(); ++c) {
        const Index gc = col(inst, i, c);
        if (gc < 0) continue;
        for (Index r = 0; r < Jl.rows(); ++r)
          if (Jl(r, c) != 0.0) entries.emplace_back(row(inst, i, r), gc, Jl(r, c));
      }
    }
    SparseMatrix Jref(A->n(), A->n());
    Jref.setFromTriplets(entries.begin(), entries.end());
    const Eigen::Map<const Eigen::VectorXd> Fa(F.data(), A->n());
    const double dF = (Fa - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    const SparseMatrix diff = matrix() - Jref;
    double dJ = 0.0, big = 0.0;
    for (Index k = 0; k < diff.nonZeros(); ++k)
      dJ = std::max(dJ, std::abs(diff.valuePtr()[k]));
    for (Index k = 0; k < Jref.nonZeros(); ++k)
      big = std::max(big, std::abs(Jref.valuePtr()[k]));
    return {dF, dJ / big};
  }
};

Sze36& model() {
  omp_set_num_threads(1);  // the one-thread cost (`alula run --threads 1`)
  static Sze36 m;
  return m;
}

// The assembled residual and matrix are the instances' own, summed. Sums in the same
// order give equal values; 1e-13 of the largest entry leaves room for a different order
// of the (few, at most four elements per node) additions per entry and catches any
// wrong row, column or missing block (an O(1) relative error).
bool assembled_as_instances(benchmark::State& st) {
  static const std::pair<double, double> d = model().against_instances();
  st.counters["residual_error"] = d.first;
  st.counters["jacobian_error"] = d.second;
  if (d.first < 1e-13 && d.second < 1e-13) return true;
  st.SkipWithError(("assembly differs from the instances' evaluation: residual " +
                    std::to_string(d.first) + ", matrix " + std::to_string(d.second))
                       .c_str());
  return false;
}

void Residual(benchmark::State& st) {
  Sze36& m = model();
  m.count(st);
  if (!assembled_as_instances(st)) return;
  std::vector<double> F(m.F.size());
  for (auto _ : st) {
    m.A->residual(m.state, m.ctx, F.data());
    benchmark::DoNotOptimize(F.data());
  }
}

void Jacobian(benchmark::State& st) {
  Sze36& m = model();
  m.count(st);
  if (!assembled_as_instances(st)) return;
  std::vector<double> J(m.J.size());
  for (auto _ : st) {
    m.A->jacobian(m.state, m.ctx, 1.0, 0.0, J.data());
    benchmark::DoNotOptimize(J.data());
  }
}

// The static driver's factorisation (StaticSolver: linear_solver_options and the
// private unknowns only when condensing).
std::unique_ptr<CondensedLU> make_lu(const Sze36& m, bool condensed) {
  alula::kernel::CondensedLUOptions o;
  o.condense = condensed;
  o.equilibrate = condensed;
  return std::make_unique<CondensedLU>(
      m.A->n(), m.A->col_ptr(), m.A->row_idx(),
      condensed ? alula::kernel::private_unknowns(*m.built.model, *m.dofs)
                : std::vector<std::vector<Index>>{},
      o);
}

// A generic solution x0 (entries 1 in size) and the right-hand side A x0 it solves. A b
// of entries 1 in size would ask for a solution of entries 6e4 (the cylinder's soft
// inextensional modes) with |A| |x| / |b| about 3e10, so that even an exact solve
// rounded to doubles leaves |A x - b| / |b| about 5e-10 (observed, both LUs): a
// right-hand side in the range of A makes the relative residual a measure of the solve.
Eigen::VectorXd exact_solution(Index n) {
  Eigen::VectorXd x0(n);
  for (Index i = 0; i < n; ++i) x0(i) = std::sin(1.3 * double(i)) + 0.2;
  return x0;
}

// Full factorisation, then one refactorisation, whose solution must satisfy A x = b to
// 1e-10 relative (the brief's bound; a backward-stable solve gives about 1e-15 here, a
// wrong refactor or scaling O(1)). The forward error |x - x0| / |x0| is reported, not
// bounded: it is cond(A) eps, which the soft modes make large.
bool factored_and_solves(const Sze36& m, CondensedLU& lu, benchmark::State& st) {
  if (!lu.factor(m.J.data()) || !lu.factor(m.J.data())) {
    st.SkipWithError("singular Newton matrix");
    return false;
  }
  if (lu.full_factorisations() != 1 || lu.refactorisations() != 1) {
    st.SkipWithError("the second factorisation was not a refactorisation");
    return false;
  }
  const SparseMatrix A = m.matrix();
  const Eigen::VectorXd x0 = exact_solution(m.A->n()), b = A * x0;
  Eigen::VectorXd x = b;
  lu.solve(x.data());
  const double err = (A * x - b).norm() / b.norm();
  st.counters["solve_residual"] = err;
  st.counters["forward_error"] = (x - x0).norm() / x0.norm();
  if (!(err < 1e-10)) {
    st.SkipWithError(
        ("refactorised LU: |A x - b| / |b| = " + std::to_string(err)).c_str());
    return false;
  }
  st.counters["factored_unknowns"] = static_cast<double>(lu.reduced_size());
  st.counters["factored_nonzeros"] = static_cast<double>(lu.reduced_nonzeros());
  return true;
}

void Refactor(benchmark::State& st, bool condensed) {
  Sze36& m = model();
  m.count(st);
  const auto lu = make_lu(m, condensed);
  if (!factored_and_solves(m, *lu, st)) return;
  for (auto _ : st) {
    if (!lu->factor(m.J.data())) st.SkipWithError("singular Newton matrix");
  }
  if (lu->full_factorisations() != 1)
    st.SkipWithError("a timed factorisation pivoted afresh (not a refactorisation)");
}

void Solve(benchmark::State& st, bool condensed) {
  Sze36& m = model();
  m.count(st);
  const auto lu = make_lu(m, condensed);
  if (!factored_and_solves(m, *lu, st)) return;
  const Eigen::VectorXd b = m.matrix() * exact_solution(m.A->n());
  Eigen::VectorXd x(b.size());
  for (auto _ : st) {
    x = b;  // a fresh right-hand side each time (33k copies, 1% of a solve or less)
    lu->solve(x.data());
    benchmark::DoNotOptimize(x.data());
  }
}

BENCHMARK(Residual)->Unit(benchmark::kMillisecond);
BENCHMARK(Jacobian)->Unit(benchmark::kMillisecond);
// A refactorisation takes about half a second: at the default 0.5 s a repetition would
// time one, which on the shared machine varied by 15% between repetitions; 2 s times
// three or four.
BENCHMARK_CAPTURE(Refactor, condensed, true)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(Refactor, klu, false)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(Solve, condensed, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Solve, klu, false)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
