// VTU time series for ParaView: one UnstructuredGrid file per part and output step,
// and one PVD collection per part listing them (docs/output.md).
//
//   VtuSeries vtu(dir, model, "t");          // once per run, after the model is built
//   vtu.write(model, state, state.t);        // every output step
//
// Layout:
//   <dir>/vtu/<part>_<step>.vtu   step = 000000, 000001, ... (one counter for all parts)
//   <dir>/<part>.pvd              rewritten (temporary file + rename) after every write
// Parts:
//   - one per instance type with a cell type: each instance a cell whose points are its
//     nodes; point data displacement, rotation_vector, velocity, angular_velocity, node,
//     and the node output fields (averaged over the instances of the part sharing the
//     point); cell data instance and the instance output fields;
//   - one per instance implementing visual_size/visual_mesh (named after its label):
//     the geometry it draws, its visual fields as cell data.
// Files are XML UnstructuredGrid, Float64 points, raw binary appended data with
// UInt64 block headers (what VTK/ParaView write themselves when uncompressed).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "alula/kernel/checkpoint.hpp"
#include "alula/kernel/model.hpp"

namespace alula::kernel {

class VtuSeries {
 public:
  // Fixes the parts, their points and cells, and every buffer. abscissa is the name of
  // the PVD timestep ("t" or "lambda"); the hooks see analysis = dynamic for "t" and
  // static otherwise, unless analysis (ALULA_ANALYSIS_*) is given. Creates <dir>/vtu.
  // The model must outlive the series and keep its instances.
  VtuSeries(const std::filesystem::path& dir, const Model& m, std::string abscissa,
            int analysis = 0);
  VtuSeries(const VtuSeries&) = delete;
  VtuSeries& operator=(const VtuSeries&) = delete;
  ~VtuSeries();

  // Writes every part at state st (nodes, internal unknowns, t, lambda) and updates
  // the PVDs. A hook returning non-OK, or a malformed visual mesh, throws a
  // KernelError naming the instance; a file that cannot be written names the file.
  void write(const Model& m, const State& st, double abscissa);

  // Checkpoints: the frame count and each part's collection; load() also rewrites the
  // PVDs and removes the frames a run wrote after the checkpoint.
  void save(CheckpointData& d) const;
  void load(CheckpointData& d);

  // Part names (file stems), structural parts first, in model order.
  std::vector<std::string> part_names() const;
  std::size_t steps() const { return steps_; }
  const std::filesystem::path& directory() const { return dir_; }

  struct Part;  // defined in vtu_series.cpp

 private:
  void fill_structural(Part& p, const Model& m, const State& st);
  void fill_visual(Part& p, const Model& m, const State& st);
  void write_vtu(Part& p, const std::filesystem::path& file, double abscissa);
  void write_pvd(Part& p, double abscissa, const std::string& vtu_name);
  void write_pvd_file(Part& p);

  std::filesystem::path dir_;
  std::string abscissa_;
  int analysis_;
  std::vector<std::unique_ptr<Part>> parts_;
  std::size_t steps_ = 0;
  // Scratch shared by every instance call, sized once for the largest instance.
  std::vector<alula_node_state> node_buf_;
  std::vector<double> out_buf_;
  std::string header_;  // XML header of the file being written
};

}  // namespace alula::kernel
