// A small model whose Jacobians exercise every kind of block: a 4x3 shell4 plate (8 EAS
// parameters per element, lumped mass), a clamped corner patch flapping about -y,
// gravity on two nodes with offsets, and linear drag over the plate. Shared by the
// tests of the dynamic Jacobian (test_dynamic_jacobian.cpp) and of the condensed
// linear solver (test_condensed_lu.cpp).
#pragma once

namespace alula::test {

inline constexpr const char* kClampedPlateModel = R"json({"alula": 1,
  "meshes": {"plate": {"type": "rectangle", "origin": [0, -0.0135, 0],
                       "size": [0.08, 0.027], "divisions": [4, 3]}},
  "node_sets": {"patch": {"where": "x <= 0.021 && y <= -0.004", "mesh": "plate"}},
  "contributions": [
    {"type": "shell4", "elements": "plate", "thickness": 0.0002, "young_modulus": 7e10,
     "poisson_ratio": 0.3, "density": 2700, "mass": "lumped"},
    {"type": "gravity", "nodes": ["plate.4.3", "plate.0.0"], "mass": 1,
     "offsets": [0.01, 0.02, 0.003, -0.01, 0.005, 0.002], "acceleration": [0, 300, -981],
     "drive": "1"},
    {"type": "drag_load", "elements": "plate", "law": "linear", "coefficient": 0.5}],
  "constraints": [{"type": "clamp", "for_each_node": "patch", "axis": [0, -1, 0],
                   "angle": "0.3*(1 - cos(2*pi*5*t))"}],
  "analysis": {"type": "check"}})json";

}  // namespace alula::test
