// Running one conformance check in its own process: fork, exec, collect the report
// the child writes on its descriptor kReportFd, its stdout and stderr, its exit status,
// and kill it after a timeout. A plugin that crashes the child is reported as such and
// cannot take the harness down with it.
#pragma once

#include <string>
#include <vector>

namespace alula::kernel::conformance {

// The descriptor a child writes its report lines on (stdout stays free for whatever the
// plugin prints).
inline constexpr int kReportFd = 3;

struct ChildOutcome {
  bool started = false;  // fork succeeded (an exec failure is exit status 127)
  bool timed_out = false;
  bool exited = false;
  int exit_code = -1;
  bool signalled = false;
  int signal = 0;
  std::string report;  // everything written on kReportFd
  std::string output;  // stdout and stderr, interleaved (the last 64 KiB)
  std::string error;   // why it could not be started
};

// Runs exe with argv (argv[0] included), stdin from /dev/null; SIGKILL after
// timeout_seconds. Core dumps of the child are disabled.
ChildOutcome run_child(const std::string& exe, const std::vector<std::string>& argv,
                       double timeout_seconds);

// "signal 11, Segmentation fault"
std::string signal_text(int sig);

// The last non-empty line of a text, at most max_chars long ("" if none).
std::string last_line(const std::string& text, std::size_t max_chars = 300);

}  // namespace alula::kernel::conformance
