// The conformance harness as third parties run it: `alula conformance` on the example
// plugin (every check passes) and on test plugins that each break one rule (the report
// names the check, the block and the DOF, or says the child crashed).
#include <gtest/gtest.h>
#include <algorithm>

#include <sys/wait.h>
#include "run_alula.hpp"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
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
    "balance",      "side_effects", "save_load",          "smoke_ida"};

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
  // No internal unknowns: nothing declared algebraic.
  EXPECT_EQ(r.line("example_spring", "algebraic_rates"),
            "SKIP  example_spring  algebraic_rates  no internal unknowns");
  EXPECT_TRUE(has(r.out, "\n13 passed, 0 failed, 1 skipped\n")) << r.out;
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
  EXPECT_TRUE(has(r.out, "\n10 passed, 2 failed, 2 skipped\n")) << r.out;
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
  for (const auto& c : {"jacobian", "taylor", "side_effects", "smoke_ida"}) {
    const std::string l = r.line("segfault_spring", c);
    EXPECT_EQ(l.rfind(std::string("FAIL  segfault_spring  ") + c +
                          "  crashed (signal 11, Segmentation fault); usually: a null or "
                          "dangling pointer, or an index outside an array, in the plugin "
                          "(to debug: gdb --args alula conformance-child --plugin ",
                      0),
              0u)
        << l;
    EXPECT_TRUE(
        has(l, std::string(" --type segfault_spring --check ") + c + " --seed 1)"))
        << l;
  }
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

// ------------------------------------------------------------------ issue 20, item 4

namespace {

// A minimal XML 1.0 well-formedness check (elements nest, attributes are quoted, text
// and attribute values hold only the five entities, no '<' loose), counting elements by
// name and keeping every element's attributes; "" if well formed, else the first
// problem.
struct Xml {
  std::map<std::string, int> count;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> elements;
};

std::string check_entities(const std::string& t) {
  for (std::size_t i = t.find('&'); i != std::string::npos; i = t.find('&', i + 1)) {
    bool ok = false;
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
      ok = ok || t.compare(i, std::strlen(e), e) == 0;
    if (!ok) return "bad entity at '" + t.substr(i, 10) + "'";
  }
  return "";
}

std::string parse_xml(const std::string& doc, Xml& x) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  if (doc.rfind("<?xml ", 0) == 0) i = doc.find("?>") + 2;
  bool root_done = false;
  while (i < doc.size()) {
    const std::size_t lt = doc.find('<', i);
    const std::string text =
        doc.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    if (const std::string e = check_entities(text); !e.empty()) return e;
    if (stack.empty() && text.find_first_not_of(" \n\r\t") != std::string::npos)
      return "text outside the root element";
    if (lt == std::string::npos) break;
    const std::size_t gt = doc.find('>', lt);
    if (gt == std::string::npos) return "unterminated tag";
    std::string tag = doc.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1))
        return "mismatched </" + tag + ">";
      stack.pop_back();
      if (stack.empty()) root_done = true;
      continue;
    }
    if (root_done) return "a second root element";
    const bool empty = tag.back() == '/';
    if (empty) tag.pop_back();
    std::size_t p = tag.find_first_of(" \n\t");
    const std::string name = tag.substr(0, p);
    std::map<std::string, std::string> attrs;
    while (p != std::string::npos) {
      p = tag.find_first_not_of(" \n\t", p);
      if (p == std::string::npos) break;
      const std::size_t eq = tag.find('=', p);
      if (eq == std::string::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"')
        return "unquoted attribute in <" + name + ">";
      const std::size_t close = tag.find('"', eq + 2);
      if (close == std::string::npos) return "unterminated attribute in <" + name + ">";
      const std::string value = tag.substr(eq + 2, close - eq - 2);
      if (value.find('<') != std::string::npos) return "'<' in an attribute";
      if (const std::string e = check_entities(value); !e.empty()) return e;
      const std::string key = tag.substr(p, eq - p);
      if (attrs.count(key) != 0) return "attribute " + key + " twice";
      attrs[key] = value;
      p = close + 1;
      if (p < tag.size() && tag[p] != ' ' && tag[p] != '\n' && tag[p] != '\t')
        return "no space between attributes";
    }
    ++x.count[name];
    x.elements.emplace_back(name, attrs);
    if (!empty) stack.push_back(name);
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return root_done ? "" : "no root element";
}

std::string slurp(const fs::path& p) {
  std::ifstream i(p);
  return std::string(std::istreambuf_iterator<char>(i), {});
}

}  // namespace

// --report FILE.json: the whole run as one document (plugin, path, ABI, each type with
// each check: name, status, measured figure and limit, message, time), consistent with
// the stdout lines, and the exit status is what it is without the file.
TEST(ConformanceReport, JsonDocumentHasEveryCheckWithItsFigure) {
  const fs::path dir = alula::test::fresh_dir("conformance", "json");
  const fs::path file = dir / "report.json";
  const Result r = run_cli("conformance example_spring wrong_jacobian_spring --report " +
                           file.string());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;  // as without --report: a check failed
  const nlohmann::json j = nlohmann::json::parse(slurp(file));
  ASSERT_EQ(j["plugins"].size(), 2u) << j.dump(2);
  const nlohmann::json& ex = j["plugins"][0];
  EXPECT_EQ(ex["plugin"], "example");
  EXPECT_EQ(ex["abi"], "1.2");
  EXPECT_EQ(ex["version"], "1.0.0");
  EXPECT_TRUE(has(ex["path"].get<std::string>(), "libalula_example.so"));
  EXPECT_EQ(ex["manifest"]["status"], "PASS");
  ASSERT_EQ(ex["types"].size(), 1u);
  EXPECT_EQ(ex["types"][0]["type"], "example_spring");
  EXPECT_EQ(ex["types"][0]["kind"], "contribution");
  const nlohmann::json& checks = ex["types"][0]["checks"];
  EXPECT_EQ(checks.size(), 13u);
  for (const auto& c : checks) {
    for (const char* k : {"name", "status", "measured", "limit", "message", "time"})
      EXPECT_TRUE(c.contains(k)) << k << " in " << c.dump();
    EXPECT_GT(c["time"].get<double>(), 0.0) << c.dump();
    // The message is the stdout line's.
    EXPECT_TRUE(has(r.out, "  example_spring  " + c["name"].get<std::string>() + "  " +
                               c["message"].get<std::string>()))
        << c.dump();
  }
  const auto find = [](const nlohmann::json& list, const std::string& name) {
    for (const auto& c : list)
      if (c["name"] == name) return c;
    return nlohmann::json();
  };
  const nlohmann::json jac = find(checks, "jacobian");
  EXPECT_EQ(jac["status"], "PASS");
  EXPECT_EQ(jac["limit"], 1e-6);
  EXPECT_LT(jac["measured"].get<double>(), 1e-9);
  EXPECT_TRUE(find(checks, "create")["measured"].is_null());
  const nlohmann::json wrong = find(j["plugins"][1]["types"][0]["checks"], "jacobian");
  EXPECT_EQ(wrong["status"], "FAIL");
  EXPECT_GT(wrong["measured"].get<double>(), wrong["limit"].get<double>());
  EXPECT_TRUE(has(wrong["message"].get<std::string>(), "usually: a missing term"));
  EXPECT_EQ(find(j["plugins"][1]["types"][0]["checks"], "taylor")["limit"], 3.0);
  // The summary is the stdout one.
  const nlohmann::json& sum = j["summary"];
  EXPECT_TRUE(has(r.out, std::to_string(sum["passed"].get<int>()) + " passed, " +
                             std::to_string(sum["failed"].get<int>()) + " failed, " +
                             std::to_string(sum["skipped"].get<int>()) + " skipped\n"))
      << r.out << sum.dump();
  EXPECT_EQ(sum["failed"], 2);
  EXPECT_EQ(j["seed"], 1);
  // A passing run with a report still exits 0.
  const Result ok = run_cli("conformance example_spring --report " + file.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  // An unknown type is in the document too.
  const Result typo = run_cli("conformance exampel_spring --report " + file.string());
  const nlohmann::json t = nlohmann::json::parse(slurp(file));
  ASSERT_EQ(t["lookups"].size(), 1u);
  EXPECT_EQ(t["lookups"][0]["target"], "exampel_spring");
  EXPECT_TRUE(has(t["lookups"][0]["message"].get<std::string>(), "did you mean"));
}

// --report FILE.xml: JUnit XML a CI (GitLab, Jenkins, GitHub) reads: one testsuite per
// type (and one per plugin for its manifest), one testcase per check, <failure> for a
// FAIL, <skipped/> for a SKIP, with counts that match; well formed even when a message
// holds characters XML reserves.
TEST(ConformanceReport, JUnitXmlIsWellFormedWithTheCounts) {
  const fs::path dir = alula::test::fresh_dir("conformance", "junit");
  const fs::path file = dir / "report.xml";
  // A target name with the characters XML reserves: its lookup fails, in the file too.
  const Result r = run_cli(
      "conformance example_spring wrong_jacobian_spring "
      "segfault_spring 'no\"such<type&' --report " +
      file.string());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const std::string doc = slurp(file);
  Xml x;
  ASSERT_EQ(parse_xml(doc, x), "") << doc;
  EXPECT_EQ(x.count["testsuites"], 1);
  EXPECT_EQ(x.count["testsuite"], 7);  // 3 plugins (manifest), 3 types, the lookup
  EXPECT_TRUE(has(doc, "name=\"no&quot;such&lt;type&amp;\"")) << doc;
  // Every report line is one testcase; every FAIL a failure, every SKIP a skipped.
  int lines = 0, fails = 0, skips = 0;
  std::stringstream ss(r.out);
  for (std::string l; std::getline(ss, l);) {
    lines += l.rfind("PASS  ", 0) == 0 || l.rfind("FAIL  ", 0) == 0 ||
             l.rfind("SKIP  ", 0) == 0;
    fails += l.rfind("FAIL  ", 0) == 0;
    skips += l.rfind("SKIP  ", 0) == 0;
  }
  EXPECT_EQ(x.count["testcase"], lines);
  EXPECT_EQ(x.count["failure"], fails);
  EXPECT_EQ(x.count["skipped"], skips);
  EXPECT_GE(fails, 6);  // wrong Jacobian 2, the segfaulting spring's evaluations
  // The root's and each suite's counts add up.
  int tests = 0, failures = 0, skipped = 0;
  for (const auto& [name, a] : x.elements) {
    if (name == "testsuites") {
      EXPECT_EQ(a.at("tests"), std::to_string(lines));
      EXPECT_EQ(a.at("failures"), std::to_string(fails));
      EXPECT_EQ(a.at("skipped"), std::to_string(skips));
    }
    if (name != "testsuite") continue;
    tests += std::stoi(a.at("tests"));
    failures += std::stoi(a.at("failures"));
    skipped += std::stoi(a.at("skipped"));
    EXPECT_EQ(a.at("errors"), "0");
  }
  EXPECT_EQ(tests, lines);
  EXPECT_EQ(failures, fails);
  EXPECT_EQ(skipped, skips);
  // The suite of a type and a testcase of it, named for CI.
  EXPECT_TRUE(has(doc,
                  "<testsuite name=\"wrong_jacobian_spring\" tests=\"13\" "
                  "failures=\"2\" errors=\"0\" skipped=\"2\""))
      << doc;
  EXPECT_TRUE(has(doc,
                  "<testcase classname=\"test_wrong_jacobian.wrong_jacobian_spring\" "
                  "name=\"jacobian\""))
      << doc;
  EXPECT_TRUE(has(doc, "<skipped message=\"does not declare BALANCED\"/>")) << doc;
  // Messages with '>' and quotes ("> limit", "'...'") are escaped, not cut.
  EXPECT_TRUE(has(doc, "&gt; limit 1.0e-06")) << doc;
  // If python3 is there, its parser agrees.
  if (std::system("command -v python3 >/dev/null 2>&1") == 0) {
    const std::string cmd =
        "python3 -c \"import xml.dom.minidom,sys; d=xml.dom.minidom.parse(sys.argv[1]); "
        "print(len(d.getElementsByTagName('testcase')))\" " +
        file.string() + " > " + (dir / "py.txt").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(std::stoi(slurp(dir / "py.txt")), lines);
  }
}

TEST(ConformanceReport, BadReportFilesAreRefused) {
  const Result ext = run_cli("conformance example_spring --report out.txt");
  EXPECT_EQ(ext.exit_code, 2) << ext.out << ext.err;
  EXPECT_TRUE(has(ext.err, "--report: expected a file name ending in .json or .xml"))
      << ext.err;
  const Result dir = run_cli("conformance example_spring --report /no/such/dir/r.json");
  EXPECT_EQ(dir.exit_code, 1) << dir.out << dir.err;
  EXPECT_TRUE(has(dir.err, "/no/such/dir/r.json")) << dir.err;
}

// --checks by name, --kind by kind; an unknown name is a usage error naming the valid
// ones; --list-checks says what each verifies.
TEST(ConformanceSelection, ChecksAndKindsSelectWhatRuns) {
  const Result r = run_cli("conformance example_spring --checks jacobian,taylor");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.line("example_spring", "jacobian").rfind("PASS", 0), 0u) << r.out;
  EXPECT_EQ(r.line("example_spring", "taylor").rfind("PASS", 0), 0u) << r.out;
  EXPECT_EQ(r.line("example_spring", "linearity"), "") << r.out;
  EXPECT_EQ(r.line("example_spring", "create"), "") << r.out;
  EXPECT_TRUE(has(r.out, "\n3 passed, 0 failed, 0 skipped\n")) << r.out;  // + manifest

  const Result k = run_cli(
      "conformance example_spring rigid_attachment linear_aero "
      "--kind mapper --checks create,mapper_transpose");
  EXPECT_EQ(k.exit_code, 0) << k.out << k.err;
  EXPECT_EQ(k.line("rigid_attachment", "create").rfind("PASS", 0), 0u) << k.out;
  EXPECT_EQ(k.line("rigid_attachment", "mapper_transpose").rfind("PASS", 0), 0u) << k.out;
  EXPECT_EQ(k.line("example_spring", "create"), "") << k.out;
  EXPECT_EQ(k.line("linear_aero", "create"), "") << k.out;

  const Result bad = run_cli("conformance example_spring --checks jacobian,jacobain");
  EXPECT_EQ(bad.exit_code, 2) << bad.out << bad.err;
  EXPECT_TRUE(has(bad.err,
                  "unknown check 'jacobain'; the checks are declarations, "
                  "create, invalid_parameters, jacobian, taylor"))
      << bad.err;
  EXPECT_TRUE(has(bad.err, "smoke_ida")) << bad.err;
  const Result kind = run_cli("conformance --kind aero");
  EXPECT_EQ(kind.exit_code, 2);
  EXPECT_TRUE(has(kind.err, "contribution,constraint,aero_model,mapper")) << kind.err;

  const Result list = run_cli("conformance --list-checks");
  EXPECT_EQ(list.exit_code, 0) << list.err;
  for (const char* c : {"declarations", "jacobian", "algebraic_rates", "smoke_ida",
                        "aero_jacobian", "mapper_degenerate"})
    EXPECT_TRUE(has(list.out, std::string("\n") + c + " ") ||
                list.out.rfind(std::string(c) + " ", 0) == 0)
        << c << "\n"
        << list.out;
  EXPECT_TRUE(has(list.out,
                  "J(1, 0) and J(0, 1) against central differences of the "
                  "residual, per 3x3 block [contribution, constraint]"))
      << list.out;
  EXPECT_EQ(std::count(list.out.begin(), list.out.end(), '\n'), 30) << list.out;
}

// Each FAIL line ends with what such a failure usually means.
TEST(ConformanceHints, FailuresSayWhatTheyUsuallyMean) {
  const Result w = run_cli("conformance wrong_jacobian_spring non_objective_spring");
  EXPECT_TRUE(has(w.line("wrong_jacobian_spring", "jacobian"),
                  "; usually: a missing term, a transposed block or a sign"))
      << w.out;
  EXPECT_TRUE(has(w.line("wrong_jacobian_spring", "taylor"),
                  "; usually: the Jacobian is of another residual"))
      << w.out;
  EXPECT_TRUE(has(w.line("non_objective_spring", "objectivity"),
                  "; usually: a direction fixed in the global frame"))
      << w.out;
  // Not on passes or skips.
  EXPECT_FALSE(has(w.line("wrong_jacobian_spring", "linearity"), "usually")) << w.out;
  EXPECT_FALSE(has(w.line("non_objective_spring", "balance"), "usually")) << w.out;
  const Result t = run_cli("conformance thrower");
  EXPECT_TRUE(has(t.line("thrower", "create"), "; usually: an example that does not fit"))
      << t.out;
  const Result slow = run_cli("conformance " + test_plugin("wrong_jacobian"),
                              "ALULA_CONFORMANCE_TIMEOUT=0.001");
  EXPECT_TRUE(has(slow.out,
                  "timed out (no result within 0.001 s; killed); usually: a "
                  "hook that never returns (an endless loop), or a check slower "
                  "than the timeout (ALULA_CONFORMANCE_TIMEOUT)"))
      << slow.out;
}

// smoke_ida: equations every pointwise check passes, but that IDA cannot integrate
// (tests/plugins/conformance_bugs.cpp).
TEST(ConformanceSmoke, IdaRunCatchesAnIndexProblemThePointwiseChecksPass) {
  const Result r = run_cli("conformance index3_rod level1_sign_hinge level2_sign_hinge");
  // The rigid rod written as a contribution with an algebraic multiplier (index 3):
  // exact Jacobian, objective, balanced, rigid-invariant, no rate in its equation.
  for (const auto& c : kEquationChecks) {
    if (c == "smoke_ida" || c == "save_load") continue;
    EXPECT_EQ(r.line("index3_rod", c).rfind("PASS", 0), 0u) << c << "\n" << r.out;
  }
  EXPECT_EQ(r.line("index3_rod", "algebraic_rates").rfind("PASS", 0), 0u) << r.out;
  const std::string rod = r.line("index3_rod", "smoke_ida");
  EXPECT_EQ(rod.rfind("FAIL  index3_rod  smoke_ida  dynamic analysis failed at t = 0: "
                      "IDA IDA_CONV_FAIL",
                      0),
            0u)
      << rod;
  EXPECT_TRUE(has(rod,
                  "usually: an index problem (an algebraic unknown its own equation "
                  "does not determine: a multiplier written as a contribution)"))
      << rod;
  // A constraint whose level-1 row is not the rate of its level-0 row: the initial
  // conditions cannot be made consistent.
  for (const char* c : {"jacobian", "taylor", "linearity", "side_effects"})
    EXPECT_EQ(r.line("level1_sign_hinge", c).rfind("PASS", 0), 0u) << c << r.out;
  EXPECT_TRUE(has(r.line("level1_sign_hinge", "smoke_ida"),
                  "FAIL  level1_sign_hinge  smoke_ida  dynamic analysis failed at t = 0: "
                  "initial conditions: cannot satisfy the constraints at level 1"))
      << r.out;
  // What it does not catch (docs/conformance.md): a wrong level-2 row only seeds the
  // initial accelerations, and IDA recovers from them.
  EXPECT_EQ(r.line("level2_sign_hinge", "smoke_ida").rfind("PASS", 0), 0u) << r.out;
  // Every in-tree contribution and constraint passes it (ctest -L conformance); here the
  // line of one, with what it measured.
  const Result ok = run_cli("conformance spring_damper --checks smoke_ida");
  EXPECT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_TRUE(has(ok.line("spring_damper", "smoke_ida"), "reached t_end in ")) << ok.out;
  EXPECT_TRUE(has(ok.line("spring_damper", "smoke_ida"), " error-test failures, "))
      << ok.out;
}

// algebraic_rates: an internal unknown left without internal_class is algebraic; a
// dashpot deflection with a rate equation then fails, with the fix in the message.
TEST(ConformanceAlgebraicRates, ADashpotDeclaredAlgebraicFails) {
  const Result r = run_cli("conformance algebraic_dashpot");
  const std::string l = r.line("algebraic_dashpot", "algebraic_rates");
  EXPECT_EQ(l.rfind("FAIL  algebraic_dashpot  algebraic_rates  internal 0 declared "
                    "algebraic but its equation has a rate: declare it differential in "
                    "internal_class",
                    0),
            0u)
      << r.out;
  EXPECT_TRUE(has(l, "dF/dq_dot 0 = 20 (Jacobian)")) << l;
  // Everything else about it is right: its Jacobian includes beta c.
  for (const char* c : {"jacobian", "taylor", "linearity", "objectivity", "balance"})
    EXPECT_EQ(r.line("algebraic_dashpot", c).rfind("PASS", 0), 0u) << c << r.out;
  // shell4's enhanced-strain parameters are algebraic and rate-free: they pass.
  const Result shell = run_cli("conformance shell4 --checks algebraic_rates");
  EXPECT_EQ(shell.exit_code, 0) << shell.out;
  EXPECT_TRUE(has(shell.line("shell4", "algebraic_rates"),
                  "max |dF/dq_dot| 0 of 8 algebraic internal unknown(s)"))
      << shell.out;
  // Multipliers of a constraint are not algebraic unknowns of this check.
  const Result clamp = run_cli("conformance clamp --checks algebraic_rates");
  EXPECT_TRUE(has(clamp.line("clamp", "algebraic_rates"),
                  "SKIP  clamp  algebraic_rates  no internal unknown declared algebraic "
                  "(0 differential, 6 multipliers)"))
      << clamp.out;
}

namespace {
// The figure after a key in a report line: "2.5e-09" of "...; 2.5e-09 against ...".
double figure_before(const std::string& line, const std::string& key) {
  const std::size_t k = line.find(key);
  if (k == std::string::npos) return -1.0;
  const std::size_t b = line.rfind(' ', k - 1);
  return std::stod(line.substr(b + 1, k - b - 1));
}
}  // namespace

// The jacobian check's per-block normalisation: a damper of 1e-5 N s/m with a sign
// error beside a 1e4 N/m spring is 2e-9 of the instance's largest entry (the old
// measure: below the limit, and taylor cannot see it either), but 25 % of its block's
// floor; at 1e-4 N s/m it is judged against its own block (200 %). The right damper
// passes although its blocks are far below the residual's round-off.
TEST(ConformanceJacobian, ASmallWrongBlockBesideAStiffOneFails) {
  const Result r = run_cli("conformance weak_damper_sign --checks jacobian,taylor");
  const std::string j = r.line("weak_damper_sign", "jacobian");
  EXPECT_EQ(
      j.rfind("FAIL  weak_damper_sign  jacobian  rel. error 2.5e-01 > limit "
              "1.0e-06 in 1 of 32 blocks; worst block: rows node 0 force, cols node "
              "1 velocity",
              0),
      0u)
      << j;
  const double old_measure = figure_before(j, " against the instance's largest entry");
  EXPECT_GT(old_measure, 0.0) << j;
  EXPECT_LT(old_measure, 1e-6) << j;  // what the whole-matrix normalisation passed
  EXPECT_EQ(r.line("weak_damper_sign", "taylor").rfind("PASS", 0), 0u) << r.out;

  const Result own = run_cli(
      "conformance weak_damper_sign --checks jacobian --params '{\"damping\": 1e-4}'");
  const std::string o = own.line("weak_damper_sign", "jacobian");
  EXPECT_TRUE(has(o, "rel. error 2.0e+00 > limit 1.0e-06 in 1 of 32 blocks")) << o;
  EXPECT_TRUE(has(o, "(block scale 1.0e-04; ")) << o;
  EXPECT_LT(figure_before(o, " against the instance's largest entry"), 1e-6) << o;

  for (const char* c : {"1e-5", "1e-4"}) {
    const Result right =
        run_cli(std::string("conformance weak_damper_sign --checks jacobian --params "
                            "'{\"damping\": ") +
                c + ", \"wrong_sign\": false}'");
    EXPECT_EQ(right.exit_code, 0) << c << right.out;
  }
}
