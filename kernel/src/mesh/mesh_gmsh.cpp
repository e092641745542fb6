// "gmsh": a quad mesh imported from a Gmsh MSH file, ASCII format 4.1 or 2.2.
//
// Read: the nodes, the 4-node quadrangles (element type 3) as the mesh's quads, and the
// physical groups, which become node sets (in 4.1 an element belongs to an entity of
// $Entities, which carries the physical tags; in 2.2 an element's first tag is its
// physical tag). 2-node lines (1) and points (15) count only for the groups. Any other
// element type is refused rather than skipped: a surface with a triangle or a
// second-order quad dropped would be a silently different structure.
//
// Every error is a config error at the "file" key naming the MSH file and its line.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "alula/config/format.hpp"
#include "mesh_generators.hpp"

namespace alula::kernel::detail {
namespace {

namespace fs = std::filesystem;

constexpr int kPoint = 15, kLine = 1, kQuad = 3;

int nodes_of(int type) {
  return type == kQuad ? 4 : type == kLine ? 2 : 1;
}
int dim_of(int type) {
  return type == kQuad ? 2 : type == kLine ? 1 : 0;
}

// Names of the common Gmsh element types, so that a refusal says what was found.
std::string type_name(int type) {
  static const std::map<int, const char*> names = {
      {1, "2-node line"},        {2, "3-node triangle"},      {3, "4-node quadrangle"},
      {4, "4-node tetrahedron"}, {5, "8-node hexahedron"},    {6, "6-node prism"},
      {7, "5-node pyramid"},     {8, "3-node line"},          {9, "6-node triangle"},
      {10, "9-node quadrangle"}, {11, "10-node tetrahedron"}, {12, "27-node hexahedron"},
      {13, "18-node prism"},     {14, "14-node pyramid"},     {15, "1-node point"},
      {16, "8-node quadrangle"}, {17, "20-node hexahedron"},  {18, "15-node prism"},
      {19, "13-node pyramid"},   {20, "9-node triangle"},     {21, "10-node triangle"},
      {22, "12-node triangle"},  {23, "15-node triangle"},    {24, "15-node triangle"},
      {25, "21-node triangle"},  {26, "4-node line"},         {27, "5-node line"},
      {28, "6-node line"},       {36, "16-node quadrangle"},  {37, "25-node quadrangle"}};
  const auto it = names.find(type);
  return it == names.end()
             ? "element type " + std::to_string(type)
             : "element type " + std::to_string(type) + " (" + it->second + ")";
}

// Refuses every type but points, lines and quads, saying what would serve instead.
std::string unsupported(int type) {
  static const std::vector<int> triangles = {2, 9, 20, 21, 22, 23, 24, 25};
  std::string why;
  if (std::find(triangles.begin(), triangles.end(), type) != triangles.end())
    why = "; triangles need a triangle shell, not available";
  else if (type == 10 || type == 16 || type == 36 || type == 37 || type == 8 ||
           (type >= 26 && type <= 28))
    why = "; a higher-order element: mesh at order 1 (Gmsh: -order 1)";
  else if (type >= 4 && type <= 19)
    why = "; a volume element: a shell mesh is a surface";
  return type_name(type) +
         ": only 4-node quadrangles (type 3) are supported as elements (2-node lines, "
         "type 1, and points, type 15, are read for physical groups)" +
         why;
}

// A file token as message text: printable ASCII only (a binary file's bytes would make
// the message, and any JSON it is written to, unreadable), cut at 40 characters.
std::string shown(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 40)) s += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (token.size() > 40) s += "...";
  return "'" + s + "'";
}

// Valid UTF-8 without control characters: physical names become node set names, which
// reach messages and JSON output.
bool clean_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t more = 0;  // continuation bytes of this character
    if (c < 0x20 || c == 0x7f)
      return false;
    else if (c < 0x80)
      more = 0;
    else if (c >= 0xc2 && c <= 0xdf)
      more = 1;
    else if (c >= 0xe0 && c <= 0xef)
      more = 2;
    else if (c >= 0xf0 && c <= 0xf4)
      more = 3;
    else
      return false;
    if (i + more >= s.size() && more > 0) return false;
    for (std::size_t k = 1; k <= more; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return false;
    i += more + 1;
  }
  return true;
}

// The file's text read token by token (whitespace-separated), with the line of each
// token, inside the section being read: a missing token is a truncated section.
class MshText {
 public:
  MshText(std::string text, std::string path, config::Where at)
      : text_(std::move(text)), path_(std::move(path)), at_(std::move(at)) {}

  std::size_t line() const { return token_line_; }

  [[noreturn]] void fail_at(std::size_t line, const std::string& message) const {
    at_.fail(path_ + ":" + std::to_string(line) + ": " + message);
  }
  [[noreturn]] void fail(const std::string& message) const {
    fail_at(token_line_, message);
  }

  // The next token; empty at the end of the file.
  std::string_view token() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    if (pos_ > start) token_line_ = line_;
    return std::string_view(text_).substr(start, pos_ - start);
  }

  void begin(std::string section) {
    section_ = std::move(section);
    section_line_ = token_line_;
  }

  // A token of the current section: the end of the file, or the next section's
  // header, where a value is due means the section is shorter than it says.
  std::string_view need(const std::string& what) {
    const std::string_view t = token();
    if (t.empty())
      fail("the file ends in the $" + section_ + " section (begun at line " +
           std::to_string(section_line_) + ") where " + what +
           " is due: the file is truncated (no $End" + section_ + ")");
    if (t[0] == '$')
      fail("expected " + what + ", got " + shown(t) + ": the $" + section_ +
           " section (begun at line " + std::to_string(section_line_) +
           ") is shorter than its counts declare");
    return t;
  }

  std::int64_t integer(const std::string& what, std::int64_t min, std::int64_t max) {
    const std::string_view t = need(what);
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range && end == t.data() + t.size())
      fail("expected " + what + ", got " + shown(t) + ", out of range");
    if (ec != std::errc() || end != t.data() + t.size())
      fail("expected " + what + " (an integer), got " + shown(t));
    if (v < min || v > max)
      fail("expected " + what + " " + range(min, max) + ", got " + std::to_string(v));
    return v;
  }
  int small(const std::string& what, int min, int max) {
    return static_cast<int>(integer(what, min, max));
  }
  // A count of records to read: no bound but the file's own end.
  std::int64_t count(const std::string& what) {
    return integer(what, 0, std::numeric_limits<std::int64_t>::max());
  }

  double real(const std::string& what) {
    std::string_view t = need(what);
    // from_chars refuses the '+' that other writers than Gmsh may put in front.
    if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if ((ec != std::errc() && ec != std::errc::result_out_of_range) ||
        end != t.data() + t.size())
      fail("expected " + what + " (a number), got " + shown(t));
    if (ec == std::errc::result_out_of_range || !std::isfinite(v))
      fail("expected " + what + " (a finite number), got " + shown(t));
    return v;
  }

  // A double-quoted name on the current line ($PhysicalNames).
  std::string quoted(const std::string& what) {
    skip_space();
    token_line_ = line_;
    if (pos_ >= text_.size()) need(what);  // the truncation message
    if (text_[pos_] != '"')
      fail("expected " + what + " in double quotes, got " + shown(peek()));
    const std::size_t start = ++pos_;
    while (pos_ < text_.size() && text_[pos_] != '"' && text_[pos_] != '\n') ++pos_;
    if (pos_ >= text_.size() || text_[pos_] != '"')
      fail(what + " has no closing double quote on its line");
    return text_.substr(start, pos_++ - start);
  }

  // The section's closing line, after exactly the records its counts declare.
  void end(const std::string& declared) {
    const std::string_view t = token();
    const std::string want = "$End" + section_;
    if (t.empty())
      fail("the file ends in the $" + section_ + " section (begun at line " +
           std::to_string(section_line_) + "): the file is truncated (no " + want + ")");
    if (t != want)
      fail("expected " + want + " after " + declared + ", got " + shown(t) +
           ": the section holds more than its counts declare");
  }

  // Skips a section this reader does not use, up to its closing line.
  void skip() {
    const std::string want = "$End" + section_;
    for (std::string_view t = token(); t != want; t = token())
      if (t.empty())
        fail("the file ends in the $" + section_ + " section (begun at line " +
             std::to_string(section_line_) + "): the file is truncated (no " + want +
             ")");
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view peek() const {
    std::size_t e = pos_;
    while (e < text_.size() && !is_space(text_[e])) ++e;
    return std::string_view(text_).substr(pos_, e - pos_);
  }
  static std::string range(std::int64_t min, std::int64_t max) {
    if (max == std::numeric_limits<std::int64_t>::max())
      return ">= " + std::to_string(min);
    return "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  }

  std::string text_, path_;
  config::Where at_;
  std::size_t pos_ = 0, line_ = 1, token_line_ = 1;
  std::string section_;
  std::size_t section_line_ = 0;
};

constexpr std::int64_t kMaxTag = std::numeric_limits<std::int64_t>::max();
constexpr int kMaxInt = std::numeric_limits<int>::max();
constexpr int kMinInt = std::numeric_limits<int>::min();

using GroupKey = std::pair<int, int>;  // (dimension, physical tag)

struct Element {
  int type;           // kPoint, kLine or kQuad
  std::size_t line;   // of its record
  std::int64_t tag;   // for messages
  std::size_t first;  // its node tags: Msh::element_nodes[first .. first + nodes_of)
  int dim;            // of its entity (4.1) or its type (2.2)
  int group;          // 4.1: the entity tag; 2.2: the physical tag (0: none)
};

struct Name {
  std::string name;
  std::size_t line;
};

// What the sections hold, before tags are resolved.
struct Msh {
  int version = 0;  // 41 or 22
  std::vector<std::int64_t> node_tags;
  std::vector<Eigen::Vector3d> node_x;
  std::vector<std::size_t> node_line;
  std::vector<Element> elements;
  std::vector<std::int64_t> element_nodes;
  std::map<GroupKey, Name> names;
  bool has_entities = false;
  std::map<std::pair<int, int>, std::vector<int>> entity_groups;  // (dim, tag) -> tags
  std::size_t nodes_line = 0, elements_line = 0;
};

void read_format(MshText& t, Msh& msh) {
  const std::string_view first = t.token();
  if (first != "$MeshFormat")
    t.fail("not a Gmsh MSH file: expected $MeshFormat on the first line, got " +
           (first.empty() ? std::string("an empty file") : shown(first)));
  t.begin("MeshFormat");
  const std::string_view v = t.need("the format version");
  if (v == "4.1")
    msh.version = 41;
  else if (v == "2.2")
    msh.version = 22;
  else
    t.fail("MSH format version " + shown(v) +
           " is not supported: expected 4.1 or 2.2 (Gmsh: -format msh41 or -format "
           "msh22, or Mesh.MshFileVersion)");
  if (t.small("the file type (0 ASCII, 1 binary)", 0, 1) != 0)
    t.fail(
        "binary MSH files are not supported: save the mesh as ASCII (Gmsh: "
        "Mesh.Binary = 0, or without -bin)");
  t.count("the data size");
  t.end("the format line");
}

void read_physical_names(MshText& t, Msh& msh) {
  const std::int64_t n = t.count("the number of physical names");
  for (std::int64_t k = 0; k < n; ++k) {
    const int dim = t.small("the dimension of a physical group", 0, 3);
    const int tag = t.small("a physical tag", kMinInt, kMaxInt);
    const std::size_t line = t.line();
    std::string name = t.quoted("the name of physical group " + std::to_string(tag));
    if (!clean_utf8(name))
      t.fail("the name of physical group " + std::to_string(tag) +
             " holds control characters or is not UTF-8");
    const auto [it, added] = msh.names.emplace(GroupKey{dim, tag}, Name{name, line});
    if (!added)
      t.fail("physical group (dimension " + std::to_string(dim) + ", tag " +
             std::to_string(tag) + ") is named twice (first at line " +
             std::to_string(it->second.line) + ")");
  }
  t.end(std::to_string(n) + " physical names");
}

// 4.1 only: the physical tags of each point, curve, surface and volume.
void read_entities(MshText& t, Msh& msh) {
  std::int64_t n[4];
  n[0] = t.count("the number of points");
  n[1] = t.count("the number of curves");
  n[2] = t.count("the number of surfaces");
  n[3] = t.count("the number of volumes");
  static const char* const kinds[] = {"point", "curve", "surface", "volume"};
  for (int dim = 0; dim < 4; ++dim)
    for (std::int64_t k = 0; k < n[dim]; ++k) {
      const std::string kind = kinds[dim];
      const int tag = t.small("a " + kind + " tag", kMinInt, kMaxInt);
      const std::size_t line = t.line();
      // A point has its coordinates, the others their bounding box.
      for (int c = 0; c < (dim == 0 ? 3 : 6); ++c)
        t.real(dim == 0
                   ? "a coordinate of point " + std::to_string(tag)
                   : "a bounding-box coordinate of " + kind + " " + std::to_string(tag));
      std::vector<int> groups;
      const std::int64_t np =
          t.count("the number of physical tags of " + kind + " " + std::to_string(tag));
      for (std::int64_t p = 0; p < np; ++p)
        groups.push_back(t.small("a physical tag of " + kind + " " + std::to_string(tag),
                                 kMinInt, kMaxInt));
      if (dim > 0) {
        const std::int64_t nb = t.count("the number of bounding entities of " + kind +
                                        " " + std::to_string(tag));
        for (std::int64_t b = 0; b < nb; ++b)
          t.small("a bounding entity tag of " + kind + " " + std::to_string(tag), kMinInt,
                  kMaxInt);
      }
      if (!msh.entity_groups.emplace(std::pair{dim, tag}, std::move(groups)).second)
        t.fail_at(line, kind + " " + std::to_string(tag) + " is defined twice");
    }
  msh.has_entities = true;
  t.end("the entities its counts declare");
}

void read_nodes_41(MshText& t, Msh& msh) {
  const std::int64_t blocks = t.count("the number of node blocks");
  const std::int64_t total = t.count("the number of nodes");
  if (static_cast<double>(total) > MeshReader::kMaxNodes)
    t.fail("the file declares " + std::to_string(total) + " nodes; at most " +
           config::format_number(MeshReader::kMaxNodes) + " per mesh");
  t.count("the smallest node tag");
  t.count("the largest node tag");
  std::int64_t read = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    const int dim = t.small("the entity dimension of a node block", 0, 3);
    t.small("the entity tag of a node block", kMinInt, kMaxInt);
    const int parametric = t.small("the parametric flag of a node block (0 or 1)", 0, 1);
    const std::int64_t n = t.count("the number of nodes in a block");
    if (n > total - read)
      t.fail("this block's " + std::to_string(n) + " nodes exceed the " +
             std::to_string(total) + " of the section header");
    const std::size_t first = msh.node_tags.size();
    // The block lists its tags, then their coordinates.
    for (std::int64_t k = 0; k < n; ++k) {
      msh.node_tags.push_back(t.integer("a node tag", 1, kMaxTag));
      msh.node_line.push_back(t.line());
    }
    const int extra = parametric ? dim : 0;  // u, v, w after x, y, z
    for (std::int64_t k = 0; k < n; ++k) {
      const std::string of =
          "of node " + std::to_string(msh.node_tags[first + static_cast<std::size_t>(k)]);
      Eigen::Vector3d x;
      x.x() = t.real("the x coordinate " + of);
      x.y() = t.real("the y coordinate " + of);
      x.z() = t.real("the z coordinate " + of);
      for (int e = 0; e < extra; ++e) t.real("a parametric coordinate " + of);
      msh.node_x.push_back(x);
    }
    read += n;
  }
  if (read != total)
    t.fail("the node blocks hold " + std::to_string(read) +
           " nodes, the section header "
           "declares " +
           std::to_string(total));
  t.end(std::to_string(blocks) + " node blocks");
}

void read_nodes_22(MshText& t, Msh& msh) {
  const std::int64_t total = t.count("the number of nodes");
  if (static_cast<double>(total) > MeshReader::kMaxNodes)
    t.fail("the file declares " + std::to_string(total) + " nodes; at most " +
           config::format_number(MeshReader::kMaxNodes) + " per mesh");
  for (std::int64_t k = 0; k < total; ++k) {
    const std::int64_t tag = t.integer("a node tag", 1, kMaxTag);
    msh.node_tags.push_back(tag);
    msh.node_line.push_back(t.line());
    const std::string of = "of node " + std::to_string(tag);
    Eigen::Vector3d x;
    x.x() = t.real("the x coordinate " + of);
    x.y() = t.real("the y coordinate " + of);
    x.z() = t.real("the z coordinate " + of);
    msh.node_x.push_back(x);
  }
  t.end(std::to_string(total) + " nodes");
}

void check_type(MshText& t, int type) {
  if (type != kPoint && type != kLine && type != kQuad) t.fail(unsupported(type));
}

void read_element_nodes(MshText& t, Msh& msh, Element& e) {
  e.first = msh.element_nodes.size();
  for (int c = 0; c < nodes_of(e.type); ++c)
    msh.element_nodes.push_back(
        t.integer("a node tag of element " + std::to_string(e.tag), 1, kMaxTag));
}

void read_elements_41(MshText& t, Msh& msh) {
  const std::int64_t blocks = t.count("the number of element blocks");
  const std::int64_t total = t.count("the number of elements");
  t.count("the smallest element tag");
  t.count("the largest element tag");
  std::int64_t read = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    const int dim = t.small("the entity dimension of an element block", 0, 3);
    const int entity = t.small("the entity tag of an element block", kMinInt, kMaxInt);
    const int type = t.small("the element type of a block", 1, kMaxInt);
    check_type(t, type);
    if (dim != dim_of(type))
      t.fail(type_name(type) + " in a block of an entity of dimension " +
             std::to_string(dim) + " (expected " + std::to_string(dim_of(type)) + ")");
    const std::int64_t n = t.count("the number of elements in a block");
    if (n > total - read)
      t.fail("this block's " + std::to_string(n) + " elements exceed the " +
             std::to_string(total) + " of the section header");
    for (std::int64_t k = 0; k < n; ++k) {
      Element e{type, 0, t.integer("an element tag", 1, kMaxTag), 0, dim, entity};
      e.line = t.line();
      read_element_nodes(t, msh, e);
      msh.elements.push_back(e);
    }
    read += n;
  }
  if (read != total)
    t.fail("the element blocks hold " + std::to_string(read) +
           " elements, the section header declares " + std::to_string(total));
  t.end(std::to_string(blocks) + " element blocks");
}

void read_elements_22(MshText& t, Msh& msh) {
  const std::int64_t total = t.count("the number of elements");
  for (std::int64_t k = 0; k < total; ++k) {
    const std::int64_t tag = t.integer("an element tag", 1, kMaxTag);
    const std::size_t line = t.line();
    const int type = t.small("the type of element " + std::to_string(tag), 1, kMaxInt);
    check_type(t, type);
    const std::int64_t tags =
        t.count("the number of tags of element " + std::to_string(tag));
    int physical = 0;
    for (std::int64_t g = 0; g < tags; ++g) {
      // The first is the physical tag, the rest (entity, partitions) unused here.
      const int v = t.small("a tag of element " + std::to_string(tag), kMinInt, kMaxInt);
      if (g == 0) physical = v;
    }
    Element e{type, line, tag, 0, dim_of(type), physical};
    read_element_nodes(t, msh, e);
    msh.elements.push_back(e);
  }
  t.end(std::to_string(total) + " elements");
}

Msh read_msh(MshText& t) {
  Msh msh;
  read_format(t, msh);
  std::map<std::string, std::size_t> seen;
  for (std::string_view h = t.token(); !h.empty(); h = t.token()) {
    if (h[0] != '$' || h.size() < 2)
      t.fail("expected a section header ($Nodes, $Elements, ...), got " + shown(h));
    const std::string name(h.substr(1));
    if (name.rfind("End", 0) == 0)
      t.fail(shown(h) + " closes a section that was not opened");
    const auto [it, first] = seen.emplace(name, t.line());
    if (!first)
      t.fail("a second $" + name + " section (the first at line " +
             std::to_string(it->second) + ")");
    t.begin(name);
    if (name == "MeshFormat")
      t.fail("a second $MeshFormat section (the first at line 1)");
    else if (name == "PhysicalNames")
      read_physical_names(t, msh);
    else if (name == "Entities" && msh.version == 41)
      read_entities(t, msh);
    else if (name == "PartitionedEntities")
      t.fail(
          "partitioned meshes are not supported: save the mesh before partitioning it");
    else if (name == "Nodes") {
      msh.nodes_line = t.line();
      msh.version == 41 ? read_nodes_41(t, msh) : read_nodes_22(t, msh);
    } else if (name == "Elements") {
      msh.elements_line = t.line();
      msh.version == 41 ? read_elements_41(t, msh) : read_elements_22(t, msh);
    } else
      t.skip();  // $Periodic, $NodeData, $Comments, ...: nothing a shell mesh uses
  }
  if (msh.nodes_line == 0) t.fail("the file has no $Nodes section");
  if (msh.elements_line == 0) t.fail("the file has no $Elements section");
  return msh;
}

// The mesh from the sections: quads and groups in local node indices, the nodes kept
// (those of a quad or of a physical group) in increasing tag order.
Mesh assemble(const MshText& t, const Msh& msh, const std::string& name) {
  const std::size_t n_file = msh.node_tags.size();
  std::unordered_map<std::int64_t, std::size_t> by_tag;
  by_tag.reserve(n_file);
  for (std::size_t k = 0; k < n_file; ++k) {
    const auto [it, added] = by_tag.emplace(msh.node_tags[k], k);
    if (!added)
      t.fail_at(msh.node_line[k], "node " + std::to_string(msh.node_tags[k]) +
                                      " is defined twice (first at line " +
                                      std::to_string(msh.node_line[it->second]) + ")");
  }

  std::vector<bool> used(n_file, false);
  std::vector<std::array<std::size_t, 4>> quads;  // file node indices
  std::map<GroupKey, std::vector<std::size_t>> groups;
  for (const auto& [key, ignored] : msh.names) groups[key];
  static const std::vector<int> none;
  for (const Element& e : msh.elements) {
    std::array<std::size_t, 4> nodes{};
    for (int c = 0; c < nodes_of(e.type); ++c) {
      const std::int64_t tag = msh.element_nodes[e.first + static_cast<std::size_t>(c)];
      const auto it = by_tag.find(tag);
      if (it == by_tag.end())
        t.fail_at(e.line, "element " + std::to_string(e.tag) + " references node " +
                              std::to_string(tag) +
                              ", which the $Nodes section does not define");
      nodes[static_cast<std::size_t>(c)] = it->second;
    }
    if (e.type == kQuad) {
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          if (nodes[static_cast<std::size_t>(a)] == nodes[static_cast<std::size_t>(b)])
            t.fail_at(e.line, "quadrangle " + std::to_string(e.tag) + " repeats node " +
                                  std::to_string(
                                      msh.node_tags[nodes[static_cast<std::size_t>(a)]]) +
                                  ": a degenerate quad");
      quads.push_back(nodes);
    }
    const std::vector<int>* tags = &none;
    std::vector<int> one;
    if (msh.version == 22) {
      if (e.group != 0) one.push_back(e.group);  // 0: in no physical group
      tags = &one;
    } else if (msh.has_entities) {
      const auto it = msh.entity_groups.find({e.dim, e.group});
      if (it == msh.entity_groups.end())
        t.fail_at(e.line, "element " + std::to_string(e.tag) + " belongs to entity " +
                              std::to_string(e.group) + " of dimension " +
                              std::to_string(e.dim) +
                              ", which the $Entities section does not define");
      tags = &it->second;
    }
    const bool quad = e.type == kQuad;
    for (int g : *tags) {
      auto& members = groups[{e.dim, g}];
      for (int c = 0; c < nodes_of(e.type); ++c)
        members.push_back(nodes[static_cast<std::size_t>(c)]);
    }
    if (quad || !tags->empty())
      for (int c = 0; c < nodes_of(e.type); ++c)
        used[nodes[static_cast<std::size_t>(c)]] = true;
  }
  if (quads.empty())
    t.fail_at(msh.elements_line,
              "the $Elements section holds no 4-node quadrangle (type 3): a gmsh mesh "
              "needs at least one");

  // Local numbering: the kept nodes by increasing tag.
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < n_file; ++k)
    if (used[k]) kept.push_back(k);
  std::sort(kept.begin(), kept.end(), [&](std::size_t a, std::size_t b) {
    return msh.node_tags[a] < msh.node_tags[b];
  });
  std::vector<alula_index> local(n_file, -1);
  Mesh mesh;
  mesh.labels.reserve(kept.size());
  mesh.positions.reserve(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    local[kept[k]] = static_cast<alula_index>(k);
    mesh.labels.push_back(name + "." + std::to_string(msh.node_tags[kept[k]]));
    mesh.positions.push_back(msh.node_x[kept[k]]);
  }
  mesh.quads.reserve(quads.size());
  for (const auto& q : quads)
    mesh.quads.push_back({local[q[0]], local[q[1]], local[q[2]], local[q[3]]});

  std::vector<alula_index> all(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) all[k] = static_cast<alula_index>(k);
  mesh.node_sets.push_back({name + ".all", std::move(all)});
  // Set names must be unique within the mesh, "all" included.
  std::map<std::string, GroupKey> taken = {{"all", {-1, 0}}};
  for (auto& [key, members] : groups) {
    const auto named = msh.names.find(key);
    const std::string suffix =
        named != msh.names.end() && !named->second.name.empty()
            ? named->second.name
            : "physical_" + std::to_string(key.first) + "_" + std::to_string(key.second);
    const auto [it, added] = taken.emplace(suffix, key);
    if (!added) {
      const std::size_t line =
          named != msh.names.end() ? named->second.line : msh.elements_line;
      const auto group = [](GroupKey k) {
        return "(dimension " + std::to_string(k.first) + ", tag " +
               std::to_string(k.second) + ")";
      };
      t.fail_at(line, "physical group " + group(key) + " would be the node set " +
                          config::quote(name + "." + suffix) + ", which " +
                          (it->second.first < 0
                               ? std::string("every mesh has (.all)")
                               : "physical group " + group(it->second) + " already is") +
                          ": rename one");
    }
    std::vector<alula_index> ids;
    ids.reserve(members.size());
    for (std::size_t k : members) ids.push_back(local[k]);
    // Local order is tag order: sorted and without duplicates, as documented.
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    mesh.node_sets.push_back({name + "." + suffix, std::move(ids)});
  }
  return mesh;
}

std::string read_file(const fs::path& path, bool relative, const MeshReader& r,
                      const std::string& shown_path) {
  std::error_code ec;
  const config::Where at = r.at("file");
  if (!fs::exists(path, ec))
    at.fail(
        shown_path + ": no such file" +
        (relative ? " (a relative path is taken from the config file's directory)" : ""));
  if (fs::is_directory(path, ec))
    at.fail(shown_path + ": is a directory, not a Gmsh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) at.fail(shown_path + ": cannot open the file for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) at.fail(shown_path + ": cannot read the file");
  return std::move(s).str();
}

}  // namespace

Mesh generate_gmsh(const MeshReader& r) {
  const std::string file = r.text("file");
  if (file.empty()) r.at("file").fail("expected a file name, got an empty string");
  double scale = 1.0;
  if (r.has("scale")) {
    scale = r.number("scale");
    // A negative scale would mirror the mesh and a zero one collapse it.
    if (!(scale > 0.0))
      r.at("scale").fail("expected a scale > 0, got " + config::format_number(scale));
  }
  const Eigen::Vector3d origin =
      r.has("origin") ? r.point("origin") : Eigen::Vector3d::Zero();
  const Eigen::Matrix3d axes = r.axes("axes");

  const fs::path given(file);
  const fs::path path =
      given.is_absolute() ? given : fs::path(r.where().file).parent_path() / given;
  const std::string shown_path = path.lexically_normal().string();
  MshText text(read_file(path, !given.is_absolute(), r, shown_path), shown_path,
               r.at("file"));
  const Msh msh = read_msh(text);
  // Before the mesh is built and joins the model (most of the memory); every element of
  // the file counts (lines and points too: an upper bound).
  check_mesh_memory(static_cast<double>(msh.node_tags.size()),
                    static_cast<double>(msh.elements.size()), r.where());
  Mesh mesh = assemble(text, msh, r.name());
  for (std::size_t k = 0; k < mesh.n_nodes(); ++k) {
    // File coordinates are in the frame of the axes, then scaled and moved.
    mesh.positions[k] = origin + scale * (axes * mesh.positions[k]);
    if (!mesh.positions[k].allFinite())
      r.where().fail("node " + config::quote(mesh.labels[k]) +
                     " lands at a position that is not finite (file coordinates too "
                     "large for this scale and origin)");
  }
  return mesh;
}

}  // namespace alula::kernel::detail
