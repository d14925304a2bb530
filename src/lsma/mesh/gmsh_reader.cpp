#include "lsma/mesh/gmsh_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/mesh/mesh_check.hpp"

namespace lsma {
namespace {

// The file line by line, with the current line number for messages.
class LineSource {
 public:
  explicit LineSource(const std::string& path) : path_(path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) fail_at(0, "cannot open mesh file (a directory)");
    in_.open(path);
    if (!in_) fail_at(0, "cannot open mesh file");
  }

  /// Reads the next line; false at end of file.
  bool next() {
    if (!std::getline(in_, text_)) return false;
    ++line_;
    if (!text_.empty() && text_.back() == '\r') text_.pop_back();  // files from Windows
    return true;
  }

  /// Reads the next line of section `section`; the file ending there means it was cut short.
  void next_in(std::string_view section) {
    if (!next()) {
      fail("file ends inside $" + std::string(section) + " (truncated file? expected $End" +
           std::string(section) + ")");
    }
  }

  /// Expects the closing line of `section`.
  void expect_end(std::string_view section) {
    next_in(section);
    if (trimmed() != "$End" + std::string(section)) {
      fail("expected $End" + std::string(section) + ", found '" + excerpt() + "' (" +
           std::string(section) + " count too small, or the file is damaged)");
    }
  }

  std::string_view trimmed() const {
    std::string_view s = text_;
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    return s;
  }
  /// The current line, shortened for a message.
  std::string excerpt() const {
    const std::string_view s = trimmed();
    return s.size() <= 60 ? std::string(s) : std::string(s.substr(0, 57)) + "...";
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(line_, what); }
  [[noreturn]] void fail_at(std::size_t line, const std::string& what) const {
    throw InputError(SourcePos{path_, line, 0}, what);
  }

  const std::string& text() const { return text_; }
  std::size_t line() const { return line_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::string text_;
  std::size_t line_ = 0;
};

// Whitespace-separated numbers of one line, parsed with from_chars (locale-free, fast).
class Fields {
 public:
  explicit Fields(const LineSource& src) : src_(src), rest_(src.text()) {}

  template <class T>
  T get(const char* what) {
    skip_space();
    T v{};
    const char* end = rest_.data() + rest_.size();
    const auto [p, ec] = std::from_chars(rest_.data(), end, v);
    if (ec != std::errc() || (p != end && *p != ' ' && *p != '\t')) {
      src_.fail(std::string("expected ") + what + " in '" + src_.excerpt() + "'");
    }
    rest_.remove_prefix(static_cast<std::size_t>(p - rest_.data()));
    return v;
  }

  /// The remainder of the line after skipping blanks.
  std::string_view rest() {
    skip_space();
    return rest_;
  }

 private:
  void skip_space() {
    while (!rest_.empty() && (rest_.front() == ' ' || rest_.front() == '\t')) {
      rest_.remove_prefix(1);
    }
  }
  const LineSource& src_;
  std::string_view rest_;
};

using GroupKey = std::pair<int, int>;  // (dimension, physical tag)

struct FileTriangle {
  std::array<int, 3> node;  // indices into the file's node list
  int surface;              // physical surface tag, 0 = none
  std::size_t line;
};

struct GroupNode {  // a node that a line or point element puts into a physical group
  GroupKey group;
  int node;  // index into the file's node list
  std::size_t line;
};

// Element types lsma reads, and names of the common others for the refusal message.
int nodes_per_element(int type) {
  switch (type) {
    case 1:
      return 2;  // 2-node line
    case 2:
      return 3;  // 3-node triangle
    case 15:
      return 1;  // point
    default:
      return 0;
  }
}

std::string element_type_name(int type) {
  switch (type) {
    case 3:
      return "4-node quadrangle";
    case 4:
      return "4-node tetrahedron";
    case 5:
      return "8-node hexahedron";
    case 6:
      return "6-node prism";
    case 7:
      return "5-node pyramid";
    case 8:
      return "3-node second-order line";
    case 9:
      return "6-node second-order triangle";
    case 10:
      return "9-node second-order quadrangle";
    case 11:
      return "10-node second-order tetrahedron";
    case 16:
      return "8-node second-order quadrangle";
    case 20:
      return "9-node incomplete third-order triangle";
    case 21:
      return "10-node third-order triangle";
    default:
      return "unknown to lsma";
  }
}

int element_dim(int type) { return type == 2 ? 2 : type == 1 ? 1 : 0; }

class GmshReader {
 public:
  explicit GmshReader(const std::string& path) : path_(path), src_(path) {}

  TriMesh read() {
    read_sections();
    return build();
  }

 private:
  void read_sections() {
    // $MeshFormat must come first: it decides how everything else is read.
    while (src_.next() && src_.trimmed().empty()) {
    }
    if (src_.trimmed() != "$MeshFormat") {
      src_.fail("not a Gmsh mesh file: expected $MeshFormat on the first line");
    }
    read_mesh_format();
    while (src_.next()) {
      const std::string_view head = src_.trimmed();
      if (head.empty()) continue;
      if (head.front() != '$') {
        src_.fail("expected a section such as $Nodes or $Elements, found '" + src_.excerpt() + "'");
      }
      const std::string name(head.substr(1));
      if (name == "PhysicalNames") {
        read_physical_names();
      } else if (name == "Entities" && version_ == 41) {
        if (have_nodes_) src_.fail("$Entities after $Nodes: the file is out of order");
        read_entities();
        have_entities_ = true;
      } else if (name == "PartitionedEntities") {
        src_.fail("partitioned meshes are not supported: save the mesh unpartitioned");
      } else if (name == "Nodes") {
        if (have_nodes_) src_.fail("second $Nodes section");
        version_ == 41 ? read_nodes_41() : read_nodes_22();
        index_nodes();
        have_nodes_ = true;
      } else if (name == "Elements") {
        if (!have_nodes_) src_.fail("$Elements before $Nodes: the file is out of order");
        if (have_elements_) src_.fail("second $Elements section");
        version_ == 41 ? read_elements_41() : read_elements_22();
        have_elements_ = true;
      } else if (name.starts_with("End")) {
        src_.fail("'" + src_.excerpt() + "' without its opening section");
      } else {
        skip_section(name);  // $NodeData, $Periodic, $Comments, ...: nothing lsma uses
      }
    }
    if (!have_nodes_) src_.fail("no $Nodes section (truncated file?)");
    if (!have_elements_) src_.fail("no $Elements section (truncated file?)");
  }

  void read_mesh_format() {
    src_.next_in("MeshFormat");
    Fields f(src_);
    const std::string_view rest = f.rest();
    const std::string version(rest.substr(0, rest.find_first_of(" \t")));
    if (version == "4.1") {
      version_ = 41;
    } else if (version == "2.2") {
      version_ = 22;
    } else {
      src_.fail("MSH format version " + version +
                " is not supported; lsma reads ASCII MSH 4.1 and 2.2 (gmsh -format msh41)");
    }
    Fields g(src_);
    g.get<double>("a version number");
    const int file_type = g.get<int>("the file type (0 = ASCII)");
    if (file_type != 0) {
      src_.fail("binary MSH files are not supported; save as ASCII (Mesh.Binary = 0, no -bin)");
    }
    src_.expect_end("MeshFormat");
  }

  void read_physical_names() {
    src_.next_in("PhysicalNames");
    const int n = Fields(src_).get<int>("the number of physical names");
    for (int i = 0; i < n; ++i) {
      src_.next_in("PhysicalNames");
      Fields f(src_);
      const int dim = f.get<int>("a dimension");
      const int tag = f.get<int>("a physical tag");
      const std::string_view rest = f.rest();
      const auto open = rest.find('"'), close = rest.rfind('"');
      if (open == std::string_view::npos || close == open) {
        src_.fail("expected a quoted physical group name in '" + src_.excerpt() + "'");
      }
      std::string name(rest.substr(open + 1, close - open - 1));
      if (!name.empty()) names_[{dim, tag}] = std::move(name);
      groups_.insert({dim, tag});
    }
    src_.expect_end("PhysicalNames");
  }

  // 4.1: which physical groups each geometric entity belongs to. Elements only name their
  // entity, so this is where their physical groups come from.
  void read_entities() {
    src_.next_in("Entities");
    Fields head(src_);
    std::array<long long, 4> count{};
    for (auto& c : count) c = head.get<long long>("the number of entities");
    for (int dim = 0; dim < 4; ++dim) {
      for (long long i = 0; i < count[dim]; ++i) {
        src_.next_in("Entities");
        Fields f(src_);
        const int tag = f.get<int>("an entity tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) f.get<double>("a coordinate");
        const long long n_phys = f.get<long long>("the number of physical tags");
        Span span{static_cast<int>(entity_phys_.size()), 0};
        for (long long k = 0; k < n_phys; ++k) {
          const int phys = f.get<int>("a physical tag");
          entity_phys_.push_back(phys);
          groups_.insert({dim, phys});
          ++span.count;
        }
        entities_[{dim, tag}] = span;  // bounding entities that follow are not needed
      }
    }
    src_.expect_end("Entities");
  }

  void add_node(long long tag, Fields& f) {
    const double x = f.get<double>("a node x coordinate");
    const double y = f.get<double>("a node y coordinate");
    const double z = f.get<double>("a node z coordinate");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      src_.fail("node " + std::to_string(tag) + " has a coordinate that is not a finite number");
    }
    node_tag_.push_back(tag);
    x_.push_back(x);
    y_.push_back(y);
    z_.push_back(z);
    node_line_.push_back(src_.line());
  }

  void read_nodes_41() {
    src_.next_in("Nodes");
    Fields head(src_);
    const long long n_blocks = head.get<long long>("the number of node blocks");
    const long long n_nodes = head.get<long long>("the number of nodes");
    reserve_nodes(n_nodes);
    std::vector<long long> tags;
    for (long long b = 0; b < n_blocks; ++b) {
      src_.next_in("Nodes");
      Fields f(src_);
      f.get<int>("an entity dimension");
      f.get<int>("an entity tag");
      f.get<int>("the parametric flag");
      const long long n = f.get<long long>("the number of nodes in the block");
      // A block lists its n tags, then n coordinate lines (x y z, then u v if parametric).
      tags.clear();
      for (long long i = 0; i < n; ++i) {
        src_.next_in("Nodes");
        tags.push_back(Fields(src_).get<long long>("a node tag"));
      }
      for (long long i = 0; i < n; ++i) {
        src_.next_in("Nodes");
        Fields c(src_);
        add_node(tags[static_cast<std::size_t>(i)], c);
      }
    }
    if (static_cast<long long>(node_tag_.size()) != n_nodes) {
      src_.fail("$Nodes announces " + std::to_string(n_nodes) + " nodes but its blocks hold " +
                std::to_string(node_tag_.size()));
    }
    src_.expect_end("Nodes");
  }

  void read_nodes_22() {
    src_.next_in("Nodes");
    const long long n_nodes = Fields(src_).get<long long>("the number of nodes");
    reserve_nodes(n_nodes);
    for (long long i = 0; i < n_nodes; ++i) {
      src_.next_in("Nodes");
      Fields f(src_);
      add_node(f.get<long long>("a node tag"), f);
    }
    src_.expect_end("Nodes");
  }

  void reserve_nodes(long long n) {
    // A damaged count must not turn into a huge allocation; vectors grow past this if needed.
    const auto r = static_cast<std::size_t>(std::clamp(n, 0LL, 1LL << 24));
    node_tag_.reserve(r);
    x_.reserve(r);
    y_.reserve(r);
    z_.reserve(r);
    node_line_.reserve(r);
  }

  // Node tag -> position in the file. Gmsh numbers nodes 1..n in file order, which takes the
  // shortcut; any other numbering goes through a sorted table.
  void index_nodes() {
    const std::size_t n = node_tag_.size();
    contiguous_ = true;
    for (std::size_t i = 0; i < n && contiguous_; ++i) {
      contiguous_ = node_tag_[i] == node_tag_[0] + static_cast<long long>(i);
    }
    if (contiguous_) return;
    sorted_tags_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sorted_tags_[i] = {node_tag_[i], static_cast<int>(i)};
    std::sort(sorted_tags_.begin(), sorted_tags_.end());
    for (std::size_t i = 1; i < n; ++i) {
      if (sorted_tags_[i].first == sorted_tags_[i - 1].first) {
        const auto [a, b] = std::minmax(sorted_tags_[i].second, sorted_tags_[i - 1].second);
        src_.fail_at(node_line_[static_cast<std::size_t>(b)],
                     "node tag " + std::to_string(sorted_tags_[i].first) +
                         " is defined twice (first at line " +
                         std::to_string(node_line_[static_cast<std::size_t>(a)]) + ")");
      }
    }
  }

  int find_node(long long tag) const {
    if (contiguous_) {
      const long long i = tag - (node_tag_.empty() ? 0 : node_tag_[0]);
      return i >= 0 && i < static_cast<long long>(node_tag_.size()) ? static_cast<int>(i) : -1;
    }
    const auto it = std::lower_bound(sorted_tags_.begin(), sorted_tags_.end(),
                                     std::pair<long long, int>{tag, -1});
    return it != sorted_tags_.end() && it->first == tag ? it->second : -1;
  }

  int element_node(Fields& f) {
    const long long tag = f.get<long long>("a node tag");
    const int i = find_node(tag);
    if (i < 0) src_.fail("element uses node tag " + std::to_string(tag) + ", not in $Nodes");
    return i;
  }

  [[noreturn]] void refuse_type(int type) const {
    src_.fail("element type " + std::to_string(type) + " (" + element_type_name(type) +
              ") is not supported: lsma needs 3-node triangles: mesh with "
              "Mesh.ElementOrder=1 and no recombination");
  }

  // Reads the nodes of one element of `type` (already checked) from the rest of its line
  // and files it under the physical groups `phys` of dimension `dim`.
  void add_element(int type, int dim, Fields& f, const int* phys, int n_phys) {
    if (in_element_.size() < node_tag_.size()) in_element_.resize(node_tag_.size(), 0);
    if (type == 2) {
      FileTriangle t{{}, 0, src_.line()};
      for (auto& v : t.node) in_element_[static_cast<std::size_t>(v = element_node(f))] = 1;
      if (n_phys > 1) {
        src_.fail("triangle is in " + (n_phys == 2 ? std::string("two") : std::to_string(n_phys)) +
                  " physical surfaces (" + group_label({dim, phys[0]}) + " and " +
                  group_label({dim, phys[1]}) +
                  "); a triangle may belong to one physical surface (material) only");
      }
      if (n_phys == 1 && dim == 2) t.surface = phys[0];
      triangles_.push_back(t);
      return;
    }
    for (int k = 0; k < nodes_per_element(type); ++k) {
      const int v = element_node(f);
      in_element_[static_cast<std::size_t>(v)] = 1;
      for (int p = 0; p < n_phys; ++p) group_nodes_.push_back({{dim, phys[p]}, v, src_.line()});
    }
  }

  void read_elements_41() {
    src_.next_in("Elements");
    Fields head(src_);
    const long long n_blocks = head.get<long long>("the number of element blocks");
    const long long n_elements = head.get<long long>("the number of elements");
    long long seen = 0;
    for (long long b = 0; b < n_blocks; ++b) {
      src_.next_in("Elements");
      Fields f(src_);
      const int dim = f.get<int>("an entity dimension");
      const int entity = f.get<int>("an entity tag");
      const int type = f.get<int>("an element type");
      const long long n = f.get<long long>("the number of elements in the block");
      if (nodes_per_element(type) == 0) refuse_type(type);
      const int* phys = nullptr;
      int n_phys = 0;
      if (have_entities_) {
        const auto it = entities_.find({dim, entity});
        if (it == entities_.end()) {
          src_.fail("element block of entity " + std::to_string(entity) + " (dimension " +
                    std::to_string(dim) + "), which $Entities does not list");
        }
        phys = entity_phys_.data() + it->second.first;
        n_phys = it->second.count;
      }
      for (long long i = 0; i < n; ++i) {
        src_.next_in("Elements");
        Fields e(src_);
        e.get<long long>("an element tag");
        add_element(type, dim, e, phys, n_phys);
      }
      seen += n;
    }
    if (seen != n_elements) {
      src_.fail("$Elements announces " + std::to_string(n_elements) +
                " elements but its blocks hold " + std::to_string(seen));
    }
    src_.expect_end("Elements");
  }

  void read_elements_22() {
    src_.next_in("Elements");
    const long long n_elements = Fields(src_).get<long long>("the number of elements");
    for (long long i = 0; i < n_elements; ++i) {
      src_.next_in("Elements");
      Fields f(src_);
      f.get<long long>("an element tag");
      const int type = f.get<int>("an element type");
      if (nodes_per_element(type) == 0) refuse_type(type);
      // Tags: physical group first (0 = none), then elementary entity, then partitions.
      const int n_tags = f.get<int>("the number of tags");
      int phys = 0;
      for (int k = 0; k < n_tags; ++k) {
        const int t = f.get<int>("an element tag value");
        if (k == 0) phys = t;
      }
      const int dim = element_dim(type);
      if (phys != 0) groups_.insert({dim, phys});
      add_element(type, dim, f, &phys, phys != 0 ? 1 : 0);
    }
    src_.expect_end("Elements");
  }

  void skip_section(const std::string& name) {
    const std::string end = "$End" + name;
    do {
      src_.next_in(name);
    } while (src_.trimmed() != end);
  }

  std::string group_label(const GroupKey& g) const {
    const auto it = names_.find(g);
    return it != names_.end() ? '"' + it->second + '"' : "tag " + std::to_string(g.second);
  }
  std::string group_name(const GroupKey& g) const {
    const auto it = names_.find(g);
    return it != names_.end() ? it->second : std::to_string(g.second);
  }

  // Two triangles on the same three nodes: MSH 2.2 writes a triangle once per physical
  // surface it is in, so this is how a triangle in two materials shows there.
  void check_repeated_triangles() const {
    std::vector<std::pair<std::array<int, 3>, int>> key(triangles_.size());
    for (std::size_t i = 0; i < triangles_.size(); ++i) {
      auto n = triangles_[i].node;
      std::sort(n.begin(), n.end());
      key[i] = {n, static_cast<int>(i)};
    }
    std::sort(key.begin(), key.end());
    for (std::size_t i = 1; i < key.size(); ++i) {
      if (key[i].first != key[i - 1].first) continue;
      const FileTriangle& a = triangles_[static_cast<std::size_t>(key[i - 1].second)];
      const FileTriangle& b = triangles_[static_cast<std::size_t>(key[i].second)];
      const std::string first = " (first at line " + std::to_string(a.line) + ")";
      if (a.surface != 0 && b.surface != 0 && a.surface != b.surface) {
        src_.fail_at(b.line, "triangle is in two physical surfaces (" +
                                 group_label({2, a.surface}) + " and " +
                                 group_label({2, b.surface}) + ")" + first +
                                 "; a triangle may belong to one physical surface (material) "
                                 "only");
      }
      src_.fail_at(b.line, "the same triangle is given twice" + first);
    }
  }

  TriMesh build() {
    if (triangles_.empty()) {
      src_.fail_at(0, std::string("no 3-node triangles (element type 2) in the file") +
                          (groups_.empty() ? ""
                                           : "; Gmsh saves only the elements of physical "
                                             "groups: add a Physical Surface, or set "
                                             "Mesh.SaveAll=1"));
    }
    check_repeated_triangles();
    check_planar();

    // A node that no element of any kind uses is a broken file (or a hand edit gone wrong).
    in_element_.resize(node_tag_.size(), 0);
    for (std::size_t i = 0; i < node_tag_.size(); ++i)
      if (!in_element_[i])
        src_.fail_at(node_line_[i], "node " + std::to_string(node_tag_[i]) +
                                        " is used by no element (an unreferenced node)");
    // Keep only the nodes triangles use, numbered in file order. The others are used only
    // by point or line elements and are not mesh points: Gmsh writes circle centres and other
    // construction points with a point element when nothing is physical, or with
    // Mesh.SaveAll=1.
    std::vector<int> id(node_tag_.size(), -1);
    for (const FileTriangle& t : triangles_) {
      for (const int v : t.node) id[static_cast<std::size_t>(v)] = 0;
    }
    TriMesh mesh;
    mesh.source = path_;
    for (std::size_t i = 0; i < id.size(); ++i) {
      if (id[i] < 0) continue;
      id[i] = mesh.n_nodes();
      mesh.x.push_back(x_[i]);
      mesh.y.push_back(y_[i]);
    }

    // Regions: the physical surfaces that hold triangles, by tag, then "" for triangles in
    // none. (Gmsh lists groups in $PhysicalNames even when, as with Mesh.SaveAll in MSH 2.2,
    // it writes no element of them; an empty region could only hide a deck mistake.)
    std::map<int, int> region_of_surface;
    for (const FileTriangle& t : triangles_) {
      if (t.surface != 0) region_of_surface.emplace(t.surface, 0);
    }
    for (auto& [tag, r] : region_of_surface) {
      r = static_cast<int>(mesh.region_names.size());
      mesh.region_names.push_back(group_name({2, tag}));
    }
    int unassigned = -1;
    mesh.tri.reserve(triangles_.size());
    mesh.tri_region.reserve(triangles_.size());
    for (const FileTriangle& t : triangles_) {
      mesh.tri.push_back({id[static_cast<std::size_t>(t.node[0])],
                          id[static_cast<std::size_t>(t.node[1])],
                          id[static_cast<std::size_t>(t.node[2])]});
      int r;
      if (t.surface != 0) {
        r = region_of_surface.at(t.surface);
      } else {
        if (unassigned < 0) {
          unassigned = static_cast<int>(mesh.region_names.size());
          mesh.region_names.push_back("");
        }
        r = unassigned;
      }
      mesh.tri_region.push_back(r);
    }

    build_node_groups(mesh, id);
    finalize_mesh(mesh);
    return mesh;
  }

  void check_planar() const {
    // lsma is 2D and drops z, which is only right for a mesh in a plane z = const.
    const auto z0_node = static_cast<std::size_t>(triangles_.front().node[0]);
    double xlo = x_[z0_node], xhi = xlo, ylo = y_[z0_node], yhi = ylo, dz = 0;
    std::size_t worst = z0_node;
    for (const FileTriangle& t : triangles_) {
      for (const int v : t.node) {
        const auto i = static_cast<std::size_t>(v);
        xlo = std::min(xlo, x_[i]), xhi = std::max(xhi, x_[i]);
        ylo = std::min(ylo, y_[i]), yhi = std::max(yhi, y_[i]);
        if (std::abs(z_[i] - z_[z0_node]) > dz) dz = std::abs(z_[i] - z_[z0_node]), worst = i;
      }
    }
    if (dz > 1e-10 * std::hypot(xhi - xlo, yhi - ylo)) {
      src_.fail_at(node_line_[worst],
                   "the mesh is not flat: node " + std::to_string(node_tag_[worst]) + " has z = " +
                       std::to_string(z_[worst]) + ", node " + std::to_string(node_tag_[z0_node]) +
                       " has z = " + std::to_string(z_[z0_node]) +
                       "; lsma needs a 2D mesh in a plane z = const");
    }
  }

  void build_node_groups(TriMesh& mesh, const std::vector<int>& id) const {
    std::map<GroupKey, std::vector<int>> nodes;
    for (const GroupNode& gn : group_nodes_) {
      const int v = id[static_cast<std::size_t>(gn.node)];
      if (v < 0) {
        src_.fail_at(gn.line, "node " +
                                  std::to_string(node_tag_[static_cast<std::size_t>(gn.node)]) +
                                  " of physical group " + group_label(gn.group) +
                                  " is on no triangle, so it is not a lattice point");
      }
      nodes[gn.group].push_back(v);
    }
    for (std::size_t e = 0; e < triangles_.size(); ++e) {
      if (triangles_[e].surface == 0) continue;
      auto& set = nodes[{2, triangles_[e].surface}];
      set.insert(set.end(), mesh.tri[e].begin(), mesh.tri[e].end());
    }
    // Groups with no element in the file are left out, like empty regions. Node groups are
    // keyed by name, so two groups with one name (e.g. unnamed curve 1 and surface 1, both
    // "1") would merge silently: refuse that instead.
    std::map<std::string, GroupKey> by_name;
    for (auto& [g, set] : nodes) {
      const auto [it, fresh] = by_name.emplace(group_name(g), g);
      if (!fresh) {
        src_.fail_at(0, "physical groups (dimension " + std::to_string(it->second.first) +
                            ", tag " + std::to_string(it->second.second) + ") and (dimension " +
                            std::to_string(g.first) + ", tag " + std::to_string(g.second) +
                            ") both give node group \"" + it->first + "\": name them differently");
      }
      std::sort(set.begin(), set.end());
      set.erase(std::unique(set.begin(), set.end()), set.end());
      mesh.node_groups[it->first] = std::move(set);
    }
  }

  struct Span {
    int first;
    int count;
  };

  std::string path_;
  LineSource src_;
  int version_ = 0;  // 41 or 22
  bool have_entities_ = false, have_nodes_ = false, have_elements_ = false;

  std::map<GroupKey, std::string> names_;  // from $PhysicalNames
  std::set<GroupKey> groups_;              // every physical group met anywhere
  std::map<GroupKey, Span> entities_;      // (dim, entity tag) -> its physical tags
  std::vector<int> entity_phys_;

  std::vector<long long> node_tag_;
  std::vector<double> x_, y_, z_;
  std::vector<std::size_t> node_line_;
  std::vector<char> in_element_;  // per node: used by some element of any type
  bool contiguous_ = true;
  std::vector<std::pair<long long, int>> sorted_tags_;

  std::vector<FileTriangle> triangles_;
  std::vector<GroupNode> group_nodes_;
};

}  // namespace

TriMesh read_gmsh(const std::string& path) { return GmshReader(path).read(); }

}  // namespace lsma
