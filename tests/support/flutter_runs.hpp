// The typical-section flutter runs (configs/uvlm/flutter_*.json) through `alula run`, and
// the growth rate of their pitch response by the logarithmic decrement: the extrema of
// the pitch (each refined by the parabola through it and its two neighbours) after a
// settling time, and a least-squares line through ln|extremum| against time, whose
// slope is the growth rate sigma (1/s; > 0 grows); the frequency is pi over the mean
// spacing of the extrema.
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "run_alula.hpp"

namespace alula::test {

struct Decay {
  double sigma = 0.0;  // growth rate, 1/s
  double omega = 0.0;  // rad/s
  int extrema = 0;     // how many the fit used
};

inline Decay log_decrement(const std::vector<double>& t, const std::vector<double>& y,
                           double t_skip) {
  std::vector<double> te, le;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    if (t[i] < t_skip) continue;
    const double d0 = y[i] - y[i - 1], d1 = y[i + 1] - y[i];
    if (!(d0 * d1 <= 0.0) || d0 == 0.0) continue;
    const double den = y[i - 1] - 2.0 * y[i] + y[i + 1];
    if (den == 0.0) continue;
    // Vertex of the parabola through the three samples (uniform spacing h).
    const double h = t[i + 1] - t[i], u = 0.5 * (y[i - 1] - y[i + 1]) / den;
    te.push_back(t[i] + u * h);
    le.push_back(std::log(std::abs(y[i] - 0.25 * (y[i - 1] - y[i + 1]) * u)));
  }
  Decay r;
  r.extrema = static_cast<int>(te.size());
  if (te.size() < 3) return r;
  const double n = static_cast<double>(te.size());
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (std::size_t i = 0; i < te.size(); ++i) {
    st += te[i];
    sl += le[i];
    stt += te[i] * te[i];
    stl += te[i] * le[i];
  }
  r.sigma = (n * stl - st * sl) / (n * stt - st * st);
  r.omega = std::acos(-1.0) * (n - 1.0) / (te.back() - te.front());
  return r;
}

struct FlutterRun {
  bool ok = false;
  std::string why;
  Decay decay;
  long steps = 0;
  double wall_s = 0.0;
};

// One run of `config` (relative to configs/) with the given --set arguments; the pitch
// fitted after t_skip (s).
inline FlutterRun run_flutter(const std::string& config, const std::string& name,
                              const std::string& sets, double t_skip) {
  FlutterRun f;
  const auto dir = scratch_dir("flutter_" + name);
  const RunResult r =
      run_alula("run " + config_path(config) + " -o " + dir.string() + " " + sets,
                "OMP_NUM_THREADS=1");
  if (r.exit_code != 0) {
    f.why = "alula run failed: " + r.err;
    return f;
  }
  const auto summary = read_summary(dir);
  f.steps = summary["statistics"]["steps"].get<long>();
  f.wall_s = summary["wall_time_s"].get<double>();
  const auto p = read_probes(dir);
  f.decay = log_decrement(p.at("t"), p.at("pitch"), t_skip);
  f.ok = f.decay.extrema >= 3;
  if (!f.ok) f.why = "fewer than 3 extrema of the pitch after the settling time";
  std::filesystem::remove_all(dir);
  return f;
}

// Where the growth rate changes sign, by linear interpolation between two speeds.
inline double zero_crossing(double x0, double s0, double x1, double s1) {
  return x0 - s0 * (x1 - x0) / (s1 - s0);
}

}  // namespace alula::test
