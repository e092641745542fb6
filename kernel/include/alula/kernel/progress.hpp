// One-line progress report of a long run on stderr:
//
//   alula: t = 0.1234 / 1 (12.3%), 456 steps, 3.2e2 steps/s, ETA 27 s
//
// At most once per second on a terminal (the line rewritten in place with a carriage
// return), at most every 5 s otherwise (one line each). Nothing is printed during the
// first interval, so short runs stay quiet. update() is cheap enough for every step
// (one clock read when nothing is printed).
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

namespace alula::kernel {

class Progress {
 public:
  struct Options {
    std::FILE* stream = stderr;
    int tty = -1;                   // 1 terminal, 0 not, -1: isatty(stream)
    std::function<double()> clock;  // seconds, monotonic; empty: steady_clock
  };

  // what: the abscissa's name ("t", "lambda"); it runs from start to end.
  Progress(std::string what, double start, double end);
  Progress(std::string what, double start, double end, Options options);

  // The abscissa reached and the steps taken so far.
  void update(double value, long steps);
  // A final line ("... 100.0%, 456 steps in 12 s, 3.8e1 steps/s") if any line was
  // printed; ends the terminal line. Further calls do nothing.
  void done();

  // The text of one report (no line end); for tests and the final line.
  std::string line(double value, long steps, double elapsed, bool final = false) const;

 private:
  double now() const;

  std::string what_;
  double start_, end_;
  Options opt_;
  bool tty_;
  double interval_;
  double t0_, next_;
  double value_ = 0.0;
  long steps_ = 0;
  bool printed_ = false, done_ = false;
  std::size_t last_length_ = 0;
};

}  // namespace alula::kernel
