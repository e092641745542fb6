// A parameter study (`alula sweep`, docs/sweeps.md): the base config, the parameters
// that vary (JSON pointers with lists or ranges, combined as a full grid or zipped), the
// overrides every case shares, and what is collected from each case's outputs.
#pragma once

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace alula::kernel::sweep {

struct Parameter {
  std::string name;     // the table's column (default: the pointer)
  std::string pointer;  // where in the base config
  std::vector<nlohmann::json> values;
};

// One collected value per case: a statistic of a probes.csv column, or a value of
// summary.json at a JSON pointer.
struct Collect {
  // change: y(to) - y(from); rate: that divided by the time between the two rows (the
  // mean of a quantity whose time integral the column is: a cycle-mean force from an
  // impulse probe).
  enum class Stat { Final, Mean, Max, Min, Change, Rate };
  std::string name;
  std::string probe;  // probes.csv column (empty for a summary value)
  Stat stat = Stat::Final;
  // The column from and to are read in (default: the abscissa, probes.csv's first):
  // e.g. a probe of t f, so a window in cycles follows a swept frequency.
  std::string window;
  double from = -HUGE_VAL;  // mean, max, min: rows with the abscissa in [from, to]
  double to = HUGE_VAL;
  std::string summary;  // JSON pointer into summary.json
};

struct Spec {
  std::filesystem::path file;  // the sweep file
  std::filesystem::path base;  // the base config, absolute
  std::vector<Parameter> parameters;
  bool grid = true;              // false: zipped (every list of one length)
  std::vector<std::string> set;  // overrides of every case
  std::vector<Collect> collect;
  int threads_per_case = 1;
};

// Reads and checks a sweep file; ConfigError naming the file and JSON pointer.
Spec read_spec(const std::filesystem::path& file);
// The spec as JSON with the base path absolute (written into the output directory, so
// `alula sweep --collect DIR` and array jobs need only DIR).
nlohmann::json spec_json(const Spec& s);
Spec spec_from_json(const nlohmann::json& j, const std::filesystem::path& file);

// One case: its index, directory name and the overrides that make it.
struct Case {
  std::size_t index = 0;
  std::string dir;                     // case_0003
  std::vector<nlohmann::json> values;  // one per parameter
  std::vector<std::string> overrides;  // spec.set, then "pointer=value" per parameter
};
std::vector<Case> cases(const Spec& s);

}  // namespace alula::kernel::sweep
