// The commands of the `alula` tool, as library functions (the CLI and the tests call
// these). Each returns the process exit code; errors are one line on the logger.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "alula/kernel/checkpoint.hpp"

namespace alula::kernel {

struct RunOptions {
  std::string config;
  std::filesystem::path output_dir;    // empty: ./out/<config stem>
  std::vector<std::string> overrides;  // "/json/pointer=value"
  int threads = 0;                     // assembly threads; 0: OpenMP's default
  // Checkpoints (docs/output.md): "X" every X of simulated time (or lambda), "Nsteps"
  // every N accepted steps; empty: none.
  std::string checkpoint_every;
  bool restart_at_checkpoints = false;
  // `alula run --resume DIR`: continue the run in DIR from its checkpoint (the config
  // and overrides are the ones its summary.json records).
  std::filesystem::path resume;
};

// "0.05" -> every 0.05 of the abscissa, "200steps" -> every 200 steps; KernelError
// naming the option otherwise.
CheckpointPolicy parse_checkpoint_every(const std::string& text, bool restart);

int command_run(const RunOptions& o);
int command_validate(const RunOptions& o);
int command_plugins();
// `alula describe TYPE | --all [--format text|markdown]`: a type's doc, parameters and
// example; --all every type on the search path (the markdown of the in-tree plugins is
// docs/reference/types.md, generated at build time and compared in CI).
struct DescribeOptions {
  std::string type;
  bool all = false;
  std::string format = "text";
};
int command_describe(const DescribeOptions& o);
int command_schema();
// `alula conformance` is in conformance.hpp (command_conformance).

}  // namespace alula::kernel
