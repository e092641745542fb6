// VTU/PVD series and the progress line: files written for a model of plugin instances
// are parsed back (XML header, raw appended binary blocks) and compared with what the
// instances and node states hold; the progress line with an injected clock.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "alula/kernel/error.hpp"
#include "alula/kernel/progress.hpp"
#include "alula/kernel/vtu_series.hpp"
#include "alula/rotation.hpp"
#include "model_fixture.hpp"

namespace fs = std::filesystem;
using namespace alula::kernel;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("alula_test_vtu_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// ALULA_TEST_KEEP=1 keeps the files (to open them in ParaView).
void cleanup(const fs::path& d) {
  if (std::getenv("ALULA_TEST_KEEP") == nullptr) fs::remove_all(d);
}

std::string attribute(const std::string& tag, const std::string& name) {
  const std::regex re("\\b" + name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(tag, m, re) ? m[1].str() : "";
}

// A VTU as this writer makes it: XML header, then raw appended blocks (UInt64 byte
// count, data) at each DataArray's offset after the '_'.
struct Vtu {
  long n_points = -1, n_cells = -1;
  struct Arr {
    std::string section, type;
    int n_components = 1;
    std::vector<double> f64;
    std::vector<std::int64_t> i64;
    std::vector<std::uint8_t> u8;
  };
  std::map<std::string, Arr> arrays;  // "PointData/displacement", "Points", ...

  explicit Vtu(const fs::path& file) {
    const std::string s = read_file(file);
    EXPECT_NE(s.find("type=\"UnstructuredGrid\""), std::string::npos);
    EXPECT_NE(s.find("header_type=\"UInt64\""), std::string::npos);
    const std::size_t app = s.find("<AppendedData encoding=\"raw\">");
    EXPECT_NE(app, std::string::npos);
    const std::size_t data = s.find('_', app) + 1;
    EXPECT_EQ(s.substr(s.size() - 30), "\n  </AppendedData>\n</VTKFile>\n");
    const std::string head = s.substr(0, app);
    std::smatch m;
    if (std::regex_search(head, m, std::regex("<Piece ([^>]*)>"))) {
      n_points = std::stol(attribute(m[1].str(), "NumberOfPoints"));
      n_cells = std::stol(attribute(m[1].str(), "NumberOfCells"));
    }
    const std::regex tag_re(
        "<(/?)(FieldData|PointData|CellData|Points|Cells|DataArray)"
        "([^>]*)>");
    std::string section;
    for (auto it = std::sregex_iterator(head.begin(), head.end(), tag_re);
         it != std::sregex_iterator(); ++it) {
      const std::smatch& t = *it;
      if (t[2] != "DataArray") {
        section = t[1] == "/" ? "" : t[2].str();
        continue;
      }
      const std::string a = t[3].str();
      Arr arr;
      arr.section = section;
      arr.type = attribute(a, "type");
      const std::string nc = attribute(a, "NumberOfComponents");
      arr.n_components = nc.empty() ? 1 : std::stoi(nc);
      EXPECT_EQ(attribute(a, "format"), "appended");
      const std::size_t at = data + std::stoul(attribute(a, "offset"));
      std::uint64_t bytes = 0;
      std::memcpy(&bytes, s.data() + at, sizeof bytes);
      const char* p = s.data() + at + sizeof bytes;
      EXPECT_LE(at + sizeof bytes + bytes, s.size());
      if (arr.type == "Float64") {
        arr.f64.resize(bytes / 8);
        std::memcpy(arr.f64.data(), p, bytes);
      } else if (arr.type == "Int64") {
        arr.i64.resize(bytes / 8);
        std::memcpy(arr.i64.data(), p, bytes);
      } else if (arr.type == "UInt8") {
        arr.u8.assign(p, p + bytes);
      } else {
        ADD_FAILURE() << "unexpected type " << arr.type;
      }
      const std::string name = attribute(a, "Name");
      arrays[name.empty() ? section : section + "/" + name] = std::move(arr);
    }
  }
  const Arr& at(const std::string& key) const {
    auto it = arrays.find(key);
    if (it == arrays.end()) throw std::runtime_error("no array " + key);
    return it->second;
  }
};

// (timestep, file) of every DataSet of a PVD.
std::vector<std::pair<double, std::string>> read_pvd(const fs::path& file) {
  const std::string s = read_file(file);
  EXPECT_NE(s.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(s.find("</Collection>\n</VTKFile>"), std::string::npos);
  std::vector<std::pair<double, std::string>> r;
  const std::regex re("<DataSet ([^>]*)/>");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re);
       it != std::sregex_iterator(); ++it) {
    const std::string a = (*it)[1].str();
    r.emplace_back(std::stod(attribute(a, "timestep")), attribute(a, "file"));
  }
  return r;
}

const char* kConfig = R"({
  "alula": 1,
  "nodes": [
    {"label": "a", "position": [0, 0, 0]},
    {"label": "b", "position": [1, 0, 0]},
    {"label": "c", "position": [1, 1, 0]},
    {"label": "d", "position": [5, 5, 5]}
  ],
  "contributions": [
    {"type": "example_spring", "label": "s1", "node1": "a", "node2": "b", "stiffness": 100},
    {"type": "rec_contribution", "label": "rec", "node": "d", "gain": 2.5, "drive": "t"},
    {"type": "example_spring", "label": "s2", "node1": "b", "node2": "c", "stiffness": 200}
  ],
  "aerodynamics": [
    {"type": "rec_visual", "label": "wing", "gamma": 3, "chord": 0.25, "panels": 2}
  ],
  "analysis": {"type": "check"}
})";

}  // namespace

TEST(VtuSeries, PartsPointsCellsArraysAndCollections) {
  alula::test::ModelFixture fx({"test_recording", "example"}, kConfig);
  Model& m = fx.model();
  const fs::path dir = fresh_dir("parts");
  VtuSeries vtu(dir, m, "t");
  EXPECT_EQ(vtu.part_names(),
            (std::vector<std::string>{"example_spring", "rec_contribution", "wing"}));

  alula::kernel::State& st = fx.state;
  vtu.write(m, st, 0.0);
  // Step 1: c moved to (1, 1.5, 0) (s2 stretched by 0.5), b turned 90 deg about z.
  st.t = 0.5;
  st.nodes[2].x[1] = 1.5;
  st.nodes[2].v[0] = 7.0;
  const Eigen::Matrix3d Rz = alula::so3::exp(Eigen::Vector3d(0, 0, std::numbers::pi / 2));
  Eigen::Map<Eigen::Matrix3d>(st.nodes[1].R) = Rz;
  vtu.write(m, st, 0.5);
  EXPECT_EQ(vtu.steps(), 2u);

  for (const std::string part : {"example_spring", "rec_contribution", "wing"}) {
    const auto ds = read_pvd(dir / (part + ".pvd"));
    ASSERT_EQ(ds.size(), 2u) << part;
    EXPECT_EQ(ds[0].first, 0.0);
    EXPECT_EQ(ds[1].first, 0.5);
    EXPECT_EQ(ds[0].second, "vtu/" + part + "_000000.vtu");
    EXPECT_EQ(ds[1].second, "vtu/" + part + "_000001.vtu");
    EXPECT_TRUE(fs::exists(dir / ds[1].second));
    EXPECT_FALSE(fs::exists(dir / (part + ".pvd.tmp")));
  }

  // Springs: points a, b, c (d is not used by them), one line each.
  const Vtu s(dir / "vtu" / "example_spring_000001.vtu");
  EXPECT_EQ(s.n_points, 3);
  EXPECT_EQ(s.n_cells, 2);
  EXPECT_EQ(s.at("Cells/connectivity").i64, (std::vector<std::int64_t>{0, 1, 1, 2}));
  EXPECT_EQ(s.at("Cells/offsets").i64, (std::vector<std::int64_t>{2, 4}));
  EXPECT_EQ(s.at("Cells/types").u8, (std::vector<std::uint8_t>{3, 3}));
  EXPECT_EQ(s.at("PointData/node").i64, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(s.at("CellData/instance").i64, (std::vector<std::int64_t>{0, 2}));
  const auto& pts = s.at("Points");
  EXPECT_EQ(pts.n_components, 3);
  EXPECT_EQ(pts.f64, (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1.5, 0}));
  EXPECT_EQ(s.at("PointData/displacement").f64,
            (std::vector<double>{0, 0, 0, 0, 0, 0, 0, 0.5, 0}));
  EXPECT_EQ(s.at("PointData/velocity").f64,
            (std::vector<double>{0, 0, 0, 0, 0, 0, 7, 0, 0}));
  const auto& rot = s.at("PointData/rotation_vector").f64;
  ASSERT_EQ(rot.size(), 9u);
  EXPECT_NEAR(rot[5], std::numbers::pi / 2, 1e-14);
  EXPECT_NEAR(std::abs(rot[3]) + std::abs(rot[4]) + std::abs(rot[8]), 0.0, 1e-14);
  const auto& axial = s.at("CellData/axial_force");
  EXPECT_EQ(axial.n_components, 1);
  ASSERT_EQ(axial.f64.size(), 2u);
  EXPECT_NEAR(axial.f64[0], 0.0, 1e-12);
  EXPECT_NEAR(axial.f64[1], 200 * 0.5, 1e-10);
  EXPECT_EQ(s.at("FieldData/TimeValue").f64, (std::vector<double>{0.5}));

  // Step 0 holds the reference state.
  const Vtu s0(dir / "vtu" / "example_spring_000000.vtu");
  EXPECT_EQ(s0.at("Points").f64, (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0}));
  EXPECT_EQ(s0.at("CellData/axial_force").f64, (std::vector<double>{0, 0}));

  // The recording contribution: a vertex with the 2-component "echo" = (gain, t).
  const Vtu r(dir / "vtu" / "rec_contribution_000001.vtu");
  EXPECT_EQ(r.n_points, 1);
  EXPECT_EQ(r.n_cells, 1);
  EXPECT_EQ(r.at("Cells/types").u8, (std::vector<std::uint8_t>{1}));
  EXPECT_EQ(r.at("Points").f64, (std::vector<double>{5, 5, 5}));
  EXPECT_EQ(r.at("PointData/node").i64, (std::vector<std::int64_t>{3}));
  EXPECT_EQ(r.at("CellData/echo").n_components, 2);
  EXPECT_EQ(r.at("CellData/echo").f64, (std::vector<double>{2.5, 0.5}));

  // The visual part: two quads, gamma = 3 (c + 1), normal (0, 0, 1).
  const Vtu w(dir / "vtu" / "wing_000001.vtu");
  EXPECT_EQ(w.n_points, 6);
  EXPECT_EQ(w.n_cells, 2);
  EXPECT_EQ(w.at("Cells/connectivity").i64,
            (std::vector<std::int64_t>{0, 2, 3, 1, 2, 4, 5, 3}));
  EXPECT_EQ(w.at("Cells/offsets").i64, (std::vector<std::int64_t>{4, 8}));
  EXPECT_EQ(w.at("Cells/types").u8, (std::vector<std::uint8_t>{9, 9}));
  EXPECT_EQ(w.at("Points").f64, (std::vector<double>{0, 0, 0, 0, 0.25, 0, 1, 0, 0, 1,
                                                     0.25, 0, 2, 0, 0, 2, 0.25, 0}));
  EXPECT_EQ(w.at("CellData/gamma").f64, (std::vector<double>{3, 6}));
  EXPECT_EQ(w.at("CellData/normal").n_components, 3);
  EXPECT_EQ(w.at("CellData/normal").f64, (std::vector<double>{0, 0, 1, 0, 0, 1}));
  cleanup(dir);
}

// ------------------------------------------------------------ synthetic quads

namespace {

// A contribution type written against the C table directly: a quad with an instance
// field "membrane_force" (3) = (index, t, 0) and a node field "strain" = index.
struct Quad {
  std::array<alula_index, 4> nodes{};
  double index = 0;
  bool fail = false;
};
const alula_output_decl kQuadOutputs[] = {
    {"membrane_force", "N/m", ALULA_OUTPUT_INSTANCE, 3},
    {"strain", "", ALULA_OUTPUT_NODE, 1}};
alula_status quad_output(void* self, const alula_eval* ev, alula_real* v,
                         alula_message* msg) {
  const auto* q = static_cast<const Quad*>(self);
  if (q->fail) {
    std::snprintf(msg->text, sizeof msg->text, "no output today");
    return ALULA_FATAL;
  }
  v[0] = q->index;
  v[1] = ev->t;
  v[2] = 0.0;
  for (int k = 0; k < 4; ++k) v[3 + k] = q->index;
  return ALULA_OK;
}
void quad_destroy(void*) {}

struct SyntheticModel {
  alula_type_vtable vt{};
  alula_type_decl decl{};
  LoadedPlugin plugin;
  TypeEntry entry;
  std::vector<std::unique_ptr<Quad>> quads;
  Model m;
  alula::kernel::State state;

  // nx x ny quads on the unit grid in the xy plane.
  SyntheticModel(int nx, int ny) {
    vt.destroy = &quad_destroy;
    vt.output = &quad_output;
    decl.name = "synthetic_quad";
    decl.kind = ALULA_KIND_CONTRIBUTION;
    decl.vtable = &vt;
    plugin.path = "synthetic.so";
    entry.decl = &decl;
    entry.plugin = &plugin;
    auto id = [&](int i, int j) { return static_cast<alula_index>(j * (nx + 1) + i); };
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        NodeRecord n;
        n.label = "n" + std::to_string(id(i, j));
        n.x0 = Eigen::Vector3d(i, j, 0);
        m.nodes.push_back(n);
      }
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        auto q = std::make_unique<Quad>();
        q->nodes = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
        q->index = static_cast<double>(quads.size());
        auto inst = std::make_unique<Instance>();
        inst->label = "q" + std::to_string(quads.size());
        inst->section = "contributions";
        inst->type = &entry;
        inst->self = q.get();
        inst->model = &m;
        inst->info.n_nodes = 4;
        inst->info.nodes = q->nodes.data();
        inst->info.cell_type = ALULA_CELL_QUAD;
        inst->info.n_outputs = 2;
        inst->info.outputs = kQuadOutputs;
        m.instances.push_back(std::move(inst));
        quads.push_back(std::move(q));
      }
    for (const auto& inst : m.instances) {
      inst->q_first = m.n_internal_total;
      m.n_internal_total += static_cast<std::size_t>(inst->info.n_internal);
    }
    state = m.reference_state();
  }
};

}  // namespace

TEST(VtuSeries, NodeFieldsAreAveragedOverTheInstancesSharingAPoint) {
  SyntheticModel sm(3, 2);
  const fs::path dir = fresh_dir("average");
  VtuSeries vtu(dir, sm.m, "lambda");
  sm.state.t = 0.25;
  vtu.write(sm.m, sm.state, 1.0);
  const Vtu v(dir / "vtu" / "synthetic_quad_000000.vtu");
  EXPECT_EQ(v.n_points, 12);
  EXPECT_EQ(v.n_cells, 6);
  const auto& strain = v.at("PointData/strain").f64;
  ASSERT_EQ(strain.size(), 12u);
  EXPECT_EQ(strain[0], 0.0);                    // corner: quad 0 only
  EXPECT_EQ(strain[5], (0.0 + 1 + 3 + 4) / 4);  // interior point (1, 1)
  EXPECT_EQ(strain[1], (0.0 + 1) / 2);          // edge point (1, 0)
  const auto& mf = v.at("CellData/membrane_force");
  EXPECT_EQ(mf.n_components, 3);
  EXPECT_EQ(mf.f64[3 * 4 + 0], 4.0);
  EXPECT_EQ(mf.f64[3 * 4 + 1], 0.25);
  EXPECT_EQ(read_pvd(dir / "synthetic_quad.pvd").at(0).first, 1.0);
  cleanup(dir);
}

TEST(VtuSeries, AFailingHookNamesTheInstance) {
  SyntheticModel sm(2, 1);
  const fs::path dir = fresh_dir("fail");
  VtuSeries vtu(dir, sm.m, "t");
  vtu.write(sm.m, sm.state, 0.0);
  sm.quads[1]->fail = true;
  try {
    vtu.write(sm.m, sm.state, 0.1);
    FAIL() << "a failing output hook was not reported";
  } catch (const KernelError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("'q1'"), std::string::npos) << w;
    EXPECT_NE(w.find("synthetic_quad"), std::string::npos) << w;
    EXPECT_NE(w.find("no output today"), std::string::npos) << w;
  }
  // The collection still lists the step that was written, and only that one.
  EXPECT_EQ(read_pvd(dir / "synthetic_quad.pvd").size(), 1u);
  cleanup(dir);
}

TEST(VtuSeries, TimingOfAWriteOf2000Quads) {
  SyntheticModel sm(50, 40);  // 2000 quads, 2091 nodes
  const fs::path dir = fresh_dir("timing");
  VtuSeries vtu(dir, sm.m, "t");
  for (auto& s : sm.state.nodes) s.x[2] = 0.01 * s.x[0];
  const int n = 50;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) vtu.write(sm.m, sm.state, 0.01 * k);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
          .count() /
      n;
  std::cout << "one write of 2000 quads (" << sm.m.nodes.size() << " nodes, "
            << fs::file_size(dir / "vtu" / "synthetic_quad_000000.vtu")
            << " bytes): " << ms << " ms\n";
  EXPECT_EQ(read_pvd(dir / "synthetic_quad.pvd").size(), static_cast<std::size_t>(n));
  EXPECT_LT(ms, 200.0);
  cleanup(dir);
}

// ------------------------------------------------------------------ progress

namespace {

struct Captured {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* f = open_memstream(&buf, &size);
  ~Captured() {
    std::fclose(f);
    std::free(buf);
  }
  std::string text() {
    std::fflush(f);
    return std::string(buf, size);
  }
};

}  // namespace

TEST(Progress, TerminalLineRewrittenAtMostOncePerSecond) {
  Captured out;
  double now = 10.0;
  Progress p("t", 0.0, 1.0, {out.f, 1, [&] { return now; }});
  now = 10.5;
  p.update(0.1, 10);
  EXPECT_EQ(out.text(), "");  // nothing in the first second
  now = 11.5;
  p.update(0.25, 100);
  EXPECT_EQ(out.text(),
            "\ralula: t = 0.25 / 1 (25.0%), 100 steps, 6.7e1 steps/s, ETA 5 s");
  const std::string first = out.text();
  now = 12.0;
  p.update(0.3, 120);  // within a second of the last line
  EXPECT_EQ(out.text(), first);
  now = 12.6;
  p.update(0.5, 200);
  EXPECT_NE(
      out.text().find("\ralula: t = 0.5 / 1 (50.0%), 200 steps, 7.7e1 steps/s, ETA 3 s"),
      std::string::npos)
      << out.text();
  now = 14.6;
  p.update(1.0, 400);
  p.done();
  const std::string all = out.text();
  EXPECT_NE(all.find("\ralula: t = 1 / 1 (100.0%), 400 steps in 5 s, 8.7e1 steps/s"),
            std::string::npos)
      << all;
  EXPECT_EQ(all.back(), '\n');
  p.done();  // once only
  EXPECT_EQ(out.text(), all);
}

TEST(Progress, PlainLinesEveryFiveSecondsWhenNotATerminal) {
  Captured out;
  double now = 0.0;
  Progress p("lambda", 0.0, 2.0, {out.f, 0, [&] { return now; }});
  now = 4.0;
  p.update(0.5, 4);
  EXPECT_EQ(out.text(), "");
  now = 5.0;
  p.update(0.5, 5);
  EXPECT_EQ(out.text(),
            "alula: lambda = 0.5 / 2 (25.0%), 5 steps, 1.0e0 steps/s, ETA 15 s\n");
  auto lines = [&] {
    const std::string t = out.text();
    return std::count(t.begin(), t.end(), '\n');
  };
  now = 9.0;
  p.update(1.0, 9);
  EXPECT_EQ(lines(), 1);
  now = 10.0;
  p.update(1.0, 10);
  EXPECT_EQ(lines(), 2);
}

TEST(Progress, QuietForShortRunsAndFormats) {
  Captured out;
  double now = 0.0;
  Progress p("t", 0.0, 1.0, {out.f, 1, [&] { return now; }});
  now = 0.5;
  p.update(1.0, 3);
  p.done();
  EXPECT_EQ(out.text(), "");
  EXPECT_EQ(p.line(0.001, 12345, 100.0),
            "alula: t = 0.001 / 1 (0.1%), 12345 steps, 1.2e2 steps/s, ETA 27 h 45 min");
  EXPECT_EQ(p.line(0.5, 9999, 750.0),
            "alula: t = 0.5 / 1 (50.0%), 9999 steps, 1.3e1 steps/s, ETA 12 min 30 s");
  EXPECT_EQ(p.line(0.0, 0, 0.0), "alula: t = 0 / 1 (0.0%), 0 steps, 0 steps/s, ETA ?");
  EXPECT_EQ(p.line(0.123456, 956, 1.0),
            "alula: t = 0.1235 / 1 (12.3%), 956 steps, 9.6e2 steps/s, ETA 7 s");
}

// Issue 19: a run whose time barely moves had an ETA of 1e300 s, printed through
// lround as -9223372036854775808 s. Past a year (or not finite) it is "unknown".
TEST(Progress, EtaBeyondAYearIsUnknown) {
  Progress p("t", 0.0, 1.0, {nullptr, 0, [] { return 0.0; }});
  EXPECT_EQ(p.line(1e-300, 10, 10.0),
            "alula: t = 1e-300 / 1 (0.0%), 10 steps, 1.0e0 steps/s, ETA unknown");
  // One year of estimate still prints (8766 h = 365.25 days), just beyond it does not.
  const double year = 365.25 * 86400.0;
  EXPECT_EQ(p.line(0.5, 10, year),
            "alula: t = 0.5 / 1 (50.0%), 10 steps, 3.2e-7 steps/s, "
            "ETA 8766 h 00 min");
  EXPECT_EQ(p.line(0.5, 10, 1.01 * year),
            "alula: t = 0.5 / 1 (50.0%), 10 steps, 3.1e-7 steps/s, ETA unknown");
}
