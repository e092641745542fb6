// Surface meshes of quadrilaterals, as the config's "meshes" section generates them or
// imports them (Gmsh), and lines of nodes ("line": no quads; beams are made on its node
// sets by "along"). The kernel keeps only geometry: nodes, quads, named node sets.
// Plugins never see a mesh: a shell element receives its four nodes through an ordinary
// node-list parameter, filled per quad by the reserved instance key "elements".
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "alula/abi.h"

namespace alula::kernel {

struct Mesh {
  std::string name;     // an identifier: the prefix of every generated name
  std::string type;     // "rectangle", ..., "gmsh": a name of the mesh type table
  std::string pointer;  // JSON pointer of its config object

  // Per node, by local index (0 .. n_nodes()-1): label and reference position (global).
  std::vector<std::string> labels;
  std::vector<Eigen::Vector3d> positions;
  // Per quad: 4 local node indices, counter-clockwise about the surface normal (so a
  // shell element built on them has that normal).
  std::vector<std::array<alula_index, 4>> quads;

  // Named node sets in local indices; names are complete ("plate.x0").
  struct NodeSet {
    std::string name;
    std::vector<alula_index> nodes;
  };
  std::vector<NodeSet> node_sets;

  // Model node id of each local node: filled when the mesh's nodes join a Model (empty
  // before). Local indices stay the natural numbering for surface output.
  std::vector<alula_index> node_ids;

  std::size_t n_nodes() const { return labels.size(); }
  // Model node ids of quad k (node_ids must be filled).
  std::array<alula_index, 4> quad_node_ids(std::size_t k) const {
    const auto& q = quads[k];
    return {node_ids[static_cast<std::size_t>(q[0])],
            node_ids[static_cast<std::size_t>(q[1])],
            node_ids[static_cast<std::size_t>(q[2])],
            node_ids[static_cast<std::size_t>(q[3])]};
  }
};

}  // namespace alula::kernel
