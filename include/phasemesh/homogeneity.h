// phasemesh/homogeneity.h -- the homogeneity of an element and its dominant
// category (OOF2's c_homogeneity, doc/method.md section 1.4; the
// paper's eqs. 4-5).
//
//   H = max over categories c of area_c / element area, capped at 1;
//   the dominant category is the c with the largest area, ties going to the
//   lowest category index; an illegal element gets H = 0 and category -1
//   without any area computation.
//
// The areas are exact (phasemesh/category_areas.h), so under Epeck H is the
// exact rational value. compute_homogeneity(mesh, runs, np) writes every
// element's H (as double) and dominant category into f:homogeneity and
// f:category (phasemesh/skeleton.h).
#ifndef PHASEMESH_HOMOGENEITY_H
#define PHASEMESH_HOMOGENEITY_H

#include <phasemesh/category_areas.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/internal/element_points.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/legality.h>
#include <phasemesh/internal/mesh_geometry.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <cstddef>

namespace phasemesh {

/// The homogeneity of one element and its dominant category (-1 if illegal).
template <class FT>
struct Element_homogeneity {
  FT homogeneity = FT(0);
  int category = -1;
};

/// H and the dominant category from an element's category areas.
template <class FT>
Element_homogeneity<FT> homogeneity_of(const Category_areas<FT>& areas) {
  Element_homogeneity<FT> h;
  h.category = 0;
  FT largest(0);
  for (const auto& [category, area] : areas.areas) // by increasing category
    if (area > largest) {
      largest = area;
      h.category = int(category);
    }
  if (areas.total > FT(0)) {
    h.homogeneity = largest / areas.total;
    if (h.homogeneity > FT(1)) h.homogeneity = FT(1);
  }
  return h;
}

/// The homogeneity of the element with corners corners[0..n).
template <class Point, class GeomTraits>
Element_homogeneity<typename GeomTraits::FT> homogeneity(const Point* corners, std::size_t n,
                                                         const Category_runs& runs,
                                                         const GeomTraits& gt) {
  if (is_illegal_polygon(corners, n, gt)) return {};
  return homogeneity_of(category_areas(corners, n, runs, gt));
}

namespace internal {
/// The named parameters element_homogeneity reads (doc/named_parameters.md).
struct Element_homogeneity_reads : Reads<CGAL::internal_np::vertex_point_t> {};
} // namespace internal

/// The homogeneity of face `f` of `mesh`. Named parameters: geom_traits,
/// vertex_point_map.
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
auto element_homogeneity(typename boost::graph_traits<Mesh>::face_descriptor f, const Mesh& mesh,
                         const Category_runs& runs,
                         const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Element_homogeneity_reads>(np);
  const auto [vpm, gt] = internal::mesh_geometry(mesh, np);
  const auto e = internal::element_points(f, mesh, vpm);
  return homogeneity(e.point.data(), e.size, runs, gt);
}

namespace internal {
/// The named parameters compute_homogeneity reads (doc/named_parameters.md).
struct Compute_homogeneity_reads : Reads<CGAL::internal_np::vertex_point_t> {};
} // namespace internal

/// Writes every element's homogeneity and dominant category into
/// f:homogeneity and f:category.
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
void compute_homogeneity(Mesh& mesh, const Category_runs& runs,
                         const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Compute_homogeneity_reads>(np);
  auto h_map = homogeneity_map(mesh);
  auto c_map = category_map(mesh);
  for (auto f : mesh.faces()) {
    const auto h = element_homogeneity(f, mesh, runs, np);
    put(h_map, f, CGAL::to_double(h.homogeneity));
    put(c_map, f, h.category);
  }
}

} // namespace phasemesh

#endif // PHASEMESH_HOMOGENEITY_H
