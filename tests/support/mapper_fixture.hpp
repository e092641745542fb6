// One mapper instance ("map") of a type, made from config text with the given extra
// parameters, and its hooks called through the C boundary (what mapper tests need), and
// the kernel log's lines captured while a CapturedLog lives.
#pragma once

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "alula/kernel/log.hpp"
#include "model_fixture.hpp"

namespace alula::test {

// A point cloud (3 per point) moved rigidly: x -> Q x + t.
inline Eigen::VectorXd moved(const Eigen::VectorXd& x, const Eigen::Matrix3d& Q,
                             const Eigen::Vector3d& t) {
  Eigen::VectorXd y(x.size());
  for (Eigen::Index i = 0; i < x.size() / 3; ++i)
    y.segment<3>(3 * i) = Q * x.segment<3>(3 * i) + t;
  return y;
}

// extra: text appended inside the mapper's object, e.g. R"(, "basis": "quadratic")".
inline std::string mapper_config(const std::string& type, const std::string& extra) {
  return R"({"alula": 1, "nodes": [{"label": "n0", "position": [0, 0, 0]}],
             "mappers": [{"type": ")" +
         type + R"(", "label": "map")" + extra + R"(}], "analysis": {"type": "check"}})";
}

struct MapperFixture {
  ModelFixture f;
  kernel::Instance& inst;
  alula_message msg{};
  explicit MapperFixture(const std::string& type, const std::string& extra = "")
      : f({type}, mapper_config(type, extra)), inst(f.instance("map")) {}

  alula_status build(const Eigen::VectorXd& xs, const Eigen::VectorXd& xa) {
    return inst.vt().mapper_build(inst.self, xs.size() / 3, xs.data(), xa.size() / 3,
                                  xa.data(), &msg);
  }
  Eigen::VectorXd apply(const Eigen::VectorXd& xs, Eigen::Index na) {
    Eigen::VectorXd xa = Eigen::VectorXd::Constant(3 * na, NAN);  // all must be written
    EXPECT_EQ(inst.vt().mapper_apply(inst.self, xs.data(), xa.data(), &msg), ALULA_OK);
    return xa;
  }
  Eigen::VectorXd transpose(const Eigen::VectorXd& fa, Eigen::Index ns) {
    Eigen::VectorXd fs =
        Eigen::VectorXd::Constant(3 * ns, 99.0);  // overwritten, not added
    EXPECT_EQ(inst.vt().mapper_apply_transpose(inst.self, fa.data(), fs.data(), &msg),
              ALULA_OK);
    return fs;
  }
  Eigen::MatrixXd weights(Eigen::Index na, Eigen::Index ns) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(na, ns);
    alula_jacobian_writer w{&H,
                            [](void* c, alula_index r, alula_index col, alula_real v) {
                              (*static_cast<Eigen::MatrixXd*>(c))(r, col) += v;
                            },
                            nullptr};
    EXPECT_EQ(inst.vt().mapper_weights(inst.self, &w, &msg), ALULA_OK);
    return H;
  }
  // mapper_order: (declared, built).
  std::pair<int, int> order() {
    int32_t declared = -2, built = -2;
    EXPECT_EQ(inst.vt().mapper_order(inst.self, &declared, &built, &msg), ALULA_OK);
    return {declared, built};
  }
};

// The kernel logger's messages, "level|text" each ("warning|..."), while it lives.
struct CapturedLog {
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink =
      std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(64);
  CapturedLog() {
    sink->set_pattern("%l|%v");
    kernel::log().sinks().push_back(sink);
  }
  ~CapturedLog() { kernel::log().sinks().pop_back(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;
  std::vector<std::string> lines() const { return sink->last_formatted(); }
  // The warnings, less the loader's toolchain notes ("... (reported only)": a plugin
  // built by another compiler, as in the sanitizer build's copies of the Release
  // plugins), which say nothing about the plugin's own run.
  std::vector<std::string> warnings() const {
    std::vector<std::string> w;
    for (const auto& l : lines())
      if (l.rfind("warning|", 0) == 0 && l.find("(reported only)") == std::string::npos)
        w.push_back(l);
    return w;
  }
};

}  // namespace alula::test
