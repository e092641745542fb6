// The whole Alula plugin contract in one file: a linear spring-damper between two
// nodes, written the way every in-tree plugin is written. Read top to bottom.
//
// Physics. d = x2 - x1, l = |d|, e = d / l. The axial force
//     N = k (l - L0) + c e . (v2 - v1)
// acts along e. Residual convention (alula/abi.h): a node's entry is the force the node
// must supply to the element, so r2 = N e and r1 = -N e (a stretched spring, N > 0,
// pulls node 2 back towards node 1). No moments: the spring is a pin-ended bar.
//
// Jacobian (hand-derived; the conformance harness checks it against differences):
//     P = (I - e e^T) / l                          de/dx2 = P
//     d(N e)/dx2 = e (k e^T + c dv^T P) + N P      (position columns, times alpha)
//     d(N e)/dv2 = c e e^T                         (velocity columns, times alpha)
// and node 1 columns are the negatives; node 1 rows the negatives of node 2 rows.
// Nothing depends on accelerations, so beta contributes nothing.
#include <alula/sdk.hpp>

namespace {

class ExampleSpring {
 public:
  static constexpr const char* doc =
      "Linear spring-damper between two nodes (example of the whole plugin contract).";
  // Zero forces when moved rigidly, forces rotate with the body, and the two node
  // forces balance: the conformance harness checks each flag it sees.
  static constexpr uint32_t flags =
      ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE | ALULA_FLAG_BALANCED;
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 1000.0, "damping": 2.0})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first end");
    p.node("node2", "second end");
    p.real("stiffness", "N/m", "axial stiffness k").min(0.0);
    p.real("damping", "N s/m", "axial damping c").defaults(0.0).min(0.0);
    p.real("length", "m", "unstretched length L0 (default: the reference distance)")
        .optional()
        .positive();
  }

  // Parameters arrive validated; the constructor only checks what needs the model.
  ExampleSpring(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        k_(p.real("stiffness")),
        c_(p.real("damping")) {
    if (n1_ == n2_) throw alula::Error("node1 and node2 must differ");
    alula::Vec3 x1, x2;
    alula::Mat3 R;
    host.reference(n1_, x1, R);
    host.reference(n2_, x2, R);
    L0_ = p.given("length") ? p.real("length") : (x2 - x1).norm();
    if (!(L0_ > 0.0)) throw alula::Error("the two nodes coincide: give 'length'");
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.cell_type = ALULA_CELL_LINE;
    i.outputs = {{"axial_force", "N", ALULA_OUTPUT_INSTANCE, 1}};
    return i;
  }

  void residual(const alula::Eval& e, std::span<double> f) const {
    const Axial a = axial(e);
    const alula::Vec3 F = a.N * a.e;
    alula::map3(f, alula::row_of(0, 0)) -= F;
    alula::map3(f, alula::row_of(1, 0)) += F;
  }

  void jacobian(const alula::Eval& e, double alpha, double /*beta*/,
                const alula::JacobianWriter& jw) const {
    const Axial a = axial(e);
    const alula::Mat3 P = (alula::Mat3::Identity() - a.e * a.e.transpose()) / a.l;
    const alula::Mat3 K =
        a.e * (k_ * a.e.transpose() + c_ * a.dv.transpose() * P) + a.N * P;
    const alula::Mat3 C = c_ * a.e * a.e.transpose();
    // Node 2 rows: +K at node 2 columns, -K at node 1 columns; node 1 rows: opposite.
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        const double s = (r == c) ? alpha : -alpha;
        jw.add_block(alula::row_of(r, 0), alula::col_of(c, alula::kColX), s * K);
        jw.add_block(alula::row_of(r, 0), alula::col_of(c, alula::kColV), s * C);
      }
    }
  }

  // History: the largest elongation reached on accepted steps. Committed only here,
  // so a rejected trial step never changes it.
  void commit(const alula::Eval& e) {
    max_elongation_ = std::max(max_elongation_, axial(e).l - L0_);
  }
  std::size_t state_size() const { return sizeof max_elongation_; }
  void save(std::span<std::byte> b) const {
    std::memcpy(b.data(), &max_elongation_, b.size());
  }
  void load(std::span<const std::byte> b) {
    std::memcpy(&max_elongation_, b.data(), b.size());
  }

  void output(const alula::Eval& e, std::span<double> v) const { v[0] = axial(e).N; }

  alula::Energy energy(const alula::Eval& e) const {
    const double s = axial(e).l - L0_;
    return {0.0, 0.5 * k_ * s * s};
  }

 private:
  struct Axial {
    alula::Vec3 e, dv;
    double l, N;
  };
  Axial axial(const alula::Eval& ev) const {
    const alula::Vec3 d = ev.nodes[1].x - ev.nodes[0].x;
    Axial a;
    a.l = d.norm();
    if (!(a.l > 0.0)) throw alula::Recoverable("spring collapsed to zero length");
    a.e = d / a.l;
    a.dv = ev.nodes[1].v - ev.nodes[0].v;
    a.N = k_ * (a.l - L0_) + c_ * a.e.dot(a.dv);
    return a;
  }

  alula_index n1_, n2_;
  double k_, c_, L0_ = 0.0;
  double max_elongation_ = 0.0;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(ExampleSpring, "example_spring")
ALULA_PLUGIN("example", "1.0.0")
