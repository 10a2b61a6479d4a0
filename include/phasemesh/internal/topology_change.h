// phasemesh/internal/topology_change.h -- trial changes that replace two
// adjacent elements by others (Merge Triangles, Swap Edges), measured against
// the element cache of Node_mover and applied with CGAL's Euler operations.
// Not documented API.
//
// A change is the polygon U made of two elements f and g that share the edge
// h, cut into pieces: one piece (U itself: a merge), two pieces along a
// diagonal (u, w) of U, or three quads around a new centre node joined to
// three alternate corners of a hexagon U. Applying it joins f and g
// (Euler::join_face) and cuts U again (Euler::split_face, or
// Euler::add_center_vertex followed by join_face of the other spokes).
#ifndef PHASEMESH_INTERNAL_TOPOLOGY_CHANGE_H
#define PHASEMESH_INTERNAL_TOPOLOGY_CHANGE_H

#include <phasemesh/acceptance_criteria.h>
#include <phasemesh/element_targets.h>
#include <phasemesh/groups.h>
#include <phasemesh/internal/node_mover.h>
#include <phasemesh/split_quads.h>

#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <optional>
#include <set>
#include <vector>

namespace phasemesh {
namespace internal {

template <class Mesh>
struct Two_element_change {
  using Vertex = typename Mesh::Vertex_index;
  using Halfedge = typename Mesh::Halfedge_index;
  Halfedge shared;                          ///< the edge between the two elements
  std::vector<std::vector<Vertex>> pieces;  ///< the new elements (centre: null vertex)
  std::optional<std::pair<Vertex, Vertex>> diagonal;
  std::vector<Vertex> spokes;               ///< three-quad split: corners joined to the centre
  std::optional<typename Mesh::Point> centre;
};

/// The corners of the union of the two faces of `shared` (f its face, g the
/// other), counter-clockwise, starting at source(shared): [node0, the corners
/// of g after node0, node1, the corners of f after node1].
template <class Mesh>
std::vector<typename Mesh::Vertex_index> union_corners(const Mesh& mesh, typename Mesh::Halfedge_index shared) {
  std::vector<typename Mesh::Vertex_index> corners;
  // Around g (the face of opposite(shared)) from target(shared) = source of opposite,
  // then around f from source(shared).
  for (auto h = mesh.next(mesh.opposite(shared)); h != mesh.opposite(shared); h = mesh.next(h))
    corners.push_back(mesh.source(h));
  for (auto h = mesh.next(shared); h != shared; h = mesh.next(h)) corners.push_back(mesh.source(h));
  return corners;
}

template <class Mover, class Mesh>
Trial_change evaluate_two_element_change(Mover& mover, const Mesh& mesh, const Two_element_change<Mesh>& c) {
  const auto f = mesh.face(c.shared), g = mesh.face(mesh.opposite(c.shared));
  const double before = (mover.energy(mover.measure(f)) + mover.energy(mover.measure(g))) / 2;
  Trial_change change;
  double after = 0;
  for (const auto& piece : c.pieces) {
    std::vector<typename Mesh::Point> p;
    for (auto v : piece) p.push_back(v == Mesh::null_vertex() ? *c.centre : mesh.point(v));
    const auto m = mover.measure_polygon(p);
    if (m.illegal) change.legal = false;
    after += mover.energy(m);
    if (mover.criterion().limited()) change.after.push_back({m.homogeneity, m.shape, std::nullopt, std::nullopt});
  }
  change.delta_energy = after / double(c.pieces.size()) - before;
  return change;
}

/// The halfedge of face `f` whose target is `v`.
template <class Mesh>
typename Mesh::Halfedge_index halfedge_to(const Mesh& mesh, typename Mesh::Face_index f, typename Mesh::Vertex_index v) {
  for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
    if (mesh.target(h) == v) return h;
  return Mesh::null_halfedge();
}

/// Applies `c`; returns the faces it made, in the groups of both elements it
/// replaced (`groups`: the mesh's, phasemesh/groups.h).
template <class Mover, class Mesh>
std::vector<typename Mesh::Face_index> apply_two_element_change(Mover& mover, Mesh& mesh, const Two_element_change<Mesh>& c,
                                                                const Group_membership<Mesh>& groups) {
  using Face = typename Mesh::Face_index;
  const Face f = mesh.face(c.shared), g = mesh.face(mesh.opposite(c.shared));
  mover.forget(f);
  mover.forget(g);
  const auto common = groups.common(std::vector<Face>{f, g});
  const auto joined = CGAL::Euler::join_face(c.shared, mesh);
  const Face u = mesh.face(joined);
  std::vector<Face> made{u};
  if (c.diagonal) {
    const auto h = CGAL::Euler::split_face(halfedge_to(mesh, u, c.diagonal->first),
                                           halfedge_to(mesh, u, c.diagonal->second), mesh);
    made = {mesh.face(h), mesh.face(mesh.opposite(h))};
  } else if (c.centre) {
    const auto spoke = CGAL::Euler::add_center_vertex(mesh.halfedge(u), mesh);
    const auto centre = mesh.target(spoke);
    mesh.point(centre) = *c.centre;
    put(pinned_map(mesh), centre, false);
    put(mobility_map(mesh), centre, Mobility::free);
    std::vector<typename Mesh::Halfedge_index> remove;
    for (auto h : CGAL::halfedges_around_target(spoke, mesh))
      if (std::find(c.spokes.begin(), c.spokes.end(), mesh.source(h)) == c.spokes.end()) remove.push_back(h);
    for (auto h : remove) CGAL::Euler::join_face(h, mesh);
    made.clear();
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(centre), mesh)) made.push_back(mesh.face(h));
  }
  for (Face m : made) mover.forget(m);
  groups.give(made, common);
  return made;
}

/// The pass that Merge Triangles and Swap Edges share: resolve the named
/// parameters, visit the target elements in shuffled order, and for each one
/// not yet processed let the criterion choose among the changes
/// `candidates(mover, f, processed)` proposes, then apply it. Elements made
/// or replaced by a change are not visited again.
template <class Mesh, class NamedParameters, class Candidates>
Topology_report two_element_pass(const char* name, Mesh& mesh, const Category_runs& runs, const NamedParameters& np,
                                 Candidates&& candidates) {
  auto visitor = visitor_of(np);
  unwrap_visitor(visitor).started(name);
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Face = typename Mesh::Face_index;
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  const Topology_parameters p = topology_parameters(np);
  const Element_targets& targets = p.targets;
  const Acceptance_criterion& criterion = p.criterion;
  const unsigned int seed = p.seed;
  // Removed elements keep their indices (not reused) until the garbage is
  // collected at the end, so the sets of indices below stay true.
  const No_recycling<Mesh> no_recycling(mesh);
  Node_mover<Mesh, Kernel> mover(mesh, runs, gt, criterion);
  const Group_membership<Mesh> groups(mesh);
  Random random(seed);
  Topology_report report;
  report.elements_before = mesh.number_of_faces();
  report.energy_before = mover.total_energy();
  std::vector<Face> order = element_target_list(mover, targets);
  random.shuffle(order);
  std::set<Face> processed, removed;
  for (Face f : order) {
    if (removed.count(f)) continue;
    processed.insert(f);
    const std::vector<Two_element_change<Mesh>> changes_of_f = candidates(mover, f, processed);
    if (changes_of_f.empty()) continue;
    ++report.candidates;
    std::vector<Trial_change> changes;
    for (const auto& c : changes_of_f) changes.push_back(evaluate_two_element_change(mover, mesh, c));
    const auto choice = choose_change(criterion, changes);
    if (!choice) continue;
    const Face g = mesh.face(mesh.opposite(changes_of_f[*choice].shared));
    processed.insert(g);
    removed.insert(g);
    removed.insert(f);
    for (Face made : apply_two_element_change(mover, mesh, changes_of_f[*choice], groups)) processed.insert(made);
    ++report.accepted;
  }
  // The cache is true for every element left (each change measured its
  // new elements); the face maps move with the elements when the garbage
  // is collected.
  report.energy_after = mover.total_energy();
  mover.store_measures();
  mesh.collect_garbage();
  report.elements_after = mesh.number_of_faces();
  unwrap_visitor(visitor).progress(name, 1, 1);
  unwrap_visitor(visitor).finished(name);
  return report;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_TOPOLOGY_CHANGE_H
