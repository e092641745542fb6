// The mesh types of the "meshes" section (internal to the kernel). Each type is one
// generator in its own file (mesh_rectangle.cpp, ...), listed in mesh_types() with the
// keys it reads; mesh.cpp checks the keys against that list, calls the generator and
// adds the result to the model. The file-based type "gmsh" is one more entry whose
// generator reads the file named by its "file" key (a text key, relative to the config's
// directory, which MeshReader::where().file gives).
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "alula/config/error.hpp"
#include "alula/config/expressions.hpp"
#include "alula/kernel/mesh.hpp"

namespace alula::kernel::detail {

// What a key of a mesh object holds: it picks the reader and the schema of the key.
enum class MeshKeyKind {
  number,     // a number or constant expression
  point,      // 3 numbers
  pair,       // 2 numbers
  divisions,  // 2 integers >= 1
  count,      // 1 integer >= 1
  axes,       // {"x": [3 numbers], "y": [3 numbers]}
  text,       // a string
};

struct MeshKey {
  const char* name;
  MeshKeyKind kind;
  bool required;
  const char* doc;
};

// One mesh object of the config, read key by key: numbers through the constants, every
// error at the member's pointer. Keys were checked against the type's list before.
class MeshReader {
 public:
  MeshReader(std::string name, const nlohmann::json& object, config::Where where,
             const config::Constants& constants)
      : name_(std::move(name)),
        object_(object),
        where_(std::move(where)),
        c_(constants) {}

  const std::string& name() const { return name_; }
  const config::Where& where() const { return where_; }
  config::Where at(const char* key) const { return where_.child(key); }
  bool has(const char* key) const { return object_.contains(key); }

  double number(const char* key) const;
  Eigen::Vector3d point(const char* key) const;
  std::array<double, 2> pair(const char* key) const;
  // "divisions": two integers >= 1, at most kMaxNodes nodes in all.
  std::array<alula_index, 2> divisions(const char* key) const;
  // One integer >= 1 ("divisions" of a line), at most kMaxNodes - 1.
  alula_index count(const char* key) const;
  // "axes" (optional): the frame [ex ey ez] of {"x", "y"}; identity when absent.
  Eigen::Matrix3d axes(const char* key) const;
  std::string text(const char* key) const;

  // Bounds the memory a config can ask for (a mesh of 1e7 nodes is already ~1 GB of
  // model and solver data).
  static constexpr double kMaxNodes = 1e7;

 private:
  std::string name_;
  const nlohmann::json& object_;
  config::Where where_;
  const config::Constants& c_;
};

// Refuses, at the mesh's pointer, a mesh whose estimated memory (nodes and elements
// times the bytes each takes in validation, measured) exceeds the machine's physical
// memory: called before the mesh is built, so the refusal comes before the allocation
// (a 1000 x 1000 mesh needed more than 6 GB and ended in a bare std::bad_alloc).
void check_mesh_memory(double nodes, double elements, const config::Where& mesh);

struct MeshType {
  const char* name;
  const char* doc;
  std::vector<MeshKey> keys;  // besides "type"
  std::function<Mesh(const MeshReader&)> generate;
};

// Every mesh type, in documentation order.
const std::vector<MeshType>& mesh_types();

Mesh generate_rectangle(const MeshReader& r);
Mesh generate_annular_sector(const MeshReader& r);
Mesh generate_cylindrical_sector(const MeshReader& r);
Mesh generate_spherical_sector(const MeshReader& r);
// "line": nodes <mesh>.<i> on a segment, no quads (mesh_line.cpp).
Mesh generate_line(const MeshReader& r);
// "gmsh": reads a Gmsh MSH file (ASCII 4.1 or 2.2), mesh_gmsh.cpp.
Mesh generate_gmsh(const MeshReader& r);

// A structured grid of (n1 + 1) x (n2 + 1) nodes, (i, j) at local index
// j * (n1 + 1) + i (i runs fastest), labelled "<mesh>.<i>.<j>", and n1 x n2 quads,
// quad (i, j) at index j * n1 + i. The structured generators share it: only positions,
// orientation of the quads and the names of the edge sets differ.
class Grid {
 public:
  Grid(alula_index n1, alula_index n2) : n1_(n1), n2_(n2) {}
  alula_index index(alula_index i, alula_index j) const { return j * (n1_ + 1) + i; }
  // i / n1 and j / n2, exactly 1 at the last node (so edges land exactly on the ends).
  double s1(alula_index i) const { return static_cast<double>(i) / n1_; }
  double s2(alula_index j) const { return static_cast<double>(j) / n2_; }

  // Nodes and quads. position(i, j) gives each reference position; quads are
  // (i,j), (i+1,j), (i+1,j+1), (i,j+1), which is counter-clockwise about
  // d1 x d2 (d1, d2 the directions of increasing i and j); reversed = true lists them
  // the other way round, for a normal -d1 x d2.
  Mesh make(const std::string& name, const std::string& type,
            const std::function<Eigen::Vector3d(alula_index, alula_index)>& position,
            bool reversed) const;
  // Nodes i = 0..n1 at fixed j, and j = 0..n2 at fixed i (increasing along the edge).
  std::vector<alula_index> along_1(alula_index j) const;
  std::vector<alula_index> along_2(alula_index i) const;
  // Adds "<mesh>.<suffix>" (every grid mesh starts with "<mesh>.all").
  static void add_set(Mesh& mesh, const std::string& suffix,
                      std::vector<alula_index> nodes);

 private:
  alula_index n1_, n2_;
};

// Shared checks of the sector types: th0 != th1 and |th1 - th0| <= 2 pi (a full turn
// is a slit surface: distinct nodes at both ends). Errors at the "angles" pointer.
void check_angles(const MeshReader& r, const char* key, const std::array<double, 2>& th);

}  // namespace alula::kernel::detail
