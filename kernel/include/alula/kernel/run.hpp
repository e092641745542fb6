// The commands of the `alula` tool, as library functions (the CLI and the tests call
// these). Each returns the process exit code; errors are one line on the logger.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace alula::kernel {

struct RunOptions {
  std::string config;
  std::filesystem::path output_dir;    // empty: ./out/<config stem>
  std::vector<std::string> overrides;  // "/json/pointer=value"
  int threads = 0;                     // assembly threads; 0: OpenMP's default
};

int command_run(const RunOptions& o);
int command_validate(const RunOptions& o);
int command_plugins();
int command_describe(const std::string& type);
int command_schema();
int command_conformance(const std::vector<std::string>& targets,
                        const std::string& params);

}  // namespace alula::kernel
