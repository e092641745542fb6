// The kernel's logger (spdlog), writing to stderr.
#pragma once

#include <spdlog/spdlog.h>

namespace alula::kernel {

spdlog::logger& log();
// "trace", "debug", "info", "warn", "error", "off"; false if unknown.
bool set_log_level(const std::string& level);

}  // namespace alula::kernel
