#include "alula/kernel/run.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "alula/config/error.hpp"
#include "alula/config/names.hpp"
#include "alula/config/overrides.hpp"
#include "alula/config/source.hpp"
#include "alula/kernel/analysis.hpp"
#include "alula/kernel/analysis/static_settings.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/conformance.hpp"
#include "alula/kernel/crash_report.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/interrupt.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/output.hpp"
#include "alula/kernel/schema_document.hpp"
#include "alula/kernel/thread_count.hpp"
#include "alula/version.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace alula::kernel {
namespace {

config::Source load_config(const RunOptions& o, std::vector<std::string>& applied) {
  config::Source src = config::load_file(o.config);
  for (const auto& s : o.overrides) {
    config::apply_override(src, s);
    applied.push_back(s);
  }
  return src;
}

// Every error the tool reports ends here: one line, non-zero exit.
template <class Fn>
int guarded(Fn&& fn) {
  try {
    return fn();
  } catch (const config::ConfigError& e) {
    log().error("{}", e.what());
  } catch (const KernelError& e) {
    log().error("{}", e.what());
  } catch (const std::bad_alloc& e) {
    log().error("{}", out_of_memory_message(e));
  } catch (const std::exception& e) {
    log().error("{}", e.what());
  }
  return 1;
}

}  // namespace

CheckpointPolicy parse_checkpoint_every(const std::string& text, bool restart) {
  CheckpointPolicy p;
  p.restart = restart;
  if (text.empty()) return p;
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  unit.erase(0, unit.find_first_not_of(' '));
  if (used == 0 || !(v > 0.0) || !std::isfinite(v) || (unit != "" && unit != "steps"))
    throw KernelError("--checkpoint-every '" + text +
                      "': expected a positive simulated time (or load parameter), e.g. "
                      "0.05, or a step count, e.g. 200steps");
  if (unit == "steps") {
    if (v != std::floor(v) || v > 1e15)
      throw KernelError("--checkpoint-every '" + text +
                        "': a step count is a whole number");
    p.every_steps = static_cast<long long>(v);
  } else {
    p.every = v;
  }
  return p;
}

namespace {

// The run `alula run --resume DIR` continues: its config (absolute path) and overrides
// from DIR/summary.json, and the checkpoint policy it ran with unless given again.
RunOptions resumed_options(const RunOptions& o) {
  const fs::path summary = o.resume / "summary.json";
  std::ifstream in(summary);
  if (!in)
    throw KernelError("cannot resume " + o.resume.string() + ": no summary.json there");
  const json s = json::parse(in, nullptr, false);
  if (!s.is_object() || !s.contains("config_file") || !s["config_file"].is_string())
    throw KernelError("cannot resume " + o.resume.string() + ": " + summary.string() +
                      " is not an Alula run's (no config_file)");
  RunOptions r = o;
  r.config = s["config_file"].get<std::string>();
  r.overrides.clear();
  for (const auto& v : s.value("overrides", json::array())) r.overrides.push_back(v);
  r.output_dir = o.resume;
  if (r.checkpoint_every.empty()) r.checkpoint_every = s.value("checkpoint_every", "");
  if (!r.restart_at_checkpoints)
    r.restart_at_checkpoints = s.value("restart_at_checkpoints", false);
  return r;
}

// The checkpoint's analysis name: the kind of state it holds.
std::string checkpoint_kind(const BuiltModel& b) {
  if (b.analysis.type == "dynamic")
    return b.analysis.get<DynamicSettings>().integrator ==
                   DynamicSettings::Integrator::GeneralizedAlpha
               ? "dynamic/generalized_alpha"
               : "dynamic/ida";
  return b.analysis.type;
}

}  // namespace

int command_run(const RunOptions& given) {
  return guarded([&] {
    const RunOptions o = given.resume.empty() ? given : resumed_options(given);
    const bool resuming = !given.resume.empty();
    const auto t0 = std::chrono::steady_clock::now();
    const CheckpointPolicy policy =
        parse_checkpoint_every(o.checkpoint_every, o.restart_at_checkpoints);
    std::vector<std::string> applied;
    config::Source src = load_config(o, applied);
    const fs::path dir =
        o.output_dir.empty() ? fs::path("out") / fs::path(o.config).stem() : o.output_dir;
    prepare_output_directory(dir);
    if (!resuming)
      if (const std::size_t n = remove_previous_run(dir); n > 0)
        log().info("removed {} files of an earlier run from {}", n, dir.string());
    install_interrupt_handlers();

    json summary;
    summary["alula_version"] = ALULA_SDK_VERSION;
    summary["config"] = o.config;
    summary["config_file"] = fs::absolute(o.config).lexically_normal().string();
    summary["config_hash"] = fnv1a_hex(src.root.dump());
    summary["overrides"] = applied;
    if (policy.on()) {
      summary["checkpoint_every"] = o.checkpoint_every;
      summary["restart_at_checkpoints"] = policy.restart;
    }
    if (resuming) summary["resumed"] = true;
    // Written now as "running", so a run killed outright (SIGKILL, a crash) leaves a
    // summary that says it never ended.
    summary["status"] = "running";
    write_summary(dir, summary);
    bool summary_writable = true;
    auto finish = [&](const std::string& status) {
      summary["status"] = status;
      summary["wall_time_s"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      try {
        write_summary(dir, summary);
      } catch (...) {
        summary_writable = false;  // not tried again for the failure it causes
        throw;
      }
    };
    // A failure's reason goes to stderr first, then into summary.json if it can still
    // be written (a full disk may refuse that too: its error follows on stderr).
    auto failed = [&](const std::string& reason) {
      log().error("{}", reason);
      summary["reason"] = reason;
      if (summary_writable) {
        try {
          finish("failed");
        } catch (const std::exception& e) {
          log().error("{}", e.what());
        }
      }
      return 1;
    };
    try {
      Loader loader;
      Registry registry;
      load_plugins(src, loader, registry);
      json plugins = json::array();
      for (const auto& p : loader.plugins())
        plugins.push_back({{"name", p->manifest->plugin_name},
                           {"version", p->manifest->plugin_version},
                           {"path", p->path}});
      summary["plugins"] = plugins;
      BuiltModel b = build_model(src, registry);
      b.control.checkpoints = policy;
      b.control.config_hash = summary["config_hash"];
      if (policy.on() && b.analysis.type != "dynamic" && b.analysis.type != "static")
        throw KernelError(
            "--checkpoint-every: checkpoints are written by dynamic and static "
            "analyses (this config's is " +
            b.analysis.type + ")");
      if (policy.on() && b.analysis.type == "static" &&
          b.analysis.get<StaticSettings>().linear)
        throw KernelError(
            "--checkpoint-every: a linear static analysis is one solve, "
            "with nothing to continue from");
      if (resuming)
        b.control.resume =
            read_checkpoint(dir, b.control.config_hash, checkpoint_kind(b));
      const ThreadCount threads = choose_thread_count(o.threads, *b.model);
      summary["threads"] = threads.threads;
      summary["threads_source"] = threads.source;
      summary["analysis"] = b.analysis.type;
      summary["model"] = {{"nodes", b.model->nodes.size()},
                          {"instances", b.model->instances.size()}};
      const AnalysisResult r = run_analysis(b, dir);
      summary["statistics"] = r.statistics;
      summary["probes"] = r.final_probes;
      if (!r.details.is_null()) summary[b.analysis.type] = r.details;
      if (r.interrupted != 0) {
        if (policy.on())
          log().error(
              "{}; continue with: alula run --resume {} (from its last checkpoint)",
              r.reason, dir.string());
        else
          log().error("{}; the outputs in {} hold every row up to it", r.reason,
                      dir.string());
        summary["reason"] = r.reason;
        summary["where"] = r.where;
        finish("interrupted");
        return 128 + r.interrupted;  // the shell's convention for a signal's end
      }
      if (!r.ok) {
        summary["where"] = r.where;
        return failed(r.reason);
      }
      finish("ok");
      log().info("{} analysis finished; output in {}", b.analysis.type, dir.string());
      return 0;
    } catch (const std::bad_alloc& e) {
      summary["reason"] = out_of_memory_message(e);
      finish("failed");
      throw;
    } catch (const std::exception& e) {
      return failed(e.what());
    }
  });
}

int command_validate(const RunOptions& o) {
  return guarded([&] {
    std::vector<std::string> applied;
    config::Source src = load_config(o, applied);
    Loader loader;
    Registry registry;
    load_plugins(src, loader, registry);
    BuiltModel b = build_model(src, registry);
    std::cout << o.config << ": valid (" << b.model->nodes.size() << " nodes, "
              << b.model->instances.size() << " instances, analysis " << b.analysis.type
              << ")\n";
    return 0;
  });
}

namespace {

void load_all(Loader& loader, Registry& registry) {
  for (const auto& problem : loader.load_search_path())
    log().warn("skipped a plugin on the search path: {}", problem);
  for (const auto& p : loader.plugins()) registry.add(*p);
}

const char* param_type_name(int t) {
  switch (t) {
    case ALULA_PARAM_REAL:
      return "real";
    case ALULA_PARAM_INTEGER:
      return "integer";
    case ALULA_PARAM_BOOL:
      return "bool";
    case ALULA_PARAM_STRING:
      return "string";
    case ALULA_PARAM_ENUM:
      return "choice";
    case ALULA_PARAM_REAL_ARRAY:
      return "reals";
    case ALULA_PARAM_NODE:
      return "node";
    case ALULA_PARAM_NODE_LIST:
      return "nodes";
    case ALULA_PARAM_DRIVE:
      return "drive";
    case ALULA_PARAM_INSTANCE:
      return "instance";
    case ALULA_PARAM_JSON:
      return "json";
    default:
      return "?";
  }
}

}  // namespace

int command_plugins() {
  return guarded([&] {
    Loader loader;
    Registry registry;
    load_all(loader, registry);
    for (const auto& p : loader.plugins()) {
      const alula_manifest& m = *p->manifest;
      std::cout << m.plugin_name << " " << m.plugin_version << "  (" << p->path
                << ", ABI " << m.abi_major << "." << m.abi_minor << ", SDK "
                << m.sdk_version << ")\n";
      for (alula_index i = 0; i < m.n_types; ++i)
        std::cout << "  " << m.types[i].name << "  [" << kind_name(m.types[i].kind)
                  << "]\n";
    }
    if (loader.plugins().empty()) std::cout << "no plugins found on the search path\n";
    return 0;
  });
}

int command_describe(const std::string& type) {
  return guarded([&] {
    Loader loader;
    Registry registry;
    load_all(loader, registry);
    const TypeEntry* e = registry.find(type);
    if (e == nullptr)
      throw KernelError("unknown type '" + type + "'; " +
                        config::suggest(type, registry.names(), "type"));
    const alula_type_decl& d = *e->decl;
    std::cout << d.name << " — " << kind_name(d.kind) << " (plugin " << e->plugin->path
              << ")\n\n"
              << d.doc << "\n\nParameters:\n";
    for (alula_index i = 0; i < d.n_params; ++i) {
      const alula_param_decl& p = d.params[i];
      std::cout << "  " << p.name << " (" << param_type_name(p.type);
      if (p.unit != nullptr && p.unit[0] != '\0' && std::string(p.unit) != "-")
        std::cout << ", " << p.unit;
      std::cout << ")";
      if (p.required)
        std::cout << " required";
      else if (p.default_json != nullptr)
        std::cout << " default " << p.default_json;
      else
        std::cout << " optional";
      if (std::isfinite(p.min) || std::isfinite(p.max)) {
        std::cout << " in " << (p.min_exclusive ? "(" : "[") << p.min << ", " << p.max
                  << (p.max_exclusive ? ")" : "]");
      }
      if (p.choices != nullptr) std::cout << " one of " << p.choices;
      if (p.length > 0) std::cout << " length " << p.length;
      std::cout << "\n      " << p.doc << "\n";
    }
    if (d.example_json != nullptr)
      std::cout << "\nExample:\n  " << d.example_json << "\n";
    return 0;
  });
}

int command_schema() {
  return guarded([&] {
    Loader loader;
    Registry registry;
    load_all(loader, registry);
    std::cout << config_schema(registry).dump(2) << "\n";
    return 0;
  });
}

int command_conformance(const std::vector<std::string>& targets,
                        const std::string& params) {
  return guarded([&] {
    ConformanceOptions o;
    o.params = params;
    return run_conformance(targets, o, std::cout);
  });
}

}  // namespace alula::kernel
