#include "alula/kernel/checkpoint.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/row_file.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {
namespace {

constexpr char kMagic[] = "ALULA-CHECKPOINT-1";

}  // namespace

void CheckpointData::get_raw(void* p, std::size_t n) {
  if (pos_ + n > bytes_.size())
    throw KernelError("checkpoint " + source + " is truncated or not this run's");
  // An empty vector's data() may be null, and memcpy's pointers must not be even for
  // no bytes (UBSan: "null pointer passed as argument 1").
  if (n > 0) std::memcpy(p, bytes_.data() + pos_, n);
  pos_ += n;
}

std::vector<double> CheckpointData::get_doubles() {
  const long long n = get_long();
  if (n < 0 || static_cast<std::size_t>(n) > (bytes_.size() - pos_) / sizeof(double))
    throw KernelError("checkpoint " + source + " is truncated or not this run's");
  std::vector<double> v(static_cast<std::size_t>(n));
  get_raw(v.data(), v.size() * sizeof(double));
  return v;
}

std::string CheckpointData::get_string() {
  const long long n = get_long();
  if (n < 0 || static_cast<std::size_t>(n) > bytes_.size() - pos_)
    throw KernelError("checkpoint " + source + " is truncated or not this run's");
  std::string s(static_cast<std::size_t>(n), '\0');
  get_raw(s.data(), s.size());
  return s;
}

void write_checkpoint(const fs::path& dir, const std::string& config_hash,
                      const std::string& analysis, const CheckpointData& body) {
  CheckpointData d;
  d.put(std::string(kMagic));
  d.put(config_hash);
  d.put(analysis);
  d.put_raw(body.bytes().data(), body.bytes().size());
  write_file_atomically(dir / "checkpoint.bin", d.bytes(), /*durable=*/true);
}

std::shared_ptr<CheckpointData> read_checkpoint(const fs::path& dir,
                                                const std::string& config_hash,
                                                const std::string& analysis) {
  const fs::path file = dir / "checkpoint.bin";
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw KernelError("no checkpoint to resume from in " + dir.string() + " (" +
                      file.string() +
                      " is missing: was the run started with --checkpoint-every?)");
  auto d = std::make_shared<CheckpointData>();
  std::ostringstream s;
  s << in.rdbuf();
  d->bytes() = s.str();
  d->source = file.string();
  if (d->get_string() != kMagic)
    throw KernelError(file.string() + " is not an Alula checkpoint");
  if (d->get_string() != config_hash)
    throw KernelError(file.string() +
                      " was written by another config (its hash differs from the "
                      "effective config's: the config file or an override changed)");
  const std::string a = d->get_string();
  if (a != analysis)
    throw KernelError(file.string() + " is a checkpoint of a " + a +
                      " analysis, the config's is " + analysis);
  return d;
}

void save_instance_states(const Model& m, CheckpointData& d) {
  for (const auto& inst : m.instances) {
    const alula_type_vtable& vt = inst->vt();
    if (vt.state_size == nullptr || vt.save_state == nullptr) {
      d.put(-1LL);
      continue;
    }
    alula_message msg{};
    alula_index n = 0;
    check_hook(*inst, vt.state_size(inst->self, &n, &msg), msg, "state_size");
    std::string buf(static_cast<std::size_t>(n), '\0');
    check_hook(*inst, vt.save_state(inst->self, buf.data(), n, &msg), msg, "save_state");
    d.put(buf);
  }
}

void load_instance_states(const Model& m, CheckpointData& d) {
  for (const auto& inst : m.instances) {
    const long long n = d.get_long();
    if (n < 0) continue;
    const alula_type_vtable& vt = inst->vt();
    if (vt.load_state == nullptr)
      throw KernelError(inst->describe() +
                        ": the checkpoint holds a saved state but the type cannot load "
                        "one (load_state)");
    std::string buf(static_cast<std::size_t>(n), '\0');
    d.get_raw(buf.data(), buf.size());
    alula_message msg{};
    check_hook(*inst,
               vt.load_state(inst->self, buf.data(), static_cast<alula_index>(n), &msg),
               msg, "load_state");
  }
}

void save_state(const State& s, CheckpointData& d) {
  d.put(s.t);
  d.put(s.lambda);
  d.put(static_cast<long long>(s.nodes.size()));
  d.put_raw(s.nodes.data(), s.nodes.size() * sizeof(alula_node_state));
  d.put(s.q);
  d.put(s.q_dot);
}

void load_state(const Model& m, CheckpointData& d, State& s) {
  s.t = d.get_double();
  s.lambda = d.get_double();
  const long long n = d.get_long();
  if (n != static_cast<long long>(m.nodes.size()))
    throw KernelError("checkpoint " + d.source + ": its nodes are not the model's");
  s.nodes.resize(static_cast<std::size_t>(n));
  d.get_raw(s.nodes.data(), s.nodes.size() * sizeof(alula_node_state));
  s.q = d.get_doubles();
  s.q_dot = d.get_doubles();
  if (s.q.size() != s.q_dot.size() || s.q.size() != m.n_internal_total)
    throw KernelError("checkpoint " + d.source +
                      ": its internal unknowns are not the model's");
}

void CheckpointSchedule::start(double x, long steps) {
  steps_at_last_ = steps;
  next_ = std::numeric_limits<double>::infinity();
  // The k-th multiple from an integer k, not a running sum (no drift over a long run).
  if (p_.every > 0.0) next_ = (std::floor((x + tol_) / p_.every) + 1.0) * p_.every;
}

bool CheckpointSchedule::due(double x, long steps) const {
  if (!p_.on()) return false;
  if (x >= next_ - tol_) return true;
  return p_.every_steps > 0 && steps - steps_at_last_ >= p_.every_steps;
}

}  // namespace alula::kernel
