// The plain-C boundary end to end: plugins load, register, validate parameters, and
// have every hook called through the C function table with the expected arguments.
// The recording test plugin logs what each hook received; a ring-buffer sink on the
// kernel logger captures it.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <cmath>
#include <filesystem>

#include "alula/config/source.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/loader.hpp"
#include "alula/kernel/log.hpp"

namespace fs = std::filesystem;
using namespace alula::kernel;

namespace {

const fs::path kTestPlugins = ALULA_TEST_PLUGIN_DIR;
const fs::path kPlugins = ALULA_PLUGIN_BUILD_DIR;

struct Captured {
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink =
      std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(256);
  Captured() {
    sink->set_pattern("%v");
    log().sinks().push_back(sink);
  }
  ~Captured() { log().sinks().pop_back(); }
  // The last message, without the formatter's line end.
  std::string last() const {
    auto v = sink->last_formatted(1);
    std::string s = v.empty() ? "" : v.back();
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
  }
  std::string all() const {
    std::string s;
    for (const auto& l : sink->last_formatted()) s += l + "\n";
    return s;
  }
};

const char* kConfig = R"({
  "alula": 1,
  "nodes": [
    {"label": "a", "position": [1.5, 2.5, 3.5]},
    {"label": "b", "position": [0, 0, 1], "orientation": {"axis": [0, 0, 1], "angle": "90*deg"}}
  ],
  "contributions": [
    {"type": "rec_contribution", "label": "rec", "node": "b", "gain": 2.5, "mode": "c",
     "drive": "3*t + lambda", "peer": "aero", "count": 7, "flag": true, "vector": [4, 5, 6]}
  ],
  "constraints": [{"type": "rec_constraint", "label": "con", "node": "a", "drive": "0.5*t"}],
  "aerodynamics": [{"type": "rec_aero", "label": "aero", "coefficient": 0.5}],
  "mappers": [{"type": "rec_mapper", "label": "map"}],
  "analysis": {"type": "check"}
})";

struct Fixture {
  Loader loader;
  Registry registry;
  BuiltModel built;
  explicit Fixture(const char* text = kConfig) {
    registry.add(loader.load(kTestPlugins / "libalula_test_recording.so"));
    built = build_model(alula::config::parse_text(text, "boundary.json"), registry);
  }
  Model& m() { return *built.model; }
};

}  // namespace

TEST(Boundary, ManifestOfTheRecordingPlugin) {
  Loader loader;
  const LoadedPlugin& p = loader.load(kTestPlugins / "libalula_test_recording.so");
  EXPECT_EQ(p.manifest->abi_major, ALULA_ABI_MAJOR);
  EXPECT_EQ(p.manifest->abi_minor, ALULA_ABI_MINOR);
  EXPECT_STREQ(p.manifest->plugin_name, "recording");
  ASSERT_EQ(p.manifest->n_types, 7);
  EXPECT_EQ(p.manifest->types[0].kind, ALULA_KIND_CONTRIBUTION);
  EXPECT_EQ(p.manifest->types[1].kind, ALULA_KIND_CONSTRAINT);
  EXPECT_EQ(p.manifest->types[2].kind, ALULA_KIND_AERO_MODEL);
  EXPECT_EQ(p.manifest->types[3].kind, ALULA_KIND_MAPPER);
  // Optional hooks the contribution implements are present; those it lacks are NULL.
  const alula_type_vtable& v = *p.manifest->types[0].vtable;
  EXPECT_NE(v.commit, nullptr);
  EXPECT_NE(v.save_state, nullptr);
  EXPECT_NE(v.output, nullptr);
  EXPECT_NE(v.energy, nullptr);
  EXPECT_NE(v.mass, nullptr);
  EXPECT_EQ(v.aero_loads, nullptr);
  EXPECT_EQ(p.manifest->types[1].vtable->commit, nullptr);
  EXPECT_NE(p.manifest->types[2].vtable->aero_advance, nullptr);
  EXPECT_NE(p.manifest->types[3].vtable->mapper_weights, nullptr);
  // Loading the same file twice gives the same plugin.
  EXPECT_EQ(&loader.load(kTestPlugins / "libalula_test_recording.so"), &p);
}

TEST(Boundary, CreateReceivesValidatedParameters) {
  Captured cap;
  Fixture f;
  const std::string log = cap.all();
  // Defaults, choices, integers, booleans, arrays and node ids as the plugin saw them.
  EXPECT_NE(
      log.find("create gain=2.5 mode_index=2 count=7 flag=1 mode=c node=1 vector=4,5,6"),
      std::string::npos)
      << log;
  Instance* rec = f.m().find_instance("rec");
  ASSERT_NE(rec, nullptr);
  EXPECT_EQ(rec->info.n_nodes, 1);
  EXPECT_EQ(rec->info.nodes[0], 1);
  EXPECT_EQ(rec->info.n_internal, 2);
  EXPECT_EQ(rec->info.internal_class[0], ALULA_INTERNAL_DIFFERENTIAL);
  EXPECT_EQ(rec->info.cell_type, ALULA_CELL_VERTEX);
  ASSERT_EQ(rec->info.n_outputs, 1);
  EXPECT_STREQ(rec->info.outputs[0].name, "echo");
  EXPECT_EQ(f.m().instances.size(), 4u);
}

TEST(Boundary, ResidualAndJacobianArguments) {
  Captured cap;
  Fixture f;
  Instance& rec = *f.m().find_instance("rec");
  InstanceEvalInput in = gather(rec, f.m().reference_state());
  in.nodes[0].v[0] = 7;
  in.nodes[0].w[1] = 8;
  in.nodes[0].a[2] = 9;
  in.nodes[0].w_dot[0] = 10;
  in.q = {0.25, -0.5};
  in.q_dot = {1.5, 0};
  const alula_eval ev = in.eval(0.75, 0.5, ALULA_ANALYSIS_DYNAMIC, 0);
  Eigen::VectorXd r;
  instance_residual(rec, ev, r);
  // R of node b is a 90 deg turn about z: R(0,1) = -1.
  EXPECT_EQ(
      cap.last(),
      "rec: residual t=0.75 lambda=0.5 analysis=2 level=0 x=0,0,1 v=7 w=8 a=9 w_dot=10 "
      "R01=-1 q=0.25,-0.5 q_dot=1.5");
  ASSERT_EQ(r.size(), 8);  // 6 node rows + 2 internal
  for (int k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(r[k], 2.5 * (k + 1));

  Eigen::MatrixXd J;
  instance_jacobian(rec, ev, 3.0, 4.0, J);
  EXPECT_EQ(cap.last(), "rec: jacobian t=0.75 alpha=3 beta=4");
  ASSERT_EQ(J.rows(), 8);
  ASSERT_EQ(J.cols(), 14);  // 12 node columns + 2 internal
  EXPECT_DOUBLE_EQ(J(0, 0), 3.0 * 2.5);
  EXPECT_DOUBLE_EQ(J(2, 8), 4.0 * 2.5);
  EXPECT_DOUBLE_EQ(J(6, 12), 3.0);  // block [1 2; 3 4] * alpha, column-major
  EXPECT_DOUBLE_EQ(J(7, 12), 9.0);
  EXPECT_DOUBLE_EQ(J(6, 13), 6.0);
  EXPECT_DOUBLE_EQ(J(7, 13), 12.0);
}

TEST(Boundary, CommitUsesHostServices) {
  Captured cap;
  Fixture f;
  State st = f.m().reference_state();
  st.t = 1.25;
  st.lambda = 0.75;
  const EvaluationScope scope(f.m(), st);  // what the host's time and lambda report
  Instance& rec = *f.m().find_instance("rec");
  const InstanceEvalInput in = gather(rec, st);
  const alula_eval ev = in.eval(1.25, 0.75, ALULA_ANALYSIS_DYNAMIC, 0);
  alula_message msg{};
  ASSERT_EQ(rec.vt().commit(rec.self, &ev, &msg), ALULA_OK) << msg.text;
  // drive 3 t + lambda at (2, 0.5): 6.5, rate 3; node b x = 0; peer found by label.
  EXPECT_EQ(
      cap.last(),
      "rec: commit t=1.25 commits=1 drive=6.5 rate=3 node_x=0 time=1.25 lambda=0.75 "
      "peer=rec_aero label=rec");
}

TEST(Boundary, StateOutputEnergyMass) {
  Fixture f;
  Instance& rec = *f.m().find_instance("rec");
  const InstanceEvalInput in = gather(rec, f.m().reference_state());
  const alula_eval ev = in.eval(0.5, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  const alula_type_vtable& v = rec.vt();
  alula_message msg{};
  ASSERT_EQ(v.commit(rec.self, &ev, &msg), ALULA_OK);
  alula_index n = 0;
  ASSERT_EQ(v.state_size(rec.self, &n, &msg), ALULA_OK);
  ASSERT_EQ(n, 8);
  std::vector<unsigned char> saved(8), again(8);
  ASSERT_EQ(v.save_state(rec.self, saved.data(), n, &msg), ALULA_OK);
  ASSERT_EQ(v.commit(rec.self, &ev, &msg), ALULA_OK);
  ASSERT_EQ(v.load_state(rec.self, saved.data(), n, &msg), ALULA_OK);
  ASSERT_EQ(v.save_state(rec.self, again.data(), n, &msg), ALULA_OK);
  EXPECT_EQ(saved, again);
  // A wrong buffer size is refused with a message, not a crash.
  EXPECT_EQ(v.load_state(rec.self, saved.data(), 3, &msg), ALULA_FATAL);
  EXPECT_NE(std::string(msg.text).find("3 bytes"), std::string::npos);

  double out[2] = {0, 0};
  ASSERT_EQ(v.output(rec.self, &ev, out, &msg), ALULA_OK);
  EXPECT_DOUBLE_EQ(out[0], 2.5);
  EXPECT_DOUBLE_EQ(out[1], 0.5);
  double ke = 0, pe = 0;
  ASSERT_EQ(v.energy(rec.self, &ev, &ke, &pe, &msg), ALULA_OK);
  EXPECT_DOUBLE_EQ(ke, 2.5);
  EXPECT_DOUBLE_EQ(pe, 5.0);
  double mass = 0, first[3], inertia[9];
  ASSERT_EQ(v.mass(rec.self, &ev, &mass, first, inertia, &msg), ALULA_OK);
  EXPECT_DOUBLE_EQ(mass, 2.5);
  EXPECT_DOUBLE_EQ(first[2], 3.0);
  EXPECT_DOUBLE_EQ(inertia[4], 4.0);
}

TEST(Boundary, ConstraintLevels) {
  Captured cap;
  Fixture f;
  Instance& con = *f.m().find_instance("con");
  InstanceEvalInput in = gather(con, f.m().reference_state());
  in.q = {4.0};
  in.nodes[0].v[2] = 0.75;
  Eigen::VectorXd r;
  for (int level = 0; level < 3; ++level) {
    instance_residual(con, in.eval(2.0, 1.0, ALULA_ANALYSIS_DYNAMIC, level), r);
    EXPECT_EQ(cap.last(), "con: constraint_residual level=" + std::to_string(level) +
                              " lambda_mult=4");
    EXPECT_DOUBLE_EQ(r[2], 4.0);  // reaction G^T lambda
  }
  // level 0: z - 0.5 t = 3.5 - 1; level 1: v_z - 0.5
  instance_residual(con, in.eval(2.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0), r);
  EXPECT_NEAR(r[6], 2.5, 1e-12);
  instance_residual(con, in.eval(2.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 1), r);
  EXPECT_NEAR(r[6], 0.25, 1e-8);  // drive rate by differencing (config library: ~1e-12)
}

TEST(Boundary, AeroModelAndMapperHooks) {
  Captured cap;
  Fixture f;
  Instance& aero = *f.m().find_instance("aero");
  Instance& map = *f.m().find_instance("map");
  alula_message msg{};
  alula_index n = 0;
  ASSERT_EQ(aero.vt().aero_n_points(aero.self, &n, &msg), ALULA_OK);
  ASSERT_EQ(n, 2);
  double ref[6];
  ASSERT_EQ(aero.vt().aero_reference_points(aero.self, ref, &msg), ALULA_OK);
  EXPECT_DOUBLE_EQ(ref[5], 5.0);
  const double x[6] = {1, 2, 3, 4, 5, 6}, v[6] = {0, 0, 0, 0, 0, -2};
  double fa[6];
  ASSERT_EQ(aero.vt().aero_loads(aero.self, 0.5, x, v, fa, &msg), ALULA_OK);
  EXPECT_EQ(cap.last(), "aero: aero_loads t=0.5 x0=1 v5=-2");
  EXPECT_DOUBLE_EQ(fa[5], 1.0);
  ASSERT_EQ(aero.vt().aero_advance(aero.self, 0.5, x, v, &msg), ALULA_OK);
  EXPECT_EQ(cap.last(), "aero: aero_advance t=0.5 x3=4");

  const double xs[9] = {0, 0, 0, 3, 0, 0, 0, 3, 0};
  ASSERT_EQ(map.vt().mapper_build(map.self, 3, xs, 2, x, &msg), ALULA_OK);
  EXPECT_EQ(cap.last(), "map: mapper_build n_s=3 n_a=2");
  double xa[6];
  ASSERT_EQ(map.vt().mapper_apply(map.self, xs, xa, &msg), ALULA_OK);
  EXPECT_DOUBLE_EQ(xa[0], 1.0);
  EXPECT_DOUBLE_EQ(xa[4], 1.0);
  double fs[9];
  ASSERT_EQ(map.vt().mapper_apply_transpose(map.self, fa, fs, &msg), ALULA_OK);
  EXPECT_DOUBLE_EQ(fs[2], 1.0 / 3.0);
}

TEST(Boundary, LoaderRefusesBadManifestsNamingBothSides) {
  Loader loader;
  auto message = [&](const char* file) -> std::string {
    try {
      loader.load(kTestPlugins / file);
    } catch (const PluginError& e) {
      return e.what();
    }
    return "";
  };
  const std::string major = message("libalula_test_bad_major.so");
  EXPECT_NE(major.find("ABI major " + std::to_string(ALULA_ABI_MAJOR + 1)),
            std::string::npos)
      << major;
  EXPECT_NE(major.find("kernel has ABI major " + std::to_string(ALULA_ABI_MAJOR)),
            std::string::npos)
      << major;
  const std::string sizes = message("libalula_test_bad_sizes.so");
  EXPECT_NE(sizes.find("struct sizes differ"), std::string::npos) << sizes;
  EXPECT_NE(sizes.find("eval " + std::to_string(sizeof(alula_eval) + 8)),
            std::string::npos)
      << sizes;
  EXPECT_NE(sizes.find("eval " + std::to_string(sizeof(alula_eval))), std::string::npos);
  const std::string real = message("libalula_test_bad_real.so");
  EXPECT_NE(real.find("real/index sizes 4/8 bytes, kernel 8/8 bytes"), std::string::npos)
      << real;
  const std::string none = message("libalula_test_not_a_plugin.so");
  EXPECT_NE(none.find("not an Alula plugin"), std::string::npos) << none;
  const std::string missing = message("libalula_nothing_here.so");
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
}

TEST(Boundary, ExampleSpringJacobianMatchesDifferences) {
  // The example plugin's hand-derived Jacobian against central differences of its
  // residual (position and velocity columns of both nodes).
  Loader loader;
  Registry registry;
  registry.add(loader.load(kPlugins / "libalula_example.so"));
  BuiltModel b = build_model(alula::config::parse_text(R"({
    "alula": 1,
    "nodes": [{"label": "p", "position": [0, 0, 0]},
              {"label": "q", "position": [1.0, 0.4, -0.3]}],
    "contributions": [{"type": "example_spring", "label": "s", "node1": "p", "node2": "q",
                       "stiffness": 300, "damping": 7, "length": 0.8}],
    "analysis": {"type": "check"}})",
                                                       "spring.json"),
                             registry);
  Instance& s = *b.model->find_instance("s");
  InstanceEvalInput in = gather(s, b.model->reference_state());
  in.nodes[1].x[0] += 0.1;
  in.nodes[1].v[1] = 0.6;
  in.nodes[0].v[2] = -0.2;
  Eigen::MatrixXd J;
  instance_jacobian(s, in.eval(0, 1, ALULA_ANALYSIS_DYNAMIC, 0), 1.0, 0.0, J);
  const double h = 1e-6;
  for (int n = 0; n < 2; ++n) {
    for (int c : {0, 1, 2, 6, 7, 8}) {
      InstanceEvalInput p = in, m = in;
      double* pp = c < 3 ? p.nodes[n].x + c : p.nodes[n].v + (c - 6);
      double* mm = c < 3 ? m.nodes[n].x + c : m.nodes[n].v + (c - 6);
      *pp += h;
      *mm -= h;
      Eigen::VectorXd fp, fm;
      instance_residual(s, p.eval(0, 1, ALULA_ANALYSIS_DYNAMIC, 0), fp);
      instance_residual(s, m.eval(0, 1, ALULA_ANALYSIS_DYNAMIC, 0), fm);
      const Eigen::VectorXd fd = (fp - fm) / (2 * h);
      // central differences: truncation ~h^2 |f'''| ~ 1e-9 for these magnitudes
      EXPECT_LT((fd - J.col(12 * n + c)).norm(), 1e-6 * (1.0 + fd.norm()))
          << "node " << n << " column " << c;
    }
  }
}

namespace {

const char* kAdConfig = R"J({
  "alula": 1,
  "nodes": [{"label": "p", "position": [0, 0, 0]},
            {"label": "q", "position": [1.0, 0.4, -0.3]}],
  "contributions": [
    {"type": "example_spring", "label": "hand", "node1": "p", "node2": "q",
     "stiffness": 300, "damping": 7, "length": 0.8},
    {"type": "rec_ad_spring", "label": "ad", "node1": "p", "node2": "q",
     "stiffness": 300, "damping": 7, "length": 0.8}],
  "constraints": [
    {"type": "rec_ad_distance", "label": "dist", "node1": "p", "node2": "q",
     "length": "1 + 0.1*sin(3*t)"}],
  "analysis": {"type": "check"}})J";

struct AdFixture {
  Loader loader;
  Registry registry;
  BuiltModel b;
  AdFixture() {
    registry.add(loader.load(kPlugins / "libalula_example.so"));
    registry.add(loader.load(kTestPlugins / "libalula_test_recording.so"));
    b = build_model(alula::config::parse_text(kAdConfig, "ad.json"), registry);
  }
  // A non-trivial state of both nodes.
  InstanceEvalInput state(const Instance& inst) const {
    InstanceEvalInput in = gather(inst, b.model->reference_state());
    const double v[2][3] = {{0.1, -0.2, 0.3}, {-0.4, 0.6, 0.2}};
    const double a[2][3] = {{1.0, 0.5, -0.3}, {0.2, -1.1, 0.7}};
    for (int n = 0; n < 2; ++n)
      for (int k = 0; k < 3; ++k) {
        in.nodes[n].v[k] = v[n][k];
        in.nodes[n].a[k] = a[n][k];
      }
    in.nodes[1].x[0] += 0.1;
    return in;
  }
};

}  // namespace

TEST(Boundary, AdJacobianEqualsHandDerivedThroughTheBoundary) {
  AdFixture f;
  const Instance& hand = *f.b.model->find_instance("hand");
  const Instance& ad = *f.b.model->find_instance("ad");
  const InstanceEvalInput in = f.state(hand);
  const alula_eval ev = in.eval(0.3, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  Eigen::VectorXd rh, ra;
  instance_residual(hand, ev, rh);
  instance_residual(ad, ev, ra);
  EXPECT_LT((rh - ra).norm(), 1e-13 * rh.norm());
  Eigen::MatrixXd Jh, Ja;
  instance_jacobian(hand, ev, 1.3, 0.7, Jh);
  instance_jacobian(ad, ev, 1.3, 0.7, Ja);
  // Same formula evaluated two ways: round-off only.
  EXPECT_LT((Jh - Ja).norm(), 1e-12 * Jh.norm()) << "hand\n" << Jh << "\nad\n" << Ja;
}

TEST(Boundary, AdConstraintLevelsAreTimeDerivativesAlongTheMotion) {
  AdFixture f;
  const Instance& c = *f.b.model->find_instance("dist");
  const InstanceEvalInput in = f.state(c);
  const double t = 0.4;
  auto g_at = [&](double dt) {
    // Position along the motion to second order (accelerations constant).
    InstanceEvalInput s = in;
    for (int n = 0; n < 2; ++n)
      for (int k = 0; k < 3; ++k)
        s.nodes[n].x[k] += dt * in.nodes[n].v[k] + 0.5 * dt * dt * in.nodes[n].a[k];
    Eigen::VectorXd r;
    instance_residual(c, s.eval(t + dt, 1.0, ALULA_ANALYSIS_DYNAMIC, 0), r);
    return r[12];
  };
  Eigen::VectorXd r1, r2;
  instance_residual(c, in.eval(t, 1.0, ALULA_ANALYSIS_DYNAMIC, 1), r1);
  instance_residual(c, in.eval(t, 1.0, ALULA_ANALYSIS_DYNAMIC, 2), r2);
  const double h = 1e-4;
  const double d1 = (g_at(h) - g_at(-h)) / (2 * h);
  const double d2 = (g_at(h) - 2 * g_at(0) + g_at(-h)) / (h * h);
  // Central differences: truncation ~h^2 (1e-8), round-off ~1e-16/h^2 (1e-8) for d2.
  EXPECT_NEAR(r1[12], d1, 1e-7);
  EXPECT_NEAR(r2[12], d2, 1e-5);
}

TEST(Boundary, UserExpressionsThroughTheHost) {
  Captured cap;
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    return s.replace(s.find(from), from.size(), to);
  };
  const std::string vec = "\"vector\": [4, 5, 6]";
  std::string cfg = replace(kConfig, vec, vec + ", \"law\": \"k0*theta + theta_dot^3\"");
  cfg = replace(cfg, "\"alula\": 1,", "\"alula\": 1, \"constants\": {\"k0\": 1.5},");
  Fixture f(cfg.c_str());
  // 1.5*2 + 27 = 30; gradient (1.5, 3*3^2 = 27) by accurate differencing (~1e-10).
  EXPECT_NE(cap.all().find("law value=30 d_theta=1.5 d_theta_dot=27"), std::string::npos)
      << cap.all();
  // A malformed expression is refused at create with the instance's pointer.
  const std::string bad = replace(kConfig, vec, vec + ", \"law\": \"theta +* 2\"");
  try {
    Fixture g(bad.c_str());
    FAIL() << "accepted a malformed expression";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/contributions/0"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("theta +* 2"), std::string::npos) << e.what();
  }
}
