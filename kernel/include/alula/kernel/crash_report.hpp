// A fatal signal (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) in `alula` ends with one line
// on stderr saying what was running, e.g.
//   alula: crashed (signal 11, Segmentation fault) while loading plugin /p/libx.so
//   alula: crashed (signal 6, Aborted) in create of instance 'w' (type t, plugin /p.so)
// and then dies of the same signal (default action re-raised), so a parent still sees
// the signal. Plugins run in-process for `run`, `validate` and `plugins`: the line names
// the plugin whose code crashed where the kernel knows it (the loader and instance
// creation set the activity; the command sets a fallback such as "while running the
// analysis").
#pragma once

#include <cstddef>
#include <new>
#include <string>
#include <string_view>
#include <utility>

namespace alula::kernel {

// Longest activity text kept (longer ones are cut): the crash line is written from a
// fixed buffer, no allocation in the handler.
inline constexpr std::size_t kCrashActivityBytes = 1024;

// Installs the handler for the five signals, on an alternate stack (a stack overflow is
// a SIGSEGV with no stack left to run a handler on). Idempotent.
void install_crash_handler();

// Sets the activity the crash line names ("while ..." or "in ..."), cut to
// kCrashActivityBytes - 1 bytes.
void set_crash_activity(std::string_view what);

// The crash line for signal sig and the current activity, newline-terminated, into out
// (at most size bytes, always terminated if size > 0); returns its length. Async-signal-
// safe: the handler calls it.
std::size_t format_crash_line(int sig, char* out, std::size_t size) noexcept;

// The activity for the lifetime of a scope; the previous one comes back after it.
class CrashActivity {
 public:
  explicit CrashActivity(std::string_view what);
  ~CrashActivity();
  CrashActivity(const CrashActivity&) = delete;
  CrashActivity& operator=(const CrashActivity&) = delete;

 private:
  char previous_[kCrashActivityBytes];
  std::size_t previous_length_ = 0;
};

// A std::bad_alloc that says what was being built: what() is "out of memory while
// building mesh /meshes/plate" (a bare std::bad_alloc says "std::bad_alloc"). The text
// is kept in a fixed buffer: constructing it allocates nothing.
class OutOfMemory : public std::bad_alloc {
 public:
  explicit OutOfMemory(std::string_view phase) noexcept;
  const char* what() const noexcept override { return text_; }

 private:
  char text_[kCrashActivityBytes + 32];
};

// fn(), with a std::bad_alloc from it rethrown as OutOfMemory(phase) (phase: "while
// ..."); an OutOfMemory from a narrower phase inside passes through unchanged.
template <class Fn>
decltype(auto) naming_out_of_memory(std::string_view phase, Fn&& fn) {
  try {
    return std::forward<Fn>(fn)();
  } catch (const OutOfMemory&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw OutOfMemory(phase);
  }
}

// The one-line message of a std::bad_alloc caught by a command: an OutOfMemory's own,
// otherwise "out of memory " + the current activity ("while running the analysis").
std::string out_of_memory_message(const std::bad_alloc& e);

}  // namespace alula::kernel
