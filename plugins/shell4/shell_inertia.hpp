// Inertia of the shell (README.md, "Inertia").
//
// lumped: each node carries, as a rigid body, the part of the element nearest to it
//   (the quadrant between the node, the midpoints of its two edges and the centre):
//   its mass rho h A_q, its centre of mass, and its in-plane (lamina) inertia about
//   that centre, rho h int (|r|^2 I - r r^T) dA. Summed over the elements of a
//   structured mesh this is exactly the seed's scheme (validation.md): tributary
//   mass rho h dX dY, centre offset dx/4 inwards on a boundary, inertia
//   m (dY^2, dX^2, dX^2 + dY^2) / 12. No thickness (h^2) term, as in the seed.
// consistent: the translational mass matrix rho h int N_n N_m dA of the bilinear
//   position field (exact kinetic energy of that field), plus at each node the rotary
//   inertia rho h^3 / 12 A_q of the section about its in-plane axes, and the same value
//   about the normal: a drilling regularisation so that no rotation is massless.
#pragma once

#include <alula/rigid_inertia.hpp>
#include <array>

#include "shell_geometry.hpp"

namespace shell4 {

struct ShellInertia {
  bool lumped = true;
  std::array<alula::NodeBody, 4> bodies{};      // lumped bodies, or the rotary part
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();  // consistent translational mass
  double total_mass = 0.0;
};

// R0: reference orientations of the nodes (node frames); rho_h: mass per unit area.
ShellInertia make_inertia(const ElementGeometry& g, const std::array<Mat3, 4>& R0,
                          double rho_h, double h, bool lumped);

}  // namespace shell4
