// Running the configs/uvlm cases and the reference values they are compared with
// (test_uvlm_validation.cpp, test_uvlm_full.cpp).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "run_alula.hpp"

namespace alula::test::uvlm {

struct Case {
  std::map<std::string, std::vector<double>> p;
  nlohmann::json summary;
};

inline Case run_case(const std::string& name, const std::string& extra = "") {
  const auto dir = scratch_dir("uvlm_" + name);
  const auto r = run_alula("run " + config_path("uvlm/" + name + ".json") + " -o " +
                           dir.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
  Case c;
  if (r.exit_code == 0) {
    c.p = read_probes(dir);
    c.summary = read_summary(dir);
  }
  return c;
}

// Helmbold's lift slope of a rectangular wing (1942), 2 pi A / (2 + sqrt(A^2 + 4)).
inline double helmbold(double A) {
  return 2.0 * std::numbers::pi * A / (2.0 + std::sqrt(A * A + 4.0));
}
// The elliptic wing's lifting-line value, an upper bound for a flat rectangular wing.
inline double lifting_line(double A) {
  return 2.0 * std::numbers::pi * A / (A + 2.0);
}

// The configs' incidence.
inline constexpr double kAlpha = 5.0 * std::numbers::pi / 180.0;

// C_L / alpha at the end of a steady run, which must be steady: over its last five
// chords C_L changes by less than 0.1%.
inline double steady_slope(const Case& c) {
  const auto& CL = c.p.at("CL");
  const auto& s = c.p.at("s_over_c");
  std::size_t k = s.size() - 1;
  while (k > 0 && s[k] > s.back() - 5.0) --k;
  EXPECT_LT(std::abs(CL.back() - CL[k]), 1e-3 * std::abs(CL.back())) << "not steady";
  return CL.back() / kAlpha;
}

// Each sudden start against the steady run of its lattice: monotonic after the first
// chord (the impulsive start's transient first dips, to about 0.89 of the steady value
// at U t / c = 0.6 for A = 8) and within 3% of the steady value at U t / c = 10.
inline void check_sudden_starts(const std::string& extra) {
  for (int A : {4, 8, 12, 20}) {
    const Case s = run_case("sudden_start_ar" + std::to_string(A), extra);
    const Case st = run_case("steady_ar" + std::to_string(A));
    ASSERT_FALSE(s.p.empty());
    ASSERT_FALSE(st.p.empty());
    const double steady = st.p.at("CL").back();
    const auto& CL = s.p.at("CL");
    const auto& sc = s.p.at("s_over_c");
    for (std::size_t i = 1; i < CL.size(); ++i) {
      if (sc[i - 1] >= 1.0) {
        EXPECT_GE(CL[i], CL[i - 1]) << "A = " << A << " at U t / c = " << sc[i];
      }
    }
    std::printf("A = %2d: C_L(10 c/U) = %.4f, steady %.4f (ratio %.4f)\n", A, CL.back(),
                steady, CL.back() / steady);
    EXPECT_NEAR(CL.back() / steady, 1.0, 0.03) << "A = " << A;
  }
}

}  // namespace alula::test::uvlm
