// phasemesh/category_areas.h -- the exact area of each pixel category inside
// an element (OOF2's CSkeletonElement::categoryAreas,
// reference/oof2-method.md section 1.4; the paper's eq. 4).
//
// category_areas(corners, n, runs, gt) measures a legal element (a convex,
// counter-clockwise triangle or quadrilateral, phasemesh/legality.h) against
// the pixels of an image given as Category_runs. The areas are exact
// rational functions of the corners: under a kernel with an exact number type
// (Epeck) every area is the exact rational value; with doubles it is within
// about 1e-12 relative. The categories' areas sum to the element's area.
//
// Cost: O(perimeter of the element in pixels + number of runs of equal pixels
// it crosses), independent of its area (phasemesh/internal/pixel_geometry.h
// explains the method). Under Epeck the work is done directly on the exact
// number type, never as a chain of lazy operations.
//
// Throws Invalid_parameter if the element is illegal (OOF2 gives illegal
// elements homogeneity 0 without measuring them; see element_homogeneity).
#ifndef PHASEMESH_CATEGORY_AREAS_H
#define PHASEMESH_CATEGORY_AREAS_H

#include <phasemesh/category_runs.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/element_points.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/internal/pixel_geometry.h>
#include <phasemesh/legality.h>
#include <phasemesh/internal/mesh_geometry.h>
#include <phasemesh/named_function_parameters.h>

#include <CGAL/Kernel_traits.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace phasemesh {

/// The area of each category inside one element, in physical units.
template <class FT>
struct Category_areas {
  /// (category, area) for every category with a nonzero area, by increasing category.
  std::vector<std::pair<std::size_t, FT>> areas;
  /// The element's area (the sum of `areas`).
  FT total = FT(0);

  /// The area of category c (0 if it does not occur).
  FT area_of(std::size_t c) const {
    for (const auto& a : areas)
      if (a.first == c) return a.second;
    return FT(0);
  }
};

namespace internal {

/// Category areas in pixel units, in the exact number type NT.
template <class NT, class Point, class GeomTraits>
void pixel_category_areas(const Point* corners, std::size_t n, const Category_runs& runs,
                          const GeomTraits& gt, Category_sums<NT>& sums) {
  auto x = gt.compute_x_2_object();
  auto y = gt.compute_y_2_object();
  const Domain& d = runs.domain();
  const NT dx = NT(d.width) / NT(double(d.pixels_x));
  const NT dy = NT(d.height) / NT(double(d.pixels_y));
  Pixel_polygon<NT> polygon;
  polygon.n = n;
  for (std::size_t k = 0; k < n; ++k)
    polygon.p[k] = {NT(exact_value(x(corners[k]))) / dx, NT(exact_value(y(corners[k]))) / dy};
  polygon.bound();
  polygon.i0 = floor_to_long(polygon.umin);
  polygon.j0 = floor_to_long(polygon.vmin);
  for (std::size_t k = 0; k < n; ++k) {
    polygon.p[k].u -= NT(polygon.i0);
    polygon.p[k].v -= NT(polygon.j0);
  }
  polygon.bound();
  sums.clear();
  Category_area_worker<NT>(polygon, runs, sums).run();
}

} // namespace internal

/// The category areas of the legal element with corners corners[0..n) (see
/// the file comment).
template <class Point, class GeomTraits>
Category_areas<typename GeomTraits::FT> category_areas(const Point* corners, std::size_t n,
                                                        const Category_runs& runs,
                                                        const GeomTraits& gt) {
  using FT = typename GeomTraits::FT;
  using NT = internal::Exact_value_type<FT>;
  if (is_illegal_polygon(corners, n, gt))
    throw Invalid_parameter("category areas are defined for legal elements only");
  internal::Category_sums<NT> sums;
  internal::pixel_category_areas<NT>(corners, n, runs, gt, sums);
  const Domain& d = runs.domain();
  const NT pixel_area = (NT(d.width) / NT(double(d.pixels_x))) * (NT(d.height) / NT(double(d.pixels_y)));
  Category_areas<FT> result;
  NT total(0);
  for (const auto& [category, area] : sums.entries()) {
    if (area == NT(0)) continue;
    const NT physical = area * pixel_area;
    total += physical;
    result.areas.push_back({std::size_t(category), FT(physical)});
  }
  result.total = FT(total);
  return result;
}

/// The category areas of face `f` of `mesh`. Named parameters: geom_traits,
/// vertex_point_map.
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
auto element_category_areas(typename boost::graph_traits<Mesh>::face_descriptor f, const Mesh& mesh,
                            const Category_runs& runs,
                            const NamedParameters& np = parameters::default_values()) {
  const auto [vpm, gt] = internal::mesh_geometry(mesh, np);
  const auto e = internal::element_points(f, mesh, vpm);
  return category_areas(e.point.data(), e.size, runs, gt);
}

} // namespace phasemesh

#endif // PHASEMESH_CATEGORY_AREAS_H
