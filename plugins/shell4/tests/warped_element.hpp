// The one-element shell4 config both shell4 test files build on: warped (node c 0.08
// off the plane of the others, its frame turned), non-rectangular; `extra` appends
// members to the contribution (the formulation, inertia, ...).
#pragma once

#include <string>

inline std::string warped_element_config(const std::string& extra) {
  return R"({"alula": 1,
    "nodes": [
      {"label": "a", "position": [0, 0, 0]},
      {"label": "b", "position": [1.2, 0.1, 0.02]},
      {"label": "c", "position": [1.0, 0.9, 0.08],
       "orientation": {"axis": [1, 2, 3], "angle": 0.7}},
      {"label": "d", "position": [-0.1, 1.1, -0.03]}],
    "contributions": [{"type": "shell4", "label": "s", "nodes": ["a", "b", "c", "d"],
      "thickness": 0.05, "young_modulus": 2.0e5, "poisson_ratio": 0.3)" +
         extra + R"(}],
    "analysis": {"type": "check"}})";
}
