// The "node_sets" section: named node lists, written as labels or selected from the
// nodes' reference positions ({"where"}, {"nearest"}) or combined ({"union"}).
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "alula/config/format.hpp"
#include "alula/config/names.hpp"
#include "alula/config/user_expressions.hpp"
#include "readers.hpp"

using nlohmann::json;

namespace alula::kernel::detail {
namespace {

const char* const kObjectForms =
    "{\"where\": expression of x, y, z} or {\"nearest\": [x, y, z]} (each with an "
    "optional \"mesh\"), or {\"union\": [node set names]}";

std::vector<std::string> set_names(const Model& m) {
  std::vector<std::string> names;
  names.reserve(m.node_sets.size());
  for (const auto& [name, ids] : m.node_sets) names.push_back(name);
  return names;
}

// The nodes an object selects from: those of its "mesh", or every node of the model.
struct Candidates {
  std::vector<alula_index> ids;
  std::string of;  // "mesh 'plate'" or "the model", for messages
};

Candidates candidates(const Model& m, const json& object, const config::Where& at) {
  Candidates c;
  const auto it = object.find("mesh");
  if (it == object.end()) {
    c.ids.resize(m.nodes.size());
    for (std::size_t k = 0; k < m.nodes.size(); ++k)
      c.ids[k] = static_cast<alula_index>(k);
    c.of = "the model";
  } else {
    if (!it->is_string())
      at.child("mesh").fail("expected a mesh name (a string), got " +
                            config::describe(*it));
    const std::string& name = it->get_ref<const std::string&>();
    const auto mesh = m.meshes.find(name);
    if (mesh == m.meshes.end()) {
      std::vector<std::string> names;
      for (const auto& [n, ignored] : m.meshes) names.push_back(n);
      at.child("mesh").fail("unknown mesh " + config::quote(name) + "; " +
                            config::suggest(name, names, "mesh"));
    }
    c.ids = mesh->second.node_ids;
    c.of = "mesh " + config::quote(name);
  }
  if (c.ids.empty()) at.fail(c.of + " has no nodes to select from");
  return c;
}

std::vector<alula_index> select_where(const Model& m, const json& object,
                                      const config::Where& at) {
  const Candidates c = candidates(m, object, at);
  const config::Where w = at.child("where");
  const json& text = object.at("where");
  if (!text.is_string())
    w.fail("expected an expression of x, y, z and the constants (a string), got " +
           config::describe(text));
  // x, y, z are variables of this expression only; a constant of the same name would
  // silently win inside muparser, so it is refused with a clear reason.
  for (const char* v : {"x", "y", "z"})
    if (m.constants.contains(v))
      w.fail(std::string("the constant '") + v + "' hides the coordinate " + v +
             " in \"where\"; rename the constant");
  config::ExpressionTable table(m.constants);
  const std::string& expression = text.get_ref<const std::string&>();
  const alula_index id = table.compile(expression, {"x", "y", "z"}, w);
  std::vector<alula_index> selected;
  for (alula_index node : c.ids) {
    const auto& n = m.nodes[static_cast<std::size_t>(node)];
    double value = 0.0;
    if (!table.eval(id, n.x0.data(), &value, nullptr))
      w.fail("expression " + config::quote(expression) + " is " +
             config::format_number(value) + " at node " + config::quote(n.label) +
             " (x, y, z = " + config::format_number(n.x0.x()) + ", " +
             config::format_number(n.x0.y()) + ", " + config::format_number(n.x0.z()) +
             "); expected a finite number");
    if (value != 0.0) selected.push_back(node);
  }
  if (selected.empty())
    w.fail("no node of " + c.of + " satisfies " + config::quote(expression) +
           ", so the node set would be empty (positions are rounded: compare with a "
           "tolerance, e.g. abs(x - 0.1) < 1e-9)");
  return selected;
}

std::vector<alula_index> select_nearest(const Model& m, const json& object,
                                        const config::Where& at) {
  const Candidates c = candidates(m, object, at);
  const Eigen::Vector3d p =
      read_vec3(object.at("nearest"), at.child("nearest"), m.constants);
  alula_index best = c.ids.front();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (alula_index node : c.ids) {
    const double d2 = (m.nodes[static_cast<std::size_t>(node)].x0 - p).squaredNorm();
    if (d2 < best_d2) {  // strict: a tie keeps the first node in order
      best_d2 = d2;
      best = node;
    }
  }
  return {best};
}

enum class Form { where, nearest, set_union };

Form form_of(const json& object, const config::Where& at) {
  const std::vector<std::string> keys = {"mesh", "where", "nearest", "union"};
  for (const auto& [key, value] : object.items()) {
    (void)value;
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      at.child(key).fail("unknown key " + config::quote(key) + " in a node-set object; " +
                         config::suggest(key, keys, "key"));
  }
  const int given = static_cast<int>(object.contains("where")) +
                    static_cast<int>(object.contains("nearest")) +
                    static_cast<int>(object.contains("union"));
  if (given != 1)
    at.fail(std::string(given == 0 ? "missing the selection: " : "give one selection: ") +
            "expected " + kObjectForms);
  if (object.contains("union")) {
    if (object.contains("mesh"))
      at.child("mesh").fail(
          "\"mesh\" does not apply to a union (it combines named sets)");
    return Form::set_union;
  }
  return object.contains("where") ? Form::where : Form::nearest;
}

std::vector<alula_index> labels_of(const Model& m, const json& list,
                                   const config::Where& at) {
  std::vector<alula_index> ids;
  ids.reserve(list.size());
  std::vector<std::string> labels;  // for suggestions, only on error
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& l = list[k];
    const config::Where lp = at.child(k);
    if (!l.is_string()) lp.fail("expected a node label (string)");
    const auto id = m.node_ids.find(l.get<std::string>());
    if (id == m.node_ids.end()) {
      for (const auto& n : m.nodes) labels.push_back(n.label);
      lp.fail("unknown node '" + l.get<std::string>() + "'; " +
              config::suggest(l.get<std::string>(), labels, "node"));
    }
    ids.push_back(id->second);
  }
  return ids;
}

// Unions may name any set (generated, explicit, or another union) in any order, like
// constants: resolved in passes, a cycle being an error. (JSON objects are not ordered,
// so "earlier" could not be relied on.)
void resolve_unions(Model& m, const json& section, const std::vector<std::string>& unions,
                    const config::Where& where) {
  std::vector<std::string> known = set_names(m);
  known.insert(known.end(), unions.begin(), unions.end());
  for (const std::string& name : unions) {
    const config::Where u = where.child(name).child("union");
    const json& members = section.at(name).at("union");
    if (!members.is_array() || members.empty())
      u.fail("expected a non-empty array of node set names, got " +
             config::describe(members));
    for (std::size_t k = 0; k < members.size(); ++k) {
      const json& s = members[k];
      if (!s.is_string())
        u.child(k).fail("expected a node set name (a string), got " +
                        config::describe(s));
      if (std::find(known.begin(), known.end(), s.get<std::string>()) == known.end())
        u.child(k).fail("unknown node set " + config::quote(s.get<std::string>()) + "; " +
                        config::suggest(s.get<std::string>(), known, "node set"));
    }
  }
  std::vector<std::string> pending = unions;
  while (!pending.empty()) {
    bool progress = false;
    for (auto it = pending.begin(); it != pending.end();) {
      const json& members = section.at(*it).at("union");
      bool ready = true;
      for (const auto& s : members)
        ready = ready && m.node_sets.count(s.get<std::string>());
      if (!ready) {
        ++it;
        continue;
      }
      std::vector<char> seen(m.nodes.size(), 0);
      std::vector<alula_index> ids;
      for (const auto& s : members)
        for (alula_index id : m.node_sets.at(s.get<std::string>()))
          if (!seen[static_cast<std::size_t>(id)]) {
            seen[static_cast<std::size_t>(id)] = 1;
            ids.push_back(id);
          }
      m.node_sets[*it] = std::move(ids);
      it = pending.erase(it);
      progress = true;
    }
    if (!progress) {
      std::string others;
      for (std::size_t k = 1; k < pending.size(); ++k)
        others += (k > 1 ? ", " : "") + config::quote(pending[k]);
      where.child(pending.front())
          .child("union")
          .fail("node set " + config::quote(pending.front()) +
                " depends on itself through a cycle of unions" +
                (others.empty() ? std::string() : " (with " + others + ")"));
    }
  }
}

}  // namespace

void read_node_sets(const json& root, Model& m) {
  const auto it = root.find("node_sets");
  if (it == root.end() || it->is_null()) return;
  const config::Where where{m.file, "/node_sets"};
  if (!it->is_object())
    where.fail(std::string("expected an object of name: [node labels] or ") +
               kObjectForms);
  std::vector<std::string> unions;
  for (const auto& [name, value] : it->items()) {
    const config::Where at = where.child(name);
    if (m.node_sets.count(name) != 0) {
      // Only meshes define sets before this section: name their source.
      const auto mesh = m.meshes.find(name.substr(0, name.find('.')));
      at.fail("node set " + config::quote(name) + " is already generated by " +
              (mesh != m.meshes.end() ? "mesh " + config::quote(mesh->first) + " (at " +
                                            mesh->second.pointer + ")"
                                      : std::string("a mesh")));
    }
    if (value.is_array()) {
      m.node_sets[name] = labels_of(m, value, at);
    } else if (value.is_object()) {
      switch (form_of(value, at)) {
        case Form::where:
          m.node_sets[name] = select_where(m, value, at);
          break;
        case Form::nearest:
          m.node_sets[name] = select_nearest(m, value, at);
          break;
        case Form::set_union:
          unions.push_back(name);
          break;
      }
    } else {
      at.fail(std::string("expected an array of node labels or ") + kObjectForms +
              ", got " + config::describe(value));
    }
  }
  resolve_unions(m, *it, unions, where);
}

}  // namespace alula::kernel::detail
