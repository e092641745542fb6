// Test plugin: contributions with a node list 'nodes' of a fixed length (2 and 3, as a
// 2-node and a 3-node beam would declare) and a zero residual, for the tests of the
// reserved key "along" (test_meshes.cpp), which only look at the nodes each instance
// receives.
#include <alula/sdk.hpp>

namespace {

template <int K>
class Chain {
 public:
  static constexpr const char* doc = "Zero residual on a fixed-length node list (tests).";
  static constexpr const char* example =
      K == 2 ? R"({"nodes": ["n0", "n1"]})" : R"({"nodes": ["n0", "n1", "n2"]})";
  static void declare(alula::ParamSpec& p) {
    p.nodes("nodes", "the chain's nodes, in order", K);
    p.real("weight", "N", "unused").defaults(0.0);
  }
  Chain(const alula::Params& p, const alula::Host&) {
    for (alula_index n : p.nodes("nodes")) nodes_.push_back(n);
  }
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = nodes_;
    i.cell_type = K == 2 ? ALULA_CELL_LINE : ALULA_CELL_NONE;
    return i;
  }
  void residual(const alula::Eval&, std::span<double>) const {}
  void jacobian(const alula::Eval&, double, double, const alula::JacobianWriter&) const {}

 private:
  std::vector<alula_index> nodes_;
};

using Chain2 = Chain<2>;
using Chain3 = Chain<3>;

}  // namespace

ALULA_REGISTER_CONTRIBUTION(Chain2, "test_chain2")
ALULA_REGISTER_CONTRIBUTION(Chain3, "test_chain3")
ALULA_PLUGIN("test_node_chain", "1.0.0")
