// Parallel assembly: the residual and the Jacobian of a model are bitwise the same with
// one thread and with several (each block evaluates into its own buffers; the scatter
// is serial and in block order), types that opt out stay serial, and an error in a
// block evaluated on a worker thread reaches the caller naming the instance.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "alula/kernel/error.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "model_fixture.hpp"

namespace {

using alula::kernel::Assembler;
using alula::kernel::DofMap;
using alula::kernel::EvalContext;
using alula::kernel::Layout;

// A 6x4 shell plate clamped on one edge with a drive-scaled surface load, and a
// serial test type at every node (it contributes nothing before t_nan).
const char* kConfig = R"json({"alula": 1,
  "meshes": {"plate": {"type": "rectangle", "origin": [0, 0, 0], "size": [0.3, 0.2], "divisions": [6, 4]}},
  "drives": {"ramp": "lambda * (1 + 0.5 * sin(3 * lambda))"},
  "contributions": [
    {"type": "shell4", "elements": "plate", "thickness": 0.002, "young_modulus": 7e10,
     "poisson_ratio": 0.3, "density": 2700, "surface_load": [0, 0, -300],
     "load_drive": "ramp"},
    {"type": "nan_after", "for_each_node": "plate.all", "t_nan": 1e9}],
  "constraints": [{"type": "clamp", "for_each_node": "plate.x0"}],
  "analysis": {"type": "static"}})json";

struct Assembled {
  std::vector<double> F, J;
};

Assembled assemble(alula::test::ModelFixture& f, int threads) {
  omp_set_num_threads(threads);
  const DofMap dofs = DofMap::build(f.model(), Layout::Static);
  Assembler a(f.model(), dofs);
  a.set_parallel_mode(alula::kernel::ParallelChoice::Mode::Always);
  EvalContext ctx;
  alula::kernel::State s = f.state;
  s.lambda = 0.7;
  Assembled r;
  r.F.resize(static_cast<std::size_t>(a.n()));
  r.J.resize(static_cast<std::size_t>(a.nnz()));
  a.residual(s, ctx, r.F.data());
  a.jacobian(s, ctx, 1.0, 0.0, r.J.data());
  return r;
}

// Moves every node off the reference so that every block has non-trivial entries.
void deform(alula::kernel::State& s) {
  for (std::size_t n = 0; n < s.nodes.size(); ++n) {
    const double k = static_cast<double>(n);
    s.nodes[n].x[2] += 0.002 * std::sin(0.7 * k);
    s.nodes[n].x[0] += 0.001 * std::cos(1.3 * k);
  }
}

TEST(ParallelAssembly, TypesDeclareWhetherTheyMayRunConcurrently) {
  alula::test::ModelFixture f({"shell4", "clamp", "test_nan_residual"}, kConfig);
  // shell4 takes the SDK's default; nan_after says `concurrent = false`
  // (tests/plugins/nan_residual.cpp).
  int shells = 0, serial = 0;
  for (const auto& inst : f.model().instances) {
    const std::string type = inst->type->decl->name;
    const bool concurrent = (inst->flags() & ALULA_FLAG_CONCURRENT) != 0;
    if (type == "shell4" && concurrent) ++shells;
    if (type == "nan_after" && !concurrent) ++serial;
  }
  EXPECT_EQ(shells, 24);
  EXPECT_EQ(serial, 35);
}

TEST(ParallelAssembly, ResidualAndJacobianDoNotDependOnTheThreadCount) {
  alula::test::ModelFixture f({"shell4", "clamp", "test_nan_residual"}, kConfig);
  deform(f.state);
  const Assembled one = assemble(f, 1);
  const Assembled two = assemble(f, 2);
  const Assembled three = assemble(f, 3);
  ASSERT_EQ(one.F.size(), two.F.size());
  double largest = 0.0;
  for (std::size_t i = 0; i < one.F.size(); ++i) {
    EXPECT_EQ(one.F[i], two.F[i]) << "row " << i;  // bitwise: same order of sums
    EXPECT_EQ(one.F[i], three.F[i]) << "row " << i;
    largest = std::max(largest, std::abs(one.F[i]));
  }
  EXPECT_GT(largest, 1.0);  // the state is loaded and deformed: a real comparison
  for (std::size_t k = 0; k < one.J.size(); ++k) {
    EXPECT_EQ(one.J[k], two.J[k]) << "slot " << k;
    EXPECT_EQ(one.J[k], three.J[k]) << "slot " << k;
  }
  omp_set_num_threads(1);
}

// The clock's choice holds for the whole pass: a pass it runs serially gives the hooks
// one OpenMP thread, so a plugin's own parallel loops (uvlm's, inside the coupling's
// residual) do not open a team the clock judged slower; a pass on the team leaves the
// hooks the team's size. The probe (tests/plugins/thread_probe.cpp) reports what its
// hook sees as its residual. A measured choice starts with a serial warm-up pass, then
// times a serial pass and a team pass (parallel_choice.cpp).
// Planted: the serial branch without its one-thread scope: the serial passes saw 3, failed.
TEST(ParallelAssembly, ASerialPassGivesTheHooksOneThread) {
  const std::string config = R"json({"alula": 1,
    "meshes": {"plate": {"type": "rectangle", "origin": [0, 0, 0], "size": [0.3, 0.2], "divisions": [6, 4]}},
    "contributions": [
      {"type": "shell4", "elements": "plate", "thickness": 0.002, "young_modulus": 7e10,
       "poisson_ratio": 0.3, "density": 2700},
      {"type": "thread_probe", "label": "probe", "node": "plate.6.4"}],
    "constraints": [{"type": "clamp", "for_each_node": "plate.x0"}],
    "analysis": {"type": "static"}})json";
  alula::test::ModelFixture f({"shell4", "clamp", "test_thread_probe"}, config);
  omp_set_num_threads(3);
  const DofMap dofs = DofMap::build(f.model(), Layout::Static);
  Assembler a(f.model(), dofs);  // the default, measured choice
  const auto probe_node = static_cast<std::size_t>(f.instance("probe").info.nodes[0]);
  const auto probe_row = static_cast<std::size_t>(dofs.nodes[probe_node].x);
  std::vector<double> F(static_cast<std::size_t>(a.n()));
  a.residual(f.state, EvalContext{}, F.data());
  EXPECT_EQ(F[probe_row], 1.0);  // the warm-up pass: serial
  a.residual(f.state, EvalContext{}, F.data());
  EXPECT_EQ(F[probe_row], 1.0);  // the first timed serial pass
  a.residual(f.state, EvalContext{}, F.data());
  EXPECT_EQ(F[probe_row], 3.0);         // the first timed team pass
  EXPECT_EQ(omp_get_max_threads(), 3);  // restored after the serial pass
  omp_set_num_threads(1);
}

TEST(ParallelAssembly, AFailureOnAWorkerThreadNamesTheInstance) {
  alula::test::ModelFixture f({"shell4", "clamp", "test_nan_residual"}, kConfig);
  // A NaN position makes the shells at that node non-finite; they run in parallel.
  f.state.nodes[17].x[1] = std::numeric_limits<double>::quiet_NaN();
  omp_set_num_threads(2);
  const DofMap dofs = DofMap::build(f.model(), Layout::Static);
  Assembler a(f.model(), dofs);
  a.set_parallel_mode(alula::kernel::ParallelChoice::Mode::Always);
  std::vector<double> F(static_cast<std::size_t>(a.n()));
  try {
    a.residual(f.state, EvalContext{}, F.data());
    ADD_FAILURE() << "a non-finite residual must throw";
  } catch (const alula::kernel::HookError& e) {
    EXPECT_NE(std::string(e.what()).find("(type shell4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  omp_set_num_threads(1);
}

}  // namespace
