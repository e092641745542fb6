// Test plugin: one type of every kind, each hook logging what it received through the
// host's logger ("<hook> key=value ..."), and answering with values computed from its
// inputs, so a test can check that every argument crossed the C boundary intact.
#include <alula/sdk.hpp>
#include <cstdio>
#include <sstream>

namespace {

std::string fmt(const char* f, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

class RecContribution {
 public:
  static constexpr const char* doc = "Recording contribution (tests only).";
  static constexpr const char* example =
      R"({"node": "n0", "gain": 2.0, "mode": "b", "drive": "3*t + lambda"})";
  static void declare(alula::ParamSpec& p) {
    p.node("node", "the node");
    p.real("gain", "N", "scale of every answer").range(-10.0, 10.0);
    p.choice("mode", "a|b|c", "a choice").defaults("a");
    p.drive("drive", "a drive");
    p.instance("peer", "another instance to look up").optional();
    p.integer("count", "an integer").defaults(3.0).range(0.0, 100.0);
    p.boolean("flag", "a flag").defaults(false);
    p.reals("vector", "m", "three numbers", 3).defaults({1.0, 2.0, 3.0});
    p.string("law", "a user expression of theta and theta_dot").optional();
  }
  RecContribution(const alula::Params& p, const alula::Host& h)
      : host_(h),
        node_(p.node("node")),
        gain_(p.real("gain")),
        drive_(p.drive("drive")),
        peer_(p.given("peer") ? p.instance("peer") : "") {
    h.info(fmt("create gain=%g mode_index=%g count=%g flag=%g", gain_,
               p.choice_index("mode"), static_cast<double>(p.integer("count")),
               p.boolean("flag") ? 1.0 : 0.0) +
           " mode=" + p.choice("mode") + " node=" + std::to_string(node_) +
           fmt(" vector=%g,%g,%g", p.reals("vector")[0], p.reals("vector")[1],
               p.reals("vector")[2]));
    if (p.given("law")) {
      const alula::Expression law = h.expression(p.string("law"), {"theta", "theta_dot"});
      const double vars[2] = {2.0, 3.0};
      double grad[2] = {0, 0};
      const double v = law(vars, grad);
      h.info(fmt("law value=%.10g d_theta=%.10g d_theta_dot=%.10g", v, grad[0], grad[1]));
    }
  }
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.n_internal = 2;
    i.internal_class = {ALULA_INTERNAL_DIFFERENTIAL, ALULA_INTERNAL_ALGEBRAIC};
    i.outputs = {{"echo", "N", ALULA_OUTPUT_INSTANCE, 2}};
    i.cell_type = ALULA_CELL_VERTEX;
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    const auto& n = e.nodes[0];
    host_.info(fmt("residual t=%g lambda=%g analysis=%g level=%g", e.t, e.lambda,
                   e.analysis, e.level) +
               fmt(" x=%g,%g,%g", n.x[0], n.x[1], n.x[2]) +
               fmt(" v=%g w=%g a=%g w_dot=%g", n.v[0], n.w[1], n.a[2], n.w_dot[0]) +
               fmt(" R01=%g q=%g,%g q_dot=%g", n.R(0, 1), e.q[0], e.q[1], e.q_dot[0]));
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = gain_ * static_cast<double>(k + 1);
  }
  void jacobian(const alula::Eval& e, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    host_.info(fmt("jacobian t=%g alpha=%g beta=%g", e.t, alpha, beta));
    jw.add(0, alula::col_of(0, alula::kColX), alpha * gain_);
    jw.add(2, alula::col_of(0, alula::kColV + 2), beta * gain_);
    Eigen::Matrix2d b;
    b << 1, 2, 3, 4;
    jw.add_block(6, 12, alpha * b);
  }
  void commit(const alula::Eval& e) {
    ++commits_;
    const alula::DriveValue d = host_.drive(drive_, 2.0, 0.5);
    const alula::Node n = host_.node(node_);
    std::string peer = "none";
    if (!peer_.empty()) peer = host_.find(peer_).ref.type_name;
    host_.info(
        fmt("commit t=%g commits=%g drive=%g rate=%g", e.t, commits_, d.value, d.rate) +
        fmt(" node_x=%g time=%g lambda=%g", n.x[0], host_.time(),
            host_.load_parameter()) +
        " peer=" + peer + " label=" + host_.label());
  }
  std::size_t state_size() const { return sizeof commits_; }
  void save(std::span<std::byte> b) const {
    std::memcpy(b.data(), &commits_, sizeof commits_);
  }
  void load(std::span<const std::byte> b) {
    std::memcpy(&commits_, b.data(), sizeof commits_);
  }
  void output(const alula::Eval& e, std::span<double> v) const {
    v[0] = gain_;
    v[1] = e.t;
  }
  alula::Energy energy(const alula::Eval&) const { return {gain_, 2 * gain_}; }
  alula::MassProperties mass(const alula::Eval&) const {
    alula::MassProperties m;
    m.mass = gain_;
    m.first_moment = alula::Vec3(1, 2, 3);
    m.inertia = alula::Mat3::Identity() * 4.0;
    return m;
  }

 private:
  alula::Host host_;
  alula_index node_;
  double gain_;
  alula_index drive_;
  std::string peer_;
  double commits_ = 0;
};

class RecConstraint {
 public:
  static constexpr const char* doc = "Recording constraint: z of a node follows a drive.";
  static constexpr const char* example = R"({"node": "n0", "drive": "0.5*t"})";
  static void declare(alula::ParamSpec& p) {
    p.node("node", "the node");
    p.drive("drive", "prescribed z");
  }
  RecConstraint(const alula::Params& p, const alula::Host& h)
      : host_(h), node_(p.node("node")), drive_(p.drive("drive")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.n_internal = 1;
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    host_.info(fmt("constraint_residual level=%g lambda_mult=%g", e.level, e.q[0]));
    const alula::DriveValue d = host_.drive(drive_, e.t, e.lambda);
    f[2] = e.q[0];  // reaction: G^T lambda, G = e_z
    const auto& n = e.nodes[0];
    f[6] = e.level == 0   ? n.x[2] - d.value
           : e.level == 1 ? n.v[2] - d.rate
                          : n.a[2] - d.second_rate;
  }
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    host_.info(fmt("constraint_jacobian level=%g", e.level));
    jw.add(2, 12, alpha);
    jw.add(6, e.level == 0 ? alula::col_of(0, 2) : alula::col_of(0, alula::kColV + 2),
           alpha);
  }

 private:
  alula::Host host_;
  alula_index node_;
  alula_index drive_;
};

class RecAero {
 public:
  static constexpr const char* doc = "Recording aerodynamic model: two points, f = -c v.";
  static constexpr const char* example = R"({"coefficient": 0.5})";
  static void declare(alula::ParamSpec& p) {
    p.real("coefficient", "N s/m", "linear drag coefficient").min(0.0);
  }
  RecAero(const alula::Params& p, const alula::Host& h)
      : host_(h), c_(p.real("coefficient")) {}
  std::size_t n_points() const { return 2; }
  void reference_points(std::span<double> xyz) const {
    for (std::size_t k = 0; k < xyz.size(); ++k) xyz[k] = static_cast<double>(k);
  }
  void loads(double t, std::span<const double> x, std::span<const double> v,
             std::span<double> f) const {
    host_.info(fmt("aero_loads t=%g x0=%g v5=%g", t, x[0], v[5]));
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = -c_ * v[k];
  }
  void advance(double t, std::span<const double> x, std::span<const double>) {
    host_.info(fmt("aero_advance t=%g x3=%g", t, x[3]));
  }

 private:
  alula::Host host_;
  double c_;
};

class RecMapper {
 public:
  static constexpr const char* doc =
      "Recording mapper: every target point the mean of the supports.";
  static constexpr const char* example = R"({})";
  static void declare(alula::ParamSpec&) {}
  RecMapper(const alula::Params&, const alula::Host& h) : host_(h) {}
  void build(std::span<const double> xs, std::span<const double> xa) {
    ns_ = xs.size() / 3;
    na_ = xa.size() / 3;
    host_.info(fmt("mapper_build n_s=%g n_a=%g", static_cast<double>(ns_),
                   static_cast<double>(na_)));
  }
  std::size_t n_support() const { return ns_; }
  std::size_t n_target() const { return na_; }
  void apply(std::span<const double> xs, std::span<double> xa) const {
    for (std::size_t a = 0; a < na_; ++a)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (std::size_t i = 0; i < ns_; ++i) s += xs[3 * i + c];
        xa[3 * a + c] = s / static_cast<double>(ns_);
      }
  }
  void apply_transpose(std::span<const double> fa, std::span<double> fs) const {
    for (std::size_t i = 0; i < ns_; ++i)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (std::size_t a = 0; a < na_; ++a) s += fa[3 * a + c];
        fs[3 * i + c] = s / static_cast<double>(ns_);
      }
  }
  void weights(const alula::JacobianWriter& jw) const {
    for (std::size_t a = 0; a < na_; ++a)
      for (std::size_t i = 0; i < ns_; ++i)
        jw.add(static_cast<alula_index>(a), static_cast<alula_index>(i),
               1.0 / static_cast<double>(ns_));
  }

 private:
  alula::Host host_;
  std::size_t ns_ = 0, na_ = 0;
};

// The example spring's physics written once over the scalar: the SDK's AD path must
// reproduce the example's hand-derived Jacobian through the C boundary.
class AdSpring {
 public:
  static constexpr const char* doc = "Spring-damper with an AD Jacobian (tests only).";
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 300, "damping": 7, "length": 0.8})";
  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.real("stiffness", "N/m", "k");
    p.real("damping", "N s/m", "c");
    p.real("length", "m", "L0");
  }
  AdSpring(const alula::Params& p, const alula::Host&)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        k_(p.real("stiffness")),
        c_(p.real("damping")),
        L0_(p.real("length")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    return i;
  }
  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    using std::sqrt;
    const alula::Vec3T<S> d = e.nodes[1].x - e.nodes[0].x;
    const S l = sqrt(d.squaredNorm());
    const alula::Vec3T<S> u = d / l;
    const S N = k_ * (l - L0_) + c_ * u.dot(e.nodes[1].v - e.nodes[0].v);
    for (int i = 0; i < 3; ++i) {
      f[i] -= N * u[i];
      f[6 + i] += N * u[i];
    }
  }

 private:
  alula_index n1_, n2_;
  double k_, c_, L0_;
};

// A distance constraint |x2 - x1| = L(t) written once over the scalar (time through
// time_of and drive_value, so the SDK forms dg/dt and d2g/dt2 exactly).
class AdDistance {
 public:
  static constexpr const char* doc = "Distance constraint with AD levels (tests only).";
  static constexpr const char* example =
      R"J({"node1": "n0", "node2": "n1", "length": "1 + 0.1*sin(3*t)"})J";
  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.drive("length", "prescribed distance");
  }
  AdDistance(const alula::Params& p, const alula::Host& h)
      : host_(h), n1_(p.node("node1")), n2_(p.node("node2")), L_(p.drive("length")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.n_internal = 1;
    return i;
  }
  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    using std::sqrt;
    const auto t = alula::ad::time_of(e);
    const alula::DriveValue L = host_.drive(L_, alula::ad::value(t), e.lambda);
    const alula::Vec3T<S> d = e.nodes[1].x - e.nodes[0].x;
    const S l = sqrt(d.squaredNorm());
    const alula::Vec3T<S> u = d / l;
    for (int i = 0; i < 3; ++i) {  // reactions G^T lambda
      f[i] -= e.q[0] * u[i];
      f[6 + i] += e.q[0] * u[i];
    }
    f[12] = l - alula::ad::drive_value(t, L.value, L.rate, L.second_rate);
  }

 private:
  alula::Host host_;
  alula_index n1_, n2_, L_;
};

// An aerodynamic model drawing its own geometry: a strip of quads along x (panel c
// spans [c, c+1] x [0, chord]), with cell fields gamma = gamma * (c + 1) and normal.
class RecVisual {
 public:
  static constexpr const char* doc = "Visual-mesh aerodynamic model (tests only).";
  static constexpr const char* example = R"({"gamma": 2.0})";
  static void declare(alula::ParamSpec& p) {
    p.real("gamma", "m^2/s", "circulation of the first panel").defaults(1.0);
    p.real("chord", "m", "panel chord").defaults(0.5).min(0.0);
    p.integer("panels", "number of quads").defaults(1.0).range(0.0, 1000.0);
  }
  RecVisual(const alula::Params& p, const alula::Host&)
      : gamma_(p.real("gamma")),
        chord_(p.real("chord")),
        panels_(static_cast<alula_index>(p.integer("panels"))) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.visual_fields = {{"gamma", "m^2/s", ALULA_OUTPUT_INSTANCE, 1},
                       {"normal", "", ALULA_OUTPUT_INSTANCE, 3}};
    return i;
  }
  std::size_t n_points() const { return 1; }
  void reference_points(std::span<double> xyz) const {
    for (double& x : xyz) x = 0.0;
  }
  void loads(double, std::span<const double>, std::span<const double>,
             std::span<double> f) const {
    for (double& x : f) x = 0.0;
  }
  alula::VisualSizes visual_size() const {
    return {panels_ > 0 ? 2 * (panels_ + 1) : 0, panels_, 4 * panels_};
  }
  void visual_mesh(alula::VisualMesh& m) const {
    for (alula_index k = 0; k <= panels_ && panels_ > 0; ++k) {
      const auto j = static_cast<std::size_t>(6 * k);
      m.points[j + 0] = static_cast<double>(k);  // leading edge point 2k
      m.points[j + 1] = 0.0;
      m.points[j + 2] = 0.0;
      m.points[j + 3] = static_cast<double>(k);  // trailing edge point 2k+1
      m.points[j + 4] = chord_;
      m.points[j + 5] = 0.0;
    }
    const auto n = static_cast<std::size_t>(panels_);
    for (std::size_t c = 0; c < n; ++c) {
      const auto a = static_cast<alula_index>(2 * c);
      m.offsets[c] = static_cast<alula_index>(4 * (c + 1));
      m.connectivity[4 * c + 0] = a;
      m.connectivity[4 * c + 1] = a + 2;
      m.connectivity[4 * c + 2] = a + 3;
      m.connectivity[4 * c + 3] = a + 1;
      m.cell_types[c] = ALULA_CELL_QUAD;
      m.cell_values[c] = gamma_ * static_cast<double>(c + 1);  // field gamma
      m.cell_values[n + 3 * c + 0] = 0.0;                      // then field normal
      m.cell_values[n + 3 * c + 1] = 0.0;
      m.cell_values[n + 3 * c + 2] = 1.0;
    }
  }

 private:
  double gamma_, chord_;
  alula_index panels_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(RecContribution, "rec_contribution")
ALULA_REGISTER_CONSTRAINT(RecConstraint, "rec_constraint")
ALULA_REGISTER_AERO_MODEL(RecAero, "rec_aero")
ALULA_REGISTER_MAPPER(RecMapper, "rec_mapper")
ALULA_REGISTER_CONTRIBUTION(AdSpring, "rec_ad_spring")
ALULA_REGISTER_CONSTRAINT(AdDistance, "rec_ad_distance")
ALULA_REGISTER_AERO_MODEL(RecVisual, "rec_visual")
ALULA_PLUGIN("recording", "0.0.1")
