#include "alula/kernel/run.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "alula/config/error.hpp"
#include "alula/config/format.hpp"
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

namespace {

std::string range_text(const alula_param_decl& p) {
  if (!std::isfinite(p.min) && !std::isfinite(p.max)) return "";
  std::ostringstream o;
  o << (p.min_exclusive ? "(" : "[") << config::short_number(p.min) << ", "
    << config::short_number(p.max) << (p.max_exclusive ? ")" : "]");
  return o.str();
}

std::string unit_text(const alula_param_decl& p) {
  return p.unit != nullptr && p.unit[0] != '\0' && std::string(p.unit) != "-" ? p.unit
                                                                              : "";
}

std::string default_text(const alula_param_decl& p) {
  if (p.required) return "required";
  if (p.default_json != nullptr) return std::string("default ") + p.default_json;
  return "optional";
}

void describe_text(const TypeEntry& e, std::ostream& out) {
  const alula_type_decl& d = *e.decl;
  out << d.name << " — " << kind_name(d.kind) << " (plugin " << e.plugin->path << ")\n\n"
      << d.doc << "\n\nParameters:\n";
  for (alula_index i = 0; i < d.n_params; ++i) {
    const alula_param_decl& p = d.params[i];
    out << "  " << p.name << " (" << param_type_name(p.type);
    if (!unit_text(p).empty()) out << ", " << unit_text(p);
    out << ") " << default_text(p);
    if (!range_text(p).empty()) out << " in " << range_text(p);
    if (p.choices != nullptr) out << " one of " << p.choices;
    if (p.length > 0) out << " length " << p.length;
    out << "\n      " << p.doc << "\n";
  }
  if (d.example_json != nullptr) out << "\nExample:\n  " << d.example_json << "\n";
}

// A markdown table cell: no newline, '|' escaped.
std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

// One type as markdown: the heading, the plugin by name (not by path: the reference is
// the same on every machine), the doc, a table of the parameters, the example.
void describe_markdown(const TypeEntry& e, std::ostream& out) {
  const alula_type_decl& d = *e.decl;
  const alula_manifest& m = *e.plugin->manifest;
  out << "### `" << d.name << "`\n\n"
      << "*" << kind_name(d.kind) << ", plugin `"
      << (m.plugin_name != nullptr ? m.plugin_name : "?") << "`*\n\n"
      << d.doc << "\n\n";
  if (d.n_params > 0) {
    out << "| parameter | type | unit | default | range or choices | description |\n"
           "|---|---|---|---|---|---|\n";
    for (alula_index i = 0; i < d.n_params; ++i) {
      const alula_param_decl& p = d.params[i];
      std::string range = range_text(p);
      if (p.choices != nullptr) range = p.choices;
      if (p.length > 0)
        range += (range.empty() ? "" : ", ") + std::string("length ") +
                 std::to_string(p.length);
      out << "| `" << p.name << "` | " << param_type_name(p.type) << " | "
          << cell(unit_text(p)) << " | " << cell(default_text(p)) << " | " << cell(range)
          << " | " << cell(p.doc != nullptr ? p.doc : "") << " |\n";
    }
    out << "\n";
  } else {
    out << "No parameters.\n\n";
  }
  if (d.example_json != nullptr) {
    std::string example;  // one line, runs of blanks collapsed
    for (char c : std::string(d.example_json)) {
      if (c == '\n' || c == '\t') c = ' ';
      if (c == ' ' && !example.empty() && example.back() == ' ') continue;
      example += c;
    }
    out << "Example: `" << example << "`\n\n";
  }
}

}  // namespace

int command_describe(const DescribeOptions& o) {
  return guarded([&] {
    Loader loader;
    Registry registry;
    load_all(loader, registry);
    const bool md = o.format == "markdown";
    if (!o.all) {
      const TypeEntry* e = registry.find(o.type);
      if (e == nullptr)
        throw KernelError("unknown type '" + o.type + "'; " +
                          config::suggest(o.type, registry.names(), "type"));
      md ? describe_markdown(*e, std::cout) : describe_text(*e, std::cout);
      return 0;
    }
    if (md)
      std::cout
          << "# Type reference\n\n"
             "Every type of the in-tree plugins, generated from their parameter "
             "declarations by `alula describe --all --format markdown` (CI checks "
             "that this file matches the code: `cmake --build build --target "
             "alula_type_reference` rewrites it). Kernel keys every instance "
             "object may hold besides its parameters: `type`, `label`, `comment`, "
             "`initial_internal` (not for constraints) and the generators "
             "`elements`, `for_each_node`, `along` ([config.md](../config.md)).\n\n";
    for (int kind = ALULA_KIND_CONTRIBUTION; kind <= ALULA_KIND_MAPPER; ++kind) {
      bool first = true;
      for (const auto& [name, e] : registry.types()) {
        if (e.decl->kind != kind) continue;
        if (first && md) {
          std::string heading = std::string(kind_name(kind)) + "s";
          heading[0] = static_cast<char>(heading[0] - 'a' + 'A');
          std::cout << "## " << heading << "\n\n";
        }
        if (!md && !first) std::cout << "\n";
        first = false;
        md ? describe_markdown(e, std::cout) : describe_text(e, std::cout);
      }
    }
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

}  // namespace alula::kernel
