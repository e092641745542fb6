// smoke_ida: a short run of the kernel's own IDA dynamic analysis on the type's example
// instance, every conformance node carrying a lumped body of the harness
// (lumped_body.hpp), from random initial velocities. It passes if the run reaches its
// end time without an IDA failure and every committed state is finite: what pointwise
// checks cannot see (docs/conformance.md, "smoke_ida").
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <system_error>

#include "alula/kernel/analysis.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/error.hpp"
#include "checks.hpp"
#include "fixture.hpp"
#include "lumped_body.hpp"

namespace alula::kernel::conformance {
namespace {

// A directory for the run's outputs (probes.csv), removed with its contents.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string t = std::string(base != nullptr && *base != '\0' ? base : "/tmp") +
                    "/alula_smoke_XXXXXX";
    if (::mkdtemp(t.data()) == nullptr)
      throw KernelError("smoke_ida: cannot create a temporary directory " + t);
    path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

long stat(const nlohmann::json& s, const char* name) {
  const auto it = s.find(name);
  return it != s.end() && it->is_number_integer() ? it->get<long>() : -1;
}

}  // namespace

Outcome check_smoke_ida(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Model& m = *f.model;
  const std::size_t n_nodes = m.nodes.size();
  for (std::size_t k = 0; k < n_nodes; ++k) {
    const std::string label = m.nodes[k].label;
    add_instance(m, lumped_body_type(),
                 {{"node", label}, {"mass", kSmokeMass}, {"inertia", kSmokeInertia}},
                 "/harness/bodies/" + std::to_string(k), "contributions",
                 "harness_body_" + label);
  }
  // The perturbed start: random velocities and angular velocities of every node
  // (consistent_initial_conditions projects them onto the constraints).
  Rng rng(seed * 104729ull + 17ull);
  for (NodeRecord& n : m.nodes) {
    n.v0 = rng.vector(kSmokeSpeed);
    n.w0 = rng.vector(kSmokeAngularSpeed);
  }
  BuiltModel b;
  b.model = std::move(f.model);
  DynamicSettings ds;
  ds.t_end = kSmokeEnd;
  ds.max_steps = kSmokeMaxSteps;
  b.analysis.type = "dynamic";
  b.analysis.settings = ds;
  b.output.interval = kSmokeEnd;
  b.output.vtu = false;
  const TempDir dir;
  const AnalysisResult r = run_dynamic(b, dir.path());

  const std::string setup = "IDA to t = " + num(kSmokeEnd) + " s, a lumped body (" +
                            num(kSmokeMass) + " kg, " + num(kSmokeInertia) +
                            " kg m^2) at each of the " + std::to_string(n_nodes) +
                            " nodes, random velocities up to " + num(kSmokeSpeed) +
                            " m/s and " + num(kSmokeAngularSpeed) + " rad/s";
  const nlohmann::json& st = r.statistics;
  const std::string counts = stat(st, "steps") < 0
                                 ? std::string("no step taken")
                                 : std::to_string(stat(st, "steps")) + " steps, " +
                                       std::to_string(stat(st, "newton_iterations")) +
                                       " Newton iterations, " +
                                       std::to_string(stat(st, "error_test_failures")) +
                                       " error-test failures, " +
                                       std::to_string(stat(st, "convergence_failures")) +
                                       " convergence failures";
  const double reached = r.ok ? kSmokeEnd
                              : (r.where.contains("time") && r.where["time"].is_number()
                                     ? r.where["time"].get<double>()
                                     : 0.0);
  if (!r.ok)
    return Outcome::fail(r.reason + " (" + counts + "; " + setup + ")")
        .with(reached, kSmokeEnd);
  double moved = 0.0, speed = 0.0, t_last = 0.0;
  for (const auto& inst : b.model->instances) {
    const BodyTrack* t = body_track(*inst);
    if (t == nullptr) continue;
    if (!t->finite)
      return Outcome::fail("a committed state of node " + inst->label.substr(13) +
                           " is not finite (" + counts + "; " + setup + ")")
          .with(t->t, kSmokeEnd);
    moved = std::max(moved, t->max_displacement);
    speed = std::max(speed, t->max_speed);
    t_last = std::max(t_last, t->t);
  }
  if (!(t_last >= kSmokeEnd * (1.0 - 1e-9)))
    return Outcome::fail("the run ended at t = " + num(t_last) + " s, before t_end (" +
                         counts + "; " + setup + ")")
        .with(t_last, kSmokeEnd);
  return Outcome::pass("reached t_end in " + counts +
                       "; states finite, nodes moved up to " + sci(moved) +
                       " m at up to " + sci(speed) + " m/s (" + setup + ")")
      .with(t_last, kSmokeEnd);
}

}  // namespace alula::kernel::conformance
