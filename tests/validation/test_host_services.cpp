// The host services report the solver's current iterate at every call site (issue 14,
// one-way state flow): host_iterate (tests/plugins/host_iterate.cpp) fails the run if
// node_state, time() or load_parameter() differ by one bit from the evaluation it is
// called in, also for a node that is not its own; it counts the checks per hook, so the
// test also knows each call site was reached.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

std::string data_path(const std::string& rel) {
  return (fs::path(ALULA_SOURCE_DIR) / "tests" / "data" / rel).string();
}

std::map<std::string, long> read_counts(const fs::path& file) {
  std::map<std::string, long> c;
  std::ifstream in(file);
  std::string hook;
  long n = 0;
  while (in >> hook >> n) c[hook] = n;
  return c;
}

struct Observed {
  nlohmann::json summary;
  std::map<std::string, long> owner, observer;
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
  x.owner = read_counts(out / "owner.txt");
  x.observer = read_counts(out / "observer.txt");
  return x;
}

}  // namespace

// IDA's residual and Jacobian callbacks, the commits of accepted steps, and the output at
// interpolated output times (energy probes and the VTU output hook).
TEST(HostIterate, DynamicResidualJacobianCommitAndInterpolatedOutput) {
  const Observed r = run("dynamic", "", 3);
  for (const char* hook : {"residual", "jacobian", "commit", "energy", "output"}) {
    EXPECT_GT(r.owner.count(hook) ? r.owner.at(hook) : 0, 0) << hook;
    const std::string observed = std::string(hook) + "_observed";
    EXPECT_GT(r.observer.count(observed) ? r.observer.at(observed) : 0, 0) << observed;
  }
  // Every commit is one accepted step; every energy call one output row of "watched".
  EXPECT_EQ(r.owner.at("commit"), r.summary["statistics"]["steps"].get<long>());
  EXPECT_GE(r.owner.at("energy"), 0.5 / 0.013);
}

// Statics: Newton, the tangent predictor, the central dF/dlambda differences at
// lambda +- h (the host's lambda must be the shifted one), commits of accepted steps.
TEST(HostIterate, StaticLoadSteppingAndLoadDerivative) {
  const Observed r = run("static", "", 3);
  for (const char* hook : {"residual", "jacobian", "commit", "energy"})
    EXPECT_GT(r.owner.count(hook) ? r.owner.at(hook) : 0, 0) << hook;
  EXPECT_GT(
      r.observer.count("residual_observed") ? r.observer.at("residual_observed") : 0, 0);
}

TEST(HostIterate, StaticArcLength) {
  const Observed r = run("static", "--set /analysis/path=arc_length", 3);
  EXPECT_GT(r.owner.count("residual") ? r.owner.at("residual") : 0, 0);
}
