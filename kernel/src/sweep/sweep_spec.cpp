#include "sweep_spec.hpp"

#include <cmath>
#include <cstdio>
#include <set>

#include "alula/config/error.hpp"
#include "alula/config/format.hpp"
#include "alula/config/source.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace alula::kernel::sweep {
namespace {

using config::Where;

const json& member(const json& o, const char* key) {
  static const json null;
  const auto it = o.find(key);
  return it == o.end() ? null : *it;
}

std::string string_of(const json& v, const Where& at, const char* what) {
  if (!v.is_string() || v.get_ref<const std::string&>().empty())
    at.fail(std::string("expected ") + what + " (a non-empty string), got " +
            config::describe(v));
  return v.get<std::string>();
}

double number_of(const json& v, const Where& at) {
  if (!v.is_number()) at.fail("expected a number, got " + config::describe(v));
  return v.get<double>();
}

// "range": {"from": a, "to": b, "count": n} (n >= 2, both ends included) or
// {"from": a, "to": b, "step": h}; the k-th value from an integer k, not a running sum.
std::vector<json> range_values(const json& r, const Where& at) {
  if (!r.is_object()) at.fail("expected {\"from\", \"to\", \"count\" or \"step\"}");
  for (auto it = r.begin(); it != r.end(); ++it)
    if (it.key() != "from" && it.key() != "to" && it.key() != "count" &&
        it.key() != "step")
      at.child(it.key()).fail("unknown key; a range has from, to and count or step");
  const double a = number_of(member(r, "from"), at.child("from"));
  const double b = number_of(member(r, "to"), at.child("to"));
  const json& count = member(r, "count");
  const json& step = member(r, "step");
  if (count.is_null() == step.is_null()) at.fail("give one of \"count\" and \"step\"");
  std::size_t n = 0;
  double h = 0.0;
  if (!count.is_null()) {
    if (!count.is_number_integer() || count.get<long long>() < 2 ||
        count.get<long long>() > 100000)
      at.child("count").fail("expected a whole number of values, 2 to 100000");
    n = count.get<std::size_t>();
    h = (b - a) / static_cast<double>(n - 1);
  } else {
    h = number_of(step, at.child("step"));
    if (!(h > 0.0) || !(b >= a))
      at.child("step").fail("a step is positive, with from <= to");
    n = static_cast<std::size_t>(std::floor((b - a) / h * (1.0 + 1e-12))) + 1;
    if (n > 100000) at.child("step").fail("more than 100000 values");
  }
  std::vector<json> v;
  for (std::size_t k = 0; k < n; ++k)
    v.push_back(k + 1 == n && !count.is_null() ? b : a + static_cast<double>(k) * h);
  return v;
}

Collect::Stat stat_of(const json& v, const Where& at) {
  const std::string s = v.is_null() ? "final" : string_of(v, at, "a statistic");
  if (s == "final") return Collect::Stat::Final;
  if (s == "mean") return Collect::Stat::Mean;
  if (s == "max") return Collect::Stat::Max;
  if (s == "min") return Collect::Stat::Min;
  if (s == "change") return Collect::Stat::Change;
  if (s == "rate") return Collect::Stat::Rate;
  at.fail("unknown statistic '" + s +
          "'; expected final, mean, max, min, change or rate");
}

}  // namespace

Spec spec_from_json(const json& j, const fs::path& file) {
  const Where root{file.string(), ""};
  if (!j.is_object()) root.fail("expected a sweep object");
  static const std::set<std::string> keys = {
      "alula_sweep", "title",   "comment",         "base", "parameters", "combine",
      "set",         "collect", "threads_per_case"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key()))
      root.child(it.key()).fail(
          "unknown key; a sweep has alula_sweep, title, base, parameters, combine, set, "
          "collect, threads_per_case");
  if (member(j, "alula_sweep") != 1) root.child("alula_sweep").fail("expected 1");
  Spec s;
  s.file = file;
  fs::path base = string_of(member(j, "base"), root.child("base"), "the base config");
  if (base.is_relative()) base = fs::absolute(file).parent_path() / base;
  s.base = base.lexically_normal();
  if (!fs::exists(s.base))
    root.child("base").fail("the base config " + s.base.string() + " does not exist");

  const json& ps = member(j, "parameters");
  const Where pw = root.child("parameters");
  if (!ps.is_array() || ps.empty()) pw.fail("expected a non-empty array of parameters");
  std::set<std::string> names;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Where at = pw.child(i);
    const json& p = ps[i];
    if (!p.is_object()) at.fail("expected {\"pointer\", \"values\" or \"range\"}");
    Parameter par;
    par.pointer = string_of(member(p, "pointer"), at.child("pointer"), "a JSON pointer");
    if (par.pointer[0] != '/') at.child("pointer").fail("a JSON pointer starts with '/'");
    par.name = member(p, "name").is_null()
                   ? par.pointer
                   : string_of(member(p, "name"), at.child("name"), "a column name");
    if (!names.insert(par.name).second) at.child("name").fail("duplicate column name");
    const json& values = member(p, "values");
    const json& range = member(p, "range");
    if (values.is_null() == range.is_null())
      at.fail("give one of \"values\" and \"range\"");
    if (!values.is_null()) {
      if (!values.is_array() || values.empty())
        at.child("values").fail("expected a non-empty array of values");
      par.values.assign(values.begin(), values.end());
    } else {
      par.values = range_values(range, at.child("range"));
    }
    s.parameters.push_back(std::move(par));
  }
  const json& combine = member(j, "combine");
  if (!combine.is_null()) {
    const std::string c = string_of(combine, root.child("combine"), "grid or zip");
    if (c != "grid" && c != "zip")
      root.child("combine").fail("expected \"grid\" or \"zip\"");
    s.grid = c == "grid";
  }
  if (!s.grid)
    for (std::size_t i = 1; i < s.parameters.size(); ++i)
      if (s.parameters[i].values.size() != s.parameters[0].values.size())
        pw.child(i).fail("zipped parameters have one length: " +
                         std::to_string(s.parameters[i].values.size()) +
                         " values, the first has " +
                         std::to_string(s.parameters[0].values.size()));
  const json& set = member(j, "set");
  if (!set.is_null()) {
    if (!set.is_array())
      root.child("set").fail("expected an array of \"/pointer=value\"");
    for (std::size_t i = 0; i < set.size(); ++i)
      s.set.push_back(string_of(set[i], root.child("set").child(i), "an override"));
  }
  const json& cs = member(j, "collect");
  const Where cw = root.child("collect");
  if (!cs.is_array() || cs.empty())
    cw.fail("expected a non-empty array of collected values");
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Where at = cw.child(i);
    const json& c = cs[i];
    if (!c.is_object()) at.fail("expected {\"name\", \"probe\" or \"summary\"}");
    Collect col;
    col.name = string_of(member(c, "name"), at.child("name"), "a column name");
    if (!names.insert(col.name).second) at.child("name").fail("duplicate column name");
    const json& probe = member(c, "probe");
    const json& summary = member(c, "summary");
    if (probe.is_null() == summary.is_null())
      at.fail("give one of \"probe\" and \"summary\"");
    if (!probe.is_null()) {
      col.probe = string_of(probe, at.child("probe"), "a probes.csv column");
      col.stat = stat_of(member(c, "stat"), at.child("stat"));
      if (!member(c, "from").is_null())
        col.from = number_of(member(c, "from"), at.child("from"));
      if (!member(c, "to").is_null()) col.to = number_of(member(c, "to"), at.child("to"));
      if (!member(c, "window").is_null())
        col.window =
            string_of(member(c, "window"), at.child("window"), "a probes.csv column");
    } else {
      col.summary =
          string_of(summary, at.child("summary"), "a JSON pointer into summary.json");
      if (col.summary[0] != '/')
        at.child("summary").fail("a JSON pointer starts with '/'");
    }
    s.collect.push_back(std::move(col));
  }
  const json& t = member(j, "threads_per_case");
  if (!t.is_null()) {
    if (!t.is_number_integer() || t.get<int>() < 1 || t.get<int>() > 1024)
      root.child("threads_per_case").fail("expected a whole number, 1 to 1024");
    s.threads_per_case = t.get<int>();
  }
  return s;
}

Spec read_spec(const fs::path& file) {
  const config::Source src = config::load_file(file.string());
  return spec_from_json(src.root, file);
}

json spec_json(const Spec& s) {
  json j;
  j["alula_sweep"] = 1;
  j["base"] = s.base.string();
  j["combine"] = s.grid ? "grid" : "zip";
  j["threads_per_case"] = s.threads_per_case;
  j["set"] = s.set;
  for (const auto& p : s.parameters)
    j["parameters"].push_back(
        {{"name", p.name}, {"pointer", p.pointer}, {"values", p.values}});
  static const char* stats[] = {"final", "mean", "max", "min", "change", "rate"};
  for (const auto& c : s.collect) {
    json o = {{"name", c.name}};
    if (c.probe.empty()) {
      o["summary"] = c.summary;
    } else {
      o["probe"] = c.probe;
      o["stat"] = stats[static_cast<int>(c.stat)];
      if (std::isfinite(c.from)) o["from"] = c.from;
      if (std::isfinite(c.to)) o["to"] = c.to;
      if (!c.window.empty()) o["window"] = c.window;
    }
    j["collect"].push_back(o);
  }
  return j;
}

std::vector<Case> cases(const Spec& s) {
  std::vector<std::vector<std::size_t>> picks;  // per case, the value index per parameter
  if (s.grid) {
    picks.push_back({});
    for (const auto& p : s.parameters) {
      std::vector<std::vector<std::size_t>> next;
      for (const auto& pick : picks)
        for (std::size_t v = 0; v < p.values.size(); ++v) {
          auto q = pick;
          q.push_back(v);
          next.push_back(std::move(q));
        }
      picks = std::move(next);
    }
  } else {
    for (std::size_t v = 0; v < s.parameters[0].values.size(); ++v)
      picks.emplace_back(s.parameters.size(), v);
  }
  std::vector<Case> out;
  for (std::size_t k = 0; k < picks.size(); ++k) {
    Case c;
    c.index = k;
    char name[32];
    std::snprintf(name, sizeof name, "case_%04zu", k);
    c.dir = name;
    c.overrides = s.set;
    for (std::size_t i = 0; i < s.parameters.size(); ++i) {
      const json& v = s.parameters[i].values[picks[k][i]];
      c.values.push_back(v);
      c.overrides.push_back(s.parameters[i].pointer + "=" + v.dump());
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace alula::kernel::sweep
