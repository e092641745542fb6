// The "nodes" section: labels, reference positions and orientations, initial
// velocities.
#include <set>

#include "alula/rotation.hpp"
#include "builder_parts.hpp"
#include "readers.hpp"

using nlohmann::json;

namespace alula::kernel::detail {
namespace {

Eigen::Vector3d vec3_of(const alula_param_value& v) {
  return {v.reals[0], v.reals[1], v.reals[2]};
}

Eigen::Vector3d read_vec3(const json& j, const std::string& file, const std::string& ptr,
                          const config::Constants& c) {
  return detail::read_vec3(j, config::Where{file, ptr}, c);
}

// {"rotation_vector": [..]} | {"axis": [..], "angle": a} | {"x": [..], "y": [..]}
Eigen::Matrix3d read_orientation(const json& j, const std::string& file,
                                 const std::string& ptr, const config::Constants& c) {
  const char* expected =
      "expected {\"rotation_vector\": [3 numbers]}, {\"axis\": [3 numbers], \"angle\": "
      "number} or {\"x\": [3 numbers], \"y\": [3 numbers]}";
  if (!j.is_object()) fail(file, ptr, expected);
  std::set<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  if (keys == std::set<std::string>{"rotation_vector"}) {
    return so3::exp(read_vec3(j["rotation_vector"], file, ptr + "/rotation_vector", c));
  }
  if (keys == std::set<std::string>{"axis", "angle"}) {
    Eigen::Vector3d axis = read_vec3(j["axis"], file, ptr + "/axis", c);
    if (axis.norm() == 0.0) fail(file, ptr + "/axis", "the axis must not be zero");
    const double angle = c.number(j["angle"], config::Where{file, ptr + "/angle"});
    return so3::exp(Eigen::Vector3d(axis.normalized() * angle));
  }
  if (keys == std::set<std::string>{"x", "y"}) {
    return frame_from_x_y(read_vec3(j["x"], file, ptr + "/x", c),
                          read_vec3(j["y"], file, ptr + "/y", c),
                          config::Where{file, ptr});
  }
  fail(file, ptr, expected);
}

}  // namespace

void read_nodes(const json& root, Model& m, ModelResolver& resolver) {
  const json& j = member_or_null(root, "nodes");
  if (j.is_null()) return;
  if (!j.is_array()) fail(m.file, "/nodes", "expected an array of node objects");
  const auto& decls = node_section_spec().decls();
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string ptr = "/nodes/" + std::to_string(i);
    const auto p =
        config::validate_params(decls.data(), static_cast<alula_index>(decls.size()),
                                j[i], m.file, ptr, m.constants, resolver, {});
    NodeRecord n;
    n.label = value_named(p, "label").text;
    n.pointer = ptr;
    if (n.label.empty()) fail(m.file, ptr + "/label", "a node label must not be empty");
    if (m.node_ids.count(n.label) != 0)
      fail(m.file, ptr + "/label",
           "duplicate node label '" + n.label + "' (first at " +
               m.nodes[static_cast<std::size_t>(m.node_ids[n.label])].pointer + ")");
    n.x0 = vec3_of(value_named(p, "position"));
    if (value_named(p, "orientation").given)
      n.R0 = read_orientation(j[i]["orientation"], m.file, ptr + "/orientation",
                              m.constants);
    n.v0 = vec3_of(value_named(p, "velocity"));
    n.w0 = vec3_of(value_named(p, "angular_velocity"));
    m.node_ids[n.label] = static_cast<alula_index>(m.nodes.size());
    m.nodes.push_back(std::move(n));
  }
}

}  // namespace alula::kernel::detail
