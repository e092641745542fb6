// Run-time faults as a user meets them (issue 19): a full disk, a signal, a run that
// stops advancing, an output interval that would flood the disk, a reused output
// directory. Nothing is lost silently and no run hangs.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_alula.hpp"

namespace fs = std::filesystem;
using alula::test::config_path;
using alula::test::read_summary;
using alula::test::read_text;
using alula::test::run_alula;

namespace {

fs::path scratch(const std::string& name) {
  return alula::test::fresh_dir("reliability", name);
}

// probes.csv as rows of fields; expects every line whole (ending in '\n', as many
// fields as the header).
std::vector<std::vector<std::string>> whole_rows(const fs::path& f) {
  const std::string text = read_text(f);
  EXPECT_FALSE(text.empty()) << f;
  EXPECT_EQ(text.back(), '\n') << "the last row of " << f << " is cut";
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream l(line);
    for (std::string x; std::getline(l, x, ',');) fields.push_back(x);
    if (!rows.empty()) {
      EXPECT_EQ(fields.size(), rows.front().size()) << line;
    }
    rows.push_back(fields);
  }
  return rows;
}

// The pendulum (rows every 1 ms) with a test_signal_at instance that raises sig at the
// first accepted step past 40.5 ms: rows t = 0 .. 40 ms have been computed then, fewer
// than the old writer's 64-row buffer, which left them all unwritten on a kill.
fs::path pendulum_signalled_at(const fs::path& dir, int sig) {
  std::ifstream in(config_path("mechanisms/pendulum.json"));
  nlohmann::json j = nlohmann::json::parse(in);
  j["contributions"].push_back({{"type", "signal_at"},
                                {"label", "stop"},
                                {"node", "pivot"},
                                {"time", 0.0405},
                                {"signal", sig}});
  j["output"]["vtu"] = false;
  const fs::path f = dir / "pendulum_signalled.json";
  std::ofstream(f) << j.dump(2);
  return f;
}
constexpr int kRowsBeforeTheSignal = 41;  // t = 0, 1, ..., 40 ms

}  // namespace

// Issue 19, defect 1: probes.csv on a full device ended "ok" with the rows gone.
TEST(Reliability, AFullDiskFailsTheRunWithTheReason) {
  const fs::path dir = scratch("full");
  fs::create_symlink("/dev/full", dir / "probes.csv");
  const auto r = run_alula("run " + config_path("mechanisms/driven_spin_up.json") +
                           " -o " + dir.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("probes.csv: No space left on device"), std::string::npos)
      << r.err;
  const auto s = read_summary(dir);
  EXPECT_EQ(s["status"], "failed");
  EXPECT_NE(s["reason"].get<std::string>().find("No space left"), std::string::npos);
}

// Defect 2 and item 3: SIGTERM finishes the step, keeps every row, records
// "interrupted" and exits 128 + 15.
TEST(Reliability, SigtermStopsAfterAStepWithEveryRowAndTheStatus) {
  const fs::path dir = scratch("term");
  const auto r = run_alula(
      "run " + pendulum_signalled_at(dir, SIGTERM).string() + " -o " + dir.string(),
      std::string("ALULA_TEST_SIGNAL_AT=1 ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR);
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.err;
  EXPECT_NE(r.err.find("interrupted by SIGTERM"), std::string::npos) << r.err;
  const auto s = read_summary(dir);
  EXPECT_EQ(s["status"], "interrupted");
  const auto rows = whole_rows(dir / "probes.csv");
  // Every row up to the step it stopped after, none beyond: rows 1 ms apart from
  // t = 0, the last within one interval of the step's end.
  ASSERT_GE(rows.size(), 1u + kRowsBeforeTheSignal);
  for (std::size_t k = 1; k < rows.size(); ++k)
    EXPECT_NEAR(std::stod(rows[k][0]), 0.001 * static_cast<double>(k - 1), 1e-12) << k;
  const double t_stop = s["where"]["time"];
  EXPECT_GE(t_stop, 0.0405);
  EXPECT_LE(std::stod(rows.back()[0]), t_stop + 1e-12);
  EXPECT_GT(std::stod(rows.back()[0]), t_stop - 0.001 - 1e-12);
  // summary.json's probes are the last row's.
  EXPECT_NEAR(s["probes"][rows[0][1]].get<double>(), std::stod(rows.back()[1]), 1e-10);
}

// Defect 2: SIGKILL left no summary and a 0-byte probes.csv before 64 rows. Now the
// summary says the run never ended and every row computed is there, whole.
TEST(Reliability, SigkillLeavesEveryRowWholeAndARunningSummary) {
  const fs::path dir = scratch("kill");
  const auto r = run_alula(
      "run " + pendulum_signalled_at(dir, SIGKILL).string() + " -o " + dir.string(),
      std::string("ALULA_TEST_SIGNAL_AT=1 ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR);
  EXPECT_TRUE(r.signalled || r.exit_code == 128 + SIGKILL) << r.exit_code;
  EXPECT_EQ(read_summary(dir)["status"], "running");
  const auto rows = whole_rows(dir / "probes.csv");
  EXPECT_GE(rows.size(), 1u + kRowsBeforeTheSignal);
  for (std::size_t k = 1; k < rows.size(); ++k)
    EXPECT_NEAR(std::stod(rows[k][0]), 0.001 * static_cast<double>(k - 1), 1e-12) << k;
}

// Defect 4: a drive whose slope becomes infinite at t = 0.5 collapsed the step below
// the last bit of t and ran on to max_steps (hours). `timeout` turns the old hang into
// a failure of this test (exit 124) instead of a hung CI.
TEST(Reliability, AStepBelowTheResolutionOfTimeFailsTheRun) {
  const fs::path dir = scratch("stall");
  const auto r =
      run_alula("run " + config_path("mechanisms/driven_spin_up.json") + " -o " +
                    dir.string() + " --set '/constraints/1/angle=sqrt(0.5-t)'",
                "timeout 60");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("below the resolution of t"), std::string::npos) << r.err;
  EXPECT_EQ(read_summary(dir)["status"], "failed");
}

// Item 4, statics: a load that the structure cannot pass (test_give_way fails every
// evaluation beyond lambda = 0.5123: load control closes in on it with ever shorter
// steps, each converging) ended only when the increment reached zero and then repeated
// the same point for ever. The watchdog ends it with the reason, in well under a second
// (the timeout is the hang's guard: a planted removal of the check ran into it).
TEST(Reliability, AStaticPathThatStopsMovingFailsTheRun) {
  const fs::path dir = scratch("static_stall");
  std::ifstream in(config_path("sze2004/sze32_8x1.json"));
  nlohmann::json j = nlohmann::json::parse(in);
  j["contributions"].push_back({{"type", "give_way"},
                                {"label", "limit"},
                                {"node", "strip.8.0"},
                                {"limit", 0.5123}});
  j["analysis"]["log_iterations"] = false;
  j["output"]["vtu"] = false;
  const fs::path cfg = dir / "give_way.json";
  std::ofstream(cfg) << j.dump(2);
  const auto r = run_alula(
      "run " + cfg.string() + " -o " + (dir / "out").string(),
      std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR + " timeout 60");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("the load path stopped moving"), std::string::npos) << r.err;
  const auto s = read_summary(dir / "out");
  EXPECT_EQ(s["status"], "failed");
  // It stopped just short of the load it could not pass.
  const double at = s["where"]["lambda"].get<double>();
  EXPECT_LT(at, 0.5123);
  EXPECT_GT(at, 0.5123 - 1e-6);
}

// Defect 4: an output interval of 1e-12 s wrote 680 MB a minute, 1e-20 hung with no
// rows: refused at validation, naming the pointer and the row count.
TEST(Reliability, AnOutputIntervalThatWouldFloodTheDiskIsRefused) {
  for (const char* interval : {"1e-12", "1e-20"}) {
    const auto r = run_alula("validate " + config_path("mechanisms/driven_spin_up.json") +
                             " --set /output/interval=" + interval);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("/output/interval"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("rows over the analysis (at most 1e+07)"), std::string::npos)
        << r.err;
  }
  // A fine but sane interval passes (1e-5 s over driven_spin_up's t_end: 2e5 rows).
  EXPECT_EQ(run_alula("validate " + config_path("mechanisms/driven_spin_up.json") +
                      " --set /output/interval=1e-5")
                .exit_code,
            0);
}

// Defect 7: a rerun into a used directory left the old VTU/PVD files beside the new
// probes and summary. A file the user put there stays.
TEST(Reliability, ARerunRemovesTheFilesOfTheEarlierRunOnly) {
  const fs::path dir = scratch("rerun");
  const std::string cfg = config_path("mechanisms/pendulum.json");
  ASSERT_EQ(run_alula("run " + cfg + " -o " + dir.string() + " --set /output/vtu=true")
                .exit_code,
            0);
  std::size_t frames = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "vtu")) ++frames;
  ASSERT_GT(frames, 0u);
  std::ofstream(dir / "notes.txt") << "mine\n";
  ASSERT_EQ(run_alula("run " + cfg + " -o " + dir.string() + " --set /output/vtu=false")
                .exit_code,
            0);
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension();
    EXPECT_TRUE(ext != ".vtu" && ext != ".pvd") << "stale " << e.path();
  }
  EXPECT_EQ(read_text(dir / "notes.txt"), "mine\n");
  EXPECT_EQ(read_summary(dir)["status"], "ok");
}

// A residual that turns NaN at 3.3e-7 s was reported "(t = 0.000000, lambda =
// 1.000000)": the time in significant digits names when.
TEST(Reliability, ANonFiniteResidualSaysWhenInSignificantDigits) {
  const fs::path dir = scratch("nan");
  std::ifstream in(config_path("mechanisms/pendulum.json"));
  nlohmann::json j = nlohmann::json::parse(in);
  j["contributions"].push_back(
      {{"type", "nan_after"}, {"label", "nan"}, {"node", "pivot"}, {"t_nan", 3.3e-7}});
  j["output"]["vtu"] = false;
  std::ofstream(dir / "nan.json") << j.dump();
  const auto r = run_alula("run " + (dir / "nan.json").string() + " -o " + dir.string(),
                           std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR);
  EXPECT_EQ(r.exit_code, 1);
  const auto at = r.err.find("residual is not finite (t = ");
  ASSERT_NE(at, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("0.000000"), std::string::npos) << r.err;
  // The time the residual was evaluated at, at or after t_nan (IDA's step there).
  const double t = std::stod(r.err.substr(at + 28));
  EXPECT_GE(t, 3.3e-7) << r.err;
  EXPECT_LT(t, 1e-3) << r.err;
}
