#include "alula/kernel/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace alula::kernel {

namespace {

// 3.2e2: one decimal of mantissa, the exponent without sign padding.
std::string scientific(double x) {
  if (!(x > 0.0) || !std::isfinite(x)) return "0";
  int e = static_cast<int>(std::floor(std::log10(x)));
  double m = x / std::pow(10.0, e);
  if (m >= 9.95) {
    m /= 10.0;
    ++e;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1fe%d", m, e);
  return buf;
}

// 27 s, 12 min 05 s, 3 h 07 min
std::string duration(double s) {
  char buf[48];
  const long t = std::lround(std::max(s, 0.0));
  if (t < 60)
    std::snprintf(buf, sizeof buf, "%ld s", t);
  else if (t < 3600)
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", t / 3600, (t % 3600) / 60);
  return buf;
}

// A year: an estimate beyond it says only that the run will not finish (a step far
// below the span's last bit gave 1e300 s, which overflowed lround to
// -9223372036854775808 s).
constexpr double kLongestEta = 365.25 * 86400.0;

std::string eta(double seconds) {
  if (!std::isfinite(seconds) || seconds > kLongestEta) return "ETA unknown";
  return "ETA " + duration(seconds);
}

}  // namespace

Progress::Progress(std::string what, double start, double end)
    : Progress(std::move(what), start, end, Options{}) {}

Progress::Progress(std::string what, double start, double end, Options options)
    : what_(std::move(what)), start_(start), end_(end), opt_(std::move(options)) {
  tty_ = opt_.tty >= 0 ? opt_.tty != 0
                       : (opt_.stream != nullptr && ::isatty(::fileno(opt_.stream)) != 0);
  interval_ = tty_ ? 1.0 : 5.0;
  t0_ = now();
  next_ = t0_ + interval_;
  value_ = start;
}

double Progress::now() const {
  if (opt_.clock) return opt_.clock();
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string Progress::line(double value, long steps, double elapsed, bool final) const {
  const double span = end_ - start_;
  double frac = span != 0.0 ? (value - start_) / span : 1.0;
  if (!std::isfinite(frac)) frac = 0.0;
  frac = std::clamp(frac, 0.0, 1.0);
  char head[160];
  std::snprintf(head, sizeof head, "alula: %s = %.4g / %.4g (%.1f%%), %ld steps",
                what_.c_str(), value, end_, 100.0 * frac, steps);
  std::string s = head;
  if (final) s += " in " + duration(elapsed);
  s += ", " + scientific(elapsed > 0.0 ? static_cast<double>(steps) / elapsed : 0.0) +
       " steps/s";
  if (!final) s += frac > 0.0 ? ", " + eta(elapsed * (1.0 - frac) / frac) : ", ETA ?";
  return s;
}

void Progress::update(double value, long steps) {
  value_ = value;
  steps_ = steps;
  if (done_ || opt_.stream == nullptr) return;
  const double t = now();
  if (t < next_) return;
  next_ = t + interval_;
  const std::string s = line(value, steps, t - t0_);
  if (tty_) {
    // Rewrite the line; blanks cover what a longer previous line left.
    const std::size_t pad = last_length_ > s.size() ? last_length_ - s.size() : 0;
    std::fprintf(opt_.stream, "\r%s%*s", s.c_str(), static_cast<int>(pad), "");
  } else {
    std::fprintf(opt_.stream, "%s\n", s.c_str());
  }
  std::fflush(opt_.stream);
  last_length_ = s.size();
  printed_ = true;
}

void Progress::done() {
  if (done_) return;
  done_ = true;
  if (!printed_ || opt_.stream == nullptr) return;
  const std::string s = line(value_, steps_, now() - t0_, true);
  if (tty_) {
    const std::size_t pad = last_length_ > s.size() ? last_length_ - s.size() : 0;
    std::fprintf(opt_.stream, "\r%s%*s\n", s.c_str(), static_cast<int>(pad), "");
  } else {
    std::fprintf(opt_.stream, "%s\n", s.c_str());
  }
  std::fflush(opt_.stream);
}

}  // namespace alula::kernel
