// Configs assembled from the sections a model-building test gives (test_meshes.cpp,
// test_along.cpp), the error such a config must raise, and the labels of a node set.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "alula/config/error.hpp"
#include "model_fixture.hpp"

namespace alula::test {

struct Sections {
  std::string constants = "{}";
  std::string nodes = "[]";
  std::string meshes = "{}";
  std::string node_sets = "{}";
  std::string contributions = "[]";
  std::string constraints = "[]";
};

// A check-analysis config of the sections.
inline std::string config(const Sections& s) {
  return R"({"alula": 1, "constants": )" + s.constants + R"(, "nodes": )" + s.nodes +
         R"(, "meshes": )" + s.meshes + R"(, "node_sets": )" + s.node_sets +
         R"(, "contributions": )" + s.contributions + R"(, "constraints": )" +
         s.constraints + R"(, "analysis": {"type": "check"}})";
}

// The error building the config's model raises (a test failure if none).
inline config::ConfigError error_of(std::initializer_list<std::string> plugins,
                                    const Sections& s) {
  try {
    ModelFixture f(plugins, config(s));
  } catch (const config::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << config(s);
  return config::ConfigError("", "", "");
}

// The error is at `pointer` and its message holds every one of `words`.
inline void expect_error(std::initializer_list<std::string> plugins, const Sections& s,
                         const std::string& pointer,
                         std::initializer_list<std::string> words) {
  const config::ConfigError e = error_of(plugins, s);
  EXPECT_EQ(e.pointer(), pointer) << e.what();
  for (const auto& w : words)
    EXPECT_NE(e.message().find(w), std::string::npos)
        << "missing '" << w << "' in " << e.what();
}

// The node labels of a node set, in its order.
inline std::vector<std::string> set_labels(const kernel::Model& m,
                                           const std::string& set) {
  std::vector<std::string> labels;
  for (auto id : m.node_sets.at(set))
    labels.push_back(m.nodes[static_cast<std::size_t>(id)].label);
  return labels;
}

}  // namespace alula::test
