// The SDK as a third party meets it (issue 20), through `alula` as a user runs it: the
// declarations every command holds a plugin to, which plugin wins when two provide a
// type, internal unknowns (their class, their initial values from the config, their
// probes), the versioning rules of the manifest, and the generated type reference.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_alula.hpp"

namespace fs = std::filesystem;
using alula::test::config_path;
using alula::test::read_probes;
using alula::test::read_summary;
using alula::test::read_text;
using alula::test::run_alula;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  return alula::test::fresh_dir("cli_sdk", name);
}

const fs::path kInstallDir =
    fs::path(ALULA_BIN).parent_path().parent_path() / "lib" / "alula" / "plugins";
const fs::path kDeclarations = fs::path(ALULA_TEST_PLUGIN_DIR) / "declarations";

std::string env_path(const fs::path& d) {
  return "ALULA_PLUGIN_PATH=" + d.string();
}

// The spring-mass-damper with VTU off and a short run, written into dir.
fs::path spring_mass(const fs::path& dir, const json& plugins = nullptr,
                     const std::string& name = "spring_mass.json") {
  std::ifstream in(config_path("mechanisms/spring_mass_damper.json"));
  json j = json::parse(in);
  j["output"]["vtu"] = false;
  j["analysis"]["t_end"] = 0.1;
  if (!plugins.is_null()) j["plugins"] = plugins;
  const fs::path f = dir / name;
  std::ofstream(f) << j.dump(2);
  return f;
}

}  // namespace

// Defect: a parameter named outside [a-z][a-z0-9_]*, a parameter declared twice and a
// type named outside the grammar passed `plugins`, `describe`, `schema`, `validate` and
// `run`; only conformance refused them. The loader now refuses them for every command,
// naming the plugin, the type and the parameter; conformance still reports them per
// type (it loads without the check, to say which declaration is wrong).
TEST(CliSdk, DeclarationsOutsideTheGrammarAreRefusedByEveryCommand) {
  const auto listed = run_alula("plugins", env_path(kDeclarations));
  EXPECT_EQ(listed.exit_code, 0) << listed.err;  // a broken file on the path is skipped
  const std::string all = listed.out + listed.err;
  EXPECT_NE(all.find("libalula_test_bad_param_name.so, type 'declared': parameter "
                     "'Stiffness': name is not of the form [a-z][a-z0-9_]*"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("type 'declared': parameter 'k' is declared twice"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("type 'Bad-Spring': a type name is of the form [a-z][a-z0-9_]*"),
            std::string::npos)
      << all;
  const auto described = run_alula("describe declared", env_path(kDeclarations));
  EXPECT_EQ(described.exit_code, 1);
  EXPECT_NE(described.err.find("unknown type 'declared'"), std::string::npos)
      << described.err;

  // Named by a config: the run refuses it at /plugins/0.
  const fs::path dir = scratch("declarations");
  const fs::path bad = kDeclarations / "libalula_test_duplicate_param.so";
  const auto v =
      run_alula("validate " + spring_mass(dir, json::array({bad.string()})).string());
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_NE(v.err.find("/plugins/0"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("parameter 'k' is declared twice"), std::string::npos) << v.err;

  const auto c = run_alula("conformance " + bad.string());
  EXPECT_NE(c.exit_code, 0);
  EXPECT_NE(c.out.find("FAIL  declared  declarations"), std::string::npos) << c.out;
}

// Defect: a stale installed plugin could not be overridden by a fresh build of the same
// type (a hard error). Now a file named by the config, then ALULA_PLUGIN_PATH in order,
// then the install directory: the first provides the type, and a warning names both
// files; two files of the same precedence stay an error naming both.
TEST(CliSdk, AFreshBuildOverridesAnInstalledPluginWithAWarningNamingBoth) {
  const fs::path dir = scratch("override");
  const fs::path installed = kInstallDir / "libalula_spring_damper.so";
  ASSERT_TRUE(fs::exists(installed)) << installed;
  const fs::path fresh = dir / "fresh";
  fs::create_directories(fresh);

  // The same file name on ALULA_PLUGIN_PATH: the installed one is not even loaded.
  fs::copy_file(installed, fresh / "libalula_spring_damper.so");
  const fs::path cfg = spring_mass(dir);
  auto r =
      run_alula("run " + cfg.string() + " -o " + (dir / "a").string(), env_path(fresh));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("plugin " + (fresh / "libalula_spring_damper.so").string()),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(installed.string() + " (from the install directory"),
            std::string::npos)
      << r.err;
  bool fresh_loaded = false, installed_loaded = false;
  const json summary = read_summary(dir / "a");
  for (const auto& p : summary["plugins"]) {
    fresh_loaded |= p["path"] == (fresh / "libalula_spring_damper.so").string();
    installed_loaded |= p["path"] == installed.string();
  }
  EXPECT_TRUE(fresh_loaded);
  EXPECT_FALSE(installed_loaded);

  // Another file name with the same types: the type comes from the path's file.
  fs::remove(fresh / "libalula_spring_damper.so");
  fs::copy_file(installed, fresh / "libalula_my_springs.so");
  r = run_alula("run " + cfg.string() + " -o " + (dir / "b").string(), env_path(fresh));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(
      r.err.find("type 'spring_damper': " + (fresh / "libalula_my_springs.so").string() +
                 " (from ALULA_PLUGIN_PATH"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("is used, not " + installed.string()), std::string::npos) << r.err;

  // Named by the config, without ALULA_PLUGIN_PATH: the config's file wins.
  const fs::path named = spring_mass(
      dir, json::array({(fresh / "libalula_my_springs.so").string()}), "named.json");
  r = run_alula("run " + named.string() + " -o " + (dir / "c").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find((fresh / "libalula_my_springs.so").string() +
                       " (named by the config) is used"),
            std::string::npos)
      << r.err;

  // Two files of one directory with the same type: nothing says which is meant.
  fs::copy_file(installed, fresh / "libalula_spring_damper.so");
  r = run_alula("validate " + cfg.string(), env_path(fresh));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is provided by both"), std::string::npos) << r.err;
}

// Defect: internal unknowns could not be given initial values. "initial_internal" sets
// them; the probes "internal" and "internal_rate" record one unknown and its rate. On
// tau q' + q = 0 from q(0) = 2 (tau = 0.5 s): q = 2 exp(-2 t), q' = -4 exp(-2 t). The
// tolerance: IDA at rtol 1e-8 (atol_internal 1e-10, order up to 5) over one second,
// 1e-6 relative for q (at the default order 2 the global error reached 2.7e-6); its rate
// is the derivative of IDA's interpolating polynomial, an order less accurate: 1e-5
// (measured 3.2e-6 at t = 0.1).
TEST(CliSdk, InternalUnknownsStartFromTheConfigAndAreProbed) {
  const fs::path dir = scratch("internal");
  json j = {
      {"alula", 1},
      {"nodes", json::array({{{"label", "n"}, {"position", {0, 0, 0}}}})},
      {"constraints",
       json::array({{{"type", "clamp"}, {"label", "hold"}, {"node", "n"}}})},
      {"contributions", json::array({{{"type", "first_order_lag"},
                                      {"label", "lag"},
                                      {"node", "n"},
                                      {"tau", 0.5},
                                      {"initial_internal", json::array({"4/2"})}}})},
      {"analysis",
       {{"type", "dynamic"},
        {"t_end", 1.0},
        {"rtol", 1e-8},
        {"atol_internal", 1e-10},
        {"max_order", 5}}},
      {"output",
       {{"interval", 0.1},
        {"vtu", false},
        {"probes", json::array({{{"name", "q"},
                                 {"quantity", "internal"},
                                 {"instance", "lag"},
                                 {"index", 0}},
                                {{"name", "q_dot"},
                                 {"quantity", "internal_rate"},
                                 {"instance", "lag"},
                                 {"index", 0}}})}}}};
  const fs::path cfg = dir / "lag.json";
  std::ofstream(cfg) << j.dump(2);
  const std::string env = "ALULA_PLUGIN_PATH=" + std::string(ALULA_TEST_PLUGIN_DIR);
  const auto r = run_alula("run " + cfg.string() + " -o " + (dir / "out").string(), env);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto p = read_probes(dir / "out");
  ASSERT_EQ(p.at("t").size(), 11u);
  for (std::size_t k = 0; k < p.at("t").size(); ++k) {
    const double t = p.at("t")[k];
    EXPECT_NEAR(p.at("q")[k], 2.0 * std::exp(-2.0 * t), 1e-6 * 2.0) << "t = " << t;
    EXPECT_NEAR(p.at("q_dot")[k], -4.0 * std::exp(-2.0 * t), 1e-5 * 4.0) << "t = " << t;
  }

  // What is refused, at the pointer.
  auto refused = [&](const json& patch, const std::string& pointer,
                     const std::string& what) {
    json bad = j;
    bad.merge_patch(patch);
    const fs::path f = dir / "bad.json";
    std::ofstream(f) << bad.dump(2);
    const auto v = run_alula("validate " + f.string(), env);
    EXPECT_EQ(v.exit_code, 1) << patch.dump();
    EXPECT_NE(v.err.find(pointer), std::string::npos) << v.err;
    EXPECT_NE(v.err.find(what), std::string::npos) << v.err;
  };
  json two = j["contributions"];
  two[0]["initial_internal"] = {1, 2};
  refused({{"contributions", two}}, "/contributions/0/initial_internal",
          "has 1 internal unknown(s); 2 initial value(s) given");
  json on_constraint = j["constraints"];
  on_constraint[0]["initial_internal"] = {0, 0, 0, 0, 0, 0};
  refused({{"constraints", on_constraint}}, "/constraints/0/initial_internal",
          "a constraint's internal unknowns are its multipliers");
  json probes = j["output"]["probes"];
  probes[0]["index"] = 1;
  refused({{"output", {{"probes", probes}}}}, "/output/probes/0/index",
          "has 1 internal unknown(s): index must be 0..0");
  // Found on the way: a probe named as the abscissa wrote a second "t" column.
  json named_t = j["output"]["probes"];
  named_t[0]["name"] = "t";
  refused({{"output", {{"probes", named_t}}}}, "/output/probes/0/name",
          "'t' is probes.csv's first column (the abscissa)");
}

// Defect: an internal unknown left without internal_class was algebraic by default, so
// an author who meant a differential one (a dashpot deflection with its own rate
// equation) got other physics silently. The C++ SDK refuses a contribution with
// internal unknowns and no classes, at create, with what to do.
TEST(CliSdk, AContributionWithInternalUnknownsMustGiveTheirClass) {
  const fs::path dir = scratch("class");
  json j = {{"alula", 1},
            {"nodes", json::array({{{"label", "n"}, {"position", {0, 0, 0}}}})},
            {"contributions",
             json::array({{{"type", "lag_without_class"}, {"node", "n"}, {"tau", 0.5}}})},
            {"analysis", {{"type", "static"}}}};
  const fs::path cfg = dir / "lag.json";
  std::ofstream(cfg) << j.dump(2);
  const auto v = run_alula("validate " + cfg.string(),
                           "ALULA_PLUGIN_PATH=" + std::string(ALULA_TEST_PLUGIN_DIR));
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_NE(v.err.find("/contributions/0"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("1 internal unknowns without internal_class"), std::string::npos)
      << v.err;
}

// docs/reference/types.md is `alula describe --all --format markdown` of the in-tree
// plugins: a declaration changed without regenerating it (cmake --build build --target
// alula_type_reference) fails here.
TEST(CliSdk, TheTypeReferenceMatchesTheDeclarations) {
  const auto r = run_alula("describe --all --format markdown");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string checked_in =
      read_text(fs::path(ALULA_SOURCE_DIR) / "docs" / "reference" / "types.md");
  EXPECT_TRUE(r.out == checked_in)
      << "docs/reference/types.md is out of date: cmake --build build --target "
         "alula_type_reference";
  for (const char* t : {"### `shell4`", "### `uvlm`", "### `mls_rbf`", "### `clamp`"})
    EXPECT_NE(r.out.find(t), std::string::npos) << t;
  EXPECT_EQ(run_alula("describe").exit_code, 2);  // neither a type nor --all
}
