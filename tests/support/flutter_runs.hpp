// The typical-section flutter runs (configs/uvlm/flutter_*.json) through `alula run`, and
// the growth rate of their pitch response by the logarithmic decrement: the extrema of
// the pitch (each refined by the parabola through it and its two neighbours) after a
// settling time, and a least-squares line through ln|extremum| against time, whose
// slope is the growth rate sigma (1/s; > 0 grows); the frequency is pi over the mean
// spacing of the extrema.
#pragma once

#include <algorithm>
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

// The explicit (loose) coupling's failure is a saw-tooth of period two aerodynamic steps
// in the loads: the growth factor per aerodynamic step of the alternating part of a
// signal sampled once per step, d_n = y_n - (y_(n-1) + y_(n+1)) / 2 (a smooth response
// leaves only its curvature there), from a least-squares line through ln|d_n| over the
// last two thirds of the samples. Below 1 it dies out, above 1 it grows.
inline double alternating_growth(const std::vector<double>& y) {
  std::vector<double> l;
  for (std::size_t i = 1; i + 1 < y.size(); ++i)
    l.push_back(std::log(std::abs(y[i] - 0.5 * (y[i - 1] + y[i + 1])) + 1e-300));
  const std::size_t from = l.size() / 3;
  if (l.size() - from < 3) return 0.0;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = from; i < l.size(); ++i) {
    const double x = static_cast<double>(i);
    n += 1;
    sx += x;
    sy += l[i];
    sxx += x * x;
    sxy += x * l[i];
  }
  return std::exp((n * sxy - sx * sy) / (n * sxx - sx * sx));
}

struct FlutterRun {
  bool ran = false;  // alula run ended with status ok
  bool ok = false;   // and the pitch has at least 3 extrema to fit
  std::string why;
  Decay decay;
  double cl_alternating_growth = 0.0;  // per aerodynamic step (output every step)
  double max_pitch = 0.0;              // rad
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
    f.why = "alula run failed: " +
            r.err.substr(r.err.size() > 2000 ? r.err.size() - 2000 : 0);
    return f;
  }
  f.ran = true;
  const auto summary = read_summary(dir);
  f.steps = summary["statistics"]["steps"].get<long>();
  f.wall_s = summary["wall_time_s"].get<double>();
  const auto p = read_probes(dir);
  f.decay = log_decrement(p.at("t"), p.at("pitch"), t_skip);
  f.cl_alternating_growth = alternating_growth(p.at("CL"));
  for (double a : p.at("pitch")) f.max_pitch = std::max(f.max_pitch, std::abs(a));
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
