// The fuzz target's harness (fuzz/fuzz_input.hpp) and the inputs it found: every file of
// fuzz/regressions/ goes through the same path as under libFuzzer and must come out as
// a reported error or a valid model (the sanitizer build, .ci/sanitize, runs this test
// under AddressSanitizer and UBSan). The seeds of fuzz/seeds/ must validate.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

#include "../../fuzz/fuzz_input.hpp"
#include "../../fuzz/json_mutator.hpp"

namespace fs = std::filesystem;
using alula::fuzz::Outcome;

namespace {

const fs::path kSource = ALULA_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A private directory for fuzz.json and fuzz.msh, holding the Gmsh files of
// configs/sze2004 as the fuzz target's does.
struct WorkDir {
  fs::path path;
  WorkDir() {
    std::string tmpl = (fs::temp_directory_path() / "alula_fuzz_test_XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp");
    path = tmpl;
    for (const auto& e : fs::directory_iterator(kSource / "configs" / "sze2004"))
      if (e.path().extension() == ".msh")
        fs::copy_file(e.path(), path / e.path().filename());
  }
  ~WorkDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The outcome; the error's text is printed when it is not the one expected.
Outcome run(const std::string& data, std::string* what = nullptr) {
  WorkDir dir;
  std::string error;
  const Outcome o =
      alula::fuzz::validate_input(alula::fuzz::split_input(data), dir.path, &error);
  if (!error.empty()) std::cout << "refused: " << error << "\n";
  if (what != nullptr) *what = error;
  return o;
}

}  // namespace

TEST(FuzzHarness, SplitsAtNulBytes) {
  using namespace std::string_literals;
  const auto in = alula::fuzz::split_input("{}\0/a=1\0$MeshFormat\n4.1\0/b=2"s);
  EXPECT_EQ(in.config, "{}");
  ASSERT_EQ(in.overrides.size(), 2u);
  EXPECT_EQ(in.overrides[0], "/a=1");
  EXPECT_EQ(in.overrides[1], "/b=2");
  ASSERT_TRUE(in.msh.has_value());
  EXPECT_EQ(*in.msh, "$MeshFormat\n4.1");
  std::string many = "{}";
  for (int k = 0; k < 20; ++k) many += "\0/c=1"s;
  EXPECT_EQ(alula::fuzz::split_input(many).overrides.size(), alula::fuzz::kMaxOverrides);
}

TEST(FuzzHarness, LeavesOutPluginPathsAndLargeMeshes) {
  EXPECT_EQ(run(R"({"alula": 1, "plugins": ["/tmp/x.so"]})"), Outcome::skipped);
  EXPECT_NE(run(R"({"alula": 1, "plugins": ["gravity"]})"), Outcome::skipped);
  const std::string mesh =
      R"({"alula": 1, "constants": {"n": 20000}, "meshes": {"m": {"type": "rectangle",
      "origin": [0, 0, 0], "size": [1, 1], "divisions": )";
  EXPECT_EQ(run(mesh + "[200, 200]}}}"), Outcome::skipped);
  EXPECT_EQ(run(mesh + R"(["n", 2]}}})"), Outcome::skipped);
  EXPECT_EQ(run(mesh + R"(["2*n", 2]}}})"), Outcome::skipped);  // not a plain number
  EXPECT_NE(run(mesh + "[20, 20]}}}"), Outcome::skipped);
}

TEST(FuzzHarness, EverySeedValidates) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kSource / "fuzz" / "seeds")) {
    EXPECT_EQ(run(read(e.path())), Outcome::valid) << e.path();
    ++n;
  }
  EXPECT_GT(n, 0);
}

TEST(FuzzHarness, StructureMutationsKeepTheConfigJson) {
  const std::string seed = read(kSource / "fuzz" / "seeds" / "tour_overrides");
  int changed = 0;
  for (unsigned k = 0; k < 300; ++k) {
    std::string buf = seed;
    buf.resize(65536);
    auto* data = reinterpret_cast<std::uint8_t*>(buf.data());
    const std::size_t n = alula::fuzz::mutate_structure(data, seed.size(), buf.size(), k);
    if (n == 0) continue;
    buf.resize(n);
    const auto in = alula::fuzz::split_input(buf);
    EXPECT_TRUE(nlohmann::json::accept(in.config)) << k;
    EXPECT_GE(in.overrides.size(), 3u) << k;  // the seed's overrides are kept
    changed += buf != seed;
  }
  EXPECT_GT(changed, 200);
}

TEST(FuzzRegressions, EveryFoundInputIsReportedOrValid) {
  const fs::path dir = kSource / "fuzz" / "regressions";
  if (!fs::exists(dir)) GTEST_SKIP() << "no regressions yet";
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".md") continue;
    EXPECT_NE(run(read(e.path())), Outcome::skipped) << e.path();
  }
}
