// Hooks that must not change the instance, and checkpoints that restore it exactly.
#include <cstring>

#include "checks.hpp"
#include "fixture.hpp"

namespace alula::kernel::conformance {
namespace {

// Values recorded under a name ("residual, level 1"), compared bit for bit.
struct Snapshot {
  std::vector<std::pair<std::string, std::vector<double>>> items;
  void add(std::string name, const double* v, std::size_t n) {
    items.emplace_back(std::move(name), std::vector<double>(v, v + n));
  }
  void add(std::string name, const std::vector<double>& v) {
    add(std::move(name), v.data(), v.size());
  }
};

// The first difference of b from a, "" if bit-identical.
std::string first_difference(const Snapshot& a, const Snapshot& b, const Instance& inst,
                             int* n_diff) {
  std::string first;
  *n_diff = 0;
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    const auto& [name, va] = a.items[i];
    const auto& vb = b.items[i].second;
    for (std::size_t k = 0; k < va.size(); ++k) {
      if (std::memcmp(&va[k], &vb[k], sizeof(double)) == 0) continue;
      ++*n_diff;
      if (!first.empty()) continue;
      std::string entry = "entry " + std::to_string(k);
      if (name.rfind("residual", 0) == 0)
        entry = "row " + std::to_string(k) + " (" +
                row_name(inst, static_cast<alula_index>(k)) + ")";
      if (name.rfind("jacobian", 0) == 0) {
        const auto nr = static_cast<std::size_t>(inst.n_rows());
        entry = "row " + std::to_string(k % nr) + " (" +
                row_name(inst, static_cast<alula_index>(k % nr)) + "), col " +
                std::to_string(k / nr) + " (" +
                col_name(inst, static_cast<alula_index>(k / nr), false) + ")";
      }
      first = name + " " + entry + ": " + exact(va[k]) + " then " + exact(vb[k]);
    }
  }
  return first;
}

Snapshot record(Instance& inst, const Probe& base) {
  Snapshot s;
  for (int level : residual_levels(inst)) {
    Probe p = base;
    p.level = level;
    const Eigen::VectorXd F = residual(inst, p);
    s.add("residual" + (inst.kind() == ALULA_KIND_CONSTRAINT
                            ? " (level " + std::to_string(level) + ")"
                            : std::string()),
          F.data(), static_cast<std::size_t>(F.size()));
  }
  for (int level : jacobian_levels(inst)) {
    Probe p = base;
    p.level = level;
    const Eigen::MatrixXd J = jacobian(inst, p, 1.0, 0.625);
    s.add("jacobian(1, 0.625)" + (inst.kind() == ALULA_KIND_CONSTRAINT
                                      ? " (level " + std::to_string(level) + ")"
                                      : std::string()),
          J.data(), static_cast<std::size_t>(J.size()));
  }
  s.add("output", output(inst, base));
  s.add("energy", energy(inst, base));
  s.add("mass", mass(inst, base));
  return s;
}

std::string called_hooks(const Instance& inst) {
  std::string s = "residual, jacobian";
  if (inst.vt().output != nullptr) s += ", output";
  if (inst.vt().energy != nullptr) s += ", energy";
  if (inst.vt().mass != nullptr) s += ", mass";
  if (has_state_hooks(inst)) s += ", state_size, save_state";
  return s;
}

}  // namespace

Outcome check_side_effects(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  const Probe p = random_probe(inst, seed, 0);
  const Probe other = random_probe(inst, seed, 1);
  const Snapshot first = record(inst, p);
  const Snapshot again = record(inst, p);
  int n = 0;
  std::string diff = first_difference(first, again, inst, &n);
  if (!diff.empty())
    return Outcome::fail(std::to_string(n) +
                         " values differ between two identical calls; first: " + diff)
        .with(n, 0);
  // Other calls, at another state, then the first state again.
  record(inst, other);
  if (has_state_hooks(inst)) save(inst);
  const Snapshot after = record(inst, p);
  diff = first_difference(first, after, inst, &n);
  std::size_t total = 0;
  for (const auto& it : first.items) total += it.second.size();
  if (!diff.empty())
    return Outcome::fail(std::to_string(n) + " of " + std::to_string(total) +
                         " values changed after calls of " + called_hooks(inst) +
                         " at another state; first: " + diff)
        .with(n, 0);
  return Outcome::pass(std::to_string(total) +
                       " values bit-identical on repeated calls " +
                       "and after calls of " + called_hooks(inst) +
                       " at another state (limit: 0 differences)")
      .with(0, 0);
}

Outcome check_save_load(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  if (!has_state_hooks(inst)) return Outcome::skip("no state hooks (nothing to save)");
  const Probe a = random_probe(inst, seed, 0);
  const Probe b = random_probe(inst, seed, 1);
  const Probe probe = random_probe(inst, seed, 2);
  commit(inst, a);
  const std::vector<std::byte> saved = save(inst);
  const Snapshot before = record(inst, probe);
  commit(inst, b);
  load(inst, saved);
  const std::vector<std::byte> again = save(inst);
  auto bytes_differ = [&](const std::vector<std::byte>& x) {
    if (x.size() != saved.size())
      return "size " + std::to_string(x.size()) + " bytes, saved " +
             std::to_string(saved.size());
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k] != saved[k])
        return "first difference at byte " + std::to_string(k) + " of " +
               std::to_string(x.size());
    return std::string();
  };
  std::string d = bytes_differ(again);
  if (!d.empty())
    return Outcome::fail(
        "save after commit at another state and load of the first save differs: " + d);
  int n = 0;
  d = first_difference(before, record(inst, probe), inst, &n);
  if (!d.empty())
    return Outcome::fail(std::to_string(n) +
                         " values differ after load from those at save: " + d)
        .with(n, 0);
  // The saved bytes are the whole state: a fresh instance loaded with them agrees.
  Fixture fresh = make_fixture(e);
  load(*fresh.inst, saved);
  d = bytes_differ(save(*fresh.inst));
  if (!d.empty()) return Outcome::fail("a fresh instance loaded and saved again: " + d);
  d = first_difference(before, record(*fresh.inst, probe), *fresh.inst, &n);
  if (!d.empty())
    return Outcome::fail(std::to_string(n) +
                         " values of a fresh instance loaded with the save differ: " + d)
        .with(n, 0);
  return Outcome::pass(std::to_string(saved.size()) +
                       " bytes: save, commit elsewhere, load, save identical; residual, "
                       "Jacobian and outputs after load bit-identical, also in a fresh "
                       "instance (limit: 0 differences)")
      .with(0, 0);
}

}  // namespace alula::kernel::conformance
