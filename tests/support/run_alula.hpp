// Running the `alula` binary as a user does, and reading what it wrote.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace alula::test {

struct RunResult {
  int exit_code = -1;
  bool signalled = false;
  std::string out, err;
};

inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("alula_" + name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// `alula args`, with extra environment assignments ("A=B ") in front.
inline RunResult run_alula(const std::string& args, const std::string& env = "") {
  const auto dir = scratch_dir("run");
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd =
      env + " " + ALULA_BIN + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  RunResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  r.signalled = WIFSIGNALED(status);
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream i(p);
    return std::string(std::istreambuf_iterator<char>(i), {});
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// An empty directory for one test's outputs: TMPDIR/alula_<suite>_<pid>/<name>, removed
// first if an earlier run of the test left it.
inline std::filesystem::path fresh_dir(const std::string& suite,
                                       const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("alula_" + suite + "_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A whole file as text (empty if it cannot be read).
inline std::string read_text(const std::filesystem::path& f) {
  std::ifstream i(f);
  return std::string(std::istreambuf_iterator<char>(i), {});
}

inline nlohmann::json read_summary(const std::filesystem::path& dir) {
  std::ifstream i(dir / "summary.json");
  return nlohmann::json::parse(i);
}

// One probes.csv cell. Not std::stod: it throws on a subnormal value (strtod's
// ERANGE), which the round-off of a quantity that is exactly zero can print (the rigid
// hover's side force: -2.6e-309); strtod returns the value.
inline double parse_cell(const std::string& c) {
  char* end = nullptr;
  const double v = std::strtod(c.c_str(), &end);
  if (end == c.c_str()) throw std::runtime_error("probes.csv: not a number: '" + c + "'");
  return v;
}

// probes.csv as columns by name.
inline std::map<std::string, std::vector<double>> read_probes(
    const std::filesystem::path& dir) {
  std::ifstream i(dir / "probes.csv");
  std::string line;
  std::getline(i, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(i, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string c; std::getline(ls, c, ',') && k < names.size(); ++k)
      cols[names[k]].push_back(parse_cell(c));
  }
  return cols;
}

inline std::string config_path(const std::string& rel) {
  return std::string(ALULA_SOURCE_DIR) + "/configs/" + rel;
}

}  // namespace alula::test
