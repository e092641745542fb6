// Checkpoints and resume (issue 19, item 5) through `alula run` as a user runs it: a
// run stopped by SIGTERM or killed by SIGKILL at a chosen point, then `alula run
// --resume DIR`, against the same run uninterrupted. The stop comes from the
// test_signal_at plugin (a contribution that adds nothing to the equations and raises
// the signal at the first accepted step past its time, once: its "raised" flag is in
// the checkpoint), so the point is random (seeded) yet reproducible.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "run_alula.hpp"

namespace fs = std::filesystem;
using alula::test::read_summary;
using alula::test::read_text;
using alula::test::run_alula;
using alula::test::RunResult;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  return alula::test::fresh_dir("checkpoints", name);
}

json load(const std::string& rel) {
  std::ifstream in(std::string(ALULA_SOURCE_DIR) + "/configs/" + rel);
  return json::parse(in);
}

// The config with a signal_at instance on `node` (time 1e9: never) and VTU off,
// written next to the outputs.
fs::path with_signal(json j, const std::string& node, double time, int sig,
                     const fs::path& file) {
  j["contributions"].push_back({{"type", "signal_at"},
                                {"label", "stop"},
                                {"node", node},
                                {"time", time},
                                {"signal", sig}});
  j["output"]["vtu"] = false;
  std::ofstream(file) << j.dump(2);
  return file;
}

RunResult run_cli(const std::string& args, bool signal = false) {
  return run_alula(args, std::string(signal ? "ALULA_TEST_SIGNAL_AT=1 " : "") +
                             "ALULA_PLUGIN_PATH=" + ALULA_TEST_PLUGIN_DIR);
}

std::vector<std::vector<double>> rows(const fs::path& dir) {
  std::ifstream in(dir / "probes.csv");
  std::vector<std::vector<double>> r;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream l(line);
    for (std::string x; std::getline(l, x, ',');) v.push_back(std::stod(x));
    r.push_back(v);
  }
  return r;
}

// The largest difference of two runs' rows relative to each column's largest value
// (columns compared where both have rows at the same times; every column but the first,
// the time).
double largest_difference(const std::vector<std::vector<double>>& a,
                          const std::vector<std::vector<double>>& b) {
  EXPECT_EQ(a.size(), b.size());
  const std::size_t n = std::min(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t c = 1; n > 0 && c < a[0].size(); ++c) {
    double scale = 1e-300;
    for (std::size_t k = 0; k < n; ++k) scale = std::max(scale, std::abs(a[k][c]));
    // A column at round-off level throughout (the constraint drift, 1e-11) is noise
    // relative to itself: left out.
    if (scale < 1e-6) continue;
    for (std::size_t k = 0; k < n; ++k)
      worst = std::max(worst, std::abs(a[k][c] - b[k][c]) / scale);
  }
  return worst;
}

double random_time(double from, double to, unsigned seed) {
  std::mt19937 g(seed);
  return std::uniform_real_distribution<double>(from, to)(g);
}

// Interrupted at `when` by sig, resumed, against the same run uninterrupted with
// --restart-at-checkpoints: probes.csv identical to the text (12 significant digits: the
// rows agree to 1e-12), so no row is duplicated or missing and the state (the wake of
// an aerodynamic model among it) came back exactly.
struct Comparison {
  fs::path reference, resumed;
};
Comparison interrupt_and_resume(const json& base, const std::string& node,
                                const std::string& every, double when, int sig,
                                const std::string& name) {
  const fs::path dir = scratch(name);
  Comparison c{dir / "reference", dir / "resumed"};
  // One config for both runs (the same hash): the signal only fires in a process with
  // ALULA_TEST_SIGNAL_AT, the interrupted one.
  const fs::path cfg = with_signal(base, node, when, sig, dir / "config.json");
  const std::string opts = " --threads 1 --checkpoint-every " + every;
  const auto r0 = run_cli("run " + cfg.string() + " -o " + c.reference.string() + opts +
                          " --restart-at-checkpoints");
  EXPECT_EQ(r0.exit_code, 0) << r0.err;
  const auto r1 = run_cli("run " + cfg.string() + " -o " + c.resumed.string() + opts +
                              " --restart-at-checkpoints",
                          true);
  if (sig == SIGKILL) {
    EXPECT_TRUE(r1.signalled || r1.exit_code == 128 + SIGKILL) << r1.err;
    EXPECT_EQ(read_summary(c.resumed)["status"], "running");
  } else {
    EXPECT_EQ(r1.exit_code, 128 + sig) << r1.err;
    EXPECT_EQ(read_summary(c.resumed)["status"], "interrupted");
    EXPECT_NE(r1.err.find("alula run --resume " + c.resumed.string()), std::string::npos)
        << r1.err;
  }
  const std::size_t cut_rows = rows(c.resumed).size();
  const auto r2 = run_cli("run --resume " + c.resumed.string());
  EXPECT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_NE(r2.err.find("resumed at "), std::string::npos) << r2.err;
  EXPECT_EQ(read_summary(c.resumed)["status"], "ok");
  const std::string a = read_text(c.resumed / "probes.csv"),
                    b = read_text(c.reference / "probes.csv");
  const auto ra = rows(c.resumed), rb = rows(c.reference);
  std::printf("  stopped at %.5f with %zu rows; resumed: %zu rows, reference %zu\n", when,
              cut_rows, ra.size(), rb.size());
  EXPECT_LT(cut_rows, rb.size());
  EXPECT_TRUE(a == b) << "probes.csv differs: largest relative difference "
                      << largest_difference(ra, rb);
  return c;
}

}  // namespace

// IDA (BDF, variable order and step) on the double pendulum (chaotic: any difference in
// the restored state would grow), killed outright: resumed from the last checkpoint.
// Against a plain run (no restarts) it differs by IDA's restart only, which is within
// what the tolerance allows: no more than the plain run at rtol differs from one at
// rtol / 10.
TEST(Checkpoints, IdaResumedAfterSigkillIsTheRestartedRunAndWithinTheTolerance) {
  json base = load("mechanisms/double_pendulum.json");
  base["analysis"]["t_end"] = 2.0;
  const double when = random_time(0.6, 1.9, 19);
  const Comparison c =
      interrupt_and_resume(base, "link1", "0.5", when, SIGKILL, "ida_kill");
  const fs::path dir = c.reference.parent_path();
  const fs::path plain_cfg = dir / "config.json";
  json tight = base;
  tight["analysis"]["rtol"] = base["analysis"]["rtol"].get<double>() / 10;
  const fs::path tight_cfg = with_signal(tight, "link1", 1e9, 15, dir / "tight.json");
  ASSERT_EQ(
      run_cli("run " + plain_cfg.string() + " -o " + (dir / "plain").string()).exit_code,
      0);
  ASSERT_EQ(
      run_cli("run " + tight_cfg.string() + " -o " + (dir / "tight").string()).exit_code,
      0);
  // The same kill and resume without --restart-at-checkpoints: IDA restarts once, at
  // the resume.
  const fs::path once = dir / "resumed_once";
  const auto k = run_cli("run " + plain_cfg.string() + " -o " + once.string() +
                             " --threads 1 --checkpoint-every 0.5",
                         true);
  EXPECT_TRUE(k.signalled || k.exit_code == 128 + SIGKILL) << k.err;
  ASSERT_EQ(run_cli("run --resume " + once.string()).exit_code, 0);
  const double resumed = largest_difference(rows(once), rows(dir / "plain"));
  const double tolerance = largest_difference(rows(dir / "tight"), rows(dir / "plain"));
  std::printf(
      "  killed at t = %.4f: resumed - plain %.3g, plain at rtol/10 - plain %.3g\n", when,
      resumed, tolerance);
  RecordProperty("resumed_vs_plain", std::to_string(resumed));
  RecordProperty("rtol_vs_rtol10", std::to_string(tolerance));
  EXPECT_GT(resumed, 0.0);  // IDA did restart: not the same run
  EXPECT_LE(resumed, tolerance);
}

TEST(Checkpoints, IdaResumedAfterSigtermIsTheRestartedRun) {
  json base = load("mechanisms/double_pendulum.json");
  base["analysis"]["t_end"] = 2.0;
  interrupt_and_resume(base, "link1", "0.5", random_time(0.6, 1.9, 7), SIGTERM,
                       "ida_term");
}

// Generalized-alpha on the flapping plate (16 x 6 shells, half a 5 Hz cycle),
// checkpoints every 40 steps.
TEST(Checkpoints, GeneralizedAlphaResumedAfterSigtermIsTheRestartedRun) {
  json base = load("flap_plate/case4_5hz_16x6.json");
  base["analysis"]["t_end"] = 0.1;
  interrupt_and_resume(base, "plate.0.0", "40steps", random_time(0.045, 0.095, 3),
                       SIGTERM, "alpha_plate");
}

// The strongly coupled wing in hover (generalized-alpha, free-wake uvlm through
// aero_coupling; the CI test's coarse variant, the down-stroke): checkpoints fall on
// the aerodynamic steps, so the wake in the checkpoint is the one the next step starts
// from, and resume restores it exactly (uvlm's state: rows, velocities, ages,
// circulations).
TEST(Checkpoints, CoupledWingResumedAfterSigtermHasItsWakeBack) {
  json base = load("mav_wing/hover_uvlm.json");
  base["constants"]["steps"] = 20;
  base["constants"]["wake_cycles"] = 1;
  base["constants"]["cycles"] = 1;
  base["aerodynamics"][0]["surfaces"][0]["nc"] = 4;
  base["aerodynamics"][0]["surfaces"][0]["ns"] = 8;
  base["analysis"]["t_end"] = "0.5/f";
  const Comparison c = interrupt_and_resume(
      base, "hinge", "0.0125", random_time(0.015, 0.045, 11), SIGTERM, "coupled_wing");
  // Every aerodynamic step's wake rows, as the output shows them, came back.
  const json s = read_summary(c.resumed);
  // at(), not a const operator[]: a summary without the key (a failed resume) is then a
  // test failure, not a read past nlohmann's map (undefined; ASan stopped the test).
  EXPECT_GT(s.at("probes").at("wake_rows").get<double>(), 1.0);
}

// Statics: path following by arc length on the hinged cylindrical roof (Sze 3.3, 6 x 30
// shells with EAS internal unknowns, past its limit point), checkpoints every 0.2 of the
// load parameter's travel, stopped by SIGTERM; resumed, it is the restarted run to the
// digit. Resumed once without the restart option, it reaches the plain run's final
// state: only the factorisation differs (a new one at the resume), so the two agree to
// the Newton tolerance (increment_tolerance 1e-9 of the model size), asserted at 1e-8
// for the round-off that the path's 20-odd further steps carry.
TEST(Checkpoints, ArcLengthPathResumedAfterSigtermReachesTheSameState) {
  const json base = load("sze2004/sze33_6x30.json");
  const Comparison c = interrupt_and_resume(base, "ring.0.30", "0.2",
                                            random_time(0.3, 0.8, 5), SIGTERM, "arc");
  EXPECT_GE(read_summary(c.resumed)["statistics"]["checkpoints"].get<int>(), 1);
  const fs::path dir = c.reference.parent_path();
  const fs::path cfg = dir / "config.json";
  ASSERT_EQ(run_cli("run " + cfg.string() + " -o " + (dir / "plain").string()).exit_code,
            0);
  const fs::path once = dir / "resumed_once";
  const auto k = run_cli(
      "run " + cfg.string() + " -o " + once.string() + " --checkpoint-every 0.2", true);
  EXPECT_EQ(k.exit_code, 128 + SIGTERM) << k.err;
  ASSERT_EQ(run_cli("run --resume " + once.string()).exit_code, 0);
  const auto a = rows(once), b = rows(dir / "plain");
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  const double d = largest_difference({a.back()}, {b.back()});
  std::printf("  final state, resumed once - plain: %.3g\n", d);
  RecordProperty("arc_final_resumed_vs_plain", std::to_string(d));
  EXPECT_LE(d, 1e-8);
}

// Statics in load control (Sze 3.2, the cantilever strip rolled up by an end moment, 8 x
// 1, 40 load steps), checkpoints every 5 steps, killed outright by SIGKILL: resumed from
// the last checkpoint, the restarted run to the digit.
TEST(Checkpoints, LoadPathResumedAfterSigkillIsTheRestartedRun) {
  json base = load("sze2004/sze32_8x1.json");
  base["analysis"]["log_iterations"] = false;
  interrupt_and_resume(base, "strip.8.0", "5steps", random_time(0.3, 0.9, 23), SIGKILL,
                       "load_path");
}

TEST(Checkpoints, ResumeRefusesWhatItCannotContinue) {
  const fs::path dir = scratch("refusals");
  const std::string cfg =
      std::string(ALULA_SOURCE_DIR) + "/configs/mechanisms/pendulum.json";
  // No checkpoint in the directory.
  ASSERT_EQ(run_cli("run " + cfg + " -o " + (dir / "plain").string()).exit_code, 0);
  auto r = run_cli("run --resume " + (dir / "plain").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no checkpoint to resume from"), std::string::npos) << r.err;
  // Not a run's directory.
  r = run_cli("run --resume " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no summary.json"), std::string::npos) << r.err;
  // A bad --checkpoint-every.
  r = run_cli("run " + cfg + " -o " + (dir / "bad").string() +
              " --checkpoint-every 0.1s");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--checkpoint-every '0.1s'"), std::string::npos) << r.err;
  // The config changed since the checkpoint.
  const fs::path copy = dir / "pendulum.json";
  fs::copy_file(cfg, copy);
  ASSERT_EQ(run_cli("run " + copy.string() + " -o " + (dir / "changed").string() +
                    " --checkpoint-every 1")
                .exit_code,
            0);
  json j = json::parse(read_text(copy));
  j["constants"]["m"] = 2.0;
  std::ofstream(copy) << j.dump();
  r = run_cli("run --resume " + (dir / "changed").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("written by another config"), std::string::npos) << r.err;
}
