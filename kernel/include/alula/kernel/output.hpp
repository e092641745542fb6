// Output directory, probe CSV and summary.json.
//
// Layout of an output directory (docs/output.md):
//   summary.json   what ran and how it ended (written at the end, and on failure)
//   probes.csv     header row; one row per output point: the abscissa (t or lambda)
//                  then one column per probe component
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/probes.hpp"

namespace alula::kernel {

// Creates the directory (and parents) and proves it writable; KernelError otherwise.
void prepare_output_directory(const std::filesystem::path& dir);

// Writes summary.json through a temporary file and a rename, so a reader never sees
// half a file.
void write_summary(const std::filesystem::path& dir, const nlohmann::json& summary);

// probes.csv, buffered; flush() after every few rows keeps a failed run's rows.
class ProbeWriter {
 public:
  ProbeWriter(const std::filesystem::path& file, const std::string& abscissa,
              const std::vector<Probe>& probes);
  // Writes the probes' values at state s as one row; returns them.
  const std::vector<double>& row(double abscissa, const Model& m, const State& s,
                                 const ProbeIntegrals* work = nullptr);
  void flush() { out_.flush(); }
  std::size_t rows() const { return rows_; }
  // The values of the last row written (empty before the first).
  const std::vector<double>& last() const { return last_; }

 private:
  std::ofstream out_;
  const std::vector<Probe>* probes_;
  std::size_t rows_ = 0;
  std::vector<double> last_;
};

// 64-bit FNV-1a of a text, as 16 hex digits (identifies the effective config).
std::string fnv1a_hex(const std::string& text);

}  // namespace alula::kernel
