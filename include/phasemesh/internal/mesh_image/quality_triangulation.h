// phasemesh/internal/mesh_image/quality_triangulation.h -- stage 2
// ("triangulate") of mesh_image (phasemesh/mesh_image.h): a mesh of the
// image's rectangle whose edges include the simplified boundaries, with every
// triangle angle at least the floor and every edge at most the size bound.
//
// 1. The boundary segments are the constraints of a constrained Delaunay
//    triangulation; those longer than `lattice` x max_size (and not on a grid
//    line) are first cut into equal pieces, since refinement would halve
//    them.
// 2. Under a size bound, the inside gets a grid of square quad cells of side
//    at most `cell` x max_size (quad_cells: the grid lines follow the
//    axis-parallel boundary segments at least `feature_length` x max_size
//    long; a cell is dropped near a boundary that is not on its grid lines,
//    and single cells and spurs are dropped), whose sides are constraints and
//    whose insides refinement leaves alone (Mesh_2 seeds); and a triangular
//    lattice of spacing `lattice` x max_size where neither the boundaries nor
//    the cells are within `clearance` x spacing.
// 3. Delaunay refinement (CGAL Mesh_2's refine_Delaunay_mesh_2) with the
//    shape bound sin^2(floor + 0.25 degree) and the size bound: Ruppert's
//    refinement grades the triangles from the smallest boundary features
//    outwards by itself. A cell whose side it splits keeps its triangles if
//    they are within the floor and the bound; otherwise the cell and its
//    neighbours are dropped and the mesh made again (build_working_mesh).
// The result, a Working_mesh, holds each node's kind (what the optimizer may
// do with it) and the constrained edges. Coordinates are those of the frame
// (pixels, scaled by ax and ay).
#ifndef PHASEMESH_INTERNAL_MESH_IMAGE_QUALITY_TRIANGULATION_H
#define PHASEMESH_INTERNAL_MESH_IMAGE_QUALITY_TRIANGULATION_H

#include <phasemesh/internal/mesh_image/boundary_simplification.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {
namespace mesh_image {

using Work_mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_2>;

/// What a node of the working mesh may do.
enum class Node_kind : char {
  free,        ///< an inserted point off the boundaries: moves and goes
  on_boundary, ///< an inserted point on a boundary segment: goes along it
  fixed        ///< a node of the simplified boundaries: stays
};

inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

/// The working mesh of the last stages: triangles (later quads too) in
/// pixel coordinates, each node's kind (by vertex index), and the edges
/// that are boundary segments (by their two vertex indices).
struct Working_mesh {
  Work_mesh mesh;
  std::vector<Node_kind> kind;
  std::unordered_set<std::uint64_t> constrained;
  std::size_t quads_from_cells = 0, attempts = 0;
  bool is_constrained(Work_mesh::Vertex_index a, Work_mesh::Vertex_index b) const {
    return constrained.count(pair_key(std::uint32_t(a), std::uint32_t(b))) != 0;
  }
};

struct Triangulation_options {
  double min_angle_deg = 20;
  double max_size = 0; ///< pixels; 0: none
  double lattice = 0.95;   ///< lattice spacing / max_size
  double clearance = 0.6;  ///< no lattice point nearer the boundaries (x spacing)
  bool quads = true;       ///< fill the inside with a grid of square quads
  double cell = 0.97;      ///< quad cell side / max_size
  double cell_clearance = 0.5; ///< no cell nearer the boundaries (x max_size)
  double feature_length = 0.5; ///< axis-parallel boundaries this long (x max_size) are grid lines
  bool open_blocks = true;      ///< drop single cells and spurs
  bool band_lattice = true;     ///< a triangular lattice between the cells and the boundaries
  double ax = 1, ay = 1;        ///< a pixel's width and height in the mesh's coordinates
  bool periodic_x = false, periodic_y = false; ///< the sides to match (match_periodic_sides)
  std::size_t periodic_rounds = 64; ///< refinements that may be needed until they match
};

namespace detail {

using Tk = CGAL::Exact_predicates_inexact_constructions_kernel;
/// The info of a vertex: whether it is a node of the simplified boundaries
/// (refinement's own points are value-initialised to false).
struct Boundary_node_flag {
  bool value = false;
  std::uint32_t index = 0; ///< the node's index in the working mesh, once made
};
using Tvb0 = CGAL::Triangulation_vertex_base_with_info_2<Boundary_node_flag, Tk>;
using Tvb = CGAL::Delaunay_mesh_vertex_base_2<Tk, Tvb0>;
using Tfb = CGAL::Delaunay_mesh_face_base_2<Tk>;
using Ttds = CGAL::Triangulation_data_structure_2<Tvb, Tfb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Tk, Ttds, CGAL::Exact_predicates_tag>;

/// sin^2 of the smallest angle of the triangle a, b, c (counter-clockwise),
/// or -1 if it is not positively oriented or has an edge longer than
/// sqrt(size2). (The shared measure of the triangulation and the optimizer.)
template <class Point>
double triangle_quality(const Point& a, const Point& b, const Point& c, double size2) {
  const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  if (!(area2 > 0)) return -1;
  const double ab = CGAL::squared_distance(a, b), bc = CGAL::squared_distance(b, c), ca = CGAL::squared_distance(c, a);
  const double l1 = std::max({ab, bc, ca});
  if (l1 > size2) return -1;
  const double l2 = ab + bc + ca - l1 - std::min({ab, bc, ca});
  return area2 * area2 / (l1 * l2);
}

} // namespace detail

/// Grid lines over [0, extent]: the `features` (coordinates of long
/// axis-parallel boundary segments, so that cells can lie along them), and
/// between two neighbouring features equal cells of at most `cell`.
inline std::vector<double> cell_lines(double extent, double cell, std::vector<double> features) {
  features.push_back(0);
  features.push_back(extent);
  std::sort(features.begin(), features.end());
  features.erase(std::unique(features.begin(), features.end()), features.end());
  std::vector<double> lines{0};
  for (std::size_t f = 1; f < features.size(); ++f) {
    const double a = features[f - 1], b = features[f];
    const std::size_t n = std::max<std::size_t>(1, std::size_t(std::ceil((b - a) / cell - 1e-9)));
    for (std::size_t k = 1; k <= n; ++k) lines.push_back(k == n ? b : a + (b - a) * double(k) / double(n));
  }
  return lines;
}

/// Whether the segment from a to b meets the box [x0, x1] x [y0, y1]
/// (Liang-Barsky clipping; a point is a segment too).
template <class Point>
bool segment_meets_box(const Point& a, const Point& b, double x0, double y0, double x1, double y1) {
  double t0 = 0, t1 = 1;
  const double d[2] = {b.x() - a.x(), b.y() - a.y()};
  const double lo[2] = {x0 - a.x(), y0 - a.y()}, hi[2] = {x1 - a.x(), y1 - a.y()};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (lo[k] > 0 || hi[k] < 0) return false;
      continue;
    }
    double ta = lo[k] / d[k], tb = hi[k] / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// The squares of the quad grid that no boundary comes near: cell (i, j) is
/// [xs[i], xs[i+1]] x [ys[j], ys[j+1]]; kept[j * nx + i].
struct Quad_cells {
  std::vector<double> xs, ys;
  std::vector<char> kept;
  std::size_t nx() const { return xs.size() - 1; }
  std::size_t ny() const { return ys.size() - 1; }
};

inline Quad_cells quad_cells(const Boundary_segments& boundary, double width, double height, double cell,
                             double clearance, double feature_length, bool open_blocks, double ax, double ay) {
  using detail::Tk;
  using Point = Tk::Point_2;
  Quad_cells q;
  // Axis-parallel boundary segments at least `feature_length` long become grid lines.
  std::vector<double> fx, fy;
  for (const auto& [a, b] : boundary.segments) {
    const Corner &ca = boundary.nodes[a], &cb = boundary.nodes[b];
    if (ca.x == cb.x && std::abs(double(ca.y - cb.y)) * ay >= feature_length) fx.push_back(double(ca.x) * ax);
    if (ca.y == cb.y && std::abs(double(ca.x - cb.x)) * ax >= feature_length) fy.push_back(double(ca.y) * ay);
  }
  q.xs = cell_lines(width, cell, fx);
  q.ys = cell_lines(height, cell, fy);
  const std::size_t nx = q.nx(), ny = q.ny();
  q.kept.assign(nx * ny, 1);
  auto index = [](const std::vector<double>& lines, double x) {
    const std::size_t k = std::size_t(std::upper_bound(lines.begin(), lines.end(), x) - lines.begin());
    return std::min(lines.size() - 2, k == 0 ? 0 : k - 1);
  };
  auto column = [&](double x) { return index(q.xs, x); };
  auto row = [&](double y) { return index(q.ys, y); };
  // A cell is dropped when a boundary node that is not a grid corner, or a
  // boundary segment that is not on a grid line, comes within `clearance` of it.
  auto drop_near = [&](const Point& a, const Point& b) {
    const std::size_t i0 = column(std::min(a.x(), b.x()) - clearance), i1 = column(std::max(a.x(), b.x()) + clearance);
    const std::size_t j0 = row(std::min(a.y(), b.y()) - clearance), j1 = row(std::max(a.y(), b.y()) + clearance);
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i) {
        char& k = q.kept[j * nx + i];
        if (!k) continue;
        if (segment_meets_box(a, b, q.xs[i] - clearance, q.ys[j] - clearance, q.xs[i + 1] + clearance,
                              q.ys[j + 1] + clearance))
          k = 0;
      }
  };
  // A segment on a grid line (the border's among them) is made of cell sides
  // (a node of it inside a cell side drops the cell).
  auto along_grid = [&](const Corner& a, const Corner& b) {
    return (a.x == b.x && std::binary_search(q.xs.begin(), q.xs.end(), double(a.x) * ax)) ||
           (a.y == b.y && std::binary_search(q.ys.begin(), q.ys.end(), double(a.y) * ay));
  };
  // a node at a corner of the grid is a corner of its cells
  auto is_grid_corner = [&](const Corner& c) {
    return std::binary_search(q.xs.begin(), q.xs.end(), double(c.x) * ax) &&
           std::binary_search(q.ys.begin(), q.ys.end(), double(c.y) * ay);
  };
  for (const Corner& c : boundary.nodes)
    if (!is_grid_corner(c)) drop_near(Point(double(c.x) * ax, double(c.y) * ay), Point(double(c.x) * ax, double(c.y) * ay));
  for (const auto& [a, b] : boundary.segments) {
    const Corner &ca = boundary.nodes[a], &cb = boundary.nodes[b];
    if (!along_grid(ca, cb))
      drop_near(Point(double(ca.x) * ax, double(ca.y) * ay), Point(double(cb.x) * ax, double(cb.y) * ay));
  }
  // An opening of the kept cells (erode, then dilate within what was kept;
  // outside the image counts as kept): single cells and one-cell spurs cost
  // more triangles around them than they save.
  if (open_blocks) {
    auto at = [&](const std::vector<char>& m, long i, long j) {
      return i < 0 || j < 0 || i >= long(nx) || j >= long(ny) || m[std::size_t(j) * nx + std::size_t(i)];
    };
    std::vector<char> eroded(q.kept.size(), 0);
    for (long j = 0; j < long(ny); ++j)
      for (long i = 0; i < long(nx); ++i) {
        bool all = true;
        for (long dj = -1; dj <= 1; ++dj)
          for (long di = -1; di <= 1; ++di) all = all && at(q.kept, i + di, j + dj);
        eroded[std::size_t(j) * nx + std::size_t(i)] = all;
      }
    for (long j = 0; j < long(ny); ++j)
      for (long i = 0; i < long(nx); ++i) {
        char& k = q.kept[std::size_t(j) * nx + std::size_t(i)];
        if (!k) continue;
        bool any = false;
        for (long dj = -1; dj <= 1; ++dj)
          for (long di = -1; di <= 1; ++di) {
            const long a = i + di, b = j + dj;
            any = any || (a >= 0 && b >= 0 && a < long(nx) && b < long(ny) && eroded[std::size_t(b) * nx + std::size_t(a)]);
          }
        k = any;
      }
  }
  return q;
}

/// Periodic sides: refinement splits the segments of a side where it needs
/// to, and not those of the opposite side; each point a side has and its
/// opposite side has not is inserted there (on a constrained segment, which
/// it splits), and refinement runs again, until the two sides of each
/// periodic pair have points at the same coordinates along them. Two points
/// of opposite sides within `tolerance` of each other along them (the same
/// point, reached by two roundings: a cell line and a split point, say) are
/// made equal instead, the one refinement put there moved onto the other,
/// so that no sliver of a segment is made between them. The side points are
/// then fixed (the optimizer neither moves nor removes them).
template <class Cdt, class Refine>
void match_periodic_points(Cdt& cdt, double width, double height, const Triangulation_options& options,
                           Refine refine) {
  using Point = typename Cdt::Point;
  using Vertex_handle = typename Cdt::Vertex_handle;
  const double tolerance = 1e-9 * std::max(width, height);
  auto on_side = [&](const Point& p) {
    return (options.periodic_x && (p.x() == 0 || p.x() == width)) ||
           (options.periodic_y && (p.y() == 0 || p.y() == height));
  };
  for (std::size_t round = 0;; ++round) {
    // each side's points by their coordinate along it: left, right, bottom, top
    std::vector<std::pair<double, Vertex_handle>> sides[4];
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
      const Point& p = v->point();
      if (options.periodic_x && (p.x() == 0 || p.x() == width)) sides[p.x() == 0 ? 0 : 1].emplace_back(p.y(), v);
      if (options.periodic_y && (p.y() == 0 || p.y() == height)) sides[p.y() == 0 ? 2 : 3].emplace_back(p.x(), v);
    }
    std::vector<std::pair<Point, Vertex_handle>> missing; // a point and a vertex of its side to start from
    for (int a = 0; a < 4; a += 2) {
      auto& one = sides[a];
      auto& other = sides[a + 1];
      if (one.empty()) continue;
      std::sort(one.begin(), one.end());
      std::sort(other.begin(), other.end());
      // along: the coordinate along the side; which: the side (a or a + 1)
      auto point_at = [&](double along, int which) {
        const double across = which == 0 ? 0 : which == 1 ? width : which == 2 ? 0 : height;
        return which < 2 ? Point(across, along) : Point(along, across);
      };
      // a point of `from` (side `which`) with nothing at its place on `to`:
      // moved onto a point within the tolerance, or missing there
      auto unmatched = [&](std::vector<std::pair<double, Vertex_handle>>& from, int which,
                           std::vector<std::pair<double, Vertex_handle>>& to) {
        for (auto& [t, v] : from) {
          const auto next = std::lower_bound(to.begin(), to.end(), std::make_pair(t, Vertex_handle()),
                                             [](const auto& x, const auto& y) { return x.first < y.first; });
          if (next != to.end() && next->first == t) continue;
          auto near = to.end();
          if (next != to.end() && next->first - t <= tolerance) near = next;
          if (next != to.begin() && t - std::prev(next)->first <= tolerance &&
              (near == to.end() || t - std::prev(next)->first < near->first - t))
            near = std::prev(next);
          if (near == to.end()) {
            missing.emplace_back(point_at(t, which ^ 1), to.front().second);
          } else if (!v->info().value) { // a point of refinement moves onto the other
            v->set_point(point_at(near->first, which));
            t = near->first;
          } else {
            near->second->set_point(point_at(t, which ^ 1));
            near->first = t;
          }
        }
      };
      unmatched(one, a, other);
      std::sort(other.begin(), other.end());
      unmatched(other, a + 1, one);
    }
    if (missing.empty()) {
      for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
        if (on_side(v->point())) v->info().value = true;
      return;
    }
    if (round == options.periodic_rounds)
      throw std::logic_error("mesh_image: the periodic sides still differ after " + std::to_string(round) +
                             " refinements");
    for (const auto& [p, v] : missing) cdt.insert(p, v->face());
    refine();
  }
}

/// The working mesh of `boundary` on [0, width] x [0, height] (see the file
/// comment).
/// One attempt of build_working_mesh with these cells (none if empty);
/// false, with the cells dropped whose sides refinement split into
/// triangles below the floor (and their neighbours), if any was.
inline bool try_working_mesh(const Boundary_segments& boundary, double width, double height,
                             const Triangulation_options& options, Quad_cells& cells, Working_mesh& w) {
  using namespace detail;
  using Point = Tk::Point_2;
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handle(boundary.nodes.size());
  // Every point is located from a face near it (the last vertex inserted:
  // the nodes come chain by chain, the cell corners row by row); located
  // from nowhere, each insertion walked across the triangulation, and the
  // stage grew as the 1.5th power of the number of nodes.
  Cdt::Face_handle near;
  auto insert = [&](const Point& p) {
    const Cdt::Vertex_handle v = cdt.insert(p, near);
    near = v->face();
    return v;
  };
  for (std::size_t k = 0; k < boundary.nodes.size(); ++k) {
    handle[k] = insert(Point(double(boundary.nodes[k].x) * options.ax, double(boundary.nodes[k].y) * options.ay));
    handle[k]->info().value = true;
  }
  const bool bounded = options.max_size > 0;
  const double spacing = bounded ? options.lattice * options.max_size : 0;
  // Segments inside the image longer than the spacing are cut into equal
  // pieces (refinement would halve them, twice as many as needed).
  std::vector<std::pair<Point, Point>> pieces;
  for (const auto& [a, b] : boundary.segments) {
    const Point pa = handle[a]->point(), pb = handle[b]->point();
    const double length = std::sqrt(CGAL::squared_distance(pa, pb));
    // (not those on a grid line, the border's among them: the cell corners cut them)
    auto on_line = [](const std::vector<double>& lines, double x) {
      return std::binary_search(lines.begin(), lines.end(), x);
    };
    const bool along_grid = (pa.x() == pb.x() && (pa.x() == 0 || pa.x() == width || on_line(cells.xs, pa.x()))) ||
                            (pa.y() == pb.y() && (pa.y() == 0 || pa.y() == height || on_line(cells.ys, pa.y())));
    const std::size_t parts = spacing > 0 && !along_grid ? std::size_t(std::ceil(length / spacing - 1e-9)) : 1;
    Cdt::Vertex_handle previous = handle[a];
    for (std::size_t k = 1; k <= parts; ++k) {
      near = previous->face();
      Cdt::Vertex_handle next = k == parts ? handle[b]
                                           : insert(Point(pa.x() + (pb.x() - pa.x()) * double(k) / double(parts),
                                                          pa.y() + (pb.y() - pa.y()) * double(k) / double(parts)));
      next->info().value = true;
      cdt.insert_constraint(previous, next);
      previous = next;
      // A constraint may delete faces (those it crosses): the next hint is a
      // face of a vertex, which always exists.
      near = next->face();
    }
    pieces.emplace_back(pa, pb);
  }
  // The quad cells, their corners fixed and their sides constrained.
  std::vector<Cdt::Vertex_handle> corner;
  std::vector<Point> seeds;
  std::vector<Cdt::Vertex_handle> seed_corner; // a corner of each seed's cell
  if (!cells.kept.empty()) {
    const std::size_t nx = cells.nx(), ny = cells.ny();
    corner.assign((nx + 1) * (ny + 1), Cdt::Vertex_handle());
    auto node = [&](std::size_t i, std::size_t j) {
      Cdt::Vertex_handle& v = corner[j * (nx + 1) + i];
      if (v == Cdt::Vertex_handle()) {
        v = insert(Point(cells.xs[i], cells.ys[j]));
        v->info().value = true;
      }
      return v;
    };
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        if (cells.kept[j * nx + i]) {
          node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1);
          seeds.emplace_back((cells.xs[i] + cells.xs[i + 1]) / 2, (cells.ys[j] + cells.ys[j + 1]) / 2);
          seed_corner.push_back(node(i, j));
        }
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        if (cells.kept[j * nx + i]) {
          const Cdt::Vertex_handle c[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
          for (int k = 0; k < 4; ++k) cdt.insert_constraint(c[k], c[(k + 1) % 4]);
        }
  }
  if (bounded && options.band_lattice) {
    // A triangular lattice fills what is farther than `clearance` from the
    // boundaries and from the kept cells.
    const double clearance = options.clearance * spacing;
    const double cell = std::max(clearance, 1.0);
    const std::size_t nx = std::size_t(width / cell) + 1, ny = std::size_t(height / cell) + 1;
    std::vector<std::vector<std::uint32_t>> near(nx * ny);
    for (std::uint32_t k = 0; k < pieces.size(); ++k) {
      const auto& [pa, pb] = pieces[k];
      const std::size_t i0 = std::size_t(std::max(0.0, std::min(pa.x(), pb.x()) - clearance) / cell);
      const std::size_t i1 = std::min(nx - 1, std::size_t((std::max(pa.x(), pb.x()) + clearance) / cell));
      const std::size_t j0 = std::size_t(std::max(0.0, std::min(pa.y(), pb.y()) - clearance) / cell);
      const std::size_t j1 = std::min(ny - 1, std::size_t((std::max(pa.y(), pb.y()) + clearance) / cell));
      for (std::size_t j = j0; j <= j1; ++j)
        for (std::size_t i = i0; i <= i1; ++i) near[j * nx + i].push_back(k);
    }
    const double row = spacing * std::sqrt(3.0) / 2;
    std::vector<Point> lattice;
    for (std::size_t r = 0; double(r) * row <= height; ++r)
      for (double x = (r % 2 ? spacing / 2 : 0); x <= width; x += spacing) {
        const Point p(x, double(r) * row);
        const std::size_t i = std::min(nx - 1, std::size_t(x / cell)), j = std::min(ny - 1, std::size_t(p.y() / cell));
        bool clear = true;
        for (std::uint32_t k : near[j * nx + i])
          if (CGAL::squared_distance(p, Tk::Segment_2(pieces[k].first, pieces[k].second)) < clearance * clearance) {
            clear = false;
            break;
          }
        if (clear && !cells.kept.empty()) {
          const std::size_t ci = std::size_t(std::upper_bound(cells.xs.begin(), cells.xs.end(), x) - cells.xs.begin());
          const std::size_t cj = std::size_t(std::upper_bound(cells.ys.begin(), cells.ys.end(), p.y()) - cells.ys.begin());
          // the cells around the cell of p
          for (std::size_t j = cj >= 2 ? cj - 2 : 0; clear && j <= std::min(cells.ny() - 1, cj); ++j)
            for (std::size_t i = ci >= 2 ? ci - 2 : 0; clear && i <= std::min(cells.nx() - 1, ci); ++i)
              if (cells.kept[j * cells.nx() + i] &&
                  segment_meets_box(p, p, cells.xs[i] - clearance, cells.ys[j] - clearance, cells.xs[i + 1] + clearance,
                                    cells.ys[j + 1] + clearance))
                clear = false;
        }
        if (clear) lattice.push_back(p);
      }
    cdt.insert(lattice.begin(), lattice.end());
  }
  const double margin = 0.25;
  const double s = std::sin((options.min_angle_deg + margin) * 3.14159265358979323846 / 180);
  // CGAL::refine_Delaunay_mesh_2 with the cells as seeds, but each seed
  // located from its cell's corner: CGAL locates seeds from nowhere, and
  // with thousands of cells that walk was a fifth of the whole run.
  using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
  using Mesher = CGAL::Delaunay_mesher_2<Cdt, Criteria>;
  auto refine = [&] {
    Mesher mesher(cdt, Criteria(s * s, options.max_size));
    if (!seeds.empty()) {
      for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(true);
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        const Cdt::Face_handle f = cdt.locate(seeds[k], seed_corner[k]->face());
        if (f != Cdt::Face_handle()) Mesher::propagate_marks(f, false);
      }
    }
    mesher.init(!seeds.empty()); // (no seed: the convex hull, as refine_Delaunay_mesh_2 marks it)
    mesher.refine_mesh();
  };
  refine();
  if (options.periodic_x || options.periodic_y) match_periodic_points(cdt, width, height, options, refine);

  // To a Surface_mesh with the boundary nodes and cell corners fixed, the
  // points refinement put on a constrained segment sliding along it, and the
  // constrained edges noted.
  // A cell whose side refinement split is dropped, and the mesh made again.
  const std::size_t nx = cells.xs.empty() ? 0 : cells.nx(), ny = cells.ys.empty() ? 0 : cells.ny();
  auto cell_corners = [&](std::size_t i, std::size_t j) {
    return std::array<Cdt::Vertex_handle, 4>{corner[j * (nx + 1) + i], corner[j * (nx + 1) + i + 1],
                                             corner[(j + 1) * (nx + 1) + i + 1], corner[(j + 1) * (nx + 1) + i]};
  };
  // A cell whose side refinement split keeps the triangles inside it when
  // they are within the floor and the bound; otherwise it is dropped, with
  // its neighbours (so that the attempts converge), and the mesh made again.
  const double min_sine2 = std::pow(std::sin(options.min_angle_deg * 3.14159265358979323846 / 180), 2);
  const double size2 = bounded ? options.max_size * options.max_size : std::numeric_limits<double>::infinity();
  std::vector<std::vector<Cdt::Face_handle>> inside(nx * ny);
  std::vector<char> drop(nx * ny, 0);
  bool again = false;
  std::size_t kept = 0, bad = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      if (!cells.kept[j * nx + i]) continue;
      ++kept;
      const auto c = cell_corners(i, j);
      bool whole = true;
      for (int k = 0; k < 4; ++k) whole = whole && cdt.is_edge(c[k], c[(k + 1) % 4]);
      if (whole) continue;
      // the triangles inside the cell: from its centre, within its sides
      std::vector<Cdt::Face_handle> stack{
          cdt.locate(Point((cells.xs[i] + cells.xs[i + 1]) / 2, (cells.ys[j] + cells.ys[j + 1]) / 2), c[0]->face())};
      std::vector<Cdt::Face_handle>& faces = inside[j * nx + i];
      bool good = true;
      while (!stack.empty() && good) {
        const Cdt::Face_handle f = stack.back();
        stack.pop_back();
        if (std::find(faces.begin(), faces.end(), f) != faces.end()) continue;
        faces.push_back(f);
        good = triangle_quality(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point(), size2) >= min_sine2 &&
               faces.size() <= 16;
        for (int k = 0; k < 3; ++k)
          if (!f->is_constrained(k) && !cdt.is_infinite(f->neighbor(k))) stack.push_back(f->neighbor(k));
      }
      if (!good) {
        ++bad;
        for (std::size_t b = j > 0 ? j - 1 : 0; b <= std::min(ny - 1, j + 1); ++b)
          for (std::size_t a = i > 0 ? i - 1 : 0; a <= std::min(nx - 1, i + 1); ++a) drop[b * nx + a] = 1;
        again = true;
      }
    }
  if (again) {
    // When many cells fail, more attempts would mostly fail again: none.
    if (10 * bad > kept) std::fill(cells.kept.begin(), cells.kept.end(), 0);
    for (std::size_t k = 0; k < nx * ny; ++k)
      if (drop[k]) cells.kept[k] = 0;
    return false;
  }

  // The working mesh's nodes in the order of a Hilbert curve, and its
  // faces by their first node, so that the optimizer's passes over nodes and
  // edges walk through memory as they walk across the mesh.
  w = Working_mesh();
  std::vector<Cdt::Vertex_handle> handles;
  std::vector<Tk::Point_2> points;
  handles.reserve(cdt.number_of_vertices());
  points.reserve(cdt.number_of_vertices());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    handles.push_back(v);
    points.push_back(v->point());
  }
  std::vector<std::size_t> order(handles.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  CGAL::hilbert_sort(order.begin(), order.end(),
                     CGAL::Spatial_sort_traits_adapter_2<Tk, CGAL::Pointer_property_map<Tk::Point_2>::const_type>(
                         CGAL::make_property_map(std::as_const(points))));
  w.mesh.reserve(handles.size(), 3 * handles.size(), 2 * handles.size());
  w.kind.reserve(handles.size());
  for (const std::size_t k : order) {
    const Cdt::Vertex_handle v = handles[k];
    v->info().index = std::uint32_t(w.mesh.add_vertex(v->point()));
    w.kind.push_back(v->info().value ? Node_kind::fixed
                                     : cdt.are_there_incident_constraints(v) ? Node_kind::on_boundary : Node_kind::free);
  }
  auto id = [](Cdt::Vertex_handle v) { return Work_mesh::Vertex_index(v->info().index); };
  std::vector<std::pair<std::uint32_t, Cdt::Face_handle>> triangles;
  auto add_triangle = [&](Cdt::Face_handle f) {
    triangles.emplace_back(std::min({f->vertex(0)->info().index, f->vertex(1)->info().index, f->vertex(2)->info().index}), f);
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain()) add_triangle(f);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      if (cells.kept[j * nx + i] && !inside[j * nx + i].empty())
        for (const Cdt::Face_handle f : inside[j * nx + i]) add_triangle(f);
  std::sort(triangles.begin(), triangles.end(), [](const auto& a, const auto& b) {
    return a.first < b.first ||
           (a.first == b.first && std::max({a.second->vertex(0)->info().index, a.second->vertex(1)->info().index,
                                             a.second->vertex(2)->info().index}) <
                                      std::max({b.second->vertex(0)->info().index, b.second->vertex(1)->info().index,
                                                b.second->vertex(2)->info().index}));
  });
  for (const auto& t : triangles) {
    const Cdt::Face_handle f = t.second;
    w.mesh.add_face(id(f->vertex(0)), id(f->vertex(1)), id(f->vertex(2)));
    for (int k = 0; k < 3; ++k)
      if (f->is_constrained(k))
        w.constrained.insert(pair_key(std::uint32_t(id(f->vertex(cdt.ccw(k)))), std::uint32_t(id(f->vertex(cdt.cw(k))))));
  }
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      if (!cells.kept[j * nx + i] || !inside[j * nx + i].empty()) continue;
      const auto c = cell_corners(i, j);
      w.mesh.add_face(id(c[0]), id(c[1]), id(c[2]), id(c[3]));
      ++w.quads_from_cells;
    }
  return true;
}

/// The working mesh of `boundary` on [0, width] x [0, height] (see the file
/// comment): the quad cells that refinement leaves whole (or splits into
/// triangles within the floor and the bound), after up to four attempts
/// that drop the others with their neighbours, or none when more than a
/// tenth of the cells fail.
inline Working_mesh build_working_mesh(const Boundary_segments& boundary, double width, double height,
                                       const Triangulation_options& options) {
  Quad_cells cells;
  if (options.max_size > 0 && options.quads)
    cells = quad_cells(boundary, width, height, options.cell * options.max_size, options.cell_clearance * options.max_size,
                       options.feature_length * options.max_size, options.open_blocks, options.ax, options.ay);
  Working_mesh w;
  for (std::size_t attempt = 0; attempt < 4; ++attempt) {
    if (try_working_mesh(boundary, width, height, options, cells, w)) {
      w.attempts = attempt + 1;
      return w;
    }
    if (std::find(cells.kept.begin(), cells.kept.end(), 1) == cells.kept.end()) break;
  }
  cells = Quad_cells();
  try_working_mesh(boundary, width, height, options, cells, w);
  w.attempts = 5;
  return w;
}

} // namespace mesh_image
} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_MESH_IMAGE_QUALITY_TRIANGULATION_H
