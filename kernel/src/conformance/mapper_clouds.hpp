// The point clouds the mapper checks build on: non-matching structural and aerodynamic
// meshes as aero_coupling lays out support points (each node, then its offsets), placed
// by a generic rigid motion so that no axis is special.
//
//   shell:  a 0.1 x 0.3 m plate of ne1 x ne2 elements (nodes on a grid of spacing h),
//           each node with normal offsets x +- l n (l = h/2, aero_coupling's "normal"
//           layout, 3 per node), and the corner grid of an na1 x na2 vortex lattice on
//           the plate's mid-surface (standard: 5 x 15 elements, 8 x 24 panels);
//   beam:   11 nodes on a 0.3 m axis (spacing h = 0.03), each with a triad l e_1, l e_2,
//           l e_3 (l = h/2, the "triad" layout, 4 per node), and the corner grid of a
//           4 x 20 lattice of chord 0.06 m around the axis (from -0.4 c to 0.6 c).
//
// Degenerate variants: duplicated support points, a flat (nodes only) and a collinear
// (beam nodes only) support, an aerodynamic point 10 cloud sizes away.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace alula::kernel::conformance {

struct MapperCloud {
  std::string name;        // for messages: "shell (5 x 15 elements, ..., normal offsets)"
  std::string tag;         // short: "shell", "beam"
  Eigen::VectorXd x_s;     // support points, 3 each
  Eigen::VectorXd x_a;     // aerodynamic points, 3 each
  Eigen::Vector3d centre;  // of the support points' bounding box
  double size = 1.0;       // the diagonal of that box
  Eigen::Index n_s() const { return x_s.size() / 3; }
  Eigen::Index n_a() const { return x_a.size() / 3; }
};

// The plate with ne1 x ne2 elements and an na1 x na2 lattice; triad = false: normal
// offsets, true: a triad in the plate's axes (for mappers that take groups of 4).
MapperCloud shell_cloud(int ne1, int ne2, int na1, int na2, bool triad = false);
MapperCloud standard_shell_cloud();  // 5 x 15 elements, 8 x 24 panels, normal offsets
MapperCloud standard_beam_cloud();   // 10 elements, 4 x 20 panels, triad offsets

// Both clouds moved rigidly: x -> Q x + c.
MapperCloud moved_cloud(const MapperCloud& c, const Eigen::Matrix3d& Q,
                        const Eigen::Vector3d& t);

// The degenerate clouds of the mapper_degenerate check.
std::vector<MapperCloud> degenerate_clouds();

}  // namespace alula::kernel::conformance
