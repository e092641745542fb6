#include "alula/kernel/vtu_series.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/row_file.hpp"
#include "alula/rotation.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kByteOrder =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

// Points a VTK cell type has: > 0 fixed, 0 any positive number (poly vertex, poly line,
// triangle strip, polygon, and types this table does not know).
int vtk_cell_points(int type) {
  switch (type) {
    case 1:  // vertex
      return 1;
    case 3:  // line
      return 2;
    case 5:   // triangle
    case 21:  // quadratic edge
      return 3;
    case 8:   // pixel
    case 9:   // quad
    case 10:  // tetra
      return 4;
    case 14:  // pyramid
      return 5;
    case 13:  // wedge
    case 22:  // quadratic triangle
      return 6;
    case 11:  // voxel
    case 12:  // hexahedron
    case 23:  // quadratic quad
      return 8;
    case 24:  // quadratic tetra
      return 10;
    case 25:  // quadratic hexahedron
      return 20;
    default:
      return 0;
  }
}

// A file stem from any label: [A-Za-z0-9_.-] kept, everything else '_'.
std::string sanitize(const std::string& s) {
  std::string r = s.empty() ? std::string("part") : s;
  for (char& c : r) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                    (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) c = '_';
  }
  if (r[0] == '.') r[0] = '_';
  return r;
}

// name, or name_2, name_3, ... if taken; records the result as taken.
std::string unique_name(const std::string& name, std::set<std::string>& taken) {
  std::string r = name;
  for (int k = 2; taken.count(r) != 0; ++k) r = name + "_" + std::to_string(k);
  taken.insert(r);
  return r;
}

// XML attribute text: & < > " escaped (field names come from plugins).
std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

template <class T>
void append_number(std::string& s, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

}  // namespace

namespace vtu_detail {

// One array of the appended block, in file order.
struct Array {
  const char* section;  // "FieldData", "PointData", "CellData", "Points", "Cells"
  const char* name;     // null: no Name attribute (the points)
  const char* type;     // "Float64", "Int64", "UInt8"
  int n_components;
  const void* data;
  std::size_t bytes;
};

// An output array of a part: an instance field (cell data) or a node field (point
// data), or a visual field of a visual part.
struct Field {
  std::string declared;  // name the plugin declared
  std::string name;      // array name in the file: unique in its section, XML-escaped
  int n_components = 1;
  std::vector<double> values;  // n_cells (cell) or n_points (point) tuples
  std::vector<double> weight;  // point fields: 1 / instances sharing the point, or NaN
};

struct Member {
  const Instance* inst = nullptr;
  std::size_t n_values = 0;               // values of the output hook (0: not called)
  std::vector<std::ptrdiff_t> cell_src;   // per cell field: offset in the values, or -1
  std::vector<std::ptrdiff_t> point_src;  // per point field: offset of node 0, or -1
  std::size_t conn_begin = 0;             // its first node in the connectivity
};

}  // namespace vtu_detail

using vtu_detail::Array;
using vtu_detail::Field;
using vtu_detail::Member;

struct VtuSeries::Part {
  std::string name;
  const Instance* visual = nullptr;  // a visual part: the instance drawing it
  std::vector<Member> members;
  std::vector<alula_index> nodes;  // point -> kernel node id
  std::vector<alula_index> connectivity, offsets, instance_ids;
  std::vector<std::uint8_t> types;
  std::vector<Field> cell_fields, point_fields;
  std::vector<double> x, u, rot, v, w;  // 3 per point
  // visual parts: what the hooks fill
  std::vector<double> points, visual_values;
  std::vector<std::int32_t> visual_types;
  std::vector<Array> arrays;  // of the file being written (capacity kept)
  std::string pvd_body;
};

namespace {

alula_eval make_eval(const Instance& inst, const State& st,
                     std::vector<alula_node_state>& buf, int analysis) {
  const auto nn = static_cast<std::size_t>(inst.info.n_nodes);
  for (std::size_t k = 0; k < nn; ++k)
    buf[k] = st.nodes[static_cast<std::size_t>(inst.info.nodes[k])];
  alula_eval e{};
  e.t = st.t;
  e.lambda = st.lambda;
  e.analysis = analysis;
  e.level = 0;
  e.n_nodes = inst.info.n_nodes;
  e.nodes = buf.data();
  e.n_internal = inst.info.n_internal;
  e.q = inst.info.n_internal > 0 ? st.q_of(inst) : nullptr;
  e.q_dot = inst.info.n_internal > 0 ? st.q_dot_of(inst) : nullptr;
  return e;
}

std::size_t field_index(std::vector<Field>& fields, const alula_output_decl& d,
                        const Instance& inst) {
  const std::string name = d.name != nullptr ? d.name : "";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].declared != name) continue;
    if (fields[i].n_components != d.n_components)
      throw KernelError(inst.describe() + " declares output field '" + name + "' with " +
                        std::to_string(d.n_components) +
                        " components, another instance of its type with " +
                        std::to_string(fields[i].n_components));
    return i;
  }
  Field f;
  f.declared = name;
  f.n_components = d.n_components;
  fields.push_back(std::move(f));
  return fields.size() - 1;
}

}  // namespace

VtuSeries::VtuSeries(const fs::path& dir, const Model& m, std::string abscissa,
                     int analysis)
    : dir_(dir),
      abscissa_(std::move(abscissa)),
      analysis_(analysis != 0      ? analysis
                : abscissa_ == "t" ? ALULA_ANALYSIS_DYNAMIC
                                   : ALULA_ANALYSIS_STATIC) {
  std::error_code ec;
  fs::create_directories(dir_ / "vtu", ec);
  if (ec)
    throw KernelError("output directory " + (dir_ / "vtu").string() +
                      " cannot be created: " + ec.message());

  std::set<std::string> part_names;
  std::size_t max_nodes = 0, max_values = 0;

  // Structural parts: one per type that draws cells, instances in model order.
  std::map<std::string, std::size_t> by_type;
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const Instance& inst = *m.instances[i];
    const int ct = inst.info.cell_type;
    if (ct == ALULA_CELL_NONE) continue;
    const alula_index nn = inst.info.n_nodes;
    const int need = vtk_cell_points(ct);
    if (ct < 0 || ct > 255)
      throw KernelError(inst.describe() + " declares cell type " + std::to_string(ct) +
                        ", which is not a VTK cell type");
    if (nn < 1 || (need > 0 && nn != need))
      throw KernelError(inst.describe() + " declares VTK cell type " +
                        std::to_string(ct) + " with " + std::to_string(nn) + " nodes" +
                        (need > 0 ? " (the type has " + std::to_string(need) + ")" : ""));
    auto [it, fresh] = by_type.try_emplace(inst.type_name(), parts_.size());
    if (fresh) {
      parts_.push_back(std::make_unique<Part>());
      parts_.back()->name = unique_name(sanitize(inst.type_name()), part_names);
    }
    Part& p = *parts_[it->second];
    Member mb;
    mb.inst = &inst;
    mb.conn_begin = p.connectivity.size();
    for (alula_index k = 0; k < nn; ++k) p.connectivity.push_back(inst.info.nodes[k]);
    p.offsets.push_back(static_cast<alula_index>(p.connectivity.size()));
    p.types.push_back(static_cast<std::uint8_t>(ct));
    p.instance_ids.push_back(static_cast<alula_index>(i));
    p.members.push_back(std::move(mb));
    max_nodes = std::max(max_nodes, static_cast<std::size_t>(nn));
  }

  std::vector<alula_index> local(m.nodes.size(), -1);
  for (auto& pp : parts_) {
    Part& p = *pp;
    // Points: the nodes the cells use, by node id; connectivity renumbered.
    p.nodes = p.connectivity;
    std::sort(p.nodes.begin(), p.nodes.end());
    p.nodes.erase(std::unique(p.nodes.begin(), p.nodes.end()), p.nodes.end());
    for (std::size_t k = 0; k < p.nodes.size(); ++k)
      local[static_cast<std::size_t>(p.nodes[k])] = static_cast<alula_index>(k);
    for (alula_index& c : p.connectivity) c = local[static_cast<std::size_t>(c)];
    for (alula_index n : p.nodes) local[static_cast<std::size_t>(n)] = -1;

    // Fields: the union over the part's instances, in order of first declaration.
    for (Member& mb : p.members) {
      const Instance& inst = *mb.inst;
      const alula_instance_info& info = inst.info;
      if (info.n_outputs == 0 || inst.vt().output == nullptr) continue;
      std::size_t off = 0;
      std::vector<std::pair<std::size_t, std::size_t>> cells, points;  // field, offset
      for (alula_index k = 0; k < info.n_outputs; ++k) {
        const alula_output_decl& d = info.outputs[k];
        if (d.n_components < 1)
          throw KernelError(inst.describe() + " declares output field '" +
                            (d.name != nullptr ? d.name : "") + "' with " +
                            std::to_string(d.n_components) + " components");
        if (d.location == ALULA_OUTPUT_INSTANCE) {
          cells.emplace_back(field_index(p.cell_fields, d, inst), off);
          off += static_cast<std::size_t>(d.n_components);
        } else if (d.location == ALULA_OUTPUT_NODE) {
          points.emplace_back(field_index(p.point_fields, d, inst), off);
          off += static_cast<std::size_t>(d.n_components * info.n_nodes);
        } else {
          throw KernelError(inst.describe() + " declares output field '" +
                            (d.name != nullptr ? d.name : "") + "' at location " +
                            std::to_string(d.location) + " (1 instance, 2 node)");
        }
      }
      mb.n_values = off;
      max_values = std::max(max_values, off);
      mb.cell_src.assign(p.cell_fields.size(), -1);  // resized below for later fields
      mb.point_src.assign(p.point_fields.size(), -1);
      for (auto [f, o] : cells) mb.cell_src[f] = static_cast<std::ptrdiff_t>(o);
      for (auto [f, o] : points) mb.point_src[f] = static_cast<std::ptrdiff_t>(o);
    }
    for (Member& mb : p.members) {
      mb.cell_src.resize(p.cell_fields.size(), -1);
      mb.point_src.resize(p.point_fields.size(), -1);
    }

    const std::size_t np = p.nodes.size(), nc = p.members.size();
    std::set<std::string> point_names{"displacement", "rotation_vector", "velocity",
                                      "angular_velocity", "node"};
    std::set<std::string> cell_names{"instance"};
    for (std::size_t f = 0; f < p.cell_fields.size(); ++f) {
      Field& fd = p.cell_fields[f];
      fd.name = xml_escape(unique_name(fd.declared, cell_names));
      fd.values.assign(nc * static_cast<std::size_t>(fd.n_components), kNaN);
    }
    for (std::size_t f = 0; f < p.point_fields.size(); ++f) {
      Field& fd = p.point_fields[f];
      fd.name = xml_escape(unique_name(fd.declared, point_names));
      fd.values.assign(np * static_cast<std::size_t>(fd.n_components), 0.0);
      fd.weight.assign(np, 0.0);
      for (const Member& mb : p.members) {
        if (mb.point_src[f] < 0) continue;
        for (alula_index k = 0; k < mb.inst->info.n_nodes; ++k)
          fd.weight[static_cast<std::size_t>(p.connectivity[mb.conn_begin + k])] += 1.0;
      }
      for (double& wt : fd.weight) wt = wt > 0.0 ? 1.0 / wt : kNaN;
    }
    for (auto* b : {&p.x, &p.u, &p.rot, &p.v, &p.w}) b->assign(3 * np, 0.0);
  }

  // Visual parts: one per instance drawing its own geometry.
  for (const auto& ip : m.instances) {
    const Instance& inst = *ip;
    if (inst.vt().visual_size == nullptr || inst.vt().visual_mesh == nullptr) continue;
    auto p = std::make_unique<Part>();
    p->name = unique_name(sanitize(inst.label), part_names);
    p->visual = &inst;
    std::set<std::string> cell_names;
    for (alula_index k = 0; k < inst.info.n_visual_fields; ++k) {
      const alula_output_decl& d = inst.info.visual_fields[k];
      const std::string name = d.name != nullptr ? d.name : "";
      if (d.n_components < 1)
        throw KernelError(inst.describe() + " declares visual field '" + name +
                          "' with " + std::to_string(d.n_components) + " components");
      Field f;
      f.declared = name;
      f.name = xml_escape(unique_name(name, cell_names));
      f.n_components = d.n_components;
      p->cell_fields.push_back(std::move(f));
    }
    max_nodes = std::max(max_nodes, static_cast<std::size_t>(inst.info.n_nodes));
    parts_.push_back(std::move(p));
  }

  node_buf_.resize(std::max<std::size_t>(max_nodes, 1));
  out_buf_.resize(std::max<std::size_t>(max_values, 1));
}

VtuSeries::~VtuSeries() = default;

std::vector<std::string> VtuSeries::part_names() const {
  std::vector<std::string> r;
  for (const auto& p : parts_) r.push_back(p->name);
  return r;
}

void VtuSeries::write(const Model& m, const State& st, double abscissa) {
  if (st.nodes.size() != m.nodes.size())
    throw KernelError("internal: VTU output of a state that is not the model's (" +
                      std::to_string(st.nodes.size()) + " node states, " +
                      std::to_string(m.nodes.size()) + " nodes)");
  const EvaluationScope scope(m, st);
  char step[24];
  std::snprintf(step, sizeof step, "_%06zu.vtu", steps_);
  for (auto& pp : parts_) {
    Part& p = *pp;
    if (p.visual != nullptr)
      fill_visual(p, m, st);
    else
      fill_structural(p, m, st);
    const std::string file = p.name + step;
    write_vtu(p, dir_ / "vtu" / file, abscissa);
    write_pvd(p, abscissa, file);
  }
  ++steps_;
}

void VtuSeries::fill_structural(Part& p, const Model& m, const State& st) {
  for (std::size_t k = 0; k < p.nodes.size(); ++k) {
    const auto id = static_cast<std::size_t>(p.nodes[k]);
    const alula_node_state& s = st.nodes[id];
    const NodeRecord& n = m.nodes[id];
    const Eigen::Map<const Eigen::Matrix3d> R(s.R);
    const Eigen::Vector3d th = so3::log(Eigen::Matrix3d(R * n.R0.transpose()));
    for (int c = 0; c < 3; ++c) {
      p.x[3 * k + c] = s.x[c];
      p.u[3 * k + c] = s.x[c] - n.x0[c];
      p.rot[3 * k + c] = th[c];
      p.v[3 * k + c] = s.v[c];
      p.w[3 * k + c] = s.w[c];
    }
  }
  for (Field& f : p.point_fields) std::fill(f.values.begin(), f.values.end(), 0.0);

  for (std::size_t c = 0; c < p.members.size(); ++c) {
    const Member& mb = p.members[c];
    if (mb.n_values == 0) continue;
    const Instance& inst = *mb.inst;
    const alula_eval ev = make_eval(inst, st, node_buf_, analysis_);
    std::fill_n(out_buf_.data(), mb.n_values, kNaN);  // what the hook leaves is NaN
    alula_message msg{};
    check_hook(inst, inst.vt().output(inst.self, &ev, out_buf_.data(), &msg), msg,
               "output");
    for (std::size_t f = 0; f < p.cell_fields.size(); ++f) {
      if (mb.cell_src[f] < 0) continue;
      Field& fd = p.cell_fields[f];
      const auto nc = static_cast<std::size_t>(fd.n_components);
      std::copy_n(out_buf_.data() + mb.cell_src[f], nc, fd.values.data() + c * nc);
    }
    for (std::size_t f = 0; f < p.point_fields.size(); ++f) {
      if (mb.point_src[f] < 0) continue;
      Field& fd = p.point_fields[f];
      const auto nc = static_cast<std::size_t>(fd.n_components);
      const double* src = out_buf_.data() + mb.point_src[f];
      for (alula_index k = 0; k < inst.info.n_nodes; ++k) {
        const auto pt = static_cast<std::size_t>(p.connectivity[mb.conn_begin + k]);
        for (std::size_t j = 0; j < nc; ++j) fd.values[pt * nc + j] += *src++;
      }
    }
  }
  for (Field& f : p.point_fields) {
    const auto nc = static_cast<std::size_t>(f.n_components);
    for (std::size_t k = 0; k < f.weight.size(); ++k)
      for (std::size_t j = 0; j < nc; ++j) f.values[k * nc + j] *= f.weight[k];
  }
}

void VtuSeries::fill_visual(Part& p, const Model&, const State& st) {
  const Instance& inst = *p.visual;
  const alula_eval ev = make_eval(inst, st, node_buf_, analysis_);
  alula_message msg{};
  alula_index np = 0, nc = 0, nconn = 0;
  check_hook(inst, inst.vt().visual_size(inst.self, &ev, &np, &nc, &nconn, &msg), msg,
             "visual_size");
  if (np < 0 || nc < 0 || nconn < 0)
    throw KernelError(inst.describe() + ": visual_size returned negative sizes (" +
                      std::to_string(np) + " points, " + std::to_string(nc) + " cells, " +
                      std::to_string(nconn) + " connectivity entries)");
  std::size_t nv = 0;
  for (const Field& f : p.cell_fields) nv += static_cast<std::size_t>(f.n_components);
  const auto ncs = static_cast<std::size_t>(nc);
  // resize keeps the capacity: a mesh of steady size allocates only at the first step.
  p.points.resize(3 * static_cast<std::size_t>(np));
  p.offsets.resize(ncs);
  p.connectivity.resize(static_cast<std::size_t>(nconn));
  p.visual_types.resize(ncs);
  p.types.resize(ncs);
  p.visual_values.resize(nv * ncs);
  std::fill(p.visual_values.begin(), p.visual_values.end(), kNaN);
  // Hooks may be handed empty buffers: give them valid (unused) pointers anyway.
  static double no_real;
  static alula_index no_index;
  static std::int32_t no_type;
  auto or_dummy = [](auto& vec, auto* dummy) { return vec.empty() ? dummy : vec.data(); };
  msg.text[0] = '\0';
  check_hook(inst,
             inst.vt().visual_mesh(inst.self, &ev, or_dummy(p.points, &no_real),
                                   or_dummy(p.offsets, &no_index),
                                   or_dummy(p.connectivity, &no_index),
                                   or_dummy(p.visual_types, &no_type),
                                   or_dummy(p.visual_values, &no_real), &msg),
             msg, "visual_mesh");
  alula_index prev = 0;
  for (std::size_t c = 0; c < ncs; ++c) {
    const alula_index o = p.offsets[c];
    const std::int32_t t = p.visual_types[c];
    if (o <= prev || o > nconn || t < 1 || t > 255)
      throw KernelError(inst.describe() + ": visual_mesh cell " + std::to_string(c) +
                        " has offset " + std::to_string(o) + " (previous " +
                        std::to_string(prev) + ", connectivity size " +
                        std::to_string(nconn) + ") and cell type " + std::to_string(t));
    prev = o;
    p.types[c] = static_cast<std::uint8_t>(t);
  }
  if (prev != nconn)
    throw KernelError(inst.describe() + ": visual_mesh cells use " +
                      std::to_string(prev) + " connectivity entries, visual_size said " +
                      std::to_string(nconn));
  for (alula_index c : p.connectivity)
    if (c < 0 || c >= np)
      throw KernelError(inst.describe() + ": visual_mesh connectivity refers to point " +
                        std::to_string(c) + " of " + std::to_string(np));
}

void VtuSeries::write_vtu(Part& p, const fs::path& file, double abscissa) {
  std::vector<Array>& arrays = p.arrays;
  arrays.clear();
  auto bytes = [](const auto& v) { return v.size() * sizeof(v[0]); };
  arrays.push_back({"FieldData", "TimeValue", "Float64", 1, &abscissa, sizeof abscissa});
  std::size_t n_points = 0, n_cells = 0;
  if (p.visual == nullptr) {
    n_points = p.nodes.size();
    n_cells = p.members.size();
    arrays.push_back({"PointData", "displacement", "Float64", 3, p.u.data(), bytes(p.u)});
    arrays.push_back(
        {"PointData", "rotation_vector", "Float64", 3, p.rot.data(), bytes(p.rot)});
    arrays.push_back({"PointData", "velocity", "Float64", 3, p.v.data(), bytes(p.v)});
    arrays.push_back(
        {"PointData", "angular_velocity", "Float64", 3, p.w.data(), bytes(p.w)});
    arrays.push_back({"PointData", "node", "Int64", 1, p.nodes.data(), bytes(p.nodes)});
    for (const Field& f : p.point_fields)
      arrays.push_back({"PointData", f.name.c_str(), "Float64", f.n_components,
                        f.values.data(), bytes(f.values)});
    arrays.push_back({"CellData", "instance", "Int64", 1, p.instance_ids.data(),
                      bytes(p.instance_ids)});
    for (const Field& f : p.cell_fields)
      arrays.push_back({"CellData", f.name.c_str(), "Float64", f.n_components,
                        f.values.data(), bytes(f.values)});
    arrays.push_back({"Points", nullptr, "Float64", 3, p.x.data(), bytes(p.x)});
  } else {
    n_points = p.points.size() / 3;
    n_cells = p.types.size();
    std::size_t off = 0;  // visual fields: one block per field, in declaration order
    for (const Field& f : p.cell_fields) {
      const std::size_t len = n_cells * static_cast<std::size_t>(f.n_components);
      arrays.push_back({"CellData", f.name.c_str(), "Float64", f.n_components,
                        p.visual_values.data() + off, len * sizeof(double)});
      off += len;
    }
    arrays.push_back({"Points", nullptr, "Float64", 3, p.points.data(), bytes(p.points)});
  }
  arrays.push_back({"Cells", "connectivity", "Int64", 1, p.connectivity.data(),
                    bytes(p.connectivity)});
  arrays.push_back({"Cells", "offsets", "Int64", 1, p.offsets.data(), bytes(p.offsets)});
  arrays.push_back({"Cells", "types", "UInt8", 1, p.types.data(), bytes(p.types)});

  // The header: sections in file order (field data outside the piece), every array
  // with its offset in the appended block (each block: UInt64 byte count, then data).
  std::string& h = header_;
  h.clear();
  h += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
       "byte_order=\"";
  h += kByteOrder;
  h += "\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n";
  const char* open = nullptr;
  std::uint64_t offset = 0;
  for (const Array& a : arrays) {
    if (open == nullptr || std::strcmp(open, a.section) != 0) {
      if (open != nullptr && std::strcmp(open, "FieldData") == 0) {
        h += "    </FieldData>\n    <Piece NumberOfPoints=\"";
        append_number(h, n_points);
        h += "\" NumberOfCells=\"";
        append_number(h, n_cells);
        h += "\">\n";
      } else if (open != nullptr) {
        h += "      </";
        h += open;
        h += ">\n";
      }
      h += std::strcmp(a.section, "FieldData") == 0 ? "    <" : "      <";
      h += a.section;
      h += ">\n";
      open = a.section;
    }
    h += std::strcmp(a.section, "FieldData") == 0 ? "      <DataArray type=\""
                                                  : "        <DataArray type=\"";
    h += a.type;
    h += "\"";
    if (a.name != nullptr) {
      h += " Name=\"";
      h += a.name;
      h += "\"";
    }
    if (a.n_components != 1) {
      h += " NumberOfComponents=\"";
      append_number(h, a.n_components);
      h += "\"";
    }
    if (std::strcmp(a.section, "FieldData") == 0) h += " NumberOfTuples=\"1\"";
    h += " format=\"appended\" offset=\"";
    append_number(h, offset);
    h += "\"/>\n";
    offset += sizeof(std::uint64_t) + a.bytes;
  }
  h += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
       "  <AppendedData encoding=\"raw\">\n   _";

  // Atomically, so a frame on disk is always whole (a killed run leaves its finished
  // frames readable, never half of the last).
  AtomicFile f(file);
  f.write(h);
  for (const Array& a : arrays) {
    const std::uint64_t n = a.bytes;
    f.write(&n, sizeof n);
    if (a.bytes != 0) f.write(a.data, a.bytes);
  }
  f.write("\n  </AppendedData>\n</VTKFile>\n");
  f.commit();
}

void VtuSeries::write_pvd(Part& p, double abscissa, const std::string& vtu_name) {
  p.pvd_body += "    <DataSet timestep=\"";
  append_number(p.pvd_body, abscissa);
  p.pvd_body += "\" group=\"\" part=\"0\" file=\"vtu/";
  p.pvd_body += vtu_name;
  p.pvd_body += "\"/>\n";
  write_pvd_file(p);
}

void VtuSeries::write_pvd_file(Part& p) {
  std::string& h = header_;
  h.clear();
  h += "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" ";
  h += "byte_order=\"";
  h += kByteOrder;
  h += "\">\n  <!-- abscissa: ";
  h += abscissa_;
  h += " -->\n  <Collection>\n";
  AtomicFile f(dir_ / (p.name + ".pvd"));
  f.write(h);
  f.write(p.pvd_body);
  f.write("  </Collection>\n</VTKFile>\n");
  f.commit();
}

void VtuSeries::save(CheckpointData& d) const {
  d.put(static_cast<long long>(steps_));
  d.put(static_cast<long long>(parts_.size()));
  for (const auto& p : parts_) d.put(p->pvd_body);
}

void VtuSeries::load(CheckpointData& d) {
  steps_ = static_cast<std::size_t>(d.get_long());
  if (d.get_long() != static_cast<long long>(parts_.size()))
    throw KernelError("checkpoint " + d.source + ": its VTU parts are not the model's");
  for (auto& p : parts_) {
    p->pvd_body = d.get_string();
    write_pvd_file(*p);
  }
  // Frames numbered from steps_ on were written after the checkpoint: the resumed run
  // writes them again.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_ / "vtu", ec)) {
    const std::string n = e.path().filename().string();
    const std::size_t us = n.rfind('_'),
                      dot = n.find(".vtu", us == std::string::npos ? 0 : us);
    if (us == std::string::npos || dot == std::string::npos) continue;
    const std::string digits = n.substr(us + 1, dot - us - 1);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    if (std::stoull(digits) >= steps_) fs::remove(e.path(), ec);
  }
}

}  // namespace alula::kernel
