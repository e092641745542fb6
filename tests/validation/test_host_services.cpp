// The host services report the solver's current iterate at every call site (issue 14,
// one-way state flow): host_iterate (tests/plugins/host_iterate.cpp) fails the run if
// node_state, time() or load_parameter() differ by one bit from the evaluation it is
// called in, also for a node that is not its own; it counts the checks per hook, so the
// test also knows each call site was reached.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

std::string data_path(const std::string& rel) {
  return (fs::path(ALULA_SOURCE_DIR) / "tests" / "data" / rel).string();
}

struct Report {
  std::map<std::string, long> counts;  // passed checks per hook
  std::vector<double> lambdas;         // of the residual evaluations
  long count(const std::string& hook) const {
    const auto it = counts.find(hook);
    return it == counts.end() ? 0 : it->second;
  }
};

Report read_report(const fs::path& file) {
  Report r;
  std::ifstream in(file);
  std::string key;
  double v = 0.0;
  while (in >> key >> v) {
    if (key == "residual_lambda")
      r.lambdas.push_back(v);
    else
      r.counts[key] = static_cast<long>(v);
  }
  return r;
}

struct Observed {
  nlohmann::json summary;
  Report owner, observer;
};

// Runs tests/data/host_iterate/<name>.json; the owner is contribution 0 and the
// observer the last one.
Observed run(const std::string& name, const std::string& extra, int observer_index) {
  const fs::path out = scratch_dir("host_iterate") / name;
  fs::create_directories(out);
  const std::string env = std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR;
  const RunResult r = run_alula(
      "run " + data_path("host_iterate/" + name + ".json") + " -o " + out.string() +
          " --set /contributions/0/report=" + (out / "owner.txt").string() +
          " --set /contributions/" + std::to_string(observer_index) +
          "/report=" + (out / "observer.txt").string() + " " + extra,
      env);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Observed x;
  x.summary = read_summary(out);
  EXPECT_EQ(x.summary["status"], "ok") << x.summary.value("reason", "");
  x.owner = read_report(out / "owner.txt");
  x.observer = read_report(out / "observer.txt");
  return x;
}

}  // namespace

// IDA's residual and Jacobian callbacks, the commits of accepted steps, and the output at
// interpolated output times (energy probes and the VTU output hook).
TEST(HostIterate, DynamicResidualJacobianCommitAndInterpolatedOutput) {
  const Observed r = run("dynamic", "", 3);
  for (const char* hook : {"residual", "jacobian", "commit", "energy", "output"}) {
    EXPECT_GT(r.owner.count(hook), 0) << hook;
    const std::string observed = std::string(hook) + "_observed";
    EXPECT_GT(r.observer.count(observed), 0) << observed;
  }
  // Every commit is one accepted step; every energy call one output row of "watched".
  EXPECT_EQ(r.owner.count("commit"), r.summary["statistics"]["steps"].get<long>());
  EXPECT_GE(r.owner.count("energy"), 0.5 / 0.013);
}

// Statics: Newton, the tangent predictor, the central dF/dlambda differences at
// lambda +- h (the host's lambda must be the shifted one), commits of accepted steps.
TEST(HostIterate, StaticLoadSteppingAndLoadDerivative) {
  const Observed r = run("static", "", 3);
  for (const char* hook : {"residual", "jacobian", "commit", "energy"})
    EXPECT_GT(r.owner.count(hook), 0) << hook;
  EXPECT_GT(r.observer.count("residual_observed"), 0);
  // The load derivative's central differences were among the checked evaluations: a
  // residual at lambda = k/4 +- 1e-6 (4 load steps, the kernel's step h = 1e-6).
  int shifted = 0;
  for (double l : r.owner.lambdas) {
    const double off = std::abs(4.0 * l - std::round(4.0 * l)) / 4.0;
    if (std::abs(off - 1e-6) < 1e-9) ++shifted;
  }
  EXPECT_GE(shifted, 2) << "no residual at lambda +- h";
}

TEST(HostIterate, StaticArcLength) {
  const Observed r = run("static", "--set /analysis/path=arc_length", 3);
  EXPECT_GT(r.owner.count("residual"), 0);
  EXPECT_GT(r.owner.count("commit"), 0);
}
