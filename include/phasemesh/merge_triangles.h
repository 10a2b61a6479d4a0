// phasemesh/merge_triangles.h -- Merge Triangles: join pairs of triangles of
// one phase into quadrilaterals (OOF2's MergeTriangles,
// reference/oof2-method.md section 3.10; the paper's Table I).
//
//   merge_triangles(mesh, runs, np) -> Topology_report
//
// The target triangles are visited in shuffled order. Each one's candidates
// are its edge neighbours that are triangles not yet processed and have the
// same dominant category; the merged quad (node0, the sister's opposite node,
// node1, the triangle's own opposite node) must be legal, i.e. strictly
// convex. The acceptance criterion picks one (deltaE = E of the quad - mean E
// of the two triangles) or none. Named parameters: element_targets,
// acceptance_criterion, alpha, random_seed, geom_traits.
#ifndef PHASEMESH_MERGE_TRIANGLES_H
#define PHASEMESH_MERGE_TRIANGLES_H

#include <phasemesh/internal/topology_change.h>
#include <phasemesh/split_quads.h>

#include <set>

namespace phasemesh {

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Topology_report merge_triangles(Mesh& mesh, const Category_runs& runs,
                                const NamedParameters& np = parameters::default_values()) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Face = typename Mesh::Face_index;
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  const Element_targets targets = choose_parameter(get_parameter(np, internal_np::element_targets), Element_targets::all_elements());
  Acceptance_criterion criterion =
      choose_parameter(get_parameter(np, internal_np::acceptance_criterion), Acceptance_criterion::average_energy());
  criterion.alpha = choose_parameter(get_parameter(np, internal_np::alpha), criterion.alpha);
  const auto seed = static_cast<unsigned int>(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u));
  internal::Node_mover<Mesh, Kernel> mover(mesh, runs, gt, criterion);
  internal::Random random(seed);
  Topology_report report;
  report.elements_before = mesh.number_of_faces();
  report.energy_before = mover.total_energy();
  std::vector<Face> order = internal::element_target_list(mover, targets);
  random.shuffle(order);
  std::set<Face> processed, removed;
  for (Face f : order) {
    if (removed.count(f) || mesh.degree(f) != 3) continue;
    processed.insert(f);
    std::vector<internal::Two_element_change<Mesh>> candidates;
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
    if (candidates.empty()) continue;
    ++report.candidates;
    std::vector<Trial_change> changes;
    for (const auto& c : candidates) changes.push_back(internal::evaluate_two_element_change(mover, mesh, c));
    const auto choice = choose_change(criterion, changes);
    if (!choice) continue;
    const Face g = mesh.face(mesh.opposite(candidates[*choice].shared));
    processed.insert(g);
    removed.insert(g);
    removed.insert(f);
    for (Face made : internal::apply_two_element_change(mover, mesh, candidates[*choice])) processed.insert(made);
    ++report.accepted;
  }
  mesh.collect_garbage();
  report.elements_after = mesh.number_of_faces();
  internal::Node_mover<Mesh, Kernel> after(mesh, runs, gt, criterion);
  report.energy_after = after.total_energy();
  after.store_measures();
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_MERGE_TRIANGLES_H
