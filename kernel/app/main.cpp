// alula: the command line tool.
//   alula run CONFIG [-o OUTDIR] [--set /pointer=value ...] [--threads N]
//   alula validate CONFIG [--set ...]
//   alula plugins | describe TYPE | schema | conformance [PLUGIN.so|TYPE ...]
// Exit status 0 on success, 2 for a usage error, 1 for any other error; errors are one
// line on stderr (docs/cli.md). A fatal signal names what was running (crash_report.hpp).
#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "alula/kernel/conformance.hpp"
#include "alula/kernel/crash_report.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/run.hpp"
#include "alula/kernel/sweep.hpp"
#include "alula/kernel/thread_count.hpp"
#include "alula/version.hpp"
#ifdef ALULA_WITH_MPI
#include "mpi_engine.hpp"
#endif

namespace {

// The documented exit status of a usage error (CLI11's own codes are 100-ish and vary
// by error kind).
constexpr int kUsageError = 2;

// --threads: a whole number 1..kMaxThreads, said as such (CLI::PositiveNumber printed
// its range up to DBL_MAX, and a count past what libgomp can start crashed inside it).
CLI::Validator thread_count_range() {
  using alula::kernel::kMaxThreads;
  return CLI::Validator(
      [](std::string& text) -> std::string {
        int n = 0;
        const char* end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, n);
        if (ec == std::errc() && p == end && n >= 1 && n <= kMaxThreads) return {};
        return "expected a whole number of threads from 1 to " +
               std::to_string(kMaxThreads) + ", got '" + text + "'";
      },
      "1.." + std::to_string(kMaxThreads));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace alula::kernel;
  CLI::App app{"Alula: multibody simulation kernel for flexible flapping wings"};
  app.set_version_flag("--version", ALULA_SDK_VERSION);
  app.require_subcommand(1);
  std::string level = "info";
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off")
      ->default_val("info");

  RunOptions ro;
  std::string outdir;
  auto* run = app.add_subcommand("run", "run the analysis of a config");
  run->add_option("config", ro.config, "config file (JSON; not with --resume)");
  run->add_option("-o,--output", outdir, "output directory (default out/<config stem>)");
  run->add_option("--set", ro.overrides, "override a value: /json/pointer=value")
      ->take_all();
  run->add_option("--checkpoint-every", ro.checkpoint_every,
                  "write a checkpoint every X of simulated time, or of the load "
                  "parameter's travel in statics (or Nsteps steps): resume with --resume "
                  "OUTDIR (docs/output.md)");
  run->add_flag("--restart-at-checkpoints", ro.restart_at_checkpoints,
                "restart the integrator at each checkpoint as a resumed run does (to "
                "compare the two exactly)");
  std::string resume_dir;
  run->add_option("--resume", resume_dir,
                  "continue the run in this output directory from its last checkpoint");
  run->add_option(
         "--threads", ro.threads,
         "assembly threads (default: OMP_NUM_THREADS, else automatic: docs/cli.md)")
      ->check(thread_count_range());

  auto* validate = app.add_subcommand("validate", "validate a config without running it");
  validate->add_option("config", ro.config, "config file (JSON)")->required();
  validate->add_option("--set", ro.overrides, "override a value: /json/pointer=value")
      ->take_all();

  auto* plugins = app.add_subcommand("plugins", "list the plugins on the search path");
  auto* describe = app.add_subcommand("describe", "describe a type and its parameters");
  DescribeOptions dopt;
  describe->add_option("type", dopt.type, "type name");
  describe->add_flag("--all", dopt.all,
                     "every type on the search path, by kind and name");
  describe->add_option("--format", dopt.format, "text (default) or markdown")
      ->check(CLI::IsMember({"text", "markdown"}));
  auto* schema = app.add_subcommand("schema", "print the JSON Schema of configs");
  alula::kernel::sweep::Options so;
  std::string sweep_out, sweep_collect;
  auto* sweep = app.add_subcommand(
      "sweep", "a parameter study: one alula run per case, one table (docs/sweeps.md)");
  sweep->add_option("sweep", so.sweep_file, "sweep file (JSON)");
  sweep->add_option("-o,--output", sweep_out, "output directory (default out/<sweep>)");
  sweep
      ->add_option("--workers", so.workers,
                   "local engine: cases at a time (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  sweep
      ->add_option("--case-index", so.case_index,
                   "run this case only (job arrays; default SLURM_ARRAY_TASK_ID if set)")
      ->check(CLI::NonNegativeNumber);
  sweep->add_option("--collect", sweep_collect,
                    "build DIR/sweep.csv from the case directories, run nothing");
  std::vector<std::string> targets;
  auto* conformance = app.add_subcommand("conformance", "run the conformance checks");
  conformance->add_option("targets", targets,
                          "plugin files or type names (default: all)");
  ConformanceOptions conformance_options;
  conformance->add_option("--params", conformance_options.params,
                          "JSON object merged over each type's example parameters "
                          "(check a variant)");
  conformance
      ->add_option("--report", conformance_options.report,
                   "also write the results to FILE.json (JSON) or FILE.xml (JUnit XML)")
      ->check(CLI::Validator(
          [](std::string& f) -> std::string { return unknown_conformance_report(f); },
          "FILE.json|FILE.xml"));
  conformance
      ->add_option("--checks", conformance_options.checks,
                   "run only these checks (comma-separated names; --list-checks)")
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& c) -> std::string { return unknown_conformance_check(c); },
          "CHECK"));
  std::string conformance_kind_word;
  conformance
      ->add_option("--kind", conformance_kind_word, "check only the types of this kind")
      ->check(CLI::IsMember(conformance_kind_words()));
  bool list_checks = false;
  conformance->add_flag("--list-checks", list_checks,
                        "print every check with what it verifies, and exit");
  // One conformance check in its own process, started by `conformance` (hidden).
  ConformanceChildArgs child;
  auto* conformance_child = app.add_subcommand("conformance-child", "");
  conformance_child->group("");
  conformance_child->add_option("--plugin", child.plugin)->required();
  conformance_child->add_flag("--list", child.list);
  conformance_child->add_option("--type", child.type);
  conformance_child->add_option("--check", child.check);
  conformance_child->add_option("--seed", child.seed);
  conformance_child->add_option("--params", child.params);
  conformance_child->add_option("--report-fd", child.report_fd);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Prints help or the version on stdout (status 0), an error and the hint on stderr.
    return app.exit(e) == 0 ? 0 : kUsageError;
  }
  if (!set_log_level(level)) {
    std::cerr << "alula: unknown --log-level '" << level
              << "' (expected trace, debug, info, warn, error or off)\n";
    return kUsageError;
  }
  ro.output_dir = outdir;
  // A conformance child dies of its signal unannounced: its parent reports it.
  if (!*conformance_child) install_crash_handler();
  if (*run) set_crash_activity("while running the analysis");
  if (*validate) set_crash_activity("while validating the config");
  if (*plugins) set_crash_activity("while listing the plugins");
  if (*describe) set_crash_activity("while describing type " + dopt.type);
  if (*schema) set_crash_activity("while writing the schema");
  if (*sweep) set_crash_activity("while running a sweep");
  if (*conformance) set_crash_activity("while running the conformance checks");
  if (*run) {
    ro.resume = resume_dir;
    if (resume_dir.empty() == ro.config.empty()) {
      std::cerr << "config is required (or --resume OUTDIR instead, not both)\n"
                   "Run with --help for more information.\n";
      return kUsageError;
    }
    return command_run(ro);
  }
  if (*validate) return command_validate(ro);
  if (*plugins) return command_plugins();
  if (*describe) {
    if (dopt.all == !dopt.type.empty()) {
      std::cerr << "describe: give a type name or --all (not both)\n"
                   "Run with --help for more information.\n";
      return kUsageError;
    }
    return command_describe(dopt);
  }
  if (*schema) return command_schema();
  if (*sweep) {
    so.output_dir = sweep_out;
    so.collect = sweep_collect;
    if (so.collect.empty() == so.sweep_file.empty()) {
      std::cerr << "sweep: give a sweep file, or --collect DIR (not both)\n"
                   "Run with --help for more information.\n";
      return kUsageError;
    }
    if (so.case_index < 0)
      if (const char* id = std::getenv("SLURM_ARRAY_TASK_ID")) {
        long v = -1;
        const auto [p, ec] = std::from_chars(id, id + std::strlen(id), v);
        if (ec != std::errc() || *p != '\0' || v < 0) {
          std::cerr << "sweep: SLURM_ARRAY_TASK_ID='" << id << "' is not a case index\n";
          return kUsageError;
        }
        so.case_index = v;
      }
#ifdef ALULA_WITH_MPI
    if (alula::app::under_mpirun()) return alula::app::run_sweep_under_mpi(so);
#endif
    return alula::kernel::sweep::command_sweep(so);
  }
  if (*conformance && list_checks) {
    list_conformance_checks(std::cout);
    return 0;
  }
  if (*conformance) {
    conformance_options.kind = conformance_kind(conformance_kind_word);
    return command_conformance(targets, conformance_options);
  }
  if (*conformance_child) return run_conformance_child(child);
  return kUsageError;
}
