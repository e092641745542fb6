#include "alula/kernel/crash_report.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>

namespace alula::kernel {
namespace {

// Two slots and an index: a new activity is written into the slot not in use and then
// published, so a signal arriving mid-update reads a whole (old or new) text.
struct ActivitySlot {
  char text[kCrashActivityBytes];
  std::size_t length;
};
ActivitySlot g_slots[2] = {{"while running alula", 19}, {"", 0}};
std::atomic<int> g_current{0};

constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

// strsignal() is not async-signal-safe: the names of the signals handled, fixed.
const char* signal_name(int sig) noexcept {
  switch (sig) {
    case SIGSEGV:
      return "Segmentation fault";
    case SIGBUS:
      return "Bus error";
    case SIGFPE:
      return "Floating point exception";
    case SIGILL:
      return "Illegal instruction";
    case SIGABRT:
      return "Aborted";
    default:
      return "fatal signal";
  }
}

// Appends to a fixed buffer, cutting what does not fit (keeps one byte for the '\0').
struct LineBuffer {
  char* out;
  std::size_t size;
  std::size_t length = 0;
  void add(const char* text, std::size_t n) noexcept {
    if (size == 0) return;
    const std::size_t room = size - 1 - length;
    const std::size_t k = std::min(n, room);
    std::memcpy(out + length, text, k);
    length += k;
    out[length] = '\0';
  }
  void add(const char* text) noexcept { add(text, std::strlen(text)); }
  void add(int value) noexcept {
    char digits[16];
    std::size_t n = 0;
    unsigned v =
        value < 0 ? 0u - static_cast<unsigned>(value) : static_cast<unsigned>(value);
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 && n < sizeof digits);
    if (value < 0) add("-", 1);
    while (n > 0) add(&digits[--n], 1);
  }
};

void on_fatal_signal(int sig) {
  char line[kCrashActivityBytes + 128];
  const std::size_t n = format_crash_line(sig, line, sizeof line);
  for (std::size_t done = 0; done < n;) {
    const ssize_t w = ::write(STDERR_FILENO, line + done, n - done);
    if (w <= 0) break;
    done += static_cast<std::size_t>(w);
  }
  // Die of the same signal: the default action, raised again. It is blocked while this
  // handler runs, so it is delivered on return (a faulting instruction would also fault
  // again on return and meet the default action).
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

// The handler's own stack: 64 KiB, a static array (SIGSTKSZ is no longer a constant
// in glibc, and the handler needs ~ 2 KB for its line buffer).
alignas(16) char g_alt_stack[64 * 1024];

}  // namespace

std::size_t format_crash_line(int sig, char* out, std::size_t size) noexcept {
  LineBuffer b{out, size};
  const ActivitySlot& a = g_slots[g_current.load(std::memory_order_acquire)];
  b.add("alula: crashed (signal ");
  b.add(sig);
  b.add(", ");
  b.add(signal_name(sig));
  b.add(") ");
  b.add(a.text, a.length);
  // The newline even when the text was cut, so the line stays one line.
  if (b.length + 1 >= size && b.length > 0) --b.length;
  b.add("\n", 1);
  return b.length;
}

void set_crash_activity(std::string_view what) {
  const int next = 1 - g_current.load(std::memory_order_relaxed);
  ActivitySlot& s = g_slots[next];
  s.length = std::min(what.size(), kCrashActivityBytes - 1);
  std::memcpy(s.text, what.data(), s.length);
  s.text[s.length] = '\0';
  g_current.store(next, std::memory_order_release);
}

CrashActivity::CrashActivity(std::string_view what) {
  const ActivitySlot& s = g_slots[g_current.load(std::memory_order_acquire)];
  previous_length_ = s.length;
  std::memcpy(previous_, s.text, s.length);
  set_crash_activity(what);
}

CrashActivity::~CrashActivity() {
  set_crash_activity(std::string_view(previous_, previous_length_));
}

OutOfMemory::OutOfMemory(std::string_view phase) noexcept {
  LineBuffer b{text_, sizeof text_};
  b.add("out of memory ");
  b.add(phase.data(), phase.size());
}

std::string out_of_memory_message(const std::bad_alloc& e) {
  if (const auto* named = dynamic_cast<const OutOfMemory*>(&e)) return named->what();
  const ActivitySlot& a = g_slots[g_current.load(std::memory_order_acquire)];
  return "out of memory " + std::string(a.text, a.length);
}

void install_crash_handler() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  stack_t ss{};
  ss.ss_sp = g_alt_stack;
  ss.ss_size = sizeof g_alt_stack;
  ::sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_handler = &on_fatal_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_ONSTACK;
  for (const int sig : kSignals) ::sigaction(sig, &sa, nullptr);
}

}  // namespace alula::kernel
