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
#include "block_jacobian.hpp"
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

void JacobianIntoBlock(benchmark::State& st, const char* formulation) {
  alula::test::ModelFixture f({"shell4"}, element(formulation));
  const auto in = deformed(f);
  alula::bench::BlockJacobian block(f.instance("s"), in);
  for (auto _ : st) {
    if (!block.fill()) st.SkipWithError("jacobian failed");
    benchmark::DoNotOptimize(block.J.data());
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
