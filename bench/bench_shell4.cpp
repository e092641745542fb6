// Cost of one shell4 element through the C boundary: residual (hand-written strain
// variations, forces in reverse) and Jacobian (material part from B, geometric part from
// one Dual<12> pass seeded from the double pass), with and without the EAS internal
// unknowns, at a deformed state. Jacobian goes through the kernel's checking evaluation
// (instance_jacobian: a fresh matrix, range and pattern checks per entry);
// JacobianIntoBlock calls the plugin's hook with a writer like the assembler's (adds
// into a preallocated local matrix), the cost a Newton iteration pays per element.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "alula/rotation.hpp"
#include "model_fixture.hpp"

namespace {

std::string element(const std::string& formulation) {
  return R"({"alula": 1,
    "nodes": [{"label": "a", "position": [0, 0, 0]}, {"label": "b", "position": [1, 0, 0]},
              {"label": "c", "position": [1, 1, 0]}, {"label": "d", "position": [0, 1, 0]}],
    "contributions": [{"type": "shell4", "label": "s", "nodes": ["a", "b", "c", "d"],
      "thickness": 0.01, "young_modulus": 7e10, "poisson_ratio": 0.3, "density": 2700,
      "formulation": ")" +
         formulation + R"("}],
    "analysis": {"type": "check"}})";
}

alula::kernel::InstanceEvalInput deformed(alula::test::ModelFixture& f) {
  auto in = f.input("s");
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    const double k = static_cast<double>(n) + 1.0;
    in.nodes[n].x[2] += 0.05 * std::sin(k);
    Eigen::Map<Eigen::Matrix3d>(in.nodes[n].R) =
        alula::so3::exp(Eigen::Vector3d(0.1 * k, -0.05 * k, 0.02));
  }
  return in;
}

void Residual(benchmark::State& st, const char* formulation) {
  alula::test::ModelFixture f({"shell4"}, element(formulation));
  const auto in = deformed(f);
  Eigen::VectorXd r;
  for (auto _ : st) {
    r = f.residual("s", in);
    benchmark::DoNotOptimize(r.data());
  }
}

void Jacobian(benchmark::State& st, const char* formulation) {
  alula::test::ModelFixture f({"shell4"}, element(formulation));
  const auto in = deformed(f);
  Eigen::MatrixXd J;
  for (auto _ : st) {
    J = f.jacobian("s", in, 1.0, 0.0);
    benchmark::DoNotOptimize(J.data());
  }
}

// The assembler's local writer (kernel/src/solver/assembler.cpp): range test, add.
struct LocalWriter {
  Eigen::MatrixXd* J;
  static void add(void* ctx, alula_index r, alula_index c, alula_real v) {
    auto* w = static_cast<LocalWriter*>(ctx);
    if (r < 0 || c < 0 || r >= w->J->rows() || c >= w->J->cols()) return;
    (*w->J)(r, c) += v;
  }
  static void add_block(void* ctx, alula_index r0, alula_index c0, alula_index nr,
                        alula_index nc, const alula_real* values, alula_index ld) {
    auto* w = static_cast<LocalWriter*>(ctx);
    if (r0 < 0 || c0 < 0 || r0 + nr > w->J->rows() || c0 + nc > w->J->cols()) return;
    for (alula_index j = 0; j < nc; ++j)
      for (alula_index i = 0; i < nr; ++i) (*w->J)(r0 + i, c0 + j) += values[i + j * ld];
  }
};

void JacobianIntoBlock(benchmark::State& st, const char* formulation) {
  alula::test::ModelFixture f({"shell4"}, element(formulation));
  const auto in = deformed(f);
  const auto& inst = f.instance("s");
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(inst.n_rows(), inst.n_cols());
  LocalWriter w{&J};
  const alula_jacobian_writer jw{&w, &LocalWriter::add, &LocalWriter::add_block};
  for (auto _ : st) {
    J.setZero();
    alula_message msg{};
    if (inst.vt().jacobian(inst.self, &ev, 1.0, 0.0, &jw, &msg) != ALULA_OK)
      st.SkipWithError("jacobian failed");
    benchmark::DoNotOptimize(J.data());
  }
}

BENCHMARK_CAPTURE(Residual, eas_ans, "eas_ans");
BENCHMARK_CAPTURE(Residual, ans, "ans");
BENCHMARK_CAPTURE(Jacobian, eas_ans, "eas_ans");
BENCHMARK_CAPTURE(Jacobian, ans, "ans");
BENCHMARK_CAPTURE(JacobianIntoBlock, eas_ans, "eas_ans");
BENCHMARK_CAPTURE(JacobianIntoBlock, ans, "ans");

}  // namespace

BENCHMARK_MAIN();
