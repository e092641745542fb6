// Readers of the kernel's config sections shared between builder.cpp and the files of
// the mesh and node-set sections (internal to the kernel).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "alula/config/error.hpp"
#include "alula/config/expressions.hpp"
#include "alula/kernel/model.hpp"

namespace alula::kernel::detail {

// An array of 3 numbers or constant expressions.
Eigen::Vector3d read_vec3(const nlohmann::json& j, const config::Where& at,
                          const config::Constants& c);

// The frame whose x axis is x and whose x-y plane holds y (the node orientation form
// {"x", "y"} and the mesh "axes"): columns ex, ey, ez = ex x ey. x and y must be
// non-zero and not parallel, an error at `at` otherwise.
Eigen::Matrix3d frame_from_x_y(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                               const config::Where& at);

// "meshes": generates every mesh's nodes (appended to m.nodes), quads and node sets
// (added to m.node_sets) and keeps the meshes in m.meshes. Reads after "nodes", so a
// generated label colliding with an explicit node is an error naming both.
void read_meshes(const nlohmann::json& root, Model& m);

// "node_sets": arrays of labels, {"where"}, {"nearest"} and {"union"} objects.
void read_node_sets(const nlohmann::json& root, Model& m);

}  // namespace alula::kernel::detail
