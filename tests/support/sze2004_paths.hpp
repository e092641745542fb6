// The Sze, Liu & Lo (2004) path-following benchmarks 3.3, 3.5 and 3.6 through
// `alula run`: running a config of configs/sze2004/ and reading its equilibrium path,
// and comparing two meshes' paths at equal load factor.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "run_alula.hpp"

namespace alula::test {

using Path = std::map<std::string, std::vector<double>>;

// Runs configs/sze2004/<name>.json (extra: more CLI arguments); expects a run that
// ends with status ok (every step converged) at lambda = 1 unless told otherwise.
inline Path run_sze(const std::string& name, const std::string& extra = "",
                    bool to_lambda_one = true) {
  const auto out =
      scratch_dir("sze") / (name + std::to_string(std::hash<std::string>{}(extra)));
  const RunResult r = run_alula("run " + config_path("sze2004/" + name + ".json") +
                                " -o " + out.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_summary(out);
  EXPECT_EQ(summary["status"], "ok") << summary.dump();
  Path p = read_probes(out);
  if (to_lambda_one) {
    EXPECT_FALSE(p["lambda"].empty());
    if (!p["lambda"].empty()) {
      EXPECT_DOUBLE_EQ(p["lambda"].back(), 1.0);
    }
  }
  const auto& s = summary["statistics"];
  std::cout << name << ": " << s["load_steps"] << " steps, " << s["newton_iterations"]
            << " Newton iterations, " << summary["wall_time_s"] << " s\n";
  return p;
}

// y(x) by linear interpolation on a table with increasing x (x inside its range).
inline double interpolate(const std::vector<double>& x, const std::vector<double>& y,
                          double at) {
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  if (it == x.begin()) return y.front();
  if (it == x.end()) return y.back();
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return (1.0 - w) * y[k - 1] + w * y[k];
}

// A bound on the error of interpolate(x, y, at) between the table's points: linear
// interpolation errs by h^2/8 |y''| and the second difference there is about h^2 y'',
// so half the largest second difference around the bracket bounds it with a margin
// (for uneven spacing and higher terms). Where the path turns sharply between two
// points (a snap), this is what a comparison at points in between must allow.
inline double interpolation_error(const std::vector<double>& x,
                                  const std::vector<double>& y, double at) {
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const auto k = static_cast<std::size_t>(it - x.begin());
  double e = 0.0;
  for (std::size_t j = (k > 1 ? k - 1 : 1); j <= k && j + 1 < y.size(); ++j)
    e = std::max(e, std::abs(y[j + 1] - 2.0 * y[j] + y[j - 1]));
  return 0.5 * e;
}

inline bool increasing(const std::vector<double>& x) {
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1])) return false;
  return true;
}

}  // namespace alula::test
