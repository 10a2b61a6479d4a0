// phasemesh/skeleton_3.h -- the 3D skeleton: a tetrahedralisation of the box
// [0, X] x [0, Y] x [0, Z] held in CGAL's Triangulation_data_structure_3
// (through a Triangulation_3, whose infinite vertex closes the box's
// boundary), with node and element indices and the properties phasemesh
// keeps on it.
//
// Why Triangulation_data_structure_3 (doc/skeleton_3.md has the numbers):
// rebuilding a structure from a list of tetrahedra is what every refinement
// pass does (OOF3D's Refine makes a new skeleton), and on 1.3 million
// tetrahedra TDS_3 takes 1.3 times the time and 1.5 times the memory of
// bare index arrays with face neighbours, Linear_cell_complex 4.6 and 7
// times. TDS_3 is also what CGAL Mesh_3 and Tetrahedral_remeshing produce,
// so their meshes and ours share one type of navigation.
//
// Indices. Node n is vertex(n), element e is cell(e); vertex(n)->info() == n
// and cell(e)->info() == e. The element's nodes are element(e) in the order
// they were given (OOF3D's, with positive signed volume
// det[p1 - p0, p2 - p0, p3 - p0] / 6), and cell(e)->vertex(i) is node
// element(e)[i]: every rule table that numbers a tetrahedron's corners,
// edges and faces (VTK's numbering, doc/method_3.md) reads the cell as is.
//
// Properties (vectors indexed by node or element; property maps through
// the *_map() functions):
// | property     | key     | value       | meaning                                        |
// |--------------|---------|-------------|------------------------------------------------|
// | pinned       | node    | uint8_t     | a pinned node never moves (default false)      |
// | mobility     | node    | Mobility_3  | which coordinates are fixed (the box's sides)  |
// | category     | element | int         | dominant category, -1 if unknown or illegal    |
// | homogeneity  | element | double      | homogeneity H in [0, 1] (NaN if not computed)  |
// | shape_energy | element | double      | shape energy (NaN if not computed)             |
// Mobility follows OOF3D: a coordinate exactly 0 or exactly the box's size
// in that axis is fixed when the node is made and never recomputed, so nodes
// on a face slide in it, on an edge along it, and corners never move.
//
// Groups and selections of elements, faces, segments and nodes, and OOF3D's
// named boundaries, are carried as read (Skeleton_3_groups): the 3D JSON
// format keeps them (io/skeleton_3_json.h), and Refine's targets read them.
#ifndef PHASEMESH_SKELETON_3_H
#define PHASEMESH_SKELETON_3_H

#include <phasemesh/exceptions.h>

#include <CGAL/Triangulation_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/number_utils.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

/// Which of a node's coordinates are fixed: bit 0 x, bit 1 y, bit 2 z.
using Mobility_3 = std::uint8_t;

namespace internal {
/// One key for the segment between nodes a and b, whichever comes first.
inline std::uint64_t segment_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}
} // namespace internal

/// The selections, groups and named boundaries of a 3D skeleton, as OOF3D
/// keeps them: elements and nodes by index, segments by their two nodes,
/// faces by their three nodes (boundaries: oriented).
struct Skeleton_3_groups {
  using Segment = std::array<std::uint32_t, 2>;
  using Face = std::array<std::uint32_t, 3>;
  std::vector<std::uint32_t> selected_elements, selected_nodes;
  std::vector<Segment> selected_segments;
  std::vector<Face> selected_faces;
  std::map<std::string, std::vector<std::uint32_t>> element_groups, node_groups;
  std::map<std::string, std::vector<Segment>> segment_groups;
  std::map<std::string, std::vector<Face>> face_groups;
  std::map<std::string, std::vector<std::uint32_t>> point_boundaries;
  std::map<std::string, std::vector<Segment>> edge_boundaries;
  std::map<std::string, std::vector<Face>> face_boundaries;
};

/// A tetrahedral skeleton of the box [0, X] x [0, Y] x [0, Z] over kernel K.
template <class K>
class Skeleton_3 {
public:
  using Kernel = K;
  using FT = typename K::FT;
  using Point_3 = typename K::Point_3;
  using Node_index = std::uint32_t;
  using Element_index = std::uint32_t;
  using Element = std::array<Node_index, 4>;
  using Vertex_base = CGAL::Triangulation_vertex_base_with_info_3<Node_index, K>;
  using Cell_base = CGAL::Triangulation_cell_base_with_info_3<Element_index, K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vertex_base, Cell_base>;
  using Triangulation = CGAL::Triangulation_3<K, Tds>;
  using Vertex_handle = typename Triangulation::Vertex_handle;
  using Cell_handle = typename Triangulation::Cell_handle;

  /// The largest number of nodes or elements (2^32 - 2).
  static constexpr std::size_t max_size = std::numeric_limits<std::uint32_t>::max() - 1;

  /// An empty skeleton of the unit box (no element).
  Skeleton_3() : size_{FT(1), FT(1), FT(1)} {}

  /// The skeleton of the box [0, X] x [0, Y] x [0, Z] made of `elements`
  /// over `nodes`. Throws Invalid_skeleton unless the elements form a
  /// conforming mesh whose boundary is a closed surface (every face in one
  /// or two elements, twice with opposite orientations, every boundary edge
  /// in two boundary faces) and every element's nodes exist and differ.
  /// Geometry (positive volumes, the box tiled) is check_skeleton_3's
  /// (phasemesh/is_valid_skeleton_3.h).
  Skeleton_3(const std::array<FT, 3>& size, std::vector<Point_3> nodes, std::vector<Element> elements)
    : size_(size) {
    build(std::move(nodes), std::move(elements));
  }

  Skeleton_3(const Skeleton_3& other)
    : size_(other.size_), pinned_(other.pinned_), mobility_(other.mobility_), category_(other.category_),
      homogeneity_(other.homogeneity_), shape_energy_(other.shape_energy_), groups_(other.groups_) {
    std::vector<Point_3> points;
    points.reserve(other.number_of_nodes());
    for (Node_index n = 0; n < other.number_of_nodes(); ++n) points.push_back(other.point(n));
    rebuild_keeping_properties(std::move(points), other.elements_);
  }
  Skeleton_3& operator=(const Skeleton_3& other) {
    if (this != &other) {
      Skeleton_3 copy(other);
      swap(copy);
    }
    return *this;
  }
  Skeleton_3(Skeleton_3&& other) noexcept : Skeleton_3() { swap(other); }
  Skeleton_3& operator=(Skeleton_3&& other) noexcept {
    swap(other);
    return *this;
  }
  void swap(Skeleton_3& other) noexcept {
    std::swap(size_, other.size_);
    triangulation_.swap(other.triangulation_);
    vertices_.swap(other.vertices_);
    cells_.swap(other.cells_);
    elements_.swap(other.elements_);
    pinned_.swap(other.pinned_);
    mobility_.swap(other.mobility_);
    category_.swap(other.category_);
    homogeneity_.swap(other.homogeneity_);
    shape_energy_.swap(other.shape_energy_);
    std::swap(groups_, other.groups_);
  }

  /// The box's size (X, Y, Z).
  const std::array<FT, 3>& size() const { return size_; }

  std::size_t number_of_nodes() const { return vertices_.size(); }
  std::size_t number_of_elements() const { return elements_.size(); }

  const Point_3& point(Node_index n) const { return vertices_[n]->point(); }
  const Element& element(Element_index e) const { return elements_[e]; }
  const std::vector<Element>& elements() const { return elements_; }
  Vertex_handle vertex(Node_index n) const { return vertices_[n]; }
  Cell_handle cell(Element_index e) const { return cells_[e]; }
  /// The triangulation: its finite cells are the elements; its infinite
  /// cells close the box's boundary.
  const Triangulation& triangulation() const { return triangulation_; }

  /// Moves node n to p, keeping its fixed coordinates (mobility) as they
  /// are. Precondition: n < number_of_nodes().
  void move_node(Node_index n, const Point_3& p) {
    const Point_3& old = point(n);
    const Mobility_3 m = mobility_[n];
    vertices_[n]->set_point(Point_3(m & 1 ? old.x() : p.x(), m & 2 ? old.y() : p.y(), m & 4 ? old.z() : p.z()));
  }

  bool pinned(Node_index n) const { return pinned_[n] != 0; }
  void set_pinned(Node_index n, bool p) { pinned_[n] = p ? 1 : 0; }
  Mobility_3 mobility(Node_index n) const { return mobility_[n]; }
  int category(Element_index e) const { return category_[e]; }
  double homogeneity(Element_index e) const { return homogeneity_[e]; }
  double shape_energy(Element_index e) const { return shape_energy_[e]; }
  void set_category(Element_index e, int c) { category_[e] = c; }
  void set_homogeneity(Element_index e, double h) { homogeneity_[e] = h; }
  void set_shape_energy(Element_index e, double s) { shape_energy_[e] = s; }

  /// Property maps over the index vectors (keys: node or element indices).
  auto pinned_map() { return boost::make_iterator_property_map(pinned_.begin(), boost::identity_property_map()); }
  auto category_map() { return boost::make_iterator_property_map(category_.begin(), boost::identity_property_map()); }
  auto homogeneity_map() {
    return boost::make_iterator_property_map(homogeneity_.begin(), boost::identity_property_map());
  }
  auto shape_energy_map() {
    return boost::make_iterator_property_map(shape_energy_.begin(), boost::identity_property_map());
  }

  Skeleton_3_groups& groups() { return groups_; }
  const Skeleton_3_groups& groups() const { return groups_; }

  /// The local corners of the face opposite corner i of a positively
  /// oriented tetrahedron, counter-clockwise seen from outside (the order of
  /// OOF3D's boundary faces; CGAL's infinite cell across that face lists
  /// them in this order before the infinite vertex).
  static std::array<int, 3> outward_face_corners(int i) {
    if (i & 1) return {(i + 1) & 3, (i + 3) & 3, (i + 2) & 3};
    return {(i + 1) & 3, (i + 2) & 3, (i + 3) & 3};
  }

  /// The mobility OOF3D gives a node made at p in a box of this size.
  Mobility_3 mobility_at(const Point_3& p) const {
    Mobility_3 m = 0;
    const FT c[3] = {p.x(), p.y(), p.z()};
    for (int a = 0; a < 3; ++a)
      if (c[a] == FT(0) || c[a] == size_[a]) m = Mobility_3(m | (1 << a));
    return m;
  }

private:
  struct Face_record {
    std::array<Node_index, 3> nodes; // sorted
    Element_index element;
    std::uint8_t index;
  };

  void rebuild_keeping_properties(std::vector<Point_3> nodes, std::vector<Element> elements) {
    auto pinned = pinned_;
    auto mobility = mobility_;
    auto category = category_;
    auto homogeneity = homogeneity_;
    auto shape = shape_energy_;
    build(std::move(nodes), std::move(elements));
    pinned_ = std::move(pinned);
    mobility_ = std::move(mobility);
    category_ = std::move(category);
    homogeneity_ = std::move(homogeneity);
    shape_energy_ = std::move(shape);
  }

  void build(std::vector<Point_3> nodes, std::vector<Element> elements) {
    if (nodes.size() > max_size || elements.size() > max_size)
      throw Invalid_skeleton("a 3D skeleton has at most " + std::to_string(max_size) + " nodes and elements");
    for (std::size_t e = 0; e < elements.size(); ++e) {
      const Element& t = elements[e];
      for (int i = 0; i < 4; ++i) {
        if (t[i] >= nodes.size())
          throw Invalid_skeleton("element " + std::to_string(e) + " names node " + std::to_string(t[i]) +
                                 ", and there are " + std::to_string(nodes.size()) + " nodes");
        for (int j = 0; j < i; ++j)
          if (t[i] == t[j])
            throw Invalid_skeleton("element " + std::to_string(e) + " names node " + std::to_string(t[i]) + " twice");
      }
    }
    Triangulation tr;
    Tds& tds = tr.tds();
    tds.clear();
    std::vector<Vertex_handle> vertices(nodes.size());
    std::vector<Cell_handle> cells(elements.size());
    const Vertex_handle infinite = tds.create_vertex();
    tr.set_infinite_vertex(infinite);
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      vertices[n] = tds.create_vertex();
      vertices[n]->set_point(nodes[n]);
      vertices[n]->info() = Node_index(n);
    }
    for (std::size_t e = 0; e < elements.size(); ++e) {
      const Element& t = elements[e];
      cells[e] = tds.create_cell(vertices[t[0]], vertices[t[1]], vertices[t[2]], vertices[t[3]]);
      cells[e]->info() = Element_index(e);
      for (int i = 0; i < 4; ++i) vertices[t[i]]->set_cell(cells[e]);
    }
    if (!elements.empty()) connect(tr, cells, elements);
    triangulation_.swap(tr);
    vertices_ = std::move(vertices);
    cells_ = std::move(cells);
    elements_ = std::move(elements);
    pinned_.assign(nodes.size(), 0);
    mobility_.resize(nodes.size());
    for (std::size_t n = 0; n < nodes.size(); ++n) mobility_[n] = mobility_at(point(Node_index(n)));
    category_.assign(elements_.size(), -1);
    homogeneity_.assign(elements_.size(), std::numeric_limits<double>::quiet_NaN());
    shape_energy_.assign(elements_.size(), std::numeric_limits<double>::quiet_NaN());
  }

  // Neighbours across every face; an infinite cell on every boundary face.
  static void connect(Triangulation& tr,
                      const std::vector<Cell_handle>& cells, const std::vector<Element>& elements) {
    Tds& tds = tr.tds();
    tds.set_dimension(3);
    std::vector<Face_record> faces;
    faces.reserve(4 * elements.size());
    for (std::size_t e = 0; e < elements.size(); ++e)
      for (int i = 0; i < 4; ++i) {
        std::array<Node_index, 3> f = {elements[e][(i + 1) & 3], elements[e][(i + 2) & 3], elements[e][(i + 3) & 3]};
        std::sort(f.begin(), f.end());
        faces.push_back({f, Element_index(e), std::uint8_t(i)});
      }
    std::sort(faces.begin(), faces.end(), [](const Face_record& a, const Face_record& b) {
      return a.nodes < b.nodes || (a.nodes == b.nodes && a.element < b.element);
    });
    auto face_name = [](const std::array<Node_index, 3>& f) {
      return "(" + std::to_string(f[0]) + ", " + std::to_string(f[1]) + ", " + std::to_string(f[2]) + ")";
    };
    const Vertex_handle infinite = tr.infinite_vertex();
    struct Boundary_edge {
      std::array<Node_index, 2> nodes;
      Cell_handle cell;
      int index;
    };
    std::vector<Boundary_edge> edges;
    for (std::size_t a = 0; a < faces.size();) {
      const bool pair = a + 1 < faces.size() && faces[a + 1].nodes == faces[a].nodes;
      if (pair && a + 2 < faces.size() && faces[a + 2].nodes == faces[a].nodes)
        throw Invalid_skeleton("the face " + face_name(faces[a].nodes) + " is in more than two elements");
      const Cell_handle c = cells[faces[a].element];
      const int i = faces[a].index;
      if (pair) {
        const Cell_handle d = cells[faces[a + 1].element];
        const int j = faces[a + 1].index;
        // The two must see the face with opposite orientations: the
        // vertex opposite the face lies on either side.
        if (same_orientation(elements[faces[a].element], i, elements[faces[a + 1].element], j))
          throw Invalid_skeleton("elements " + std::to_string(faces[a].element) + " and " +
                                 std::to_string(faces[a + 1].element) + " overlap at the face " +
                                 face_name(faces[a].nodes) + " (both on one side of it)");
        tds.set_adjacency(c, i, d, j);
        a += 2;
      } else {
        // The infinite cell across face i of c: the face seen from outside,
        // then the infinite vertex (a positively oriented cell for CGAL).
        const auto f = outward_face_corners(i);
        const Cell_handle ic = tds.create_cell(c->vertex(f[0]), c->vertex(f[1]), c->vertex(f[2]), infinite);
        ic->info() = std::numeric_limits<Element_index>::max();
        tds.set_adjacency(c, i, ic, 3);
        infinite->set_cell(ic);
        for (int k = 0; k < 3; ++k) {
          Node_index x = ic->vertex((k + 1) % 3)->info(), y = ic->vertex((k + 2) % 3)->info();
          edges.push_back({{std::min(x, y), std::max(x, y)}, ic, k});
        }
        a += 1;
      }
    }
    std::sort(edges.begin(), edges.end(),
              [](const Boundary_edge& a, const Boundary_edge& b) { return a.nodes < b.nodes; });
    for (std::size_t a = 0; a < edges.size(); a += 2) {
      if (a + 1 >= edges.size() || edges[a + 1].nodes != edges[a].nodes ||
          (a + 2 < edges.size() && edges[a + 2].nodes == edges[a].nodes))
        throw Invalid_skeleton("the boundary is not a closed surface at the segment (" +
                               std::to_string(edges[a].nodes[0]) + ", " + std::to_string(edges[a].nodes[1]) +
                               "): it is not in exactly two boundary faces");
      tds.set_adjacency(edges[a].cell, edges[a].index, edges[a + 1].cell, edges[a + 1].index);
    }
  }

  // Whether tetrahedra s and t list their faces i and j with the same
  // orientation (as seen from outside the face's own element).
  static bool same_orientation(const Element& s, int i, const Element& t, int j) {
    auto outward = [](const Element& e, int k) {
      const auto f = outward_face_corners(k);
      return std::array<Node_index, 3>{e[f[0]], e[f[1]], e[f[2]]};
    };
    const auto a = outward(s, i), b = outward(t, j);
    // a and b have the same nodes; the same cyclic order means the same orientation.
    for (int r = 0; r < 3; ++r)
      if (a[0] == b[r]) return a[1] == b[(r + 1) % 3];
    return false;
  }

  std::array<FT, 3> size_;
  Triangulation triangulation_;
  std::vector<Vertex_handle> vertices_;
  std::vector<Cell_handle> cells_;
  std::vector<Element> elements_;
  std::vector<std::uint8_t> pinned_;
  std::vector<Mobility_3> mobility_;
  std::vector<int> category_;
  std::vector<double> homogeneity_;
  std::vector<double> shape_energy_;
  Skeleton_3_groups groups_;
};

} // namespace phasemesh

#endif // PHASEMESH_SKELETON_3_H
