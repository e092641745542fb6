#include "alula/kernel/interrupt.hpp"

#include <csignal>

namespace alula::kernel {
namespace {

volatile std::sig_atomic_t g_signal = 0;

// Records the signal and restores the default action of both, so that a second signal
// of either kind ends the process (signal(2) is async-signal-safe).
void on_signal(int sig) {
  g_signal = sig;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  // SA_RESTART: a write(2) of output in progress resumes (RowFile retries EINTR too).
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() {
  return static_cast<int>(g_signal);
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

}  // namespace alula::kernel
