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
#include "table_interpolation.hpp"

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

// The displacement-controlled path dc (the load point's column `load_point` imposed)
// against the arc-length path arc, as functions of the load point's distance from the
// reference (sign: +1 or -1 so that it increases), at every arc-length point up to the
// arc path's first snap-back in that displacement (which a displacement control cannot
// follow) or the end of dc. Tolerances: 1e-3 of full load in lambda and 0.5% of the
// largest |other| for the column `other`, plus the interpolation error bound of dc
// where the path turns sharply between two controlled points. Returns the number of
// points compared.
inline int expect_follows_arc_length(const Path& arc, const Path& dc,
                                     const std::string& load_point,
                                     const std::string& other, double sign) {
  std::vector<double> s_dc, s_arc;
  for (double a : dc.at(load_point)) s_dc.push_back(sign * a);
  for (double a : arc.at(load_point)) s_arc.push_back(sign * a);
  EXPECT_TRUE(increasing(s_dc));
  double largest = 0.0;
  for (double b : arc.at(other)) largest = std::max(largest, std::abs(b));
  int compared = 0;
  for (std::size_t i = 1; i < s_arc.size(); ++i) {
    if (s_arc[i] <= s_arc[i - 1] || s_arc[i] > s_dc.back()) break;  // snap-back or end
    const double s = s_arc[i];
    EXPECT_NEAR(arc.at("lambda")[i], interpolate(s_dc, dc.at("lambda"), s),
                1e-3 + interpolation_error(s_dc, dc.at("lambda"), s))
        << "at " << load_point << " = " << arc.at(load_point)[i];
    EXPECT_NEAR(arc.at(other)[i], interpolate(s_dc, dc.at(other), s),
                5e-3 * largest + interpolation_error(s_dc, dc.at(other), s))
        << "at " << load_point << " = " << arc.at(load_point)[i];
    ++compared;
  }
  return compared;
}

}  // namespace alula::test
