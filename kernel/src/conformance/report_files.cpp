#include "report_files.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "alula/kernel/error.hpp"
#include "alula/kernel/registry.hpp"
#include "alula/kernel/row_file.hpp"
#include "alula/version.hpp"
#include "checks.hpp"

namespace alula::kernel::conformance {
namespace {

using json = nlohmann::ordered_json;

json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json check_json(const CheckResult& c) {
  return {{"name", c.check},
          {"status", status_word(c.status)},
          {"measured", number_or_null(c.measured)},
          {"limit", number_or_null(c.limit)},
          {"message", c.detail},
          {"time", c.seconds}};
}

// Text valid in XML 1.0: invalid UTF-8 and control characters (other than tab and
// line breaks) become '?', and the five special characters entities.
std::string xml_text(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      switch (c) {
        case '&':
          out += "&amp;";
          break;
        case '<':
          out += "&lt;";
          break;
        case '>':
          out += "&gt;";
          break;
        case '"':
          out += "&quot;";
          break;
        case '\'':
          out += "&apos;";
          break;
        default:
          out += (c < 0x20 && c != '\t' && c != '\n' && c != '\r') ? '?'
                                                                   : static_cast<char>(c);
      }
      continue;
    }
    // A multi-byte sequence: copied only if well formed (no overlongs, no surrogates).
    const int n = c >= 0xF0 && c <= 0xF4   ? 4
                  : c >= 0xE0              ? 3
                  : c >= 0xC2 && c <= 0xDF ? 2
                                           : 0;
    bool ok = n > 0 && i + static_cast<std::size_t>(n) <= s.size();
    for (int k = 1; ok && k < n; ++k)
      ok =
          (static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]) & 0xC0) == 0x80;
    if (ok && n == 3) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      ok = !(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 >= 0xA0);
    }
    if (ok && n == 4) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      ok = !(c == 0xF0 && c1 < 0x90) && !(c == 0xF4 && c1 >= 0x90);
    }
    if (ok) {
      out.append(s, i, static_cast<std::size_t>(n));
      i += static_cast<std::size_t>(n);
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

struct Counts {
  int tests = 0, failures = 0, skipped = 0;
  double seconds = 0.0;
  void add(const CheckResult& c) {
    ++tests;
    failures += c.status == Status::Fail ? 1 : 0;
    skipped += c.status == Status::Skip ? 1 : 0;
    seconds += c.seconds;
  }
};

std::string suite_open(const std::string& name, const Counts& n) {
  return "  <testsuite name=\"" + xml_text(name) + "\" tests=\"" +
         std::to_string(n.tests) + "\" failures=\"" + std::to_string(n.failures) +
         "\" errors=\"0\" skipped=\"" + std::to_string(n.skipped) + "\" time=\"" +
         seconds_text(n.seconds) + "\">\n";
}

std::string property(const std::string& name, const std::string& value) {
  return "      <property name=\"" + xml_text(name) + "\" value=\"" + xml_text(value) +
         "\"/>\n";
}

std::string testcase(const std::string& classname, const CheckResult& c) {
  std::string s = "    <testcase classname=\"" + xml_text(classname) + "\" name=\"" +
                  xml_text(c.check) + "\" time=\"" + seconds_text(c.seconds) + "\"";
  if (c.status == Status::Pass)
    return s + ">\n      <system-out>" + xml_text(c.detail) +
           "</system-out>\n    </testcase>\n";
  if (c.status == Status::Skip)
    return s + ">\n      <skipped message=\"" + xml_text(c.detail) +
           "\"/>\n    </testcase>\n";
  return s + ">\n      <failure message=\"" + xml_text(c.detail) + "\" type=\"FAIL\">" +
         xml_text(c.detail) + "</failure>\n    </testcase>\n";
}

}  // namespace

std::string report_format(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") return "json";
  if (ext == ".xml") return "xml";
  return "";
}

std::string report_json(const RunReport& r) {
  json plugins = json::array();
  for (const PluginReport& p : r.plugins) {
    json types = json::array();
    for (const TypeReport& t : p.types) {
      json checks = json::array();
      for (const CheckResult& c : t.checks) checks.push_back(check_json(c));
      types.push_back(
          {{"type", t.name}, {"kind", kind_word(t.kind)}, {"checks", checks}});
    }
    plugins.push_back({{"plugin", p.name.empty() ? json(nullptr) : json(p.name)},
                       {"path", p.file},
                       {"abi", p.abi.empty() ? json(nullptr) : json(p.abi)},
                       {"version", p.version.empty() ? json(nullptr) : json(p.version)},
                       {"manifest", check_json(p.manifest)},
                       {"types", types}});
  }
  json lookups = json::array();
  for (const CheckResult& c : r.lookups)
    lookups.push_back({{"target", c.subject},
                       {"status", status_word(c.status)},
                       {"message", c.detail}});
  const json doc = {{"alula_version", ALULA_SDK_VERSION},
                    {"seed", r.seed},
                    {"params", r.params.empty() ? json(nullptr) : json(r.params)},
                    {"plugins", plugins},
                    {"lookups", lookups},
                    {"summary",
                     {{"passed", r.tally.passed},
                      {"failed", r.tally.failed},
                      {"skipped", r.tally.skipped}}},
                    {"time", r.seconds}};
  return doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string report_junit(const RunReport& r) {
  std::string body;
  Counts all;
  for (const PluginReport& p : r.plugins) {
    const std::string plugin = p.name.empty() ? p.file : p.name;
    // The plugin's own suite: its manifest.
    Counts m;
    m.add(p.manifest);
    all.add(p.manifest);
    body += suite_open(std::filesystem::path(p.file).filename().string(), m);
    body += "    <properties>\n" + property("path", p.file) + property("abi", p.abi) +
            property("version", p.version) + "    </properties>\n";
    body += testcase(plugin, p.manifest) + "  </testsuite>\n";
    for (const TypeReport& t : p.types) {
      Counts n;
      for (const CheckResult& c : t.checks) n.add(c);
      for (const CheckResult& c : t.checks) all.add(c);
      body += suite_open(t.name, n);
      body += "    <properties>\n" + property("plugin", plugin) +
              property("path", p.file) + property("kind", kind_word(t.kind)) +
              "    </properties>\n";
      for (const CheckResult& c : t.checks) body += testcase(plugin + "." + t.name, c);
      body += "  </testsuite>\n";
    }
  }
  if (!r.lookups.empty()) {
    Counts n;
    for (const CheckResult& c : r.lookups) n.add(c);
    for (const CheckResult& c : r.lookups) all.add(c);
    body += suite_open("lookup", n);
    for (const CheckResult& c : r.lookups) {
      CheckResult named = c;
      named.check = c.subject;
      body += testcase("lookup", named);
    }
    body += "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"alula "
         "conformance\" tests=\"" +
         std::to_string(all.tests) + "\" failures=\"" + std::to_string(all.failures) +
         "\" errors=\"0\" skipped=\"" + std::to_string(all.skipped) + "\" time=\"" +
         seconds_text(r.seconds) + "\">\n" + body + "</testsuites>\n";
}

void write_report(const std::string& path, const RunReport& r) {
  const std::string f = report_format(path);
  if (f.empty())
    throw KernelError("--report " + path +
                      ": expected a file name ending in .json or .xml");
  write_file_atomically(path, f == "json" ? report_json(r) : report_junit(r));
}

}  // namespace alula::kernel::conformance
