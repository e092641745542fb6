// The conformance harness as third parties run it: `alula conformance` on the example
// plugin (every check passes) and on test plugins that each break one rule (the report
// names the check, the block and the DOF, or says the child crashed).
#include <gtest/gtest.h>
#include <algorithm>

#include <sys/wait.h>
#include "run_alula.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
  int exit_code = -1;
  bool signalled = false;
  std::string out, err;
  // The report line of one check ("" if none).
  std::string line(const std::string& type, const std::string& check) const {
    const std::string key = "  " + type + "  " + check + "  ";
    const std::size_t p = out.find(key);
    if (p == std::string::npos || p < 4) return "";
    const std::size_t begin = out.rfind('\n', p);
    const std::size_t b = begin == std::string::npos ? 0 : begin + 1;
    return out.substr(b, out.find('\n', p) - b);
  }
};

// Runs `alula args` with the test plugins on the search path (env: extra variables).
Result run_cli(const std::string& args, const std::string& env = "") {
  const auto run = alula::test::run_alula(
      args, std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR + " " + env);
  Result r;
  r.exit_code = run.exit_code;
  r.signalled = run.signalled;
  r.out = run.out;
  r.err = run.err;
  return r;
}

std::string test_plugin(const std::string& name) {
  return std::string(ALULA_TEST_PLUGIN_DIR) + "/libalula_test_" + name + ".so";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const std::vector<std::string> kEquationChecks = {
    "declarations", "create",       "invalid_parameters", "jacobian",
    "taylor",       "linearity",    "rigid_invariance",   "objectivity",
    "balance",      "side_effects", "save_load"};

}  // namespace

TEST(Conformance, ExamplePassesEveryCheck) {
  const Result r = run_cli("conformance example_spring");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "PASS  example  manifest  ABI 1.2")) << r.out;
  for (const auto& c : kEquationChecks) {
    const std::string l = r.line("example_spring", c);
    EXPECT_EQ(l.rfind("PASS", 0), 0u) << c << ": " << l << "\n" << r.out;
  }
  // Each line states its measure and its limit.
  EXPECT_TRUE(has(r.line("example_spring", "jacobian"), "(limit 1.0e-06)")) << r.out;
  EXPECT_TRUE(has(r.line("example_spring", "taylor"), "(limit > 3)")) << r.out;
  EXPECT_TRUE(has(r.line("example_spring", "linearity"), "(limit 1.0e-12)")) << r.out;
  EXPECT_TRUE(has(r.out, "\n12 passed, 0 failed, 0 skipped\n")) << r.out;
}

TEST(Conformance, WrongJacobianNamesBlockAndDof) {
  const Result r = run_cli("conformance " + test_plugin("wrong_jacobian"));
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_FALSE(r.signalled);
  const std::string j = r.line("wrong_jacobian_spring", "jacobian");
  EXPECT_EQ(j.rfind("FAIL", 0), 0u) << r.out;
  EXPECT_TRUE(has(j, "> limit 1.0e-06")) << j;
  EXPECT_TRUE(has(j, "in 1 of 32 blocks")) << j;
  EXPECT_TRUE(has(j, "worst block: rows node 1 force, cols node 0 position")) << j;
  EXPECT_TRUE(has(j, "DOF: row 7 (node 1 force y), col 0 (node 0 position x)")) << j;
  const std::string t = r.line("wrong_jacobian_spring", "taylor");
  EXPECT_EQ(t.rfind("FAIL", 0), 0u) << r.out;
  EXPECT_TRUE(has(t, "first-order remainder")) << t;
  EXPECT_TRUE(has(t, "failing directions: every column kind, node 0 position;")) << t;
  // The rest of the spring is right.
  for (const auto& c :
       {"linearity", "rigid_invariance", "objectivity", "balance", "side_effects"})
    EXPECT_EQ(r.line("wrong_jacobian_spring", c).rfind("PASS", 0), 0u) << c << r.out;
  EXPECT_TRUE(has(r.out, "\n9 passed, 2 failed, 1 skipped\n")) << r.out;
}

TEST(Conformance, NonObjectiveForceIsCaught) {
  const Result r = run_cli("conformance " + test_plugin("non_objective"));
  EXPECT_NE(r.exit_code, 0) << r.out;
  const std::string o = r.line("non_objective_spring", "objectivity");
  EXPECT_EQ(o.rfind("FAIL", 0), 0u) << r.out;
  EXPECT_TRUE(has(o, "> limit 1.0e-10")) << o;
  EXPECT_TRUE(has(o, "(node 0 force")) << o;
  EXPECT_TRUE(has(o, "(Q times the unrotated value)")) << o;
  // Exact Jacobian, zero force when moved rigidly, balance not declared.
  EXPECT_EQ(r.line("non_objective_spring", "jacobian").rfind("PASS", 0), 0u) << r.out;
  EXPECT_EQ(r.line("non_objective_spring", "rigid_invariance").rfind("PASS", 0), 0u)
      << r.out;
  EXPECT_EQ(r.line("non_objective_spring", "balance"),
            "SKIP  non_objective_spring  balance  does not declare BALANCED");
}

TEST(Conformance, CrashingResidualIsReportedPerCheck) {
  const Result r = run_cli("conformance " + test_plugin("segfault"));
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_FALSE(r.signalled) << "the harness itself must survive";
  for (const auto& c : {"jacobian", "taylor", "side_effects"})
    EXPECT_EQ(r.line("segfault_spring", c),
              std::string("FAIL  segfault_spring  ") + c +
                  "  crashed (signal 11, Segmentation fault)")
        << r.out;
  // Checks that never evaluate the residual still run and pass.
  for (const auto& c : {"declarations", "create", "invalid_parameters", "linearity"})
    EXPECT_EQ(r.line("segfault_spring", c).rfind("PASS", 0), 0u) << c << r.out;
  EXPECT_TRUE(has(r.out, " failed, ")) << r.out;
}

TEST(Conformance, CreateFailureSkipsTheRest) {
  const Result r = run_cli("conformance thrower");
  EXPECT_NE(r.exit_code, 0);
  const std::string c = r.line("thrower", "create");
  EXPECT_EQ(c.rfind("FAIL", 0), 0u) << r.out;
  EXPECT_TRUE(has(c, "deliberate failure in the constructor")) << c;
  EXPECT_EQ(r.line("thrower", "jacobian"),
            "SKIP  thrower  jacobian  not run: create failed");
}

TEST(Conformance, BadManifestAndUnknownTargets) {
  const Result bad = run_cli("conformance " + test_plugin("bad_sizes"));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(has(bad.out, "manifest  plugin ")) << bad.out;
  EXPECT_TRUE(has(bad.out, "struct sizes differ")) << bad.out;
  EXPECT_TRUE(has(bad.out, "\n0 passed, 1 failed, 0 skipped\n")) << bad.out;
  const Result missing = run_cli("conformance /no/such/libalula_x.so");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_TRUE(has(missing.out, "FAIL  /no/such/libalula_x.so  manifest  plugin file"))
      << missing.out;
  const Result typo = run_cli("conformance exampel_spring");
  EXPECT_NE(typo.exit_code, 0);
  EXPECT_TRUE(has(typo.out,
                  "FAIL  exampel_spring  lookup  unknown type; did you mean "
                  "'example_spring'?"))
      << typo.out;
}

TEST(Conformance, HangingChildTimesOut) {
  const Result r =
      run_cli("conformance example_spring", "ALULA_CONFORMANCE_TIMEOUT=0.001");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(has(r.out, "timed out (no result within 0.001 s; killed)")) << r.out;
  const Result bad = run_cli("conformance example_spring", "ALULA_CONFORMANCE_TIMEOUT=x");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(has(bad.err, "ALULA_CONFORMANCE_TIMEOUT")) << bad.err;
}

TEST(Conformance, OtherSeedsPassToo) {
  for (const char* seed : {"2", "12345"}) {
    const Result r = run_cli("conformance example_spring",
                             std::string("ALULA_CONFORMANCE_SEED=") + seed);
    EXPECT_EQ(r.exit_code, 0) << seed << r.out;
  }
}

TEST(Conformance, DefaultRunsEveryPluginOnTheSearchPath) {
  const Result r = run_cli("conformance");
  EXPECT_NE(r.exit_code, 0);  // the test plugins fail on purpose
  for (const auto& p :
       {"test_wrong_jacobian", "test_non_objective", "test_segfault", "example"})
    EXPECT_TRUE(has(r.out, std::string("PASS  ") + p + "  manifest")) << p << r.out;
  EXPECT_TRUE(has(r.out, "libalula_test_bad_major.so  manifest")) << r.out;
}

TEST(Conformance, ChildSubcommandIsHidden) {
  const Result r = run_cli("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(has(r.out, "conformance")) << r.out;
  EXPECT_FALSE(has(r.out, "conformance-child")) << r.out;
  // It still runs one check when asked directly (the report goes to stdout).
  const Result c = run_cli("conformance-child --plugin " + test_plugin("wrong_jacobian") +
                           " --type wrong_jacobian_spring --check balance");
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_EQ(c.out.rfind("PASS  wrong_jacobian_spring  balance  ", 0), 0u) << c.out;
}

// Aerodynamic models and mappers get kind checks of their own (docs/conformance.md): the
// good ones pass them, and aero_coupling runs its contribution checks on companions the
// fixture creates (linear_aero from the test plugins, a rigid_attachment mapper).
TEST(Conformance, AeroModelMapperAndCouplingPass) {
  const Result r = run_cli("conformance linear_aero rigid_attachment aero_coupling");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* c : {"aero_side_effects", "aero_save_load", "aero_translation",
                        "aero_rotation", "aero_jacobian", "next_event", "aero_coupling"})
    EXPECT_EQ(r.line("linear_aero", c).rfind("PASS", 0), 0u) << c << "\n" << r.out;
  EXPECT_TRUE(has(r.line("linear_aero", "aero_jacobian"), "(limit 1.0e-06)")) << r.out;
  EXPECT_TRUE(has(r.line("linear_aero", "aero_coupling"), "Jacobian rel. error"))
      << r.out;
  for (const char* c :
       {"mapper_transpose", "mapper_weights", "mapper_partition_of_unity", "mapper_order",
        "mapper_polynomials", "mapper_rigid_motion", "mapper_moment",
        "mapper_frame_invariance", "mapper_convergence", "mapper_degenerate"})
    EXPECT_EQ(r.line("rigid_attachment", c).rfind("PASS", 0), 0u) << c << "\n" << r.out;
  // It takes groups of four (triads): the shell cloud's normal offsets are refused, by
  // its build, with its message in the line.
  EXPECT_TRUE(has(r.line("rigid_attachment", "mapper_polynomials"),
                  "shell cloud refused by build"))
      << r.out;
  for (const char* c : {"create", "invalid_parameters", "linearity", "side_effects"})
    EXPECT_EQ(r.line("aero_coupling", c).rfind("PASS", 0), 0u) << c << "\n" << r.out;
  // Declared approximate: not judged, but evaluated with the companions and finite.
  EXPECT_TRUE(has(r.line("aero_coupling", "jacobian"),
                  "SKIP  aero_coupling  jacobian  declares APPROXIMATE_JACOBIAN; entries "
                  "finite, max rel. error "))
      << r.out;
  // Equation checks are not run on an aero model, nor aero checks on a mapper.
  EXPECT_EQ(r.line("linear_aero", "taylor"), "");
  EXPECT_EQ(r.line("rigid_attachment", "aero_translation"), "");
}

// Each broken variant of linear_aero fails exactly the check that guards its flaw, and
// passes (or skips) the others.
TEST(Conformance, BrokenAeroModelsFailExactlyTheirCheck) {
  const struct {
    const char *type, *check, *says;
  } cases[] = {
      {"linear_aero_side_effect", "aero_side_effects",
       "saved state changed after calls of aero_loads, aero_loads_rates"},
      {"linear_aero_wrong_jacobian", "aero_jacobian",
       "at row 0 (load on point 0 x), col 9 (point 0 velocity x)"},
      {"linear_aero_not_invariant", "aero_translation",
       "> limit 1.0e-10 under the translation (0.3, -1.2, 0.7) m, fresh instance"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.type);
    const Result r = run_cli(std::string("conformance ") + c.type);
    EXPECT_NE(r.exit_code, 0) << r.out;
    const std::string l = r.line(c.type, c.check);
    EXPECT_EQ(l.rfind("FAIL", 0), 0u) << r.out;
    EXPECT_TRUE(has(l, c.says)) << l;
    EXPECT_TRUE(has(r.out, " passed, 1 failed, ")) << r.out;
  }
}

// Each broken mapper (tests/plugins/broken_mappers.cpp) fails exactly the checks that
// guard its flaw and passes the others.
TEST(Conformance, BrokenMappersFailExactlyTheirChecks) {
  const struct {
    const char* type;
    std::vector<std::string> failing;
    const char* says;  // in the first failing line
  } cases[] = {
      {"shepard_claims_linear",
       {"mapper_polynomials", "mapper_rigid_motion", "mapper_moment",
        "mapper_convergence"},
       "max error of the declared polynomials (scaled coordinates) on the shell"},
      {"max_norm_nearest",
       {"mapper_frame_invariance"},
       "max difference of H built on rigidly moved copies of both clouds"},
      {"segment_projection",
       {"mapper_degenerate"},
       "duplicated support points (the shell cloud with its first 6 repeated): H has a "
       "non-finite entry"},
  };
  const std::vector<std::string> all = {
      "mapper_transpose", "mapper_weights",          "mapper_partition_of_unity",
      "mapper_order",     "mapper_polynomials",      "mapper_rigid_motion",
      "mapper_moment",    "mapper_frame_invariance", "mapper_convergence",
      "mapper_degenerate"};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.type);
    const Result r = run_cli(std::string("conformance ") + c.type);
    EXPECT_NE(r.exit_code, 0) << r.out;
    for (const std::string& check : all) {
      const std::string l = r.line(c.type, check);
      const bool should_fail =
          std::find(c.failing.begin(), c.failing.end(), check) != c.failing.end();
      if (should_fail)
        EXPECT_EQ(l.rfind("FAIL", 0), 0u) << check << "\n" << r.out;
      else
        EXPECT_NE(l.rfind("FAIL", 0), 0u) << check << "\n" << r.out;
    }
    EXPECT_TRUE(has(r.line(c.type, c.failing.front()), c.says)) << r.out;
  }
}

// The variant of a type's parameters under `--params` is what the checks build: the
// quadratic MLS declares degree 2 and reproduces it.
TEST(Conformance, ParamsOverrideChecksAVariant) {
  const Result r = run_cli("conformance mls_rbf --params '{\"basis\": \"quadratic\"}'");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.line("mls_rbf", "mapper_order"), "declared degree 2")) << r.out;
  EXPECT_TRUE(has(r.line("mls_rbf", "mapper_polynomials"), "PASS")) << r.out;
  const Result bad = run_cli("conformance mls_rbf --params '[1]'");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(has(bad.out + bad.err, "--params '[1]': expected a JSON object"))
      << bad.out << bad.err;
}

// Without an aerodynamic model on the search path the coupling's evaluating checks
// SKIP with the reason; its creation and parameter checks still run and pass.
// Without the test plugins on the search path the coupling's companion model is the
// in-tree uvlm: its checks evaluate (a coupling with no model at all on any path can no
// longer happen in this tree; the fixture then reports SKIP with the reason).
TEST(Conformance, CouplingFindsTheInTreeModelWithoutTestPlugins) {
  const auto run = alula::test::run_alula("conformance aero_coupling",
                                          "ALULA_PLUGIN_PATH=/no/such/dir");
  EXPECT_EQ(run.exit_code, 0) << run.out;
  Result r;
  r.out = run.out;
  EXPECT_EQ(r.line("aero_coupling", "create").rfind("PASS", 0), 0u) << r.out;
  EXPECT_EQ(r.line("aero_coupling", "side_effects").rfind("PASS", 0), 0u) << r.out;
  EXPECT_TRUE(has(r.line("aero_coupling", "jacobian"), "entries finite")) << r.out;
}
