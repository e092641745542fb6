// Output directory, probe CSV and summary.json.
//
// Layout of an output directory (docs/output.md):
//   summary.json   what ran and how it ended (written at the end, and on failure)
//   probes.csv     header row; one row per output point: the abscissa (t or lambda)
//                  then one column per probe component
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/probes.hpp"
#include "alula/kernel/row_file.hpp"

namespace alula::kernel {

// Creates the directory (and parents) and proves it writable; KernelError otherwise.
void prepare_output_directory(const std::filesystem::path& dir);

// Removes what an earlier run wrote into dir (summary.json, probes.csv, eigen.csv, the
// PVD collections and vtu/ frames, static/ of an eigen analysis), so the directory holds
// the files of one run only; a directory without an Alula summary.json is left as it
// is. Returns the number of files removed.
std::size_t remove_previous_run(const std::filesystem::path& dir);

// Writes summary.json through a temporary file and a rename, so a reader never sees
// half a file; a failed write (a full disk) throws a KernelError naming the file.
void write_summary(const std::filesystem::path& dir, const nlohmann::json& summary);

// probes.csv: each row handed to the operating system as it is written (RowFile), so
// the file holds every row computed so far, in whole rows, whatever ends the run; a
// failed write throws (the run fails with the file and the reason).
class ProbeWriter {
 public:
  ProbeWriter(const std::filesystem::path& file, const std::string& abscissa,
              const std::vector<Probe>& probes);
  // Resuming: the file cut back to `bytes` (its size at the checkpoint, rows whole),
  // then appended to; rows and the last row's values as they were then.
  ProbeWriter(const std::filesystem::path& file, const std::vector<Probe>& probes,
              std::uint64_t bytes, std::size_t rows, std::vector<double> last);
  // Writes the probes' values at state s as one row; returns them.
  const std::vector<double>& row(double abscissa, const Model& m, const State& s,
                                 const ProbeIntegrals* work = nullptr);
  // The rows so far made durable (fsync: checkpoints).
  void sync() { file_.sync(); }
  std::size_t rows() const { return rows_; }
  std::uint64_t bytes() const { return file_.size(); }
  // The values of the last row written (empty before the first).
  const std::vector<double>& last() const { return last_; }

 private:
  RowFile file_;
  const std::vector<Probe>* probes_;
  std::size_t rows_ = 0;
  std::vector<double> last_;
  std::string text_;  // the row being formatted (capacity kept)
};

// 64-bit FNV-1a of a text, as 16 hex digits (identifies the effective config).
std::string fnv1a_hex(const std::string& text);

}  // namespace alula::kernel
