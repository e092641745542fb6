// The `alula` command line as a user meets it: every bad input ends with a non-zero
// exit and one clear error line saying where and what was expected; never a crash.
#include <gtest/gtest.h>

#include <sched.h>
#include <sys/wait.h>
#include "run_alula.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Result {
  int exit_code = -1;
  bool signalled = false;
  std::string out, err;
  int error_lines() const {
    int n = 0;
    for (std::size_t p = err.find("[error]"); p != std::string::npos;
         p = err.find("[error]", p + 1))
      ++n;
    return n;
  }
};

fs::path scratch() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("alula_cli_" + std::to_string(getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// Runs `alula args` with the test plugins on the search path.
Result run_cli(const std::string& args) {
  const auto run = alula::test::run_alula(
      args, std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR);
  Result r;
  r.exit_code = run.exit_code;
  r.signalled = run.signalled;
  r.out = run.out;
  r.err = run.err;
  return r;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}

// A valid config with two nodes and the example spring; `extra` goes into the spring.
std::string spring_config(const std::string& spring_extra = "",
                          const std::string& top_extra = "") {
  return std::string(R"({
  "alula": 1,)") +
         top_extra + R"(
  "nodes": [{"label": "a", "position": [0, 0, 0]},
            {"label": "b", "position": [1, 0, 0]}],
  "contributions": [{"type": "example_spring", "label": "s", "node1": "a", "node2": "b",
                     "stiffness": 100)" +
         spring_extra + R"(}],
  "analysis": {"type": "check"}
})";
}

// Expect failure with exactly one error line containing every fragment.
void expect_error(const Result& r, std::initializer_list<std::string> fragments) {
  EXPECT_FALSE(r.signalled) << "crashed: " << r.err;
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.error_lines(), 1) << r.err;
  for (const auto& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "missing '" << f << "' in: " << r.err;
}

}  // namespace

TEST(Cli, ValidConfigValidatesAndRuns) {
  const fs::path cfg = write("ok.json", spring_config());
  const Result v = run_cli("validate " + cfg.string());
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("valid (2 nodes, 1 instances, analysis check)"),
            std::string::npos);
  const fs::path out = scratch() / "ok_out";
  const Result r = run_cli("run " + cfg.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream s(out / "summary.json");
  const auto j = nlohmann::json::parse(s);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["config_hash"].get<std::string>().size(), 16u);
  // The spring is unstretched at the reference: zero residual.
  EXPECT_EQ(j["check"]["instances"][0]["residual_norm"], 0.0);
}

TEST(Cli, MalformedJsonGivesLineAndColumn) {
  const fs::path cfg =
      write("malformed.json", "{\n  \"alula\": 1,\n  \"nodes\": [,]\n}\n");
  expect_error(run_cli("validate " + cfg.string()), {"malformed.json:3:"});
}

TEST(Cli, MissingConfigFile) {
  expect_error(run_cli("validate " + (scratch() / "nope.json").string()), {"nope.json"});
}

TEST(Cli, UnknownTypeSuggestsClosestNames) {
  std::string c = spring_config();
  c.replace(c.find("example_spring"), 14, "example_sprng");
  expect_error(
      run_cli("validate " + write("unknown_type.json", c).string()),
      {"/contributions/0/type", "unknown type 'example_sprng'", "example_spring"});
}

TEST(Cli, UnknownParameter) {
  expect_error(
      run_cli("validate " +
              write("unknown_param.json", spring_config(R"(, "stifness": 3)")).string()),
      {"/contributions/0/stifness", "stiffness"});
}

TEST(Cli, MissingParameter) {
  std::string c = spring_config();
  c.replace(c.find(R"(, "node2": "b")"), 14, "");
  expect_error(run_cli("validate " + write("missing_param.json", c).string()),
               {"/contributions/0", "node2"});
}

TEST(Cli, MistypedParameter) {
  expect_error(
      run_cli("validate " +
              write("mistyped.json", spring_config(R"(, "damping": "lots")")).string()),
      {"/contributions/0/damping"});
  expect_error(
      run_cli("validate " +
              write("mistyped2.json", spring_config(R"(, "damping": [1])")).string()),
      {"/contributions/0/damping", "number"});
}

TEST(Cli, OutOfRangeParameter) {
  expect_error(run_cli("validate " +
                       write("range.json", spring_config(R"(, "damping": -1)")).string()),
               {"/contributions/0/damping", "-1"});
}

TEST(Cli, UnknownNode) {
  std::string c = spring_config();
  c.replace(c.find(R"("node2": "b")"), 12, R"("node2": "bb")");
  expect_error(run_cli("validate " + write("unknown_node.json", c).string()),
               {"/contributions/0/node2", "'bb'"});
}

TEST(Cli, DuplicateLabels) {
  std::string c = spring_config();
  c.replace(c.find(R"("label": "b")"), 12, R"("label": "a")");
  expect_error(run_cli("validate " + write("dup_node.json", c).string()),
               {"/nodes/1/label", "duplicate node label 'a'", "/nodes/0"});
  std::string d = spring_config();
  const std::string spring =
      R"({"type": "example_spring", "label": "s", "node1": "a", "node2": "b", "stiffness": 1})";
  d.replace(d.find("\"contributions\": ["), 18, "\"contributions\": [" + spring + ",");
  expect_error(run_cli("validate " + write("dup_inst.json", d).string()),
               {"/contributions/1/label", "duplicate label 's'", "/contributions/0"});
}

TEST(Cli, PluginFileMissingOrNotAPlugin) {
  expect_error(run_cli("validate " +
                       write("missing_plugin.json",
                             spring_config("", R"( "plugins": ["./nowhere/libx.so"],)"))
                           .string()),
               {"/plugins/0", "does not exist"});
  const std::string notp =
      std::string(ALULA_TEST_PLUGIN_DIR) + "/libalula_test_not_a_plugin.so";
  expect_error(
      run_cli("validate " + write("not_plugin.json",
                                  spring_config("", " \"plugins\": [\"" + notp + "\"],"))
                                .string()),
      {"/plugins/0", "not an Alula plugin"});
  expect_error(
      run_cli("validate " + write("unknown_plugin.json",
                                  spring_config("", R"( "plugins": ["nonexistent"],)"))
                                .string()),
      {"/plugins/0", "libalula_nonexistent.so", "not found"});
}

TEST(Cli, AbiMismatchNamesBothSides) {
  const std::string bad =
      std::string(ALULA_TEST_PLUGIN_DIR) + "/libalula_test_bad_major.so";
  expect_error(
      run_cli("validate " +
              write("abi.json", spring_config("", " \"plugins\": [\"" + bad + "\"],"))
                  .string()),
      {"/plugins/0", "ABI major 2", "kernel has ABI major 1"});
}

TEST(Cli, PluginThatThrowsInItsConstructor) {
  std::string c = spring_config();
  c.replace(c.find("\"contributions\": ["), 18,
            R"("contributions": [{"type": "thrower", "label": "t", "node": "a"},)");
  expect_error(run_cli("validate " + write("thrower.json", c).string()),
               {"/contributions/0", "thrower", "deliberate failure in the constructor"});
}

TEST(Cli, OutputDirectoryThatCannotBeWritten) {
  const fs::path cfg = write("ok2.json", spring_config());
  const fs::path file = write("a_file", "x");
  expect_error(run_cli("run " + cfg.string() + " -o " + (file / "out").string()),
               {"output directory", "cannot be created"});
}

TEST(Cli, SetOverridesAnyValue) {
  const fs::path cfg = write("set.json", spring_config());
  const Result ok =
      run_cli("validate " + cfg.string() + " --set /contributions/0/damping=2.5");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  expect_error(run_cli("validate " + cfg.string() + " --set /contributions/0/damping=-3"),
               {"/contributions/0/damping"});
}

TEST(Cli, UnknownSectionAndVersion) {
  expect_error(
      run_cli("validate " +
              write("section.json", spring_config("", R"( "node": [],)")).string()),
      {"/node", "unknown section", "nodes"});
  std::string c = spring_config();
  c.replace(c.find("\"alula\": 1"), 10, "\"alula\": 7");
  expect_error(run_cli("validate " + write("version.json", c).string()),
               {"/alula", "\"alula\": 1"});
}

TEST(Cli, PluginsDescribeSchema) {
  const Result p = run_cli("plugins");
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("example_spring"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("rec_mapper  [interface mapper]"), std::string::npos) << p.out;
  const Result d = run_cli("describe example_spring");
  EXPECT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(d.out.find("stiffness (real, N/m) required in [0, inf]"), std::string::npos)
      << d.out;
  expect_error(run_cli("describe example_sprin"), {"example_spring"});
  const Result s = run_cli("schema");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto j = nlohmann::json::parse(s.out);
  EXPECT_EQ(j["properties"]["alula"]["const"], 1);
  bool found = false;
  for (const auto& t : j["properties"]["contributions"]["items"]["oneOf"])
    found = found || t["properties"]["type"]["const"] == "example_spring";
  EXPECT_TRUE(found);
}

TEST(Cli, ConformanceLoadsChecksManifestsAndExamples) {
  const Result ok = run_cli("conformance example_spring");
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("PASS  example_spring  create"), std::string::npos) << ok.out;
  const Result bad = run_cli(std::string("conformance ") + ALULA_TEST_PLUGIN_DIR +
                             "/libalula_test_bad_sizes.so");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.out.find("FAIL"), std::string::npos);
  EXPECT_NE(bad.out.find("struct sizes differ"), std::string::npos) << bad.out;
  const Result thrower = run_cli("conformance thrower");
  EXPECT_NE(thrower.exit_code, 0);
  EXPECT_NE(thrower.out.find("deliberate failure"), std::string::npos) << thrower.out;
}

TEST(Cli, BadMeshNamesThePointer) {
  const std::string c = R"({"alula": 1,
  "meshes": {"plate": {"type": "rectangle", "origin": [0, 0, 0], "size": [1, 1],
                       "divisions": [0, 2]}},
  "analysis": {"type": "check"}})";
  expect_error(run_cli("validate " + write("bad_mesh.json", c).string()),
               {"bad_mesh.json:/meshes/plate/divisions/0: expected an integer >= 1"});
}

namespace {

// summary.json's thread count and its source for `alula run cfg` in the environment
// `env` (an `env` command line prefix).
std::pair<int, std::string> threads_of_run(const fs::path& cfg, const std::string& name,
                                           const std::string& env,
                                           const std::string& args = "") {
  const fs::path out = scratch() / name;
  const auto r =
      alula::test::run_alula("run " + cfg.string() + " -o " + out.string() + " " + args,
                             env + " ALULA_PLUGIN_PATH=" + ALULA_TEST_PLUGIN_DIR);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = alula::test::read_summary(out);
  return {j["threads"].get<int>(), j["threads_source"].get<std::string>()};
}

int cores_available() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
  return CPU_COUNT(&set);
}

}  // namespace

// A small model never gets a team by default: on a shared machine a team made a
// pendulum 30 times slower than one thread (issue 18). OMP_NUM_THREADS, which CI sets,
// is removed from the environment here so that the default itself is what runs.
TEST(Cli, TheDefaultThreadCountIsOneForASmallModel) {
  const fs::path cfg = write("threads_small.json", spring_config());
  const auto [n, source] = threads_of_run(cfg, "threads_small", "env -u OMP_NUM_THREADS");
  EXPECT_EQ(n, 1);
  EXPECT_EQ(source, "automatic");
}

// Above the size where a team can pay (about ten shells), the default is every core,
// the Assembler then choosing serial or parallel passes by their measured time; the
// user's --threads and the environment's OMP_NUM_THREADS are taken as given.
TEST(Cli, TheThreadCountOfALargeModelAndOfTheUsersChoice) {
  const fs::path cfg = write("threads_large.json", R"({"alula": 1,
    "meshes": {"plate": {"type": "rectangle", "origin": [0, 0, 0], "size": [1, 1],
                         "divisions": [8, 8]}},
    "contributions": [{"type": "shell4", "elements": "plate", "thickness": 0.01,
                       "young_modulus": 7e10, "poisson_ratio": 0.3, "density": 2700}],
    "analysis": {"type": "check"}})");
  const auto dflt = threads_of_run(cfg, "threads_large", "env -u OMP_NUM_THREADS");
  EXPECT_EQ(dflt.first, cores_available());
  EXPECT_EQ(dflt.second, "automatic");
  const auto user =
      threads_of_run(cfg, "threads_user", "env -u OMP_NUM_THREADS", "--threads 3");
  EXPECT_EQ(user.first, 3);
  EXPECT_EQ(user.second, "--threads");
  const auto envn = threads_of_run(cfg, "threads_env", "env OMP_NUM_THREADS=1");
  EXPECT_EQ(envn.first, 1);
  EXPECT_EQ(envn.second, "OMP_NUM_THREADS");
}
