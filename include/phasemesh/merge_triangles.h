// phasemesh/merge_triangles.h -- Merge Triangles: join pairs of triangles of
// one phase into quadrilaterals (OOF2's MergeTriangles,
// doc/method.md section 3.10; the paper's Table I).
//
//   merge_triangles(mesh, runs, np) -> Topology_report
//
// The target triangles are visited in shuffled order. Each one's candidates
// are its edge neighbours that are triangles not yet processed and have the
// same dominant category; the merged quad (node0, the sister's opposite node,
// node1, the triangle's own opposite node) must be legal, i.e. strictly
// convex. The acceptance criterion picks one (deltaE = E of the quad - mean E
// of the two triangles) or none. Named parameters: element_targets,
// acceptance_criterion, alpha, random_seed, visitor, geom_traits.
#ifndef PHASEMESH_MERGE_TRIANGLES_H
#define PHASEMESH_MERGE_TRIANGLES_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/internal/topology_change.h>

#include <set>

namespace phasemesh {

namespace internal {
/// The named parameters merge_triangles reads (doc/named_parameters.md).
struct Merge_triangles_reads : Reads<internal_np::element_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Topology_report merge_triangles(Mesh& mesh, const Category_runs& runs,
                                const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Merge_triangles_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  using Face = typename Mesh::Face_index;
  return internal::two_element_pass("merge_triangles", mesh, runs, np, [&](auto& mover, Face f, const std::set<Face>& processed) {
    std::vector<internal::Two_element_change<Mesh>> candidates;
    if (mesh.degree(f) != 3) return candidates;
    for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const auto across = mesh.opposite(h);
      if (mesh.is_border(across)) continue;
      const Face g = mesh.face(across);
      if (mesh.degree(g) != 3 || processed.count(g) || mover.category_of(g) != mover.category_of(f)) continue;
      internal::Two_element_change<Mesh> c;
      c.shared = h;
      c.pieces = {internal::union_corners(mesh, h)};
      candidates.push_back(c);
    }
    return candidates;
  });
}

} // namespace phasemesh

#endif // PHASEMESH_MERGE_TRIANGLES_H
