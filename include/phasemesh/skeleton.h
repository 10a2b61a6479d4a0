// phasemesh/skeleton.h -- the skeleton: a CGAL::Surface_mesh of 2D points whose
// faces are counter-clockwise triangles and quadrilaterals (OOF2's elements),
// with the property maps phasemesh keeps on it.
//
// Property maps (create-or-get through the functions below):
// | name           | key    | value          | meaning                                   |
// |----------------|--------|----------------|-------------------------------------------|
// | v:pinned       | vertex | bool           | a pinned node never moves (default false) |
// | v:mobility     | vertex | Mobility       | which coordinates may move (boundary)     |
// | f:category     | face   | int            | dominant category, -1 if unknown/illegal  |
// | f:homogeneity  | face   | double         | homogeneity H in [0, 1]                   |
// | f:shape_energy | face   | double         | shape energy (NaN if illegal)             |
//
// Mobility follows OOF2 (doc/method.md section 1.2): it is decided
// from exact coordinates when a node is made, x is fixed iff x == 0 or x == W,
// y is fixed iff y == 0 or y == H. So edge nodes slide along their side and
// corners never move, and a fixed coordinate stays exactly equal to the side's
// coordinate in every kernel because it is never recomputed.
#ifndef PHASEMESH_SKELETON_H
#define PHASEMESH_SKELETON_H

#include <phasemesh/domain.h>
#include <phasemesh/internal/property_maps.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <cstdint>
#include <limits>
#include <optional>

namespace phasemesh {

/// The skeleton type for a CGAL kernel: faces are CCW triangles and quads.
template <class Kernel>
using Skeleton = CGAL::Surface_mesh<typename Kernel::Point_2>;

/// Which coordinates of a node may move. A bit set: x = 1, y = 2.
enum class Mobility : std::uint8_t {
  fixed = 0,  ///< a corner of the domain: never moves
  x_only = 1, ///< on the bottom or top side: slides along x
  y_only = 2, ///< on the left or right side: slides along y
  free = 3    ///< an interior node
};

inline bool can_move_x(Mobility m) { return (std::uint8_t(m) & 1u) != 0; }
inline bool can_move_y(Mobility m) { return (std::uint8_t(m) & 2u) != 0; }

/// The mobility of a node at `p` in `domain`, from exact coordinates.
template <class Point>
Mobility boundary_mobility(const Point& p, const Domain& domain) {
  using FT = typename CGAL::Kernel_traits<Point>::Kernel::FT;
  const bool x_fixed = p.x() == FT(0) || p.x() == FT(domain.width);
  const bool y_fixed = p.y() == FT(0) || p.y() == FT(domain.height);
  return Mobility((x_fixed ? 0u : 1u) | (y_fixed ? 0u : 2u));
}

/// The map v:pinned of `mesh` (created, all false, if absent).
template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Vertex_index, bool> pinned_map(Mesh& mesh) {
  return internal::get_or_create_property_map<typename Mesh::Vertex_index, bool>(mesh, "v:pinned",
                                                                                 false);
}

/// The map v:mobility of `mesh` (created, all Mobility::free, if absent).
template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Vertex_index, Mobility>
mobility_map(Mesh& mesh) {
  return internal::get_or_create_property_map<typename Mesh::Vertex_index, Mobility>(
      mesh, "v:mobility", Mobility::free);
}

/// The map f:category of `mesh` (created, all -1, if absent).
template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Face_index, int> category_map(Mesh& mesh) {
  return internal::get_or_create_property_map<typename Mesh::Face_index, int>(mesh, "f:category",
                                                                              -1);
}

/// The map f:homogeneity of `mesh` (created, all 0, if absent).
template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Face_index, double>
homogeneity_map(Mesh& mesh) {
  return internal::get_or_create_property_map<typename Mesh::Face_index, double>(
      mesh, "f:homogeneity", 0.0);
}

/// The map f:shape_energy of `mesh` (created, all NaN, if absent).
template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Face_index, double>
shape_energy_map(Mesh& mesh) {
  return internal::get_or_create_property_map<typename Mesh::Face_index, double>(
      mesh, "f:shape_energy", std::numeric_limits<double>::quiet_NaN());
}

/// Sets v:mobility of every node of `mesh` from its position in `domain`.
template <class Mesh>
void assign_boundary_mobility(Mesh& mesh, const Domain& domain) {
  auto mobility = mobility_map(mesh);
  for (auto v : mesh.vertices()) put(mobility, v, boundary_mobility(mesh.point(v), domain));
}

/// Number of faces of `mesh` with `degree` sides.
template <class Mesh>
std::size_t number_of_faces_of_degree(const Mesh& mesh, std::size_t degree) {
  std::size_t n = 0;
  for (auto f : mesh.faces())
    if (mesh.degree(f) == degree) ++n;
  return n;
}

namespace internal {

/// Throws Invalid_parameter unless the nodes of `mesh` span exactly the
/// domain [0, W] x [0, H] (within a relative 1e-9): a mesh made for an image
/// of another size, or with another physical size, is refused before a
/// modifier touches it.
template <class Mesh>
void check_mesh_fits_domain(const Mesh& mesh, const Domain& domain) {
  if (mesh.number_of_vertices() == 0) throw Invalid_parameter("the skeleton is empty");
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (auto v : mesh.vertices()) {
    const double x = CGAL::to_double(mesh.point(v).x()), y = CGAL::to_double(mesh.point(v).y());
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
  const double tx = 1e-9 * domain.width, ty = 1e-9 * domain.height;
  if (!(std::abs(x0) <= tx && std::abs(y0) <= ty && std::abs(x1 - domain.width) <= tx &&
        std::abs(y1 - domain.height) <= ty))
    throw Invalid_parameter("the skeleton spans [" + std::to_string(x0) + ", " + std::to_string(x1) + "] x [" +
                            std::to_string(y0) + ", " + std::to_string(y1) + "], not the image's domain [0, " +
                            std::to_string(domain.width) + "] x [0, " + std::to_string(domain.height) + "]");
}

} // namespace internal

} // namespace phasemesh

#endif // PHASEMESH_SKELETON_H
