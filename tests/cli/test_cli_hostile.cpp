// The `alula` command line against hostile and careless input (issue 19, defect groups
// 3, 5, 6 and item 6): every case ends with a clear message and the documented exit
// status, never a bare crash, a hang or a silent garbage result. A plugin that crashes
// the process is named on the way down.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "run_alula.hpp"

namespace fs = std::filesystem;
using alula::test::config_path;
using alula::test::RunResult;

namespace {

fs::path scratch() {
  static const fs::path d = [] {
    fs::path p =
        fs::temp_directory_path() / ("alula_hostile_" + std::to_string(getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// `alula args` with the test plugins on the search path; `prefix` goes before the
// binary (a `timeout`, or shell commands ending in ';').
RunResult run_cli(const std::string& args, const std::string& prefix = "") {
  return alula::test::run_alula(
      args, prefix + " ALULA_PLUGIN_PATH=" + std::string(ALULA_TEST_PLUGIN_DIR));
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// The text in single quotes for sh (a quote inside closes, escapes, reopens).
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// A failure reported as one error line holding every fragment, with exit status 1.
void expect_one_error(const RunResult& r, std::initializer_list<std::string> fragments) {
  EXPECT_FALSE(r.signalled) << r.err;
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(count_of(r.err, "[error]"), 1) << r.err;
  for (const auto& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
}

// A usage error: status 2, CLI11's message and its hint on stderr.
void expect_usage_error(const RunResult& r, const std::string& message) {
  EXPECT_FALSE(r.signalled) << r.err;
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Run with --help for more information."), std::string::npos)
      << r.err;
}

std::string tour() {
  return config_path("examples/tour.json");
}

// AddressSanitizer reserves terabytes of address space: a build with it (the tests and
// `alula` share the flags) cannot run under `ulimit -v`.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

#define SKIP_UNDER_ADDRESS_SANITIZER() \
  if (kAddressSanitizer) GTEST_SKIP() << "ulimit -v cannot hold an ASan build"

}  // namespace

// ------------------------------------------------------------ --set values

// 60000 levels overflowed the stack (SIGSEGV in the summary's json dump).
TEST(HostileCli, SetValueNestedTooDeepIsAnError) {
  const std::string deep = std::string(60000, '[') + std::string(60000, ']');
  const auto out = scratch() / "deep_out";
  const RunResult r = run_cli("run " + tour() + " -o " + out.string() + " --set " +
                              shell_quote("/title=" + deep));
  expect_one_error(r, {"tour.json:/title: override '/title=[[[",
                       "objects and arrays are nested deeper than 256 levels, the limit "
                       "of config files (the pointer's path counts for 1 level)"});
  // The message quotes 80 bytes of the override, not 120000.
  EXPECT_LT(r.err.size(), 1000u);
}

// A broken JSON value was reported as "expected an object, got a string".
TEST(HostileCli, BrokenJsonSetValueGivesTheParseError) {
  const RunResult r = run_cli("validate " + tour() + " --set " +
                              shell_quote(R"(/analysis={"type": check)"));
  expect_one_error(r,
                   {"tour.json:/analysis: override '/analysis={\"type\": check': the "
                    "value is not valid JSON (at byte 10 of the value): syntax error"});
  EXPECT_EQ(r.err.find("got a string"), std::string::npos) << r.err;
  // Plain text stays a string.
  const RunResult ok = run_cli("validate " + tour() + " --set /analysis/type=check");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// ------------------------------------------------------------ exit status

// --threads 100000 crashed inside libgomp; --threads 0 printed a 300-digit range.
TEST(HostileCli, ThreadsOutOfRangeIsAUsageError) {
  for (const std::string n : {"0", "100000", "-1", "1025", "two", "1.5"}) {
    const auto out = scratch() / "threads_out";
    const RunResult r =
        run_cli("run " + tour() + " -o " + out.string() + " --threads " + n);
    expect_usage_error(r,
                       "--threads: expected a whole number of threads from 1 to 1024, "
                       "got '" +
                           n + "'");
    EXPECT_LT(r.err.size(), 200u) << r.err;
  }
  // The bounds themselves are accepted.
  for (const std::string n : {"1", "1024"}) {
    const auto out = scratch() / ("threads_ok_" + n);
    const RunResult r =
        run_cli("run " + tour() + " -o " + out.string() + " --threads " + n);
    EXPECT_EQ(r.exit_code, 0) << n << ": " << r.err;
  }
}

// OMP_NUM_THREADS=100000 crashed inside libgomp like --threads 100000: the same bound.
TEST(HostileCli, OmpNumThreadsBeyondTheBoundIsAnError) {
  const auto out = scratch() / "omp_out";
  const RunResult r =
      run_cli("run " + tour() + " -o " + out.string(), "OMP_NUM_THREADS=100000");
  expect_one_error(r, {"OMP_NUM_THREADS=100000 asks for 100000 threads; at most 1024"});
  EXPECT_EQ(alula::test::read_summary(out)["status"], "failed");
}

// Usage errors exited with CLI11's codes 105-114; the documented status is 2.
TEST(HostileCli, UsageErrorsExitTwo) {
  expect_usage_error(run_cli(""), "A subcommand is required");
  expect_usage_error(run_cli("bogus"), "A subcommand is required");
  expect_usage_error(run_cli("run"), "config is required");
  expect_usage_error(run_cli("validate " + tour() + " --nope"),
                     "The following argument was not expected: --nope");
  expect_usage_error(run_cli("describe"), "describe: give a type name or --all");
  expect_usage_error(run_cli("run " + tour() + " --set"),
                     "--set: 1 required TEXT missing");
  // Help and version are not errors.
  for (const std::string args : {"--help", "run --help", "--version"}) {
    const RunResult r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_FALSE(r.out.empty()) << args;
  }
}

// ------------------------------------------------------------ UTF-8

// nlohmann's type_error.316 with no location, or its raw bytes quoted.
TEST(HostileCli, NonUtf8InputIsRefusedWithTheFirstBadByte) {
  const fs::path bad = write("latin1.json", "{\"alula\": 1,\n \"title\": \"caf\xe9\"}");
  expect_one_error(run_cli("validate " + bad.string()),
                   {"latin1.json:2:15: invalid UTF-8: byte 0xE9 at byte offset 27 (a "
                    "config must be UTF-8 text)"});
  const auto out = scratch() / "utf8_out";
  const RunResult r = run_cli("run " + tour() + " -o " + out.string() + " --set " +
                              shell_quote("/title=caf\xe9"));
  expect_one_error(r, {"override '/title=caf?': invalid UTF-8: byte 0xE9 at byte offset "
                       "10 of the override"});
  EXPECT_FALSE(fs::exists(out / "summary.json"));  // refused before the run
}

// A non-UTF-8 config file name failed after the run (the summary's dump threw),
// leaving an empty summary.json.tmp.
TEST(HostileCli, NonUtf8ConfigFileNameStillWritesTheSummary) {
  std::ifstream in(tour());
  const std::string text(std::istreambuf_iterator<char>(in), {});
  const fs::path config = write("tour_\xff.json", text);
  const auto out = scratch() / "name_out";
  const RunResult r =
      run_cli("run " + shell_quote(config.string()) + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "summary.json")) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json.tmp"));
  const nlohmann::json s = alula::test::read_summary(out);
  EXPECT_EQ(s.at("status"), "ok");
  // The invalid byte is replaced by U+FFFD (EF BF BD) in the summary.
  const std::string name = s.at("config").get<std::string>();
  EXPECT_TRUE(name.ends_with("/tour_\xef\xbf\xbd.json")) << name;
}

// ------------------------------------------------------------ size and memory

// /dev/zero was read forever. The timeout and a 2 GB address-space limit turn a
// regression into a quick failure instead of a machine out of memory (the capped read
// needs 64 MiB).
TEST(HostileCli, ConfigReadStopsAtTheSizeCap) {
  SKIP_UNDER_ADDRESS_SANITIZER();
  const RunResult r =
      alula::test::run_alula("validate /dev/zero", "ulimit -v 2000000; timeout 20");
  expect_one_error(r, {"/dev/zero:/: cannot read the file: it is larger than 64 MiB, the "
                       "limit for a config file"});
}

namespace {

// A rectangle mesh of n x n quads with shell4 on every quad.
std::string shell_mesh_config(int n) {
  const std::string d = std::to_string(n);
  return R"({
  "alula": 1,
  "meshes": {"plate": {"type": "rectangle", "origin": [0, 0, 0], "size": [1, 1],
                       "divisions": [)" +
         d + ", " + d + R"(]}},
  "constraints": [{"type": "clamp", "label": "root", "for_each_node": "plate.x0"}],
  "contributions": [{"type": "shell4", "label": "shell", "elements": "plate",
                     "thickness": 0.01, "young_modulus": 1e9, "poisson_ratio": 0.3}],
  "analysis": {"type": "static"}
})";
}

double physical_memory_bytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
         static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

}  // namespace

// A 1000 x 1000 mesh needed more than 6 GB to validate and ended in a bare
// std::bad_alloc. The estimate refuses a mesh beyond the physical memory before any of
// it is allocated: 3000 x 3000 (9e6 quads, under the 1e7-node cap) would need ~100 GiB.
TEST(HostileCli, MeshBeyondThePhysicalMemoryIsRefusedBeforeAllocating) {
  SKIP_UNDER_ADDRESS_SANITIZER();
  // 9006001 nodes x 450 B + 9e6 elements x 11700 B (the measured costs, mesh.cpp).
  const double estimate = 9006001.0 * 450.0 + 9e6 * 11700.0;
  if (physical_memory_bytes() >= estimate) GTEST_SKIP() << "a machine with > 100 GiB";
  const fs::path config = write("huge_mesh.json", shell_mesh_config(3000));
  const auto t0 = std::chrono::steady_clock::now();
  // 4 GB of address space: a regression fails with bad_alloc instead of taking the
  // machine's memory (the refusal needs ~ 150 MB).
  const RunResult r = run_cli("validate " + config.string(), "ulimit -v 4000000;");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_one_error(
      r, {"huge_mesh.json:/meshes/plate: a mesh of 9006001 nodes and 9000000 "
          "elements needs an estimated " +
              gib(estimate) + " to build and validate",
          "more than the " + gib(physical_memory_bytes()) + " of physical memory"});
  // Refused from the counts: generating 9e6 nodes alone takes ~ 10 s. 2 s leaves room
  // for a loaded machine (the refusal itself takes ~ 50 ms, plugin loading included).
  EXPECT_LT(seconds, 2.0);
}

// Out of memory for real (an address-space limit of 250 MB; the 200 x 200 shell mesh
// needs ~ 480 MB to validate, measured, and the process starts in ~ 100 MB): the
// message says what was being built instead of "std::bad_alloc".
TEST(HostileCli, OutOfMemorySaysWhatWasBeingBuilt) {
  SKIP_UNDER_ADDRESS_SANITIZER();
  const fs::path config = write("oom_mesh.json", shell_mesh_config(200));
  const RunResult r = run_cli("validate " + config.string(), "ulimit -v 250000;");
  expect_one_error(r, {"out of memory while creating the instances of /contributions/0"});
  EXPECT_EQ(r.err.find("std::bad_alloc"), std::string::npos) << r.err;
}

// ------------------------------------------------------------ messages

// Times printed with six decimals: "failed at t = 0.000000" for t ~ 1e-21.
TEST(HostileCli, FailureTimeHasSignificantDigits) {
  const auto out = scratch() / "tiny_t_out";
  const RunResult r = run_cli(
      "run " + config_path("mechanisms/spring_mass_damper.json") + " -o " + out.string() +
      " --set /analysis/t_end=1e-20 --set /output/interval=1e-21 --set " +
      shell_quote(R"(/contributions/2={"type": "nan_after", "label": "bad", )"
                  R"("node": "mass", "t_nan": 3e-21})"));
  expect_one_error(r, {"dynamic analysis failed at t = "});
  const std::smatch m = [&] {
    std::smatch found;
    std::regex_search(r.err, found, std::regex("failed at t = ([-+.0-9e]+): "));
    return found;
  }();
  ASSERT_EQ(m.size(), 2u) << r.err;
  // The last accepted output time before the residual turned NaN at 3e-21, in six
  // significant digits at most (not 0.000000).
  const double t = std::stod(m[1].str());
  EXPECT_GT(t, 0.0) << r.err;
  EXPECT_LT(t, 3e-21) << r.err;
  EXPECT_LE(m[1].str().size(), 12u) << r.err;
}

// Redundant static supports said "no equilibrium at lambda = 0"; dynamics said
// "redundant constraints".
TEST(HostileCli, RedundantStaticSupportsAreNamed) {
  const auto out = scratch() / "redundant_out";
  const RunResult r = run_cli(
      "run " + config_path("mechanisms/spring_chain_static.json") + " -o " +
      out.string() + " --set " +
      shell_quote(
          R"(/constraints/4={"type": "clamp", "label": "again", "node": "ground"})"));
  expect_one_error(r, {"static analysis failed at lambda = 0: no equilibrium: singular "
                       "Jacobian (zero pivot at multiplier",
                       "redundant constraints"});
}

// An overflowed initial state said "tstop = 3 is behind current t = 0".
TEST(HostileCli, OverflowedInitialStateNamesTheUnknown) {
  const auto out = scratch() / "overflow_out";
  const std::string config = config_path("mechanisms/spring_mass_damper.json");
  // k A / m = 1e308 * 0.05 / 2: an acceleration of 2.5e306.
  const RunResult r =
      run_cli("run " + config + " -o " + out.string() + " --set /constants/k=1e308");
  expect_one_error(r, {"initial conditions: the initial state overflows: acceleration x "
                       "of node 'mass' is -2.5e+306 (not finite or beyond 1e+100"});
  EXPECT_EQ(r.err.find("tstop"), std::string::npos) << r.err;
  const RunResult v = run_cli("run " + config + " -o " + out.string() +
                              " --set '/nodes/1/velocity=[1e200, 0, 0]'");
  expect_one_error(v, {"velocity x of node 'mass' is 1e+200"});
}

// ------------------------------------------------------------ crashing plugins

namespace {

struct Hostile {
  std::string dir;       // the plugin's own directory
  std::string file;      // its canonical path
  int signal;            // what it dies of
  std::string activity;  // what the crash line says was running
};

Hostile data_entry() {
  const std::string dir = std::string(ALULA_HOSTILE_PLUGIN_DIR) + "/data_entry";
  const std::string file =
      fs::canonical(dir + "/libalula_test_hostile_data_entry.so").string();
  return {dir, file, SIGSEGV,
          "(signal 11, Segmentation fault) while reading the manifest of plugin " + file};
}

Hostile abort_on_load() {
  const std::string dir = std::string(ALULA_HOSTILE_PLUGIN_DIR) + "/abort_on_load";
  const std::string file =
      fs::canonical(dir + "/libalula_test_hostile_abort_on_load.so").string();
  return {dir, file, SIGABRT, "(signal 6, Aborted) while loading plugin " + file};
}

// Died of the plugin's signal (directly, or as the shell reports it: 128 + signal),
// with the one crash line naming the file.
void expect_crash_named(const RunResult& r, const Hostile& h) {
  EXPECT_TRUE(r.signalled || r.exit_code == 128 + h.signal)
      << "exit " << r.exit_code << ": " << r.err;
  EXPECT_EQ(count_of(r.err, "alula: crashed "), 1) << r.err;
  EXPECT_NE(r.err.find("alula: crashed " + h.activity + "\n"), std::string::npos)
      << r.err;
}

}  // namespace

TEST(HostileCli, CrashingPluginsAreNamedByRunValidateAndPlugins) {
  for (const Hostile& h : {data_entry(), abort_on_load()}) {
    SCOPED_TRACE(h.file);
    const fs::path config =
        write("hostile.json", R"({"alula": 1, "plugins": [")" + h.file +
                                  R"("], "analysis": {"type": "check"}})");
    const auto out = scratch() / "hostile_out";
    expect_crash_named(run_cli("run " + config.string() + " -o " + out.string()), h);
    expect_crash_named(run_cli("validate " + config.string()), h);
    // `plugins` loads the search path: the hostile directory first.
    expect_crash_named(alula::test::run_alula("plugins", "ALULA_PLUGIN_PATH=" + h.dir),
                       h);
  }
}

// A crash in a plugin's create hook names the instance, its type and the plugin.
TEST(HostileCli, CrashInCreateNamesTheInstance) {
  const std::string dir = std::string(ALULA_HOSTILE_PLUGIN_DIR) + "/crash_in_create";
  const std::string file =
      fs::canonical(dir + "/libalula_test_hostile_crash_in_create.so").string();
  const Hostile h{dir, file, SIGSEGV,
                  "(signal 11, Segmentation fault) in create of instance 'w' (type "
                  "crash_in_create, plugin " +
                      file + ")"};
  const fs::path config =
      write("crash_in_create.json", R"({"alula": 1, "plugins": [")" + file + R"("],
  "nodes": [{"label": "a", "position": [0, 0, 0]}],
  "contributions": [{"type": "crash_in_create", "label": "w", "node": "a"}],
  "analysis": {"type": "check"}})");
  const auto out = scratch() / "create_out";
  expect_crash_named(run_cli("run " + config.string() + " -o " + out.string()), h);
  expect_crash_named(run_cli("validate " + config.string()), h);
}
