// phasemesh/swap_edges.h -- Swap Edges: re-cut pairs of adjacent elements
// (OOF2's SwapEdges in edgeswap.py, doc/method.md section 3.11;
// the paper's Table I).
//
//   swap_edges(mesh, runs, np) -> Topology_report
//
// The target elements are visited in shuffled order. For each edge shared
// with an element not yet processed, the union U of the two is cut anew:
// - triangle-triangle (U a quad): the other diagonal; not if both nodes of
//   the shared edge are pinned;
// - triangle-quad (U a pentagon): the four other cuts into a quad and a
//   triangle along a diagonal;
// - quad-quad (U a hexagon): the two other cuts into two quads along a long
//   diagonal, and the two cuts into three quads around a new node at the
//   centroid of three alternate corners;
//   in both cases not if both shared nodes are pinned and the two elements'
//   dominant categories differ.
// The acceptance criterion picks one change among all of the element's
// candidates (deltaE = mean E after - mean E of the two before), or none.
// Named parameters: element_targets, acceptance_criterion, alpha,
// random_seed, visitor, geom_traits.
#ifndef PHASEMESH_SWAP_EDGES_H
#define PHASEMESH_SWAP_EDGES_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/internal/topology_change.h>

#include <set>

namespace phasemesh {

namespace internal {
/// The named parameters swap_edges reads (doc/named_parameters.md).
struct Swap_edges_reads : Reads<internal_np::element_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Topology_report swap_edges(Mesh& mesh, const Category_runs& runs,
                           const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Swap_edges_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using FT = typename Kernel::FT;
  using Face = typename Mesh::Face_index;
  using Vertex = typename Mesh::Vertex_index;
  const Kernel gt = parameters::choose_parameter<Kernel>(parameters::get_parameter(np, CGAL::internal_np::geom_traits));
  const auto pinned = pinned_map(mesh);
  return internal::two_element_pass("swap_edges", mesh, runs, np, [&](auto& mover, Face f, const std::set<Face>& processed) {
    std::vector<internal::Two_element_change<Mesh>> candidates;
    for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const auto across = mesh.opposite(h);
      if (mesh.is_border(across)) continue;
      const Face g = mesh.face(across);
      if (processed.count(g)) continue;
      const bool both_pinned = get(pinned, mesh.source(h)) && get(pinned, mesh.target(h));
      const std::vector<Vertex> p = internal::union_corners(mesh, h);
      const std::size_t n = p.size();
      auto cut = [&](std::size_t i, std::size_t j) { // along the diagonal p_i - p_j, i < j
        internal::Two_element_change<Mesh> c;
        c.shared = h;
        std::vector<Vertex> first(p.begin() + long(i), p.begin() + long(j) + 1), second;
        for (std::size_t k = j; k != i; k = (k + 1) % n) second.push_back(p[k]);
        second.push_back(p[i]);
        c.pieces = {first, second};
        c.diagonal = std::make_pair(p[i], p[j]);
        candidates.push_back(c);
      };
      // The current cut is the shared edge, p_0 - p_(degree of g - 1).
      const std::size_t current = mesh.degree(g) - 1;
      if (n == 4) {
        if (both_pinned) continue;
        cut(1, 3);
      } else if (n == 5 || n == 6) {
        if (both_pinned && mover.category_of(f) != mover.category_of(g)) continue;
        if (n == 5) {
          for (std::size_t i = 0; i < 5; ++i) {
            const std::size_t a = i, b = (i + 2) % 5;
            if ((a == 0 && b == current) || (b == 0 && a == current)) continue;
            cut((std::min)(a, b), (std::max)(a, b));
          }
        } else {
          for (std::size_t i = 0; i < 3; ++i)
            if (!(i == 0 && current == 3)) cut(i, i + 3);
          for (std::size_t start = 0; start < 2; ++start) {
            internal::Two_element_change<Mesh> c;
            c.shared = h;
            const Vertex a = p[start], b = p[start + 2], d = p[(start + 4) % 6];
            FT x = (mesh.point(a).x() + mesh.point(b).x() + mesh.point(d).x()) / FT(3);
            FT y = (mesh.point(a).y() + mesh.point(b).y() + mesh.point(d).y()) / FT(3);
            c.centre = gt.construct_point_2_object()(internal::flattened(x), internal::flattened(y));
            c.spokes = {a, b, d};
            const Vertex none = Mesh::null_vertex();
            c.pieces = {{a, p[start + 1], b, none}, {b, p[start + 3], d, none}, {d, p[(start + 5) % 6], a, none}};
            candidates.push_back(c);
          }
        }
      }
    }
    return candidates;
  });
}

} // namespace phasemesh

#endif // PHASEMESH_SWAP_EDGES_H
