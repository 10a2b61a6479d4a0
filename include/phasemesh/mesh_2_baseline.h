// phasemesh/mesh_2_baseline.h -- the mesh users compare phasemesh with: a CGAL
// Mesh_2 triangulation of the same label image, as a phasemesh skeleton, so
// that every statistic, modifier and writer of phasemesh applies to it.
//
//   mesh_2_baseline(mesh, runs, np) -> Mesh_2_baseline_report
//   mesh_2_baseline(mesh, image, np)   (any ImageSamplingTraits model)
//
// 1. Boundaries: every pixel edge between two categories and the image's
//    border, chained from junction to junction, with a node only where the
//    boundary turns or branches: a straight run of pixel edges is one
//    constraint (the tracing of mesh_image, internal/mesh_image/
//    pixel_boundaries.h).
// 2. Simplification (simplification_tolerance > 0): all chains together by
//    CGAL's Polyline_simplification_2 (squared-distance cost, stopping above
//    the tolerance squared), which keeps the chains' ends and never makes two
//    chains cross.
// 3. Mesh: the chains are the constraints of a constrained Delaunay
//    triangulation refined by CGAL's refine_Delaunay_mesh_2 with
//    Delaunay_mesh_size_criteria_2(shape_bound, max_size), then
//    lloyd_optimize_mesh_2 for number_of_iterations iterations.
// 4. The triangles become the skeleton's elements, in physical coordinates
//    (pixel corners and the domain's sides exact in every kernel), with
//    mobility assigned; the element measures are not computed
//    (skeleton_statistics measures them).
// The triangulation is made in a frame where a pixel is pixel_width x
// pixel_height scaled to a smaller side of 1, so that Mesh_2's angle bound
// holds in physical space, under CGAL's Epick whatever the mesh's kernel.
//
// Named parameters:
// - max_size: double > 0, Mesh_2's size bound (the longest edge), in
//   `units`; default: none;
// - shape_bound: double in (0, 0.25), Mesh_2's shape bound B (the smallest
//   angle is at least arcsin(sqrt(B))); default 0.125, CGAL's (20.7 degrees);
// - simplification_tolerance: double >= 0, in pixels; default 0 (the exact
//   pixel boundaries);
// - number_of_iterations: unsigned int, the iterations of
//   lloyd_optimize_mesh_2; default 0 (none);
// - units: Units::pixel (default), Units::physical or Units::fractional, for
//   max_size.
// Throws Invalid_parameter, leaving `mesh` untouched, for a parameter out of
// range; the mesh is built aside and moved into `mesh` at the end.
#ifndef PHASEMESH_MESH_2_BASELINE_H
#define PHASEMESH_MESH_2_BASELINE_H

#include <phasemesh/category_runs.h>
#include <phasemesh/concepts.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/mesh_image/pixel_boundaries.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton.h>
#include <phasemesh/units.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyline_simplification_2/simplify.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/lloyd_optimize_mesh_2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace phasemesh {

/// What mesh_2_baseline did.
struct Mesh_2_baseline_report {
  std::size_t constraint_nodes = 0; ///< nodes of the (simplified) boundaries
  double seconds = 0;
};

namespace internal {

/// Whether a triangulation vertex is a pixel corner (refinement's own
/// vertices get false).
struct Pixel_corner_flag {
  bool value = false;
};

template <class Mesh, class NamedParameters>
Mesh_2_baseline_report mesh_2_baseline_worker(Mesh& mesh, const Category_runs& runs, const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using P = K::Point_2;
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  namespace mi = internal::mesh_image;

  const Domain& domain = runs.domain();
  const double max_size =
      choose_parameter(get_parameter(np, internal_np::max_size), std::numeric_limits<double>::infinity());
  const double shape = choose_parameter(get_parameter(np, internal_np::shape_bound), 0.125);
  const double tolerance = choose_parameter(get_parameter(np, internal_np::simplification_tolerance), 0.0);
  const unsigned int lloyd =
      static_cast<unsigned int>(choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), 0u));
  const Units units = choose_parameter(get_parameter(np, internal_np::units), Units::pixel);
  if (!(max_size > 0)) throw Invalid_parameter("max_size must be > 0");
  if (!(shape > 0 && shape < 0.25)) throw Invalid_parameter("shape_bound must be in (0, 0.25)");
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw Invalid_parameter("simplification_tolerance must be finite and >= 0");

  const auto started = std::chrono::steady_clock::now();
  // The frame: pixel corners scaled so that the smaller side of a pixel is 1.
  const double pixel = std::min(domain.pixel_width(), domain.pixel_height());
  const double ax = domain.pixel_width() / pixel, ay = domain.pixel_height() / pixel;
  const double size = std::isfinite(max_size) ? max_size / extent_in(domain, units).pixel : 0.0; // 0: none
  if (size > 0 && 2.5 * double(domain.pixels_x) * ax * double(domain.pixels_y) * ay / (size * size) > double(1 << 24))
    throw Invalid_parameter("max_size " + std::to_string(max_size) + " would make more than 2^24 triangles");

  // 1. The boundaries, in pixel corners.
  const mi::Boundary_chains chains = mi::trace_boundaries(mi::run_grid(runs));
  std::vector<std::vector<P>> lines;
  lines.reserve(chains.chains.size());
  for (const auto& chain : chains.chains) {
    std::vector<P> line;
    line.reserve(chain.size());
    for (const std::uint32_t k : chain) line.emplace_back(double(chains.nodes[k].x), double(chains.nodes[k].y));
    lines.push_back(std::move(line));
  }
  // 2. Simplification, in pixels.
  if (tolerance > 0) {
    namespace PS = CGAL::Polyline_simplification_2;
    using Vb = PS::Vertex_base_2<K>;
    using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
    using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
    using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
    using Ct = CGAL::Constrained_triangulation_plus_2<Cdt>;
    Ct ct;
    for (const auto& line : lines) {
      const bool closed = line.size() > 2 && line.front() == line.back();
      ct.insert_constraint(line.begin(), closed ? line.end() - 1 : line.end(), closed);
    }
    PS::simplify(ct, PS::Squared_distance_cost(), PS::Stop_above_cost_threshold(tolerance * tolerance));
    lines.clear();
    for (auto cid = ct.constraints_begin(); cid != ct.constraints_end(); ++cid) {
      std::vector<P> line;
      for (auto v = ct.vertices_in_constraint_begin(*cid); v != ct.vertices_in_constraint_end(*cid); ++v)
        line.push_back((*v)->point());
      lines.push_back(std::move(line));
    }
  }
  // 3. Mesh_2, in the frame; a vertex remembers whether it is a pixel corner.
  using Vb0 = CGAL::Triangulation_vertex_base_with_info_2<Pixel_corner_flag, K>;
  using Vb = CGAL::Delaunay_mesh_vertex_base_2<K, Vb0>;
  using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
  Cdt cdt;
  Mesh_2_baseline_report report;
  typename Cdt::Face_handle near;
  for (const auto& line : lines) {
    typename Cdt::Vertex_handle previous;
    for (std::size_t k = 0; k < line.size(); ++k) {
      const typename Cdt::Vertex_handle v = cdt.insert(P(line[k].x() * ax, line[k].y() * ay), near);
      v->info().value = line[k].x() == std::floor(line[k].x()) && line[k].y() == std::floor(line[k].y());
      if (k > 0 && previous != v) cdt.insert_constraint(previous, v);
      near = v->face(); // (after the constraint, which may delete the faces it crosses)
      previous = v;
    }
  }
  report.constraint_nodes = cdt.number_of_vertices();
  CGAL::refine_Delaunay_mesh_2(cdt, CGAL::Delaunay_mesh_size_criteria_2<Cdt>(shape, size));
  if (lloyd > 0) CGAL::lloyd_optimize_mesh_2(cdt, CGAL::parameters::max_iteration_number = int(lloyd));

  // 4. The skeleton.
  const double width = double(domain.pixels_x) * ax, height = double(domain.pixels_y) * ay;
  auto coordinate = [&](double v, bool corner, double extent_frame, double extent, double a, std::size_t pixels) -> FT {
    if (v == 0) return FT(0);
    if (v == extent_frame) return FT(extent);
    if (corner) return FT(std::round(v / a)) * FT(extent) / FT(double(pixels));
    return FT(v * pixel);
  };
  Mesh out;
  out.reserve(typename Mesh::size_type(cdt.number_of_vertices()), 0,
              typename Mesh::size_type(cdt.number_of_faces()));
  std::vector<std::pair<typename Cdt::Vertex_handle, typename Mesh::Vertex_index>> index;
  index.reserve(cdt.number_of_vertices());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    const P& p = v->point();
    index.emplace_back(v, out.add_vertex(typename Mesh::Point(
                              coordinate(p.x(), v->info().value, width, domain.width, ax, domain.pixels_x),
                              coordinate(p.y(), v->info().value, height, domain.height, ay, domain.pixels_y))));
  }
  auto by_handle = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::sort(index.begin(), index.end(), by_handle);
  auto id = [&](typename Cdt::Vertex_handle v) {
    return std::lower_bound(index.begin(), index.end(), std::make_pair(v, typename Mesh::Vertex_index()), by_handle)
        ->second;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    out.add_face(id(f->vertex(0)), id(f->vertex(1)), id(f->vertex(2)));
  assign_boundary_mobility(out, domain);
  mesh = std::move(out);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

} // namespace internal

namespace internal {
/// The named parameters mesh_2_baseline reads (doc/named_parameters.md).
struct Mesh_2_baseline_reads : Reads<internal_np::max_size_t, internal_np::shape_bound_t, internal_np::simplification_tolerance_t,
            internal_np::units_t, CGAL::internal_np::number_of_iterations_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Mesh_2_baseline_report mesh_2_baseline(Mesh& mesh, const Category_runs& runs,
                                       const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Mesh_2_baseline_reads>(np);
  if constexpr (check_skeleton_mesh<Mesh>()) return internal::mesh_2_baseline_worker(mesh, runs, np);
  else return Mesh_2_baseline_report();
}

/// mesh_2_baseline over an image: the same, with Category_runs(image).
template <class Mesh, class ImageSamplingTraits, class NamedParameters = parameters::Default_named_parameters,
          class = std::enable_if_t<!std::is_same<ImageSamplingTraits, Category_runs>::value>>
Mesh_2_baseline_report mesh_2_baseline(Mesh& mesh, const ImageSamplingTraits& image,
                                       const NamedParameters& np = parameters::default_values()) {
  if constexpr (check_skeleton_mesh<Mesh>()) return mesh_2_baseline(mesh, Category_runs(image), np);
  else return Mesh_2_baseline_report();
}

} // namespace phasemesh

#endif // PHASEMESH_MESH_2_BASELINE_H
