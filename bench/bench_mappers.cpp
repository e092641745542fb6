// Cost of the interface mappers against point counts: building H on the reference and
// one application (x_a = H x_s; H^T costs the same products), with the operators
// compiled in from their plugin headers. The clouds: a plate (aspect 1:3) of n x 3n
// nodes with normal offsets (3 support points per node) and a non-matching lattice of
// about as many points, both growing together; one thread.
//
//   build/bench/bench_mappers --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <span>
#include <vector>

#include "../plugins/mls_rbf/mls_rbf_operator.hpp"
#include "../plugins/nearest/nearest_operator.hpp"
#include "../plugins/rbf_global/rbf_global_operator.hpp"

namespace {

struct Clouds {
  std::vector<double> x_s, x_a;
};

// About `target` support points: n x 3n nodes (spacing h) with x +- (h/2) n, and a
// lattice of as many corner points, 0.73 times the spacing (non-matching).
Clouds plate(int target) {
  const int n = std::max(2, static_cast<int>(std::lround(std::sqrt(target / 9.0))));
  const double h = 1.0 / n;
  Clouds c;
  for (int j = 0; j <= 3 * n; ++j)
    for (int i = 0; i <= n; ++i)
      for (double z : {0.0, 0.5 * h, -0.5 * h}) {
        c.x_s.push_back(i * h);
        c.x_s.push_back(j * h);
        c.x_s.push_back(z);
      }
  const std::size_t n_s = c.x_s.size() / 3;
  const int m = std::max(2, static_cast<int>(std::lround(std::sqrt(n_s / 3.0))));
  for (int j = 0; j <= 3 * m; ++j)
    for (int i = 0; i <= m; ++i) {
      c.x_a.push_back(static_cast<double>(i) / m);
      c.x_a.push_back(3.0 * j / (3 * m));
      c.x_a.push_back(0.0);
    }
  return c;
}

void counters(benchmark::State& s, const Clouds& c) {
  s.counters["n_s"] = static_cast<double>(c.x_s.size() / 3);
  s.counters["n_a"] = static_cast<double>(c.x_a.size() / 3);
}

void BM_MlsBuild(benchmark::State& s) {
  const Clouds c = plate(static_cast<int>(s.range(0)));
  alula::mls::Options o;
  o.order = static_cast<int>(s.range(1));
  for (auto _ : s) {
    alula::mls::MlsOperator op;
    op.build(c.x_s, c.x_a, o);
    benchmark::DoNotOptimize(op.values().data());
  }
  counters(s, c);
}

void BM_MlsApply(benchmark::State& s) {
  const Clouds c = plate(static_cast<int>(s.range(0)));
  alula::mls::Options o;
  o.order = static_cast<int>(s.range(1));
  alula::mls::MlsOperator op;
  op.build(c.x_s, c.x_a, o);
  std::vector<double> x_a(c.x_a.size());
  for (auto _ : s) {
    op.apply(c.x_s, x_a);
    benchmark::DoNotOptimize(x_a.data());
  }
  counters(s, c);
  s.counters["nnz_per_row"] =
      static_cast<double>(op.values().size()) / static_cast<double>(c.x_a.size() / 3);
}

void BM_NearestBuild(benchmark::State& s) {
  const Clouds c = plate(static_cast<int>(s.range(0)));
  for (auto _ : s) {
    auto choice = alula::nearest::nearest_support(c.x_s, c.x_a);
    benchmark::DoNotOptimize(choice.data());
  }
  counters(s, c);
}

void BM_NearestApply(benchmark::State& s) {
  const Clouds c = plate(static_cast<int>(s.range(0)));
  const auto choice = alula::nearest::nearest_support(c.x_s, c.x_a);
  std::vector<double> x_a(c.x_a.size());
  for (auto _ : s) {
    for (std::size_t p = 0; p < choice.size(); ++p)
      for (std::size_t k = 0; k < 3; ++k) x_a[3 * p + k] = c.x_s[3 * choice[p] + k];
    benchmark::DoNotOptimize(x_a.data());
  }
  counters(s, c);
}

void BM_RbfGlobalBuild(benchmark::State& s) {
  const Clouds c = plate(static_cast<int>(s.range(0)));
  alula::rbf_global::Options o;
  for (auto _ : s) {
    auto op = alula::rbf_global::build_operator(c.x_s, c.x_a, o);
    benchmark::DoNotOptimize(op.H.data());
  }
  counters(s, c);
}

void BM_RbfGlobalApply(benchmark::State& s) {
  const Clouds c = plate(static_cast<int>(s.range(0)));
  const auto op = alula::rbf_global::build_operator(c.x_s, c.x_a, {});
  std::vector<double> x_a(c.x_a.size());
  for (auto _ : s) {
    for (std::size_t p = 0; p < op.n_a; ++p) {
      double v[3] = {0.0, 0.0, 0.0};
      const double* row = &op.H[p * op.n_s];
      for (std::size_t j = 0; j < op.n_s; ++j)
        for (std::size_t k = 0; k < 3; ++k) v[k] += row[j] * c.x_s[3 * j + k];
      for (std::size_t k = 0; k < 3; ++k) x_a[3 * p + k] = v[k];
    }
    benchmark::DoNotOptimize(x_a.data());
  }
  counters(s, c);
}

void sizes_mls(benchmark::internal::Benchmark* b) {
  for (int order : {1, 2})
    for (int n : {100, 300, 1000, 3000, 10000}) b->Args({n, order});
}
void sizes_local(benchmark::internal::Benchmark* b) {
  for (int n : {100, 300, 1000, 3000, 10000}) b->Arg(n);
}
void sizes_dense(benchmark::internal::Benchmark* b) {
  for (int n : {100, 300, 1000, 2500}) b->Arg(n);  // under the 3,000 limit
}

}  // namespace

BENCHMARK(BM_MlsBuild)->Apply(sizes_mls)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MlsApply)->Apply(sizes_mls)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NearestBuild)->Apply(sizes_local)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NearestApply)->Apply(sizes_local)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RbfGlobalBuild)->Apply(sizes_dense)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RbfGlobalApply)->Apply(sizes_dense)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
