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
#include "alula/kernel/sections.hpp"

namespace alula::kernel {

// Creates the directory (and parents) and proves it writable; KernelError otherwise.
void prepare_output_directory(const std::filesystem::path& dir);

// Writes summary.json through a temporary file and a rename, so a reader never sees
// half a file.
void write_summary(const std::filesystem::path& dir, const nlohmann::json& summary);

// Column names of the probes: "<name>" for one component, "<name>_x" ... for "all".
std::vector<std::string> probe_columns(const std::vector<Probe>& probes);
class WorkIntegrals;
// Current values of the probes, in column order (each times its scale). Work probes
// read `work` (0 without it: the initial state).
std::vector<double> probe_values(const std::vector<Probe>& probes, const Model& m,
                                 const WorkIntegrals* work = nullptr);

// probes.csv, buffered; flush() after every few rows keeps a failed run's rows.
class ProbeWriter {
 public:
  ProbeWriter(const std::filesystem::path& file, const std::string& abscissa,
              const std::vector<Probe>& probes);
  void row(double abscissa, const Model& m, const WorkIntegrals* work = nullptr);
  void flush() { out_.flush(); }
  std::size_t rows() const { return rows_; }

 private:
  std::ofstream out_;
  const std::vector<Probe>* probes_;
  std::size_t rows_ = 0;
};

// 64-bit FNV-1a of a text, as 16 hex digits (identifies the effective config).
std::string fnv1a_hex(const std::string& text);

}  // namespace alula::kernel
