// phasemesh/skeleton_statistics.h -- how good a skeleton is: per-element
// measures and skeleton-wide statistics (OOF2's Skeleton info and
// setHomogeneityIndex, doc/method.md sections 1.4-1.5).
//
// measure_elements(mesh, runs, np) gives, for every element in mesh order,
// its area (OOF2's formula, signed), whether it is illegal, its homogeneity
// and dominant category (0 and -1 if illegal), its shape energy and its
// smallest and largest interior angle (NaN if illegal).
// skeleton_statistics(mesh, runs, np) sums them up:
// - homogeneity_index = sum over legal elements of area * H, divided by W * H;
// - illegal, elements, triangles, quads, nodes;
// - mean_shape_energy and max_shape_energy over legal elements;
// - min_angle_deg and max_angle_deg over the corners of legal elements;
// - below_0_9: elements with H < statistics_homogeneity_threshold = 0.9
//   (illegal elements count, with H = 0).
// Named parameters: geom_traits, vertex_point_map.
#ifndef PHASEMESH_SKELETON_STATISTICS_H
#define PHASEMESH_SKELETON_STATISTICS_H

#include <phasemesh/category_runs.h>
#include <phasemesh/energy.h>
#include <phasemesh/homogeneity.h>
#include <phasemesh/internal/element_points.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/legality.h>
#include <phasemesh/internal/mesh_geometry.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace phasemesh {

/// The homogeneity below which skeleton_statistics counts an element in
/// below_0_9 (the threshold OOF2's tests and the paper use).
constexpr double statistics_homogeneity_threshold = 0.9;

/// What measure_elements reports for one element.
struct Element_measure {
  double area = 0;         ///< OOF2's element area (negative if inverted)
  bool illegal = false;
  double homogeneity = 0;  ///< H, 0 if illegal
  int category = -1;       ///< dominant category, -1 if illegal
  double shape_energy = std::numeric_limits<double>::quiet_NaN(); ///< NaN if illegal
  double min_angle_deg = std::numeric_limits<double>::quiet_NaN();
  double max_angle_deg = std::numeric_limits<double>::quiet_NaN();
};

/// Skeleton-wide statistics (see the file comment).
struct Skeleton_statistics {
  std::size_t nodes = 0, elements = 0, triangles = 0, quads = 0, illegal = 0;
  double homogeneity_index = 0;
  double mean_shape_energy = 0, max_shape_energy = 0;
  double min_angle_deg = std::numeric_limits<double>::quiet_NaN();
  double max_angle_deg = std::numeric_limits<double>::quiet_NaN();
  std::size_t below_0_9 = 0;
};

namespace internal {
/// The named parameters measure_elements reads (doc/named_parameters.md).
struct Measure_elements_reads : Reads<CGAL::internal_np::vertex_point_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
std::vector<Element_measure> measure_elements(const Mesh& mesh, const Category_runs& runs,
                                              const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Measure_elements_reads>(np);
  const auto [vpm, gt] = internal::mesh_geometry(mesh, np);
  auto vector = gt.construct_vector_2_object();
  auto dot = gt.compute_scalar_product_2_object();
  auto squared_length = gt.compute_squared_length_2_object();
  constexpr double degrees = 180.0 / 3.14159265358979323846;

  std::vector<Element_measure> measures;
  measures.reserve(mesh.number_of_faces());
  for (auto f : mesh.faces()) {
    const auto e = internal::element_points(f, mesh, vpm);
    Element_measure m;
    m.illegal = e.size < 3 || e.size > 4 || is_illegal_polygon(e.point.data(), e.size, gt);
    if (e.size >= 3 && e.size <= 4) m.area = CGAL::to_double(internal::element_area(e, gt));
    if (!m.illegal) {
      const auto h = homogeneity_of(category_areas(e.point.data(), e.size, runs, gt));
      m.homogeneity = CGAL::to_double(h.homogeneity);
      m.category = h.category;
      m.shape_energy = shape_energy(e.point.data(), e.size, gt);
      m.min_angle_deg = 180;
      m.max_angle_deg = 0;
      for (std::size_t k = 0; k < e.size; ++k) {
        const auto u = vector(e[k], e[(k + e.size - 1) % e.size]);
        const auto v = vector(e[k], e[(k + 1) % e.size]);
        const double c = CGAL::to_double(dot(u, v)) /
                         std::sqrt(CGAL::to_double(squared_length(u)) *
                                   CGAL::to_double(squared_length(v)));
        const double angle = std::acos(std::clamp(c, -1.0, 1.0)) * degrees;
        m.min_angle_deg = (std::min)(m.min_angle_deg, angle);
        m.max_angle_deg = (std::max)(m.max_angle_deg, angle);
      }
    }
    measures.push_back(m);
  }
  return measures;
}

/// Writes the measures (in mesh order, as measure_elements gives them) into
/// the maps f:homogeneity, f:category and f:shape_energy of `mesh`.
template <class Mesh>
void assign_element_measures(Mesh& mesh, const std::vector<Element_measure>& measures) {
  PHASEMESH_precondition(measures.size() == mesh.number_of_faces());
  auto homogeneity = homogeneity_map(mesh);
  auto category = category_map(mesh);
  auto shape = shape_energy_map(mesh);
  std::size_t k = 0;
  for (auto f : mesh.faces()) {
    put(homogeneity, f, measures[k].homogeneity);
    put(category, f, measures[k].category);
    put(shape, f, measures[k].shape_energy);
    ++k;
  }
}

/// The statistics of a skeleton over `domain` from its element measures.
template <class Mesh>
Skeleton_statistics statistics_of(const Mesh& mesh, const std::vector<Element_measure>& measures,
                                  const Domain& domain) {
  Skeleton_statistics s;
  s.nodes = mesh.number_of_vertices();
  s.elements = mesh.number_of_faces();
  s.triangles = number_of_faces_of_degree(mesh, 3);
  s.quads = number_of_faces_of_degree(mesh, 4);
  double weighted = 0, shape_sum = 0;
  std::size_t legal = 0;
  for (const Element_measure& m : measures) {
    if (m.homogeneity < statistics_homogeneity_threshold) ++s.below_0_9;
    if (m.illegal) {
      ++s.illegal;
      continue;
    }
    ++legal;
    weighted += m.area * m.homogeneity;
    shape_sum += m.shape_energy;
    s.max_shape_energy = (std::max)(s.max_shape_energy, m.shape_energy);
    s.min_angle_deg = legal == 1 ? m.min_angle_deg : (std::min)(s.min_angle_deg, m.min_angle_deg);
    s.max_angle_deg = legal == 1 ? m.max_angle_deg : (std::max)(s.max_angle_deg, m.max_angle_deg);
  }
  s.homogeneity_index = weighted / (domain.width * domain.height);
  s.mean_shape_energy = legal ? shape_sum / double(legal) : 0.0;
  return s;
}

namespace internal {
/// The named parameters skeleton_statistics reads (doc/named_parameters.md).
struct Skeleton_statistics_reads : Reads<CGAL::internal_np::vertex_point_t> {};
} // namespace internal

/// The statistics of `mesh` measured against `runs` (see the file comment).
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Skeleton_statistics skeleton_statistics(const Mesh& mesh, const Category_runs& runs,
                                        const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Skeleton_statistics_reads>(np);
  return statistics_of(mesh, measure_elements(mesh, runs, np), runs.domain());
}

} // namespace phasemesh

#endif // PHASEMESH_SKELETON_STATISTICS_H
