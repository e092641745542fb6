#include "alula/kernel/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "alula/kernel/error.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {

namespace {

// A file a run writes (docs/output.md): summary, probe and eigen tables, PVD
// collections and VTU frames, and their temporaries.
bool is_run_output(const fs::path& name, bool in_vtu) {
  const std::string n = name.filename().string();
  auto ends = [&](const char* e) {
    const std::size_t k = std::strlen(e);
    return n.size() > k && n.compare(n.size() - k, k, e) == 0;
  };
  if (in_vtu) return ends(".vtu") || ends(".vtu.tmp");
  return n == "summary.json" || n == "summary.json.tmp" || n == "probes.csv" ||
         n == "eigen.csv" || n == "eigen.csv.tmp" || ends(".pvd") || ends(".pvd.tmp");
}

// Removes the run outputs (regular files only: a link or any other file the user put
// there stays) from d and its vtu/ and static/ (an eigen analysis's prestress run);
// returns how many.
std::size_t remove_run_outputs(const fs::path& d, bool in_vtu) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const fs::file_status st = e.symlink_status(ec);
    if (ec) continue;
    if (fs::is_directory(st) && !in_vtu) {
      const std::string sub = e.path().filename().string();
      if (sub == "vtu") n += remove_run_outputs(e.path(), true);
      if (sub == "static") n += remove_run_outputs(e.path(), false);
    } else if (fs::is_regular_file(st) && is_run_output(e.path(), in_vtu)) {
      if (fs::remove(e.path(), ec)) ++n;
    }
  }
  return n;
}

}  // namespace

std::size_t remove_previous_run(const fs::path& dir) {
  // Only a directory a run has written into (its summary.json names an Alula version)
  // is cleaned, so `-o` pointed at a folder of the user's own files removes nothing.
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(dir / "summary.json", ec))) return 0;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("alula_version")) return 0;
  return remove_run_outputs(dir, false);
}

void prepare_output_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw KernelError("output directory " + dir.string() +
                      " cannot be created: " + ec.message());
  const fs::path probe = dir / ".alula_write_test";
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr)
    throw KernelError("output directory " + dir.string() +
                      " cannot be written: " + std::strerror(errno));
  std::fclose(f);
  fs::remove(probe, ec);
}

void write_summary(const fs::path& dir, const nlohmann::json& summary) {
  // Invalid UTF-8 (a config file name is bytes) becomes U+FFFD instead of throwing
  // type_error.316 after the run and leaving an empty summary.json.tmp.
  write_file_atomically(
      dir / "summary.json",
      summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

ProbeWriter::ProbeWriter(const fs::path& file, const std::string& abscissa,
                         const std::vector<Probe>& probes)
    : file_(file, RowFile::Mode::truncate), probes_(&probes) {
  text_ = abscissa;
  for (const auto& c : probe_columns(probes)) text_ += "," + c;
  text_ += "\n";
  file_.write(text_);
}

namespace {
RowFile::Mode cut_back(const fs::path& file, std::uint64_t bytes) {
  std::error_code ec;
  fs::resize_file(file, bytes, ec);
  if (ec)
    throw KernelError("cannot resume " + file.string() + ": " + ec.message() +
                      " (it must be the file the checkpointed run wrote)");
  return RowFile::Mode::append;
}
}  // namespace

ProbeWriter::ProbeWriter(const fs::path& file, const std::vector<Probe>& probes,
                         std::uint64_t bytes, std::size_t rows, std::vector<double> last)
    : file_(file, cut_back(file, bytes)),
      probes_(&probes),
      rows_(rows),
      last_(std::move(last)) {}

namespace {
// 12 significant digits, as the stream's setprecision(12) wrote them before.
void append_value(std::string& s, double v) {
  char b[32];
  const int n = std::snprintf(b, sizeof b, "%.12g", v);
  s.append(b, static_cast<std::size_t>(n));
}
}  // namespace

const std::vector<double>& ProbeWriter::row(double abscissa, const Model& m,
                                            const State& s, const ProbeIntegrals* work) {
  last_ = probe_values(*probes_, m, s, work);
  text_.clear();
  append_value(text_, abscissa);
  for (double v : last_) {
    text_ += ',';
    append_value(text_, v);
  }
  text_ += '\n';
  file_.write(text_);
  ++rows_;
  return last_;
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream o;
  o << std::hex << std::setw(16) << std::setfill('0') << h;
  return o.str();
}

}  // namespace alula::kernel
