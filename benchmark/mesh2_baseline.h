// benchmark/mesh2_baseline.h -- the baseline our users compare us with: a
// CGAL Mesh_2 triangulation of the same label image.
//
//   mesh2_baseline(image, options) -> Skeleton<K> (triangles), in the
//   image's physical units
//
// 1. Trace: every pixel edge between two categories, and the image border,
//    becomes a boundary edge between pixel corners; corners where the
//    boundary graph does not simply pass through (degree other than 2) and
//    the four image corners are junctions; the edges are chained into
//    polylines from junction to junction (a closed loop without junction
//    starts anywhere).
//    The corners where a polyline goes straight on are dropped: a straight
//    run of pixel edges is one constraint segment (exact-boundary mode
//    included).
// 2. Simplify (options.simplify_tolerance > 0): all polylines together with
//    CGAL's Polyline_simplification_2 (squared-distance cost, stop above
//    tolerance^2 pixels^2), which keeps their endpoints and never makes two
//    polylines cross.
// 3. Mesh: the polylines are constraints of a Constrained_Delaunay_
//    triangulation_2, refined by refine_Delaunay_mesh_2 with
//    Delaunay_mesh_size_criteria_2(0.125, size) (0.125 is CGAL's default
//    shape bound: angles >= about 20.7 degrees), then optionally
//    lloyd_optimize_mesh_2 (options.lloyd_iterations).
// 4. Convert: every finite face becomes a triangle of a Surface_mesh with
//    phasemesh's maps, so that phasemesh's statistics measure it.
#ifndef PHASEMESH_BENCHMARK_MESH2_BASELINE_H
#define PHASEMESH_BENCHMARK_MESH2_BASELINE_H

#include <phasemesh/domain.h>
#include <phasemesh/label_image.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyline_simplification_2/simplify.h>
#include <CGAL/lloyd_optimize_mesh_2.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace phasemesh_benchmark {

struct Mesh2_options {
  double size = 60;               ///< Mesh_2's size bound, in pixels
  double shape = 0.125;           ///< Mesh_2's shape bound B (CGAL's default)
  double simplify_tolerance = 0;  ///< pixels; 0: exact pixel boundaries
  int lloyd_iterations = 0;       ///< 0: no Lloyd optimisation
};

using Corner = std::pair<long, long>; // pixel corner (i, j), j up

/// The category boundaries of `image` (and its border) as polylines of pixel
/// corners between junctions.
inline std::vector<std::vector<Corner>> trace_boundaries(const phasemesh::Label_image& image) {
  const long w = long(image.width()), h = long(image.height());
  std::map<Corner, std::vector<Corner>> graph;
  auto add = [&](Corner a, Corner b) {
    graph[a].push_back(b);
    graph[b].push_back(a);
  };
  for (long j = 0; j < h; ++j)
    for (long i = 0; i <= w; ++i) // vertical pixel edges x = i
      if (i == 0 || i == w || image.category(std::size_t(i - 1), std::size_t(j)) != image.category(std::size_t(i), std::size_t(j)))
        add({i, j}, {i, j + 1});
  for (long j = 0; j <= h; ++j)
    for (long i = 0; i < w; ++i) // horizontal pixel edges y = j
      if (j == 0 || j == h || image.category(std::size_t(i), std::size_t(j - 1)) != image.category(std::size_t(i), std::size_t(j)))
        add({i, j}, {i + 1, j});
  auto junction = [&](const Corner& c) {
    const bool image_corner = (c.first == 0 || c.first == w) && (c.second == 0 || c.second == h);
    return image_corner || graph[c].size() != 2;
  };
  std::map<std::pair<Corner, Corner>, bool> used;
  auto take = [&](Corner a, Corner b) {
    const auto key = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
    if (used[key]) return false;
    used[key] = true;
    return true;
  };
  std::vector<std::vector<Corner>> polylines;
  auto walk = [&](Corner start, Corner next) {
    std::vector<Corner> line{start};
    Corner previous = start, here = next;
    for (;;) {
      line.push_back(here);
      if (junction(here) || here == start) break;
      const auto& n = graph[here];
      const Corner after = n[0] == previous ? n[1] : n[0];
      if (!take(here, after)) break;
      previous = here;
      here = after;
    }
    polylines.push_back(std::move(line));
  };
  for (auto& [c, neighbours] : graph)
    if (junction(c))
      for (const Corner& n : std::vector<Corner>(neighbours))
        if (take(c, n)) walk(c, n);
  for (auto& [c, neighbours] : graph) // closed loops with no junction
    for (const Corner& n : std::vector<Corner>(neighbours))
      if (take(c, n)) walk(c, n);
  return polylines;
}

/// The Mesh_2 triangulation of `image` (see the file comment).
template <class Mesh>
Mesh mesh2_baseline(const phasemesh::Label_image& image, const Mesh2_options& options) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using P = K::Point_2;
  std::vector<std::vector<P>> lines;
  for (const auto& polyline : trace_boundaries(image)) {
    std::vector<P> line;
    for (std::size_t k = 0; k < polyline.size(); ++k) {
      const Corner& c = polyline[k];
      if (k > 0 && k + 1 < polyline.size()) { // drop c where the run goes straight on
        const Corner &a = polyline[k - 1], &b = polyline[k + 1];
        if ((b.first - c.first) * (c.second - a.second) == (b.second - c.second) * (c.first - a.first)) continue;
      }
      line.emplace_back(double(c.first), double(c.second));
    }
    lines.push_back(std::move(line));
  }
  if (options.simplify_tolerance > 0) {
    namespace PS = CGAL::Polyline_simplification_2;
    using Vb = PS::Vertex_base_2<K>;
    using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
    using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
    using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
    using Ct = CGAL::Constrained_triangulation_plus_2<Cdt>;
    Ct ct;
    for (const auto& line : lines) ct.insert_constraint(line.begin(), line.end(), line.front() == line.back());
    PS::simplify(ct, PS::Squared_distance_cost(),
                 PS::Stop_above_cost_threshold(options.simplify_tolerance * options.simplify_tolerance));
    lines.clear();
    for (auto cid = ct.constraints_begin(); cid != ct.constraints_end(); ++cid) {
      std::vector<P> line;
      for (auto v = ct.vertices_in_constraint_begin(*cid); v != ct.vertices_in_constraint_end(*cid); ++v)
        line.push_back((*v)->point());
      lines.push_back(std::move(line));
    }
  }
  using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
  using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
  Cdt cdt;
  for (const auto& line : lines)
    for (std::size_t k = 0; k + 1 < line.size(); ++k)
      if (line[k] != line[k + 1]) cdt.insert_constraint(line[k], line[k + 1]);
  CGAL::refine_Delaunay_mesh_2(cdt, CGAL::Delaunay_mesh_size_criteria_2<Cdt>(options.shape, options.size));
  if (options.lloyd_iterations > 0)
    CGAL::lloyd_optimize_mesh_2(cdt, CGAL::parameters::max_iteration_number = options.lloyd_iterations);
  // To phasemesh's skeleton, in physical units.
  const double sx = image.physical_width() / double(image.width());
  const double sy = image.physical_height() / double(image.height());
  Mesh mesh;
  using Point = typename Mesh::Point;
  std::map<typename Cdt::Vertex_handle, typename Mesh::Vertex_index> vertex;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    vertex[v] = mesh.add_vertex(Point(v->point().x() * sx, v->point().y() * sy));
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    mesh.add_face(vertex[f->vertex(0)], vertex[f->vertex(1)], vertex[f->vertex(2)]);
  phasemesh::assign_boundary_mobility(mesh, phasemesh::domain_of(image));
  return mesh;
}

} // namespace phasemesh_benchmark

#endif // PHASEMESH_BENCHMARK_MESH2_BASELINE_H
