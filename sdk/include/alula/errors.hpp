// Errors a plugin throws; the SDK shim turns them into status codes with the message.
//   alula::Error        -> ALULA_FATAL        (the run stops with this message)
//   alula::Recoverable  -> ALULA_RECOVERABLE  (the solver retries: smaller step,
//   cut-back)
// Any other std::exception is fatal too; nothing else ever crosses the C boundary.
#pragma once

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "alula/abi.h"

namespace alula {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Recoverable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline void write_message(alula_message* msg, const char* text) {
  if (msg == nullptr) return;
  std::snprintf(msg->text, ALULA_MESSAGE_CAPACITY, "%s", text != nullptr ? text : "");
}

// Runs fn(); maps every exception onto a status and a message. The only place the
// SDK catches: every C entry point of every adapter goes through here.
template <class Fn>
alula_status guard(alula_message* msg, Fn&& fn) noexcept {
  try {
    fn();
    return ALULA_OK;
  } catch (const Recoverable& e) {
    write_message(msg, e.what());
    return ALULA_RECOVERABLE;
  } catch (const std::exception& e) {
    write_message(msg, e.what());
    return ALULA_FATAL;
  } catch (...) {
    write_message(msg, "unknown exception (not derived from std::exception)");
    return ALULA_FATAL;
  }
}

}  // namespace detail
}  // namespace alula
