// phasemesh/internal/element_points.h -- the corners of an element, copied
// into a small fixed array. Not documented API.
#ifndef PHASEMESH_INTERNAL_ELEMENT_POINTS_H
#define PHASEMESH_INTERNAL_ELEMENT_POINTS_H

#include <CGAL/boost/graph/iterator.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <array>
#include <cstddef>

namespace phasemesh {
namespace internal {

/// Up to four corners of an element in counter-clockwise order; `size` is
/// the face's degree, and only the first min(size, 4) points are stored.
template <class Point>
struct Element_points {
  std::array<Point, 4> point;
  std::size_t size = 0;
  const Point& operator[](std::size_t k) const { return point[k]; }
};

template <class Mesh, class VertexPointMap>
auto element_points(typename boost::graph_traits<Mesh>::face_descriptor f, const Mesh& mesh,
                    const VertexPointMap& vpm) {
  using Point = typename boost::property_traits<VertexPointMap>::value_type;
  Element_points<Point> e;
  for (auto h : CGAL::halfedges_around_face(halfedge(f, mesh), mesh)) {
    if (e.size < 4) e.point[e.size] = get(vpm, target(h, mesh));
    ++e.size;
  }
  return e;
}

/// OOF2's element area: half the cross product for a triangle,
/// area(p0, p1, p2) + area(p0, p2, p3) for a quad (signed, so an inverted
/// element has a negative area). Computed through the traits' Compute_area_2.
template <class Point, class GeomTraits>
typename GeomTraits::FT element_area(const Element_points<Point>& e, const GeomTraits& gt) {
  auto area = gt.compute_area_2_object();
  typename GeomTraits::FT a = area(e[0], e[1], e[2]);
  if (e.size == 4) a += area(e[0], e[2], e[3]);
  return a;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_ELEMENT_POINTS_H
