// ABI 1.1 events through the dynamic driver: IDA's steps end on the instances' event
// times merged with the output times, rows are written before the event hooks of their
// time, the hooks are called once at the start and at every n * period, and an event
// time that does not lie after t is refused naming the instance and the hook.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "alula/kernel/analysis.hpp"
#include "model_fixture.hpp"

namespace {

// A free 1 kg body (no forces: IDA would take one long step to t_end) carrying the
// event counter, period 0.01 s; rows every 0.025 s, which is no multiple of it.
std::string config(bool bad = false, const char* interval = "0.025") {
  return std::string(R"({"alula": 1,
    "nodes": [{"label": "a", "position": [0, 0, 0], "velocity": [1, 0, 0]}],
    "contributions": [
      {"type": "rigid_body", "label": "body", "node": "a", "mass": 1,
       "inertia": [1, 0, 0, 0, 1, 0, 0, 0, 1]},
      {"type": "test_event_counter", "label": "counter", "node": "a", "period": 0.01,
       "bad_next_event": )") +
         (bad ? "true" : "false") + R"(}],
    "analysis": {"type": "dynamic", "t_end": 0.1},
    "output": {"interval": )" +
         std::string(interval) + R"(, "probes": [
      {"name": "x", "quantity": "position", "node": "a", "component": "x"},
      {"name": "events", "quantity": "output", "instance": "counter", "field": "events"},
      {"name": "last", "quantity": "output", "instance": "counter",
       "field": "last_event_time"}]}})";
}

std::filesystem::path scratch_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("alula_" + name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return d;
}

std::vector<std::vector<double>> read_rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> r;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

TEST(Events, RowsThenHooksAtEveryEventTime) {
  alula::test::ModelFixture f({"rigid_body", "test_event_counter"}, config());
  const auto dir = scratch_dir("events");
  const alula::kernel::AnalysisResult r = alula::kernel::run_dynamic(f.built, dir);
  ASSERT_TRUE(r.ok) << r.reason;
  // Events at 0.01 ... 0.1: ten stops reached an event.
  EXPECT_EQ(r.statistics["events"], 10);
  const auto rows = read_rows(dir / "probes.csv");
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double t = 0.025 * static_cast<double>(i);
    // Row times on the output grid, each an exact state: x = v t for the free body
    // (IDA's interpolation would also be exact for a straight line, so this is the
    // time check; the counts below check the order).
    EXPECT_NEAR(rows[i][0], t, 1e-12) << "row " << i;
    EXPECT_NEAR(rows[i][1], t, 1e-12) << "row " << i;
    // The start event plus those strictly before the row's time: a row is written
    // before the event hooks of its own time (0.05 and 0.1 are event times).
    const int before = std::max(0, static_cast<int>(std::ceil(t / 0.01 - 1e-9)) - 1);
    EXPECT_EQ(rows[i][2], 1 + before) << "row at t = " << t;
    // The last event's time is n * 0.01 exactly, as the instance named it (the start
    // event's is 0).
    const double last = before * 0.01;
    EXPECT_DOUBLE_EQ(rows[i][3], last) << "row at t = " << t;
  }
}

TEST(Events, AnEventNotAfterTIsRefusedNamingTheInstance) {
  alula::test::ModelFixture f({"rigid_body", "test_event_counter"}, config(true));
  const auto dir = scratch_dir("events_bad");
  const alula::kernel::AnalysisResult r = alula::kernel::run_dynamic(f.built, dir);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("counter"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("strictly after t"), std::string::npos) << r.reason;
  EXPECT_EQ(r.where.value("hook", ""), "next_event") << r.where.dump();
}

// Output times a little after the event times they merge with (an interval 5e-13 s
// longer than the period: after n rows the accumulated output time is n 5e-13 s late,
// beyond the recorder's own 1e-12 but within the merge tolerance, 1e-10 s here): each
// row is written at its event's stop and the next output time moves on, one row per
// event and no hang (before the recorder took the merge tolerance, the third row's
// output time stayed due forever).
TEST(Events, OutputTimesJustAfterEventsMergeIntoThem) {
  alula::test::ModelFixture f({"rigid_body", "test_event_counter"},
                              config(false, "0.0100000000005"));
  const auto dir = scratch_dir("events_merge");
  const alula::kernel::AnalysisResult r = alula::kernel::run_dynamic(f.built, dir);
  ASSERT_TRUE(r.ok) << r.reason;
  const auto rows = read_rows(dir / "probes.csv");
  ASSERT_EQ(rows.size(), 11u);
  for (std::size_t i = 0; i < rows.size(); ++i)
    EXPECT_DOUBLE_EQ(rows[i][0], static_cast<double>(i) * 0.01) << "row " << i;
}
