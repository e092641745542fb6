#include "alula/kernel/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "alula/kernel/error.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {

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
  const fs::path tmp = dir / "summary.json.tmp";
  {
    std::ofstream o(tmp);
    if (!o) throw KernelError("cannot write " + tmp.string());
    // Invalid UTF-8 (a config file name is bytes) becomes U+FFFD instead of throwing
    // type_error.316 after the run and leaving an empty summary.json.tmp.
    o << summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  }
  std::error_code ec;
  fs::rename(tmp, dir / "summary.json", ec);
  if (ec)
    throw KernelError("cannot write " + (dir / "summary.json").string() + ": " +
                      ec.message());
}

ProbeWriter::ProbeWriter(const fs::path& file, const std::string& abscissa,
                         const std::vector<Probe>& probes)
    : out_(file), probes_(&probes) {
  if (!out_) throw KernelError("cannot write " + file.string());
  out_ << abscissa;
  for (const auto& c : probe_columns(probes)) out_ << "," << c;
  out_ << "\n";
  out_ << std::setprecision(12);
}

const std::vector<double>& ProbeWriter::row(double abscissa, const Model& m,
                                            const State& s, const ProbeIntegrals* work) {
  last_ = probe_values(*probes_, m, s, work);
  out_ << abscissa;
  for (double v : last_) out_ << "," << v;
  out_ << "\n";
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
