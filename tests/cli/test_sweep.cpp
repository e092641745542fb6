// `alula sweep` as a user runs it (issue 21): configs/sweeps/spring_mass.sweep.json, six
// stiffnesses of an undamped spring-mass, through the local engine, through mpirun
// with two ranks, and as job-array tasks (--case-index, then --collect): the same table,
// matching sqrt(k/m) / (2 pi); a failing case is recorded while the others go on; a
// second run skips the finished cases.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "run_alula.hpp"

namespace fs = std::filesystem;
using alula::test::config_path;
using alula::test::read_text;
using alula::test::run_alula;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  return alula::test::fresh_dir("sweep", name);
}

// sweep.csv as rows of cells (header first), RFC 4180 quoting ("" inside quotes).
std::vector<std::vector<std::string>> table(const fs::path& dir) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_text(dir / "sweep.csv"));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.emplace_back();
      } else {
        cells.back() += c;
      }
    }
    rows.push_back(cells);
  }
  return rows;
}

// The table without its timing column (the last): what every engine must agree on.
std::string without_timing(const std::vector<std::vector<std::string>>& rows) {
  std::string s;
  for (const auto& r : rows) {
    for (std::size_t k = 0; k + 1 < r.size(); ++k) s += r[k] + ",";
    s += "\n";
  }
  return s;
}

const double kMass = 2.0;
const std::vector<double> kStiffness = {50, 100, 200, 400, 800, 1600};

// The six cases against the analytic frequency: IDA at rtol 1e-10 (order up to 5) to a
// quarter period, where v = -A omega exactly; 1e-6 relative is the bound, with
// a hundredfold margin on the 1e-8 the tolerance gives.
void expect_analytic(const std::vector<std::vector<std::string>>& rows) {
  ASSERT_EQ(rows.size(), 1 + kStiffness.size());
  EXPECT_EQ(rows[0][0], "case");
  EXPECT_EQ(rows[0][1], "k");
  EXPECT_EQ(rows[0][2], "frequency");
  for (std::size_t i = 0; i < kStiffness.size(); ++i) {
    const auto& r = rows[1 + i];
    EXPECT_EQ(std::stod(r[1]), kStiffness[i]);
    const double f = std::sqrt(kStiffness[i] / kMass) / (2.0 * std::numbers::pi);
    EXPECT_NEAR(std::stod(r[2]), f, 1e-6 * f) << "k = " << kStiffness[i];
    EXPECT_NEAR(std::stod(r[3]), -0.05, 1e-8) << "u at the quarter period";
    // The rate of u's time integral over the run (stat "rate"): the mean of the
    // displacement A (cos(omega t) - 1) over a quarter period, A (2 / pi - 1) whatever k.
    // The integral is the trapezoidal rule over IDA's steps, a few tens a quarter period
    // at order 5 (measured 2e-6 to 4e-6 off): 2e-4 of A.
    const double mean = 0.05 * (2.0 / std::numbers::pi - 1.0);
    EXPECT_NEAR(std::stod(r[4]), mean, 2e-4 * 0.05);
    EXPECT_EQ(r[r.size() - 3], "ok");
  }
}

}  // namespace

TEST(Sweep, LocalEngineGivesTheAnalyticFrequenciesAndSkipsWhatIsDone) {
  const fs::path out = scratch("local");
  const std::string sweep = config_path("sweeps/spring_mass.sweep.json");
  auto r = run_alula("sweep " + sweep + " -o " + out.string() + " --workers 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = table(out);
  expect_analytic(rows);
  EXPECT_NE(r.err.find("6 cases, 6 to run (0 finished before), engine local"),
            std::string::npos)
      << r.err;
  // Again: every case is finished, none runs, the table is the same.
  r = run_alula("sweep " + sweep + " -o " + out.string() + " --workers 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("6 cases, 0 to run (6 finished before)"), std::string::npos)
      << r.err;
  EXPECT_EQ(without_timing(table(out)), without_timing(rows));
}

TEST(Sweep, AFailingCaseIsRecordedAndTheOthersGoOn) {
  const fs::path dir = scratch("failing");
  json j = json::parse(read_text(config_path("sweeps/spring_mass.sweep.json")));
  j["base"] = config_path("sweeps/spring_mass.json");
  j["parameters"][0]["values"] = {100, -100, 400};  // k < 0: refused by spring_damper
  const fs::path sweep = dir / "failing.sweep.json";
  std::ofstream(sweep) << j.dump(2);
  const auto r = run_alula("sweep " + sweep.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;  // a study with a failed case says so
  const auto rows = table(dir / "out");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1][rows[1].size() - 3], "ok");
  EXPECT_EQ(rows[2][rows[2].size() - 3], "failed");
  EXPECT_NE(rows[2][rows[2].size() - 2].find("/contributions/1/stiffness"),
            std::string::npos)
      << rows[2][rows[2].size() - 2];
  EXPECT_EQ(rows[3][rows[3].size() - 3], "ok");
  const double f = std::sqrt(400.0 / kMass) / (2.0 * std::numbers::pi);
  EXPECT_NEAR(std::stod(rows[3][2]), f, 1e-6 * f);
  // Rerun: the failed case is retried, the finished ones are not.
  const auto again =
      run_alula("sweep " + sweep.string() + " -o " + (dir / "out").string());
  EXPECT_NE(again.err.find("3 cases, 1 to run (2 finished before)"), std::string::npos)
      << again.err;
}

TEST(Sweep, JobArrayTasksAndCollectGiveTheSameTable) {
  const fs::path out = scratch("array");
  const std::string sweep = config_path("sweeps/spring_mass.sweep.json");
  for (std::size_t i = 0; i < kStiffness.size(); ++i) {
    // As Slurm would run task i: one case per process, no table.
    const auto r = run_alula("sweep " + sweep + " -o " + out.string(),
                             "SLURM_ARRAY_TASK_ID=" + std::to_string(i));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const auto c = run_alula("sweep --collect " + out.string());
  ASSERT_EQ(c.exit_code, 0) << c.err;
  expect_analytic(table(out));
  const auto beyond =
      run_alula("sweep " + sweep + " -o " + out.string() + " --case-index 6");
  EXPECT_EQ(beyond.exit_code, 1);
  EXPECT_NE(beyond.err.find("case index 6 is beyond the study's 6 cases (0..5)"),
            std::string::npos)
      << beyond.err;
}

TEST(Sweep, MpiEngineGivesTheLocalEnginesTable) {
  if (std::string(ALULA_MPIRUN).empty()) GTEST_SKIP() << "alula was built without MPI";
  const fs::path local = scratch("mpi_local"), mpi = scratch("mpi");
  const std::string sweep = config_path("sweeps/spring_mass.sweep.json");
  ASSERT_EQ(run_alula("sweep " + sweep + " -o " + local.string()).exit_code, 0);
  // run_alula puts the environment and then the binary first: mpirun goes there.
  const auto r = run_alula("sweep " + sweep + " -o " + mpi.string(),
                           "OMPI_MCA_mpi_warn_on_fork=0 " + std::string(ALULA_MPIRUN) +
                               " --allow-run-as-root -n 2 --oversubscribe");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("engine mpi (1 worker ranks)"), std::string::npos) << r.err;
  expect_analytic(table(mpi));
  EXPECT_EQ(without_timing(table(mpi)), without_timing(table(local)));
}
