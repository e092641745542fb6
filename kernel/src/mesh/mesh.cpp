// The "meshes" section: the type table, the reader of mesh objects, the structured grid
// the generators share, and the insertion of a generated or imported mesh into the
// model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <unistd.h>

#include "../model/readers.hpp"
#include "alula/config/format.hpp"
#include "alula/config/names.hpp"
#include "alula/kernel/crash_report.hpp"
#include "alula/kernel/sections.hpp"
#include "mesh_generators.hpp"

using nlohmann::json;

namespace alula::kernel::detail {

// ---------------------------------------------------------------- memory estimate

namespace {

// What a mesh costs to validate, measured (issue 19: max RSS of `alula validate` on
// configs/shells/thin_cantilever_8x1.json at nx = ny = 100, 200, 300, shell4 on every
// quad): 11.4 KiB per element beyond its nodes, linear to 0.1%; the same mesh with no
// elements on it (200x200 to 400x400): 433 B per node. Rounded up: an estimate that
// refuses a mesh a little early is safe, one that lets it grow into swap is not. A
// line's segments count as elements (beams are made along them).
constexpr double kBytesPerElement = 11700.0;
constexpr double kBytesPerNode = 450.0;

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(pages) * static_cast<double>(page);
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

}  // namespace

void check_mesh_memory(double nodes, double elements, const config::Where& mesh) {
  const double estimate = nodes * kBytesPerNode + elements * kBytesPerElement;
  const double limit = physical_memory_bytes();
  if (estimate <= limit) return;
  char counts[96];
  std::snprintf(counts, sizeof counts, "a mesh of %.0f nodes and %.0f elements", nodes,
                elements);
  mesh.fail(std::string(counts) + " needs an estimated " + gib(estimate) +
            " to build and validate (" + config::format_number(kBytesPerElement) +
            " bytes per element, " + config::format_number(kBytesPerNode) +
            " per node, as measured with shell elements), more than the " + gib(limit) +
            " of physical memory");
}

// ---------------------------------------------------------------- MeshReader

double MeshReader::number(const char* key) const {
  return c_.number(object_.at(key), at(key));
}

Eigen::Vector3d MeshReader::point(const char* key) const {
  return read_vec3(object_.at(key), at(key), c_);
}

std::array<double, 2> MeshReader::pair(const char* key) const {
  const json& j = object_.at(key);
  if (!j.is_array() || j.size() != 2)
    at(key).fail("expected an array of 2 numbers for '" + std::string(key) + "', got " +
                 config::describe(j));
  return {c_.number(j[0], at(key).child(std::size_t{0})),
          c_.number(j[1], at(key).child(std::size_t{1}))};
}

std::array<alula_index, 2> MeshReader::divisions(const char* key) const {
  const json& j = object_.at(key);
  if (!j.is_array() || j.size() != 2)
    at(key).fail("expected an array of 2 integers >= 1 for '" + std::string(key) +
                 "', got " + config::describe(j));
  std::array<alula_index, 2> n{};
  for (std::size_t k = 0; k < 2; ++k) {
    const config::Where item = at(key).child(k);
    const double x = c_.number(j[k], item);
    // Refuse before converting: a huge or fractional count is a typo, not a request.
    if (std::floor(x) != x || x < 1.0 || x > kMaxNodes)
      item.fail("expected an integer >= 1 for item " + std::to_string(k) + " of '" + key +
                "', got " + config::format_number(x));
    n[k] = static_cast<alula_index>(x);
  }
  const double nodes =
      (static_cast<double>(n[0]) + 1.0) * (static_cast<double>(n[1]) + 1.0);
  if (nodes > kMaxNodes)
    at(key).fail("divisions " + std::to_string(n[0]) + " x " + std::to_string(n[1]) +
                 " give " + config::format_number(nodes) + " nodes; at most " +
                 config::format_number(kMaxNodes) + " per mesh");
  check_mesh_memory(nodes, static_cast<double>(n[0]) * static_cast<double>(n[1]), where_);
  return n;
}

alula_index MeshReader::count(const char* key) const {
  const config::Where w = at(key);
  const json& j = object_.at(key);
  if (j.is_array())
    w.fail("expected one integer >= 1 for '" + std::string(key) + "', got " +
           config::describe(j));
  const double x = c_.number(j, w);
  if (std::floor(x) != x || x < 1.0 || x + 1.0 > kMaxNodes)
    w.fail("expected an integer >= 1 for '" + std::string(key) + "' (at most " +
           config::format_number(kMaxNodes) + " nodes per mesh), got " +
           config::format_number(x));
  check_mesh_memory(x + 1.0, x, where_);
  return static_cast<alula_index>(x);
}

Eigen::Matrix3d MeshReader::axes(const char* key) const {
  if (!has(key)) return Eigen::Matrix3d::Identity();
  const json& j = object_.at(key);
  const config::Where w = at(key);
  if (!j.is_object())
    w.fail(
        "expected {\"x\": [3 numbers], \"y\": [3 numbers]} (the first axis and a "
        "vector in the plane), got " +
        config::describe(j));
  const std::vector<std::string> names = {"x", "y"};
  for (const auto& [k, v] : j.items()) {
    (void)v;
    if (k != "x" && k != "y")
      w.child(k).fail("unknown key " + config::quote(k) + " in '" + key + "'; " +
                      config::suggest(k, names, "key"));
  }
  for (const char* axis : {"x", "y"})
    if (!j.contains(axis))
      w.fail(std::string("missing '") + axis +
             "' in axes: expected {\"x\": [3 numbers], \"y\": [3 numbers]}");
  return frame_from_x_y(read_vec3(j.at("x"), w.child("x"), c_),
                        read_vec3(j.at("y"), w.child("y"), c_), w);
}

std::string MeshReader::text(const char* key) const {
  const json& j = object_.at(key);
  if (!j.is_string())
    at(key).fail("expected a string for '" + std::string(key) + "', got " +
                 config::describe(j));
  return j.get<std::string>();
}

// ---------------------------------------------------------------- Grid

Mesh Grid::make(const std::string& name, const std::string& type,
                const std::function<Eigen::Vector3d(alula_index, alula_index)>& position,
                bool reversed) const {
  Mesh mesh;
  mesh.name = name;
  mesh.type = type;
  const auto n = static_cast<std::size_t>((n1_ + 1) * (n2_ + 1));
  mesh.labels.resize(n);
  mesh.positions.resize(n);
  for (alula_index j = 0; j <= n2_; ++j)
    for (alula_index i = 0; i <= n1_; ++i) {
      const auto k = static_cast<std::size_t>(index(i, j));
      mesh.labels[k] = name + "." + std::to_string(i) + "." + std::to_string(j);
      mesh.positions[k] = position(i, j);
    }
  mesh.quads.reserve(static_cast<std::size_t>(n1_ * n2_));
  for (alula_index j = 0; j < n2_; ++j)
    for (alula_index i = 0; i < n1_; ++i) {
      const std::array<alula_index, 4> q = {index(i, j), index(i + 1, j),
                                            index(i + 1, j + 1), index(i, j + 1)};
      // Reversed: the same first node, then round the other way.
      mesh.quads.push_back(reversed ? std::array<alula_index, 4>{q[0], q[3], q[2], q[1]}
                                    : q);
    }
  std::vector<alula_index> all(n);
  for (std::size_t k = 0; k < n; ++k) all[k] = static_cast<alula_index>(k);
  add_set(mesh, "all", std::move(all));
  return mesh;
}

std::vector<alula_index> Grid::along_1(alula_index j) const {
  std::vector<alula_index> v;
  for (alula_index i = 0; i <= n1_; ++i) v.push_back(index(i, j));
  return v;
}

std::vector<alula_index> Grid::along_2(alula_index i) const {
  std::vector<alula_index> v;
  for (alula_index j = 0; j <= n2_; ++j) v.push_back(index(i, j));
  return v;
}

void Grid::add_set(Mesh& mesh, const std::string& suffix,
                   std::vector<alula_index> nodes) {
  mesh.node_sets.push_back({mesh.name + "." + suffix, std::move(nodes)});
}

void check_angles(const MeshReader& r, const char* key, const std::array<double, 2>& th) {
  const double span = std::abs(th[1] - th[0]);
  if (span == 0.0)
    r.at(key).fail(
        "the angles must be distinct: expected [th0, th1] with th0 != th1, got " +
        config::format_number(th[0]) + " twice");
  // A few ulps of slack, so that "2*pi" written as th1 - th0 from other constants passes.
  if (span > 2.0 * std::numbers::pi * (1.0 + 1e-12))
    r.at(key).fail("the angles span " + config::format_number(span) +
                   " rad; expected |th1 - th0| <= 2 pi (a full turn at most)");
}

// ---------------------------------------------------------------- types

const std::vector<MeshType>& mesh_types() {
  using K = MeshKeyKind;
  static const std::vector<MeshType> types = {
      {"rectangle",
       "Structured rectangle: node (i, j) at origin + i a/n1 ex + j b/n2 ey; normal ex x "
       "ey. Node sets .all, .x0, .x1, .y0, .y1, .x0y0, .x1y0, .x0y1, .x1y1.",
       {{"origin", K::point, true, "corner node (0, 0), global [m]"},
        {"size", K::pair, true, "[a, b]: lengths along ex and ey, > 0 [m]"},
        {"divisions", K::divisions, true, "[n1, n2]: quads along ex and ey"},
        {"axes", K::axes, false,
         "{\"x\": first axis ex, \"y\": a vector in the plane} (default global x, y)"}},
       &generate_rectangle},
      {"annular_sector",
       "Structured annular sector in the local x-y plane: node (i, j) at radius r0 + i "
       "(r1 - r0)/n_radial and angle th0 + j (th1 - th0)/n_circumferential from ex "
       "towards ey; normal +ez. Node sets .all, .inner, .outer, .start, .end.",
       {{"centre", K::point, true, "centre, global [m]"},
        {"inner_radius", K::number, true, "r0 >= 0 [m]"},
        {"outer_radius", K::number, true, "r1 > r0 [m]"},
        {"angles", K::pair, true,
         "[th0, th1], distinct, |th1 - th0| <= 2 pi (a full turn is slit) [rad]"},
        {"divisions", K::divisions, true, "[n_radial, n_circumferential]"},
        {"axes", K::axes, false,
         "{\"x\": ex, \"y\": a vector in the plane} (default global x, y)"}},
       &generate_annular_sector},
      {"cylindrical_sector",
       "Structured cylindrical sector about the local z axis ez = ex x ey: node (i, j) "
       "at "
       "centre + i L/n_axial ez + R (cos th ex + sin th ey); normal outward. Node sets "
       ".all, .z0, .z1, .start, .end.",
       {{"centre", K::point, true, "point on the axis at the first end, global [m]"},
        {"radius", K::number, true, "R > 0 [m]"},
        {"length", K::number, true, "L > 0, along ez [m]"},
        {"angles", K::pair, true,
         "[th0, th1], distinct, |th1 - th0| <= 2 pi (a full turn is slit) [rad]"},
        {"divisions", K::divisions, true, "[n_axial, n_circumferential]"},
        {"axes", K::axes, false,
         "{\"x\": ex, \"y\": a vector in the plane} (default global x, y)"}},
       &generate_cylindrical_sector},
      {"spherical_sector",
       "Structured zone of a sphere about the local z axis ez = ex x ey: node (i, j) at "
       "centre + R (cos phi (cos th ex + sin th ey) + sin phi ez), phi = phi0 + i "
       "(phi1 - phi0)/n_latitude, th = th0 + j (th1 - th0)/n_longitude; normal "
       "outward. Node sets .all, .lat0, .lat1, .start, .end.",
       {{"centre", K::point, true, "centre of the sphere, global [m]"},
        {"radius", K::number, true, "R > 0 [m]"},
        {"latitudes", K::pair, true,
         "[phi0, phi1], distinct, strictly between -pi/2 and pi/2 (elevation from the "
         "ex-ey plane) [rad]"},
        {"angles", K::pair, true,
         "[th0, th1] longitudes, distinct, |th1 - th0| <= 2 pi [rad]"},
        {"divisions", K::divisions, true, "[n_latitude, n_longitude]"},
        {"axes", K::axes, false,
         "{\"x\": ex, \"y\": a vector in the equator plane} (default global x, y)"}},
       &generate_spherical_sector},
      {"gmsh",
       "Quads imported from a Gmsh MSH file (ASCII, format 4.1 or 2.2): 4-node "
       "quadrangles (type 3) are the elements, in Gmsh's node order (normal: Gmsh's "
       "orientation); lines (1) and points (15) only carry physical groups. Node "
       "<mesh>.<node tag> at origin + scale (x ex + y ey + z ez) of the file's x, y, "
       "z. Node sets .all and .<physical name> (.physical_<dim>_<tag> unnamed): the "
       "nodes of the group's elements, in tag order.",
       {{"file", K::text, true, "the MSH file, relative to the config file's directory"},
        {"scale", K::number, false, "> 0, multiplies the file's coordinates (default 1)"},
        {"origin", K::point, false,
         "translation added after scaling, global [m] (default [0, 0, 0])"},
        {"axes", K::axes, false,
         "{\"x\": ex, \"y\": a vector in the plane}: the frame of the file's "
         "coordinates (default global x, y)"}},
       &generate_gmsh},
      {"line",
       "Straight line of nodes, no quads: node i at origin + i/n (end - origin), i = "
       "0..n. Nodes <mesh>.<i>; node sets .all, .start (node 0), .end (node n). Elements "
       "are made on its node sets with \"along\", not \"elements\".",
       {{"origin", K::point, true, "first node (0), global [m]"},
        {"end", K::point, true, "last node (n), global, != origin [m]"},
        {"divisions", K::count, true, "n >= 1: segments, so n + 1 nodes"}},
       &generate_line},
  };
  return types;
}

namespace {

std::string expected_value(MeshKeyKind kind) {
  switch (kind) {
    case MeshKeyKind::number:
      return "a number";
    case MeshKeyKind::point:
      return "3 numbers";
    case MeshKeyKind::pair:
      return "2 numbers";
    case MeshKeyKind::divisions:
      return "2 integers >= 1";
    case MeshKeyKind::count:
      return "an integer >= 1";
    case MeshKeyKind::axes:
      return "{\"x\": [3 numbers], \"y\": [3 numbers]}";
    case MeshKeyKind::text:
      return "a string";
  }
  return "a value";
}

std::vector<std::string> type_names() {
  std::vector<std::string> names;
  for (const auto& t : mesh_types()) names.emplace_back(t.name);
  return names;
}

const MeshType& find_type(const json& object, const config::Where& at) {
  const auto it = object.find("type");
  const std::vector<std::string> names = type_names();
  std::string listed;
  for (std::size_t k = 0; k < names.size(); ++k)
    listed += (k > 0 ? ", " : "") + config::quote(names[k]);
  if (it == object.end()) at.fail("missing \"type\" (one of " + listed + ")");
  if (!it->is_string())
    at.child("type").fail("expected a mesh type (one of " + listed + "), got " +
                          config::describe(*it));
  const std::string& type = it->get_ref<const std::string&>();
  for (const auto& t : mesh_types())
    if (type == t.name) return t;
  at.child("type").fail("unknown mesh type " + config::quote(type) + "; " +
                        config::suggest(type, names, "mesh type"));
}

// Every key known to the type, every required key present.
void check_keys(const MeshType& t, const json& object, const config::Where& at) {
  std::vector<std::string> names = {"type"};
  for (const auto& k : t.keys) names.emplace_back(k.name);
  for (const auto& [key, value] : object.items()) {
    (void)value;
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      if (key == "axes")  // every surface type has axes; a line's direction is given
        at.child(key).fail(std::string("a ") + t.name +
                           " mesh takes no 'axes': its direction is end - origin");
      at.child(key).fail("unknown key " + config::quote(key) + " for a " + t.name +
                         " mesh; " + config::suggest(key, names, "key"));
    }
  }
  for (const auto& k : t.keys)
    if (k.required && !object.contains(k.name))
      at.fail(std::string("missing required key '") + k.name + "' of a " + t.name +
              " mesh (" + expected_value(k.kind) + ": " + k.doc + ")");
}

// The mesh's nodes become model nodes (reference orientation identity, at rest) and its
// node sets model node sets.
void add_to_model(Model& m, Mesh mesh, const config::Where& at) {
  mesh.node_ids.resize(mesh.n_nodes());
  m.nodes.reserve(m.nodes.size() + mesh.n_nodes());
  for (std::size_t k = 0; k < mesh.n_nodes(); ++k) {
    const std::string& label = mesh.labels[k];
    const auto found = m.node_ids.find(label);
    if (found != m.node_ids.end())
      at.fail("mesh '" + mesh.name + "' generates the node label " +
              config::quote(label) + ", which is already the label of the node at " +
              m.nodes[static_cast<std::size_t>(found->second)].pointer);
    NodeRecord n;
    n.label = label;
    n.pointer = at.pointer;
    n.x0 = mesh.positions[k];
    const auto id = static_cast<alula_index>(m.nodes.size());
    m.node_ids.emplace(label, id);
    m.nodes.push_back(std::move(n));
    mesh.node_ids[k] = id;
  }
  for (const auto& set : mesh.node_sets) {
    if (m.node_sets.count(set.name) != 0)
      at.fail("mesh '" + mesh.name + "' generates the node set " +
              config::quote(set.name) + ", which is already defined");
    std::vector<alula_index>& ids = m.node_sets[set.name];
    ids.reserve(set.nodes.size());
    for (alula_index local : set.nodes)
      ids.push_back(mesh.node_ids[static_cast<std::size_t>(local)]);
  }
  const std::string name = mesh.name;
  m.meshes.emplace(name, std::move(mesh));
}

json key_schema(const MeshKey& k) {
  const json number = {
      {"anyOf", json::array({{{"type", "number"}},
                             {{"type", "string"},
                              {"description", "an expression of named constants"}}})}};
  auto array_of = [](json item, int n) {
    return json{
        {"type", "array"}, {"items", std::move(item)}, {"minItems", n}, {"maxItems", n}};
  };
  json s;
  switch (k.kind) {
    case MeshKeyKind::number:
      s = number;
      break;
    case MeshKeyKind::point:
      s = array_of(number, 3);
      break;
    case MeshKeyKind::pair:
      s = array_of(number, 2);
      break;
    case MeshKeyKind::divisions:
      s = array_of({{"anyOf", json::array({{{"type", "integer"}, {"minimum", 1}},
                                           {{"type", "string"}}})}},
                   2);
      break;
    case MeshKeyKind::count:
      s = {{"anyOf",
            json::array({{{"type", "integer"}, {"minimum", 1}},
                         {{"type", "string"},
                          {"description", "an expression of named constants"}}})}};
      break;
    case MeshKeyKind::axes:
      s = {{"type", "object"},
           {"properties", {{"x", array_of(number, 3)}, {"y", array_of(number, 3)}}},
           {"required", {"x", "y"}},
           {"additionalProperties", false}};
      break;
    case MeshKeyKind::text:
      s = {{"type", "string"}};
      break;
  }
  s["description"] = k.doc;
  return s;
}

}  // namespace

void read_meshes(const json& root, Model& m) {
  const auto it = root.find("meshes");
  if (it == root.end() || it->is_null()) return;
  const config::Where section{m.file, "/meshes"};
  if (!it->is_object())
    section.fail("expected an object of name: {\"type\": mesh type, ...}, got " +
                 config::describe(*it));
  for (const auto& item : it->items()) {
    // Named references, not a structured binding: clang 14 (the sanitizer build) cannot
    // capture a binding in the lambda below.
    const std::string& name = item.key();
    const json& object = item.value();
    const config::Where at = section.child(name);
    // Generated names are "<mesh>.<...>": a dot or odd character in the mesh name would
    // make them ambiguous, so names follow the rules of constants.
    if (!config::is_identifier(name))
      at.fail("mesh name " + config::quote(name) +
              " is not an identifier (a letter or '_', then letters, digits or '_', at "
              "most 100 characters)");
    if (!object.is_object())
      at.fail("expected a mesh object {\"type\": mesh type, ...}, got " +
              config::describe(object));
    const MeshType& type = find_type(object, at);
    check_keys(type, object, at);
    naming_out_of_memory("while building mesh " + at.pointer, [&] {
      Mesh mesh = type.generate(MeshReader(name, object, at, m.constants));
      mesh.name = name;
      mesh.type = type.name;
      mesh.pointer = at.pointer;
      add_to_model(m, std::move(mesh), at);
    });
  }
}

}  // namespace alula::kernel::detail

namespace alula::kernel {

json meshes_section_schema() {
  json types = json::array();
  for (const auto& t : detail::mesh_types()) {
    json properties = {{"type", {{"const", t.name}}}};
    json required = {"type"};
    for (const auto& k : t.keys) {
      properties[k.name] = detail::key_schema(k);
      if (k.required) required.push_back(k.name);
    }
    types.push_back({{"title", t.name},
                     {"description", t.doc},
                     {"type", "object"},
                     {"properties", std::move(properties)},
                     {"required", std::move(required)},
                     {"additionalProperties", false}});
  }
  return {{"type", "object"},
          {"description",
           "meshes by name (an identifier): quads, structured (nodes <mesh>.<i>.<j>, "
           "node sets <mesh>.all and the edges of the type) or imported from Gmsh (nodes "
           "<mesh>.<node tag>, node sets <mesh>.all and the physical groups); or a line "
           "of nodes (nodes <mesh>.<i>, node sets <mesh>.all, .start, .end; no quads)"},
          {"propertyNames", {{"pattern", "^[A-Za-z_][A-Za-z0-9_]*$"}}},
          {"additionalProperties", {{"oneOf", std::move(types)}}}};
}

}  // namespace alula::kernel
