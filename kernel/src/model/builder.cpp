#include "alula/kernel/builder.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <set>

#include "alula/config/error.hpp"
#include "alula/config/format.hpp"
#include "alula/config/names.hpp"
#include "alula/config/params.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/log.hpp"
#include "alula/rotation.hpp"
#include "builder_parts.hpp"
#include "readers.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace alula::kernel {
namespace detail {

const json& member_or_null(const json& obj, const char* key) {
  static const json null_value;
  auto it = obj.find(key);
  return it == obj.end() ? null_value : *it;
}

const alula_param_value& value_named(const config::ResolvedParams& p, const char* name) {
  for (const auto& v : p.values())
    if (std::string_view(v.name) == name) return v;
  throw KernelError(std::string("internal: no parameter ") + name);
}

}  // namespace detail

namespace {

using namespace detail;

const char* const kSections[] = {
    "alula",        "title",   "plugins",   "constants",     "drives",
    "nodes",        "meshes",  "node_sets", "contributions", "constraints",
    "aerodynamics", "mappers", "analysis",  "output"};

void read_constants(const json& root, Model& m) {
  const json& j = member_or_null(root, "constants");
  if (j.is_null()) return;
  if (!j.is_object()) fail(m.file, "/constants", "expected an object of name: number");
  m.constants.define_all(j, config::Where{m.file, "/constants"});
}

void read_drives(const json& root, Model& m) {
  m.drives.emplace(m.constants);
  const json& j = member_or_null(root, "drives");
  if (j.is_null()) return;
  if (!j.is_object()) fail(m.file, "/drives", "expected an object of name: expression");
  for (auto it = j.begin(); it != j.end(); ++it)
    m.drives->add_named(it.key(), it.value(),
                        config::Where{m.file, "/drives"}.child(it.key()));
}

AnalysisSettings read_analysis(const json& root, Model& m, ModelResolver& resolver) {
  AnalysisSettings a;
  const json& j = member_or_null(root, "analysis");
  if (j.is_null())
    fail(m.file, "/analysis", "missing section \"analysis\" ({\"type\": ...})");
  if (!j.is_object()) fail(m.file, "/analysis", "expected an object with a \"type\"");
  const json& t = member_or_null(j, "type");
  std::vector<std::string> names;
  for (const auto& at : analysis_types()) names.push_back(at.name);
  if (!t.is_string())
    fail(m.file, "/analysis", "missing \"type\" (one of the analysis types)");
  for (const auto& at : analysis_types()) {
    if (at.name != t.get<std::string>()) continue;
    const auto& decls = at.spec.decls();
    const auto p = config::validate_params(
        decls.data(), static_cast<alula_index>(decls.size()), j, m.file, "/analysis",
        m.constants, resolver, {"type", "comment"});
    a = at.fill(Params(p.values().data(), static_cast<alula_index>(p.values().size())),
                m.file, "/analysis");
    a.type = at.name;
    return a;
  }
  fail(m.file, "/analysis/type",
       "unknown analysis type '" + t.get<std::string>() + "'; " +
           config::suggest(t.get<std::string>(), names, "analysis type"));
}

}  // namespace

using detail::fail;
using detail::member_or_null;

void load_plugins(const config::Source& src, Loader& loader, Registry& registry) {
  const json& j = member_or_null(src.root, "plugins");
  if (!j.is_null()) {
    if (!j.is_array())
      fail(src.file, "/plugins", "expected an array of plugin names or paths");
    const fs::path base = fs::path(src.file).parent_path();
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string ptr = "/plugins/" + std::to_string(i);
      if (!j[i].is_string())
        fail(src.file, ptr, "expected a plugin name or path (string)");
      try {
        registry.add(loader.load(resolve_plugin(j[i].get<std::string>(), base)));
      } catch (const KernelError& e) {
        fail(src.file, ptr, e.what());
      }
    }
  }
  for (const auto& problem : loader.load_search_path())
    log().warn("skipped a plugin on the search path: {}", problem);
  for (const auto& p : loader.plugins()) registry.add(*p);
}

namespace {

// An output interval that would write more rows (or VTU frames) than anyone can use
// fills the disk (1e-12 s wrote 680 MB a minute) or, with events, stops the run at
// every output time; refused here, with the count, before anything runs.
constexpr double kMaxOutputRows = 1e7;
constexpr double kMaxVtuFrames = 1e5;

void check_output_volume(const BuiltModel& b, const std::string& file) {
  double span = 0.0;  // of the abscissa: t in dynamics, lambda in statics
  if (b.analysis.type == "dynamic") span = b.analysis.get<DynamicSettings>().t_end;
  if (b.analysis.type == "static") span = 1.0;
  auto check = [&](double interval, double cap, const char* pointer, const char* what) {
    if (!(interval > 0.0) || !(span > 0.0)) return;
    const double n = span / interval;
    if (n > cap)
      fail(file, pointer,
           fmt::format("{} = {:.3g} would write {:.3g} {} over the analysis (at most "
                       "{:.0e}); raise it, or use 0 for every step",
                       what, interval, n, what[0] == 'v' ? "frames" : "rows", cap));
  };
  check(b.output.interval, kMaxOutputRows, "/output/interval", "interval");
  const double vtu =
      b.output.vtu_interval > 0.0 ? b.output.vtu_interval : b.output.interval;
  if (b.output.vtu) check(vtu, kMaxVtuFrames, "/output/vtu_interval", "vtu_interval");
}

}  // namespace

BuiltModel build_model(const config::Source& src, const Registry& registry) {
  BuiltModel b;
  b.model = std::make_unique<Model>();
  Model& m = *b.model;
  m.file = src.file;
  const json& root = src.root;

  for (auto it = root.begin(); it != root.end(); ++it) {
    bool known = false;
    for (const char* s : kSections) known = known || it.key() == s;
    if (!known) {
      std::vector<std::string> names(std::begin(kSections), std::end(kSections));
      fail(m.file, "/" + it.key(),
           "unknown section '" + it.key() + "'; " +
               config::suggest(it.key(), names, "section"));
    }
  }
  const json& title = member_or_null(root, "title");
  if (!title.is_null() && !title.is_string()) fail(m.file, "/title", "expected a string");
  const json& version = member_or_null(root, "alula");
  if (!version.is_number_integer() || version.get<long long>() != 1)
    fail(m.file, "/alula", "expected the config schema version: \"alula\": 1");

  ModelResolver resolver(m);
  read_constants(root, m);
  read_drives(root, m);
  m.expressions.emplace(m.constants);
  read_nodes(root, m, resolver);
  detail::read_meshes(root, m);
  detail::read_node_sets(root, m);
  read_instances(root, m, registry);
  b.analysis = read_analysis(root, m, resolver);
  b.output = read_output(root, m, resolver, b.analysis.type);
  check_output_volume(b, m.file);
  return b;
}

}  // namespace alula::kernel
