// The parent side of `alula conformance`: finds the plugins, lists each one's types in a
// child (a plugin may crash in its static initialisers), runs every check of every type
// in a child of its own, and turns what each child reported, or how it died, into one
// report line.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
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
  std::vector<TypeLine> types;
};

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
                 " s; killed)" + reported + tail;
    } else if (o.signalled) {
      r.detail = "crashed (" + signal_text(o.signal) + ")" + reported + tail;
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
    const ChildOutcome o = run_child(opt_.child_exe, argv, opt_.timeout_seconds);
    Listing l;
    l.file = file;
    std::optional<CheckResult> said;
    for (const auto& line : lines_of(o.report)) {
      if (line.rfind("TYPE ", 0) == 0) {
        std::stringstream ss(line.substr(5));
        TypeLine t;
        ss >> t.name >> t.kind;
        if (!t.name.empty()) l.types.push_back(t);
      } else if (!said) {
        said = parse_line(line);
      }
    }
    l.manifest = judge(o, file, "manifest", said);
    if (l.manifest.status != Status::Pass) l.types.clear();
    return listings_[file] = l;
  }

  void run_type(const std::string& file, const TypeLine& t) {
    std::string blocked;
    for (const CheckInfo& c : all_checks()) {
      if ((c.kinds & kind_bit(t.kind)) == 0) continue;
      if (!blocked.empty()) {
        emit({Status::Skip, t.name, c.name, "not run: " + blocked + " failed"});
        continue;
      }
      std::vector<std::string> argv = child_argv(file);
      for (const char* a : {"--type", t.name.c_str(), "--check", c.name})
        argv.push_back(a);
      const ChildOutcome o = run_child(opt_.child_exe, argv, opt_.timeout_seconds);
      const auto lines = lines_of(o.report);
      std::optional<CheckResult> said;
      if (lines.size() == 1) said = parse_line(lines[0]);
      if (said && (said->subject != t.name || said->check != c.name)) said.reset();
      const CheckResult r = judge(o, t.name, c.name, said);
      emit(r);
      const std::string name = c.name;
      if ((name == "declarations" || name == "create") && r.status == Status::Fail)
        blocked = name;
    }
  }

  void run_file(const std::string& file) {
    const Listing l = list(file);
    emit(l.manifest);
    for (const auto& t : l.types) run_type(l.file, t);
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
          emit(l.manifest);
          announced_.push_back(file);
        }
        run_type(file, t);
        return;
      }
    }
    std::string d = "unknown type; " + config::suggest(name, known, "type");
    if (n_unlisted > 0)
      d += " (" + std::to_string(n_unlisted) +
           " plugin(s) on the search path could not be listed; first: " + unlisted + ")";
    emit({Status::Fail, name, "lookup", d});
  }

  int run(const std::vector<std::string>& targets) {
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
        emit({Status::Fail, t, "manifest", ex.what()});
      }
    }
    out_ << tally_.summary() << "\n";
    return tally_.failed == 0 && tally_.passed > 0 ? 0 : 1;
  }

 private:
  ConformanceOptions opt_;
  std::ostream& out_;
  Tally tally_;
  std::map<std::string, Listing> listings_;
  std::vector<std::string> announced_;
};

}  // namespace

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
