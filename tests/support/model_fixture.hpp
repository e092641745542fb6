// A model built from config text with chosen plugins, and one-line access to an
// instance's residual and Jacobian through the C boundary (what plugin tests need).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <string>

#include "alula/config/source.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/loader.hpp"

namespace alula::test {

inline std::filesystem::path plugin_file(const std::string& name) {
  const std::filesystem::path build = ALULA_PLUGIN_BUILD_DIR,
                              tests = ALULA_TEST_PLUGIN_DIR;
  const std::string file = "libalula_" + name + ".so";
  return std::filesystem::exists(build / file) ? build / file : tests / file;
}

struct ModelFixture {
  kernel::Loader loader;
  kernel::Registry registry;
  kernel::BuiltModel built;
  kernel::State state;  // what input() gathers from: the reference, unless changed

  // plugins: names as in libalula_<name>.so (in-tree or test plugins).
  ModelFixture(std::initializer_list<std::string> plugins, const std::string& config) {
    for (const auto& p : plugins) registry.add(loader.load(plugin_file(p)));
    built = kernel::build_model(config::parse_text(config, "test.json"), registry);
    state = built.model->reference_state();
  }
  kernel::Model& model() { return *built.model; }
  kernel::Instance& instance(const std::string& label) {
    kernel::Instance* i = built.model->find_instance(label);
    if (i == nullptr) throw std::runtime_error("no instance " + label);
    return *i;
  }
  // The instance's inputs at `state`.
  kernel::InstanceEvalInput input(const std::string& label) {
    return kernel::gather(instance(label), state);
  }
  Eigen::VectorXd residual(const std::string& label, const kernel::InstanceEvalInput& in,
                           double t = 0.0, double lambda = 1.0,
                           int analysis = ALULA_ANALYSIS_DYNAMIC, int level = 0) {
    Eigen::VectorXd f;
    kernel::instance_residual(instance(label), in.eval(t, lambda, analysis, level), f);
    return f;
  }
  Eigen::MatrixXd jacobian(const std::string& label, const kernel::InstanceEvalInput& in,
                           double alpha, double beta, double t = 0.0, double lambda = 1.0,
                           int analysis = ALULA_ANALYSIS_DYNAMIC, int level = 0) {
    Eigen::MatrixXd J;
    kernel::instance_jacobian(instance(label), in.eval(t, lambda, analysis, level), alpha,
                              beta, J);
    return J;
  }
};

}  // namespace alula::test
