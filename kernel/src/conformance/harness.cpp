// The parent side of `alula conformance`: finds the plugins, lists each one's types in a
// child (a plugin may crash in its static initialisers), runs every check of every type
// in a child of its own, and turns what each child reported, or how it died, into one
// report line.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "alula/config/names.hpp"
#include "alula/kernel/conformance.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/loader.hpp"
#include "alula/kernel/log.hpp"
#include "checks.hpp"
#include "fixture.hpp"
#include "process.hpp"
#include "report.hpp"
#include "report_files.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {
namespace {

using namespace conformance;

struct TypeLine {
  std::string name;
  int kind = 0;
};

struct Listing {
  std::string file;
  CheckResult manifest;
  std::string abi, version;  // from the child's ABI and VERSION lines
  std::vector<TypeLine> types;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string level_name() {
  switch (log().level()) {
    case spdlog::level::trace:
      return "trace";
    case spdlog::level::debug:
      return "debug";
    case spdlog::level::info:
      return "info";
    case spdlog::level::warn:
      return "warn";
    case spdlog::level::err:
    case spdlog::level::critical:
      return "error";
    default:
      return "off";
  }
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l))
    if (!l.empty()) out.push_back(l);
  return out;
}

class Parent {
 public:
  Parent(const ConformanceOptions& o, std::ostream& out) : opt_(o), out_(out) {}

  void emit(const CheckResult& r) {
    tally_.add(r.status);
    out_ << format_line(r) << "\n" << std::flush;
  }

  // The report's record of a plugin, made when its manifest line is emitted.
  PluginReport& plugin_report(const Listing& l) {
    for (PluginReport& p : report_.plugins)
      if (p.file == l.file) return p;
    PluginReport& p = report_.plugins.emplace_back();
    p.file = l.file;
    p.manifest = l.manifest;
    if (l.manifest.status == Status::Pass) p.name = l.manifest.subject;
    p.abi = l.abi;
    p.version = l.version;
    return p;
  }

  void emit_manifest(const Listing& l) {
    emit(l.manifest);
    plugin_report(l);
  }

  bool selected(const CheckInfo& c) const {
    return opt_.checks.empty() ||
           std::find(opt_.checks.begin(), opt_.checks.end(), c.name) != opt_.checks.end();
  }
  bool selected_kind(int kind) const { return opt_.kind == 0 || opt_.kind == kind; }

  // How a child ended, as a report line (the child's own when it ended normally).
  CheckResult judge(const ChildOutcome& o, const std::string& subject,
                    const std::string& check, const std::optional<CheckResult>& said) {
    CheckResult r{Status::Fail, subject, check, ""};
    const std::string last = last_line(o.output);
    const std::string tail = last.empty() ? "" : "; last output: " + last;
    const std::string reported =
        said ? " after reporting '" + format_line(*said).substr(0, 200) + "'" : "";
    if (!o.started) {
      r.detail = "could not start a child process: " + o.error;
    } else if (o.timed_out) {
      r.detail = "timed out (no result within " + num(opt_.timeout_seconds) +
                 " s; killed)" + reported + tail + "; usually: " + kTimeoutHint;
    } else if (o.signalled) {
      r.detail = "crashed (" + signal_text(o.signal) + ")" + reported + tail +
                 "; usually: " + kCrashHint + debug_hint(subject, check);
    } else if (!said) {
      r.detail = "exited with status " + std::to_string(o.exit_code) +
                 " without a report" + tail;
    } else if (o.exit_code != (said->status == Status::Fail ? 1 : 0)) {
      r.detail = "exited with status " + std::to_string(o.exit_code) + reported + tail;
    } else {
      r = *said;
    }
    return r;
  }

  // How to run the crashed check alone under a debugger.
  std::string debug_hint(const std::string& type, const std::string& check) const {
    if (check == "manifest" || current_file_.empty()) return "";
    return " (to debug: gdb --args alula conformance-child --plugin " + current_file_ +
           " --type " + type + " --check " + check + " --seed " +
           std::to_string(opt_.seed) +
           (opt_.params.empty() ? "" : " --params '" + opt_.params + "'") + ")";
  }

  std::vector<std::string> child_argv(const std::string& file) const {
    std::vector<std::string> argv{"alula",       "--log-level",
                                  level_name(),  "conformance-child",
                                  "--plugin",    file,
                                  "--seed",      std::to_string(opt_.seed),
                                  "--report-fd", std::to_string(kReportFd)};
    if (!opt_.params.empty()) {
      argv.push_back("--params");
      argv.push_back(opt_.params);
    }
    return argv;
  }

  Listing list(const std::string& file) {
    auto it = listings_.find(file);
    if (it != listings_.end()) return it->second;
    std::vector<std::string> argv = child_argv(file);
    argv.push_back("--list");
    const auto t0 = std::chrono::steady_clock::now();
    const ChildOutcome o = run_child(opt_.child_exe, argv, opt_.timeout_seconds);
    const double seconds = seconds_since(t0);
    Listing l;
    l.file = file;
    std::optional<CheckResult> said;
    for (const auto& line : lines_of(o.report)) {
      if (line.rfind("ABI ", 0) == 0) {
        l.abi = line.substr(4);
      } else if (line.rfind("VERSION ", 0) == 0) {
        l.version = line.substr(8);
      } else if (line.rfind("TYPE ", 0) == 0) {
        std::stringstream ss(line.substr(5));
        TypeLine t;
        ss >> t.name >> t.kind;
        if (!t.name.empty()) l.types.push_back(t);
      } else if (!said) {
        said = parse_line(line);
      }
    }
    l.manifest = judge(o, file, "manifest", said);
    l.manifest.seconds = seconds;
    if (l.manifest.status != Status::Pass) l.types.clear();
    return listings_[file] = l;
  }

  void run_type(const std::string& file, const TypeLine& t, PluginReport& plugin) {
    if (!selected_kind(t.kind)) return;
    TypeReport& tr = plugin.types.emplace_back();
    tr.name = t.name;
    tr.kind = t.kind;
    current_file_ = file;
    std::string blocked;
    for (const CheckInfo& c : all_checks()) {
      if ((c.kinds & kind_bit(t.kind)) == 0 || !selected(c)) continue;
      if (!blocked.empty()) {
        const CheckResult r{Status::Skip, t.name, c.name,
                            "not run: " + blocked + " failed"};
        emit(r);
        tr.checks.push_back(r);
        continue;
      }
      std::vector<std::string> argv = child_argv(file);
      for (const char* a : {"--type", t.name.c_str(), "--check", c.name})
        argv.push_back(a);
      const auto t0 = std::chrono::steady_clock::now();
      const ChildOutcome o = run_child(opt_.child_exe, argv, opt_.timeout_seconds);
      const double seconds = seconds_since(t0);
      // One report line, and the line of its figure.
      std::optional<CheckResult> said;
      int n_lines = 0;
      CheckResult figure;
      bool has_figure = false;
      for (const auto& line : lines_of(o.report)) {
        if (parse_figure_line(line, figure)) {
          has_figure = true;
          continue;
        }
        if (n_lines++ == 0) said = parse_line(line);
      }
      if (n_lines != 1) said.reset();
      if (said && (said->subject != t.name || said->check != c.name)) said.reset();
      if (said && has_figure) {
        said->measured = figure.measured;
        said->limit = figure.limit;
      }
      CheckResult r = judge(o, t.name, c.name, said);
      r.seconds = seconds;
      emit(r);
      tr.checks.push_back(r);
      const std::string name = c.name;
      if ((name == "declarations" || name == "create") && r.status == Status::Fail)
        blocked = name;
    }
  }

  void run_file(const std::string& file) {
    const Listing l = list(file);
    emit_manifest(l);
    PluginReport& p = plugin_report(l);
    for (const auto& t : l.types) run_type(l.file, t, p);
  }

  // Every libalula_*.so of the search path, in the loader's order.
  static std::vector<std::string> search_path_plugins() {
    std::vector<std::string> files;
    for (const auto& d : plugin_search_path()) {
      std::error_code ec;
      if (!fs::is_directory(d, ec)) continue;
      std::vector<fs::path> here;
      for (const auto& e : fs::directory_iterator(d, ec)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("libalula_", 0) == 0 && e.path().extension() == ".so")
          here.push_back(e.path());
      }
      std::sort(here.begin(), here.end());
      for (const auto& f : here) {
        const std::string c = fs::weakly_canonical(f, ec).string();
        if (std::find(files.begin(), files.end(), c) == files.end()) files.push_back(c);
      }
    }
    return files;
  }

  void run_type_name(const std::string& name) {
    std::vector<std::string> known;
    std::string unlisted;  // plugins whose types could not be listed
    int n_unlisted = 0;
    for (const auto& file : search_path_plugins()) {
      const Listing l = list(file);
      if (l.manifest.status != Status::Pass && n_unlisted++ == 0)
        unlisted = format_line(l.manifest).substr(6);
      for (const auto& t : l.types) {
        if (t.name != name) {
          known.push_back(t.name);
          continue;
        }
        if (std::find(announced_.begin(), announced_.end(), file) == announced_.end()) {
          emit_manifest(l);
          announced_.push_back(file);
        }
        run_type(file, t, plugin_report(l));
        return;
      }
    }
    std::string d = "unknown type; " + config::suggest(name, known, "type");
    if (n_unlisted > 0)
      d += " (" + std::to_string(n_unlisted) +
           " plugin(s) on the search path could not be listed; first: " + unlisted + ")";
    const CheckResult r{Status::Fail, name, "lookup", d};
    emit(r);
    report_.lookups.push_back(r);
  }

  int run(const std::vector<std::string>& targets) {
    const auto t0 = std::chrono::steady_clock::now();
    if (targets.empty())
      for (const auto& f : search_path_plugins()) run_file(f);
    for (const auto& t : targets) {
      const bool is_file = t.find('/') != std::string::npos ||
                           (t.size() > 3 && t.substr(t.size() - 3) == ".so");
      if (!is_file) {
        run_type_name(t);
        continue;
      }
      try {
        std::error_code ec;
        const fs::path p = resolve_plugin(t, fs::current_path());
        const fs::path c = fs::weakly_canonical(p, ec);
        run_file((ec ? p : c).string());
      } catch (const std::exception& ex) {
        Listing l;
        l.file = t;
        l.manifest = {Status::Fail, t, "manifest", ex.what()};
        emit_manifest(l);
      }
    }
    out_ << tally_.summary() << "\n";
    if (!opt_.report.empty()) {
      report_.tally = tally_;
      report_.seed = opt_.seed;
      report_.params = opt_.params;
      report_.seconds = seconds_since(t0);
      write_report(opt_.report, report_);
    }
    return tally_.failed == 0 && tally_.passed > 0 ? 0 : 1;
  }

 private:
  ConformanceOptions opt_;
  std::ostream& out_;
  Tally tally_;
  std::map<std::string, Listing> listings_;
  std::vector<std::string> announced_;
  RunReport report_;
  std::string current_file_;  // the plugin whose type is being checked
};

}  // namespace

std::vector<std::string> conformance_check_names() {
  std::vector<std::string> names;
  for (const auto& c : all_checks()) names.push_back(c.name);
  return names;
}

std::string unknown_conformance_check(const std::string& name) {
  if (find_check(name) != nullptr) return "";
  std::string all;
  for (const auto& c : all_checks())
    all += (all.empty() ? "" : ", ") + std::string(c.name);
  return "unknown check '" + name + "'; the checks are " + all;
}

std::string unknown_conformance_report(const std::string& file) {
  if (!report_format(file).empty()) return "";
  return "expected a file name ending in .json or .xml, got '" + file + "'";
}

void list_conformance_checks(std::ostream& out) {
  std::size_t w = 0;
  for (const auto& c : all_checks()) w = std::max(w, std::string(c.name).size());
  for (const auto& c : all_checks()) {
    const std::string name = c.name;
    out << name << std::string(w + 2 - name.size(), ' ') << c.summary << " ["
        << kinds_text(c.kinds) << "]\n";
  }
}

std::vector<std::string> conformance_kind_words() {
  std::vector<std::string> w;
  for (int k : {ALULA_KIND_CONTRIBUTION, ALULA_KIND_CONSTRAINT, ALULA_KIND_AERO_MODEL,
                ALULA_KIND_MAPPER})
    w.push_back(kind_word(k));
  return w;
}

int conformance_kind(const std::string& word) {
  return kind_from_word(word);
}

int command_conformance(const std::vector<std::string>& targets,
                        const ConformanceOptions& options) {
  try {
    return run_conformance(targets, options, std::cout);
  } catch (const std::exception& e) {
    log().error("{}", e.what());
  }
  return 1;
}

int run_conformance(const std::vector<std::string>& targets, std::ostream& out) {
  return run_conformance(targets, ConformanceOptions{}, out);
}

int run_conformance(const std::vector<std::string>& targets,
                    const ConformanceOptions& options, std::ostream& out) {
  ConformanceOptions o = options;
  if (const char* t = std::getenv("ALULA_CONFORMANCE_TIMEOUT")) {
    char* end = nullptr;
    const double v = std::strtod(t, &end);
    if (end == t || *end != '\0' || !(v > 0.0))
      throw KernelError("ALULA_CONFORMANCE_TIMEOUT='" + std::string(t) +
                        "': expected a positive number of seconds");
    o.timeout_seconds = v;
  }
  if (const char* s = std::getenv("ALULA_CONFORMANCE_SEED")) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0')
      throw KernelError("ALULA_CONFORMANCE_SEED='" + std::string(s) +
                        "': expected a non-negative integer");
    o.seed = v;
  }
  if (!o.params.empty()) parse_params_override(o.params);  // refused here, once
  return Parent(o, out).run(targets);
}

}  // namespace alula::kernel
