// Throughput of the Biot-Savart kernel (segment evaluations per second on 1 and 2
// threads, and the fraction of the double-precision peak), and the cost of one uvlm
// loads evaluation and one wake advance against the lattice size and the wake rows.
//
// Peak assumed: AVX2 + FMA, 2 FMA units of 4 doubles = 16 DP flops per cycle per core,
// at the clock /proc/cpuinfo reports ("cpu MHz" of the first processor). A segment
// evaluation is uvlm::kFlopsPerSegment = 66 flops (biot_savart.hpp: sqrt and division
// counted as one flop, as a peak figure counts them, although they take several cycles:
// the fraction is therefore an upper bound of the useful work).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "../plugins/uvlm/biot_savart.hpp"
#include "model_fixture.hpp"

namespace {

double clock_ghz() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("cpu MHz", 0) == 0)
      return std::stod(line.substr(line.find(':') + 1)) / 1e3;
  return 0.0;
}

// A wake-like sheet: segments on a 64 x 64 grid, targets on a parallel plane.
void BM_BiotSavart(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const std::size_t ns = 4096, nt = 1024;
  uvlm::Segments s;
  s.reserve(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    const double a[3] = {0.1 * static_cast<double>(i % 64),
                         0.1 * static_cast<double>(i / 64), 0.0};
    const double b[3] = {a[0] + 0.1, a[1] + 0.05, 0.01};
    s.push(a, b, 1.0 + 1e-3 * static_cast<double>(i), 1e-4);
  }
  uvlm::Targets t;
  t.reserve(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    const double p[3] = {0.2 * static_cast<double>(i % 32) + 0.03,
                         0.2 * static_cast<double>(i / 32), 0.3};
    t.push(p);
  }
  omp_set_num_threads(threads);
  for (auto _ : state) {
    uvlm::induce(uvlm::Core::vatistas, s, t);
    benchmark::DoNotOptimize(t.ux.data());
    benchmark::ClobberMemory();
  }
  const double evals =
      static_cast<double>(ns * nt) * static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<int64_t>(evals));
  const double ghz = clock_ghz();
  state.counters["segment_evals_per_s"] =
      benchmark::Counter(evals, benchmark::Counter::kIsRate);
  state.counters["GFLOPs"] = benchmark::Counter(evals * uvlm::kFlopsPerSegment * 1e-9,
                                                benchmark::Counter::kIsRate);
  state.counters["peak_GFLOPs"] = 16.0 * ghz * threads;
  state.counters["fraction_of_peak"] =
      benchmark::Counter(evals * uvlm::kFlopsPerSegment * 1e-9 / (16.0 * ghz * threads),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BiotSavart)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// The rate kernel (velocity and its total time derivative, what dGamma/dt needs) on the
// same sheet with moving ends and growing cores, one thread: arg 0 the explicit
// vectorised kernel (velocity_and_rate_at), arg 1 the dual-number reference it
// replaced in the loads (velocity_and_rate_at_dual).
void BM_BiotSavartRate(benchmark::State& state) {
  const bool dual = state.range(0) == 1;
  const std::size_t ns = 4096, nt = 256;
  uvlm::Segments s, r;
  s.reserve(ns);
  r.reserve(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    const double a[3] = {0.1 * static_cast<double>(i % 64),
                         0.1 * static_cast<double>(i / 64), 0.0};
    const double b[3] = {a[0] + 0.1, a[1] + 0.05, 0.01};
    const double ar[3] = {1.0, 0.0, 0.1}, br[3] = {1.0, 0.02, -0.1};
    s.push(a, b, 1.0 + 1e-3 * static_cast<double>(i), 1e-4);
    r.push(ar, br, 0.0, 1e-5);
  }
  std::vector<double> p(3 * nt), u(3 * nt), ud(3 * nt);
  for (std::size_t i = 0; i < nt; ++i) {
    p[3 * i] = 0.2 * static_cast<double>(i % 16) + 0.03;
    p[3 * i + 1] = 0.2 * static_cast<double>(i / 16);
    p[3 * i + 2] = 0.3;
  }
  const double pd[3] = {0.0, 0.0, 0.5};
  for (auto _ : state) {
    for (std::size_t i = 0; i < nt; ++i) {
      if (dual)
        uvlm::velocity_and_rate_at_dual<uvlm::Core::vatistas>(s, r, &p[3 * i], pd,
                                                              &u[3 * i], &ud[3 * i]);
      else
        uvlm::velocity_and_rate_at(uvlm::Core::vatistas, s, r, &p[3 * i], pd, &u[3 * i],
                                   &ud[3 * i]);
    }
    benchmark::DoNotOptimize(ud.data());
    benchmark::ClobberMemory();
  }
  const double evals =
      static_cast<double>(ns * nt) * static_cast<double>(state.iterations());
  state.counters["segment_evals_per_s"] =
      benchmark::Counter(evals, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BiotSavartRate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// --------------------------------------------------------- uvlm through its hooks

std::string wing(int nc, int ns, int rows, const char* jacobian = "none") {
  return R"({"alula": 1, "nodes": [{"label": "n0", "position": [0, 0, 0]}],
    "aerodynamics": [{"type": "uvlm", "label": "w", "surfaces": [{"type": "rectangle",
      "chord": 1, "span": 8, "nc": )" +
         std::to_string(nc) + R"(, "ns": )" + std::to_string(ns) +
         R"(, "rotation": [0, 0.0872665, 0]}], "free_stream": [10, 0, 0], "dt": 0.025,
      "wake": "free", "core_radius": 0.02, "jacobian": ")" +
         jacobian + R"(", "wake_rows": )" + std::to_string(rows) +
         R"(}], "analysis": {"type": "check"}})";
}

struct Wing {
  alula::test::ModelFixture f;
  alula::kernel::Instance* in;
  std::vector<double> x, zero, out;
  alula_message msg{};
  Wing(int nc, int ns, int rows, const char* jacobian = "none")
      : f({"uvlm"}, wing(nc, ns, rows, jacobian)) {
    in = &f.instance("w");
    alula_index n = 0;
    in->vt().aero_n_points(in->self, &n, &msg);
    x.resize(3 * static_cast<std::size_t>(n));
    zero.assign(x.size(), 0.0);
    out.assign(x.size(), 0.0);
    in->vt().aero_reference_points(in->self, x.data(), &msg);
  }
  void advance(double t) {
    in->vt().aero_advance(in->self, t, x.data(), zero.data(), &msg);
  }
  void loads(double t) {
    in->vt().aero_loads_rates(in->self, t, x.data(), zero.data(), zero.data(), out.data(),
                              &msg);
  }
};

// args: nc, ns, wake rows (truncation), steps taken before timing
void BM_UvlmLoads(benchmark::State& state) {
  omp_set_num_threads(1);
  Wing w(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
         static_cast<int>(state.range(2)));
  const int steps = static_cast<int>(state.range(3));
  for (int k = 0; k <= steps; ++k) w.advance(0.025 * k);
  for (auto _ : state) {
    w.loads(0.025 * steps + 0.01);
    benchmark::DoNotOptimize(w.out.data());
  }
}
void BM_UvlmAdvance(benchmark::State& state) {
  omp_set_num_threads(1);
  Wing w(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
         static_cast<int>(state.range(2)));
  const int steps = static_cast<int>(state.range(3));
  for (int k = 0; k <= steps; ++k) w.advance(0.025 * k);
  alula_index nb = 0;
  w.in->vt().state_size(w.in->self, &nb, &w.msg);
  std::vector<unsigned char> saved(static_cast<std::size_t>(nb));
  w.in->vt().save_state(w.in->self, saved.data(), nb, &w.msg);
  for (auto _ : state) {
    state.PauseTiming();
    w.in->vt().load_state(w.in->self, saved.data(), nb, &w.msg);
    state.ResumeTiming();
    w.advance(0.025 * (steps + 1));
  }
}
// One added-mass Jacobian (jacobian "added_mass": beta dF/da, alpha = 1, beta = 1e4)
// into a writer that only sums what it gets.
void BM_UvlmAddedMass(benchmark::State& state) {
  omp_set_num_threads(1);
  Wing w(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
         static_cast<int>(state.range(2)), "added_mass");
  const int steps = static_cast<int>(state.range(3));
  for (int k = 0; k <= steps; ++k) w.advance(0.025 * k);
  double sum = 0.0;
  alula_jacobian_writer jw{};
  jw.ctx = &sum;
  jw.add = [](void* c, alula_index, alula_index, alula_real v) {
    *static_cast<double*>(c) += v;
  };
  jw.add_block = [](void* c, alula_index, alula_index, alula_index nr, alula_index nc,
                    const alula_real* v, alula_index ld) {
    for (alula_index j = 0; j < nc; ++j)
      for (alula_index i = 0; i < nr; ++i) *static_cast<double*>(c) += v[j * ld + i];
  };
  for (auto _ : state) {
    w.in->vt().aero_jacobian(w.in->self, 0.025 * steps + 0.01, w.x.data(), w.zero.data(),
                             w.zero.data(), 1.0, 1e4, &jw, &w.msg);
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_UvlmAddedMass)
    ->Args({4, 13, 160, 160})
    ->Args({8, 26, 80, 80})
    ->Unit(benchmark::kMillisecond);

// The issue's lattices with a full wake: 4 x 13 at 80 and 160 rows, 8 x 26 at 80.
BENCHMARK(BM_UvlmLoads)
    ->Args({4, 13, 80, 80})
    ->Args({4, 13, 160, 160})
    ->Args({8, 26, 80, 80})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UvlmAdvance)
    ->Args({4, 13, 80, 80})
    ->Args({4, 13, 160, 160})
    ->Args({8, 26, 80, 80})
    ->Unit(benchmark::kMillisecond);

// Lattice size at a full wake of 40 rows; then the step count with truncation at 40.
BENCHMARK(BM_UvlmLoads)
    ->Args({4, 8, 40, 60})
    ->Args({4, 16, 40, 60})
    ->Args({8, 16, 40, 60})
    ->Args({8, 32, 40, 60})
    ->Args({4, 16, 40, 10})
    ->Args({4, 16, 40, 20})
    ->Args({4, 16, 40, 80})
    ->Args({4, 16, 40, 160})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UvlmAdvance)
    ->Args({4, 8, 40, 60})
    ->Args({4, 16, 40, 60})
    ->Args({8, 16, 40, 60})
    ->Args({8, 32, 40, 60})
    ->Args({4, 16, 40, 10})
    ->Args({4, 16, 40, 20})
    ->Args({4, 16, 40, 80})
    ->Args({4, 16, 40, 160})
    ->Unit(benchmark::kMillisecond);

// Cost against the steps taken, with truncation at 40 rows and without it (200 rows):
// docs/validation/plot_uvlm_cost.py draws these.
void steps_series(benchmark::internal::Benchmark* b) {
  for (int rows : {40, 200})
    for (int steps : {10, 20, 40, 60, 80, 120, 160}) b->Args({4, 16, rows, steps});
}
BENCHMARK(BM_UvlmLoads)
    ->Name("cost/loads")
    ->Apply(steps_series)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UvlmAdvance)
    ->Name("cost/advance")
    ->Apply(steps_series)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
