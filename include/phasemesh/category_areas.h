// phasemesh/category_areas.h -- the exact area of each pixel category inside
// an element (OOF2's CSkeletonElement::categoryAreas,
// doc/method.md section 1.4; the paper's eq. 4).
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
#include <phasemesh/internal/lazy_double.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/pixel_geometry.h>
#include <phasemesh/legality.h>
#include <phasemesh/internal/mesh_geometry.h>
#include <phasemesh/named_function_parameters.h>

#include <CGAL/Kernel_traits.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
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

/// The coordinates of corner p as NT: doubles (CGAL::to_double of each
/// coordinate) or the exact value type of the coordinates. Under a lazy
/// kernel they come from p's approximation or its exact point, without
/// making the lazy numbers p.x() and p.y() (internal/lazy_double.h).
template <class NT, class Point, class GeomTraits>
std::pair<NT, NT> corner_coordinates(const Point& p, const GeomTraits& gt) {
  if constexpr (Is_lazy_kernel<GeomTraits>::value) {
    if constexpr (std::is_same<NT, double>::value) {
      return {x_to_double<GeomTraits>(p), y_to_double<GeomTraits>(p)};
    } else {
      const auto& e = exact_point(p);
      return {NT(e.x()), NT(e.y())};
    }
  } else {
    const auto x = gt.compute_x_2_object()(p);
    const auto y = gt.compute_y_2_object()(p);
    if constexpr (std::is_same<NT, double>::value)
      return {CGAL::to_double(x), CGAL::to_double(y)};
    else
      return {NT(exact_value(x)), NT(exact_value(y))};
  }
}

/// Category areas in pixel units, in NT: double (a filter, from the
/// coordinates' doubles) or the exact value type of the coordinates.
/// Returns true if the element's bounding box lies in pixels of one category
/// (then `sums` has that one category).
template <class NT, class Point, class GeomTraits>
bool pixel_category_areas(const Point* corners, std::size_t n, const Category_runs& runs,
                          const GeomTraits& gt, Category_sums<NT>& sums) {
  const Domain& d = runs.domain();
  const NT dx = NT(d.width) / NT(double(d.pixels_x));
  const NT dy = NT(d.height) / NT(double(d.pixels_y));
  Pixel_polygon<NT> polygon;
  polygon.n = n;
  for (std::size_t k = 0; k < n; ++k) {
    const auto [x, y] = corner_coordinates<NT>(corners[k], gt);
    polygon.p[k] = {x / dx, y / dy};
  }
  polygon.bound();
  polygon.i0 = floor_to_long(polygon.umin);
  polygon.j0 = floor_to_long(polygon.vmin);
  for (std::size_t k = 0; k < n; ++k) {
    polygon.p[k].u -= NT(polygon.i0);
    polygon.p[k].v -= NT(polygon.j0);
  }
  polygon.bound();
  sums.clear();
  if (uniform_bounding_box(polygon, runs, sums)) return true;
  polygon.slopes();
  Category_area_worker<NT>(polygon, runs, sums).run();
  return false;
}

/// The size of a pixel, in NT.
template <class NT>
NT pixel_area_of(const Domain& d) {
  return (NT(d.width) / NT(double(d.pixels_x))) * (NT(d.height) / NT(double(d.pixels_y)));
}

/// What the modifiers need of an element's homogeneity: H as a double, the
/// dominant category, and on request whether H is exactly 1 and whether H is
/// below a threshold (both exact under an exact kernel).
struct Measured_homogeneity {
  double homogeneity = 0;
  int category = -1;
  bool homogeneous = false; ///< one category only (H = 1), if asked for
  bool below = false;       ///< H < the threshold, if one was given
};

/// The largest and second largest physical area among the sums, their
/// total, and the category of the largest (ties to the lowest category, as
/// homogeneity_of), all in NT.
template <class NT>
struct Dominant_area {
  NT largest{0}, second{0}, total{0};
  int category = 0;

  Dominant_area(const Category_sums<NT>& sums, const NT& pixel_area) {
    for (const auto& [c, area] : sums) {
      if (area == NT(0)) continue;
      const NT physical = area * pixel_area;
      total += physical;
      if (physical > largest) {
        second = largest;
        largest = physical;
        category = int(c);
      } else if (physical > second) {
        second = physical;
      }
    }
  }

  double homogeneity() const {
    return total > NT(0) ? (std::min)(1.0, CGAL::to_double(NT(largest / total))) : 0.0;
  }
};

/// The homogeneity of a legal element (not checked) as the modifiers use it
/// (see Measured_homogeneity; `threshold` < 0 asks no threshold question).
/// With a floating-point coordinate type this is homogeneity() of
/// phasemesh/homogeneity.h, and H is compared in doubles. With an exact one
/// the areas are first computed in doubles from the coordinates'
/// approximations (within about 1e-12 relative, as with Epick); the exact
/// computation runs only when that cannot decide: the two largest areas
/// within 1e-9 of the element's area of each other, H within 1e-9 of the
/// threshold, or (if asked) H = 1 not certain. So the category and the
/// answers are the exact ones, and H is within a few units in the last place
/// of the exact H's double.
template <class Point, class GeomTraits>
Measured_homogeneity measured_homogeneity(const Point* corners, std::size_t n, const Category_runs& runs,
                                          const GeomTraits& gt, double threshold = -1,
                                          bool decide_homogeneous = false) {
  using NT = Exact_value_type<typename GeomTraits::FT>;
  const Domain& d = runs.domain();
  Measured_homogeneity m;
  if constexpr (!std::is_floating_point<NT>::value) {
    Category_sums<double> sums;
    const bool uniform = pixel_category_areas<double>(corners, n, runs, gt, sums);
    const Dominant_area<double> filtered(sums, pixel_area_of<double>(d));
    const double margin = 1e-9 * filtered.total;
    m.category = filtered.category;
    m.homogeneity = filtered.homogeneity();
    m.homogeneous = uniform;
    m.below = m.homogeneity < threshold;
    const bool certain = filtered.largest - filtered.second > margin &&
                         (threshold < 0 || std::abs(m.homogeneity - threshold) > 1e-9) &&
                         (!decide_homogeneous || uniform || filtered.second > margin);
    if (certain) return m;
  }
  Category_sums<NT> sums;
  pixel_category_areas<NT>(corners, n, runs, gt, sums);
  const Dominant_area<NT> exact(sums, pixel_area_of<NT>(d));
  m.category = exact.category;
  m.homogeneity = exact.homogeneity();
  if constexpr (std::is_floating_point<NT>::value) {
    m.homogeneous = m.homogeneity == 1.0;
    m.below = m.homogeneity < threshold;
  } else {
    m.homogeneous = exact.second == NT(0) && exact.largest > NT(0);
    m.below = threshold >= 0 && exact.largest < NT(threshold) * exact.total;
  }
  return m;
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
  const NT pixel_area = internal::pixel_area_of<NT>(runs.domain());
  Category_areas<FT> result;
  NT total(0);
  for (const auto& [category, area] : sums) {
    if (area == NT(0)) continue;
    const NT physical = area * pixel_area;
    total += physical;
    result.areas.push_back({std::size_t(category), FT(physical)});
  }
  result.total = FT(total);
  return result;
}

namespace internal {
/// The named parameters element_category_areas reads (doc/named_parameters.md).
struct Element_category_areas_reads : Reads<CGAL::internal_np::vertex_point_t> {};
} // namespace internal

/// The category areas of face `f` of `mesh`. Named parameters: geom_traits,
/// vertex_point_map.
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
auto element_category_areas(typename boost::graph_traits<Mesh>::face_descriptor f, const Mesh& mesh,
                            const Category_runs& runs,
                            const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Element_category_areas_reads>(np);
  const auto [vpm, gt] = internal::mesh_geometry(mesh, np);
  const auto e = internal::element_points(f, mesh, vpm);
  return category_areas(e.point.data(), e.size, runs, gt);
}

} // namespace phasemesh

#endif // PHASEMESH_CATEGORY_AREAS_H
