// The child side: load one plugin and either list its types or run one check, writing
// the report line(s) on the report descriptor. Nothing here is shielded from the plugin:
// a crash ends this process, and the parent reports it.
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <iostream>

#include "alula/kernel/conformance.hpp"
#include "alula/kernel/loader.hpp"
#include "checks.hpp"
#include "fixture.hpp"
#include "report.hpp"

namespace alula::kernel {
namespace {

void write_all(int fd, const std::string& text) {
  if (fd == 1) {
    std::cout << text << std::flush;
    return;
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::string listing(const ConformanceChildArgs& a, int& code) {
  using namespace conformance;
  try {
    Loader loader;
    loader.check_declarations(false);  // the `declarations` check reports them per type
    const LoadedPlugin& p =
        loader.load(resolve_plugin(a.plugin, std::filesystem::current_path()));
    const alula_manifest& m = *p.manifest;
    std::string detail =
        "ABI " + std::to_string(m.abi_major) + "." + std::to_string(m.abi_minor) + ", " +
        std::to_string(m.n_types) + " types, version " +
        (m.plugin_version != nullptr ? m.plugin_version : "?") + ", " + p.path;
    for (const auto& w : p.warnings) detail += "; " + w;
    std::string text =
        format_line({Status::Pass, m.plugin_name != nullptr ? m.plugin_name : p.path,
                     "manifest", detail}) +
        "\n";
    text += "ABI " + std::to_string(m.abi_major) + "." + std::to_string(m.abi_minor) +
            "\nVERSION " + (m.plugin_version != nullptr ? m.plugin_version : "?") + "\n";
    for (alula_index i = 0; i < m.n_types; ++i)
      text += "TYPE " + std::string(m.types[i].name) + " " +
              std::to_string(m.types[i].kind) + "\n";
    code = 0;
    return text;
  } catch (const std::exception& ex) {
    code = 1;
    return format_line({Status::Fail, a.plugin, "manifest", ex.what()}) + "\n";
  }
}

conformance::CheckResult one_check(const ConformanceChildArgs& a) {
  using namespace conformance;
  CheckResult r{Status::Fail, a.type, a.check, ""};
  const char* hint = nullptr;
  try {
    const CheckInfo* c = find_check(a.check);
    if (c == nullptr) {
      r.detail = "unknown check '" + a.check + "'";
      return r;
    }
    Loader loader;
    loader.check_declarations(false);  // the `declarations` check reports them per type
    Registry registry;
    registry.add(loader.load(resolve_plugin(a.plugin, std::filesystem::current_path())));
    const TypeEntry* e = registry.find(a.type);
    if (e == nullptr) {
      r.detail = "plugin " + a.plugin + " has no type '" + a.type + "'";
      return r;
    }
    if (!a.params.empty()) set_params_override(a.type, parse_params_override(a.params));
    hint = c->hint;
    const Outcome o = c->fn(*e, a.seed);
    r.status = o.status;
    r.detail = o.detail;
    r.measured = o.measured;
    r.limit = o.limit;
  } catch (const CompanionUnavailable& ex) {
    r.status = Status::Skip;
    r.detail = ex.what();
  } catch (const std::exception& ex) {
    r.status = Status::Fail;
    r.detail = ex.what();
    // declarations and create fail by the kernel's refusal; the others here by a hook
    // that refused or threw.
    if (a.check != "declarations" && a.check != "create") hint = kHookErrorHint;
  } catch (...) {
    r.status = Status::Fail;
    r.detail = "unknown exception";
    hint = kHookErrorHint;
  }
  if (r.status == Status::Fail && hint != nullptr)
    r.detail += std::string("; usually: ") + hint;
  return r;
}

}  // namespace

int run_conformance_child(const ConformanceChildArgs& a) {
  if (a.list) {
    int code = 1;
    write_all(a.report_fd, listing(a, code));
    return code;
  }
  const conformance::CheckResult r = one_check(a);
  write_all(a.report_fd,
            conformance::format_line(r) + "\n" +
                (a.report_fd == 1 ? "" : conformance::figure_line(r) + "\n"));
  return r.status == conformance::Status::Fail ? 1 : 0;
}

}  // namespace alula::kernel
