// phasemesh/legality.h -- the legality of an element (OOF2's
// CSkeletonTriangle::illegal and CSkeletonQuad::illegal,
// doc/method.md section 1.3).
//
// An element is illegal if it is not a triangle or a quadrilateral, or
// - a triangle whose corners do not make a left turn (area <= 0), or
// - a quadrilateral with a corner p where (next - p) x (prev - p) <= 0
//   (not strictly convex: reflex, straight or inverted), or
// - any corner whose squared cosine, min(1, (u.v)^2 / (|u|^2 |v|^2)), equals 1.
// So legal quadrilaterals are strictly convex; no minimum angle or area is
// enforced. The turn tests use the traits' Orientation_2 predicate (robust
// under Epick); the cosine test is OOF2's, evaluated in the traits' field type.
//
// Named parameters: geom_traits (default: the kernel of the point type),
// vertex_point_map (default: the mesh's point map).
#ifndef PHASEMESH_LEGALITY_H
#define PHASEMESH_LEGALITY_H

#include <phasemesh/internal/element_points.h>
#include <phasemesh/internal/mesh_geometry.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/named_function_parameters.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/Kernel_traits.h>

#include <cstddef>
#include <type_traits>

namespace phasemesh {

/// True iff the corners p[0..n) in counter-clockwise order do not form a
/// legal element (see the file comment).
template <class Point, class GeomTraits>
bool is_illegal_polygon(const Point* p, std::size_t n, const GeomTraits& gt) {
  using FT = typename GeomTraits::FT;
  if (n != 3 && n != 4) return true;
  auto orientation = gt.orientation_2_object();
  auto vector = gt.construct_vector_2_object();
  auto dot = gt.compute_scalar_product_2_object();
  auto squared_length = gt.compute_squared_length_2_object();
  for (std::size_t k = 0; k < n; ++k) {
    const Point& corner = p[k];
    const Point& next = p[k + 1 == n ? 0 : k + 1];
    const Point& prev = p[k == 0 ? n - 1 : k - 1];
    if (orientation(corner, next, prev) != CGAL::LEFT_TURN) return true;
    // In exact arithmetic cos^2 >= 1 means u x v = 0, which the orientation
    // has just excluded; in floating point it catches what rounds to 1.
    if constexpr (!std::is_floating_point<FT>::value) continue;
    const auto u = vector(corner, prev);
    const auto v = vector(corner, next);
    const FT uv = dot(u, v);
    // cos^2 == 1 after OOF2's clamp to <= 1, i.e. (u.v)^2 / (|u|^2 |v|^2) >= 1.
    if (uv * uv / (squared_length(u) * squared_length(v)) >= FT(1)) return true;
  }
  return false;
}

namespace internal {
/// The named parameters is_illegal_element reads (doc/named_parameters.md).
struct Is_illegal_element_reads : Reads<CGAL::internal_np::vertex_point_t> {};
} // namespace internal

/// True iff face `f` of `mesh` is an illegal element.
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
bool is_illegal_element(typename boost::graph_traits<Mesh>::face_descriptor f, const Mesh& mesh,
                        const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Is_illegal_element_reads>(np);
  const auto [vpm, gt] = internal::mesh_geometry(mesh, np);
  const auto e = internal::element_points(f, mesh, vpm);
  return is_illegal_polygon(e.point.data(), e.size, gt);
}

namespace internal {
/// The named parameters number_of_illegal_elements reads (doc/named_parameters.md).
struct Number_of_illegal_elements_reads : Reads<CGAL::internal_np::vertex_point_t> {};
} // namespace internal

/// Number of illegal elements of `mesh`.
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
std::size_t number_of_illegal_elements(const Mesh& mesh,
                                       const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Number_of_illegal_elements_reads>(np);
  std::size_t n = 0;
  for (auto f : faces(mesh))
    if (is_illegal_element(f, mesh, np)) ++n;
  return n;
}

} // namespace phasemesh

#endif // PHASEMESH_LEGALITY_H
