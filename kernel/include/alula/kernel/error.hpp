// Kernel errors: one line, saying where (file and JSON pointer, or plugin and type)
// and what was expected. The command line prints what() and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace alula::kernel {

class KernelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A plugin refused or failed: names the file (and type, where known).
class PluginError : public KernelError {
 public:
  using KernelError::KernelError;
};

}  // namespace alula::kernel
