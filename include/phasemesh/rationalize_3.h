// phasemesh/rationalize_3.h -- Rationalize on a 3D skeleton: remove badly
// shaped tetrahedra by changing the topology around them (OOF3D's
// Rationalize with its one 3D rationalizer, RemoveBadTetrahedra;
// doc/method_3.md section 11).
//
//   rationalize_3(skeleton, runs, np) -> Rationalize_3_report
//
// The target elements (in index order) are shuffled once with OOF3D's
// generator. Each one still in the mesh when its turn comes is looked at:
// its twelve face corner angles, four solid angles and six dihedral angles
// against `acute_angle_deg` (default 15) and `obtuse_angle_deg` (150), the
// solid angles against the cones of those opening angles. If any is bad,
// the fixes are proposed, in OOF3D's order:
// - for each face corner at most acute, merge either end of the opposite side
//   into the other (each pair of nodes once);
// - for each corner with a large solid angle or an obtuse face corner: if an
//   element lies across the opposite face, the 2-3 flip of the pair, moving
//   the corner to each midpoint of that face's sides (the elements around
//   the side split in two), and moving it to the face's centroid with the
//   flip; if the face is on the box, moving the corner to the centroid
//   (the element goes) or to each side's midpoint (splitting around it);
// - if two opposite edges have obtuse dihedral angles (a flat element), a new
//   node at one edge's midpoint, the other's, or between them, where both
//   edges are split (on the box: the box edge's midpoint only);
// - if any dihedral angle is obtuse and a face is on the box, moving the
//   opposite corner onto that face, when it falls inside it.
// The criterion keeps the change with the lowest deltaE (mean effective
// energy after less before, every element weighing one) among the legal
// ones (no element after illegal or suspect, no more suspect elements than
// before): for average_energy only if deltaE <= 0, the last one on ties
// (OOF3D's `<=`). Elements made by a change are not looked at in the same
// pass. With `Rationalizers_3::automatic` every fix of every target is
// proposed whatever its angles (OOF3D's Automatic method). Nodes merge or
// move only where not pinned and their fixed coordinates stay as they are;
// a node moved onto a box face or edge takes its fixed coordinates from its
// new position. Beyond OOF3D, a change that does not conserve the volume of
// the elements it replaces or would leave a face in more than two elements
// (or in one away from the box) is refused, as is one that would leave a
// pinned node in no element (internal/rationalize_3_changes.h).
//
// Groups and selections follow the elements: an element made by a change is
// in the element groups of the elements it comes from; nodes keep theirs
// unless merged away; segment and face groups keep the members still in
// the mesh; the box's named boundaries are named again. Homogeneity,
// category and shape energy of every element are written.
//
// Named parameters:
// - element_targets: Element_targets (phasemesh/element_targets.h), default
//   all elements; selected_elements(list), heterogeneous_elements(t) (H <
//   t), badly_shaped_elements(t) (shape energy > t) also work;
// - acceptance_criterion: average_energy (default, alpha 0.3) or
//   unconditional; alpha overrides the criterion's alpha;
// - rationalizers: Rationalizers_3 (acute 15, obtuse 150, automatic false);
// - random_seed: default 17 (OOF3D's);
// - float_positions: round every new position to float, as OOF3D keeps
//   node positions (default false);
// - visitor: started, progress (every 64 targets and at the end), finished.
// Throws Invalid_parameter for a parameter out of range, a Limited criterion
// or a volume that is not the skeleton's; the skeleton is changed only at the
// end (the strong guarantee).
#ifndef PHASEMESH_RATIONALIZE_3_H
#define PHASEMESH_RATIONALIZE_3_H

#include <phasemesh/acceptance_criteria.h>
#include <phasemesh/element_targets.h>
#include <phasemesh/grid_skeleton_3.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/node_mover_3.h>
#include <phasemesh/internal/rationalize_3_changes.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton_3.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

namespace phasemesh {

/// RemoveBadTetrahedra's parameters (OOF3D's names and ranges).
struct Rationalizers_3 {
  double acute_angle_deg = 15.0;   ///< OOF3D: 15, range [0, 45]
  double obtuse_angle_deg = 150.0; ///< OOF3D: 150, range [90, 180]
  bool automatic = false;          ///< OOF3D's Automatic method: every fix, whatever the angles

  void check() const {
    if (!(acute_angle_deg >= 0 && acute_angle_deg <= 45) || !(obtuse_angle_deg >= 90 && obtuse_angle_deg <= 180))
      throw Invalid_parameter("rationalize_3: the acute angle must be in [0, 45] degrees and the obtuse angle in "
                              "[90, 180]");
  }
};

/// What rationalize_3 did.
struct Rationalize_3_report {
  std::size_t targets = 0;    ///< target elements looked at (still in the mesh at their turn)
  std::size_t candidates = 0; ///< of those, elements with at least one proposed change
  std::size_t accepted = 0;   ///< changes made
  std::size_t removed = 0;    ///< elements removed by them (OOF3D's count)
  std::size_t nodes_before = 0, nodes_after = 0;
  std::size_t elements_before = 0, elements_after = 0;
  double energy_before = 0, energy_after = 0; ///< sums of the elements' effective energies
};

namespace internal {
struct Rationalize_3_reads
    : Reads<internal_np::element_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            internal_np::rationalizers_t, internal_np::float_positions_t, CGAL::internal_np::random_seed_t,
            CGAL::internal_np::visitor_t> {};

/// Element groups, selections and segment and face groups carried from
/// `old` to `result` (see rationalize_3.h's comment).
template <class K>
void carry_rationalized_groups(const Skeleton_3<K>& old, Skeleton_3<K>& result, const Tet_workspace_3<K>& w,
                               const std::vector<std::uint32_t>& old_of_node,
                               const std::vector<std::uint32_t>& old_of_tet) {
  const Skeleton_3_groups& g = old.groups();
  Skeleton_3_groups& out = result.groups();
  out = Skeleton_3_groups();
  // Elements: each new element is in the groups of the elements it came from.
  std::vector<std::vector<std::uint32_t>> descendants(old.number_of_elements());
  for (std::uint32_t e = 0; e < old_of_tet.size(); ++e)
    for (std::uint32_t p : w.parents(old_of_tet[e])) descendants[p].push_back(e);
  auto elements = [&](const std::vector<std::uint32_t>& members) {
    std::vector<std::uint32_t> now;
    for (std::uint32_t e : members)
      if (e < descendants.size()) now.insert(now.end(), descendants[e].begin(), descendants[e].end());
    std::sort(now.begin(), now.end());
    now.erase(std::unique(now.begin(), now.end()), now.end());
    return now;
  };
  out.selected_elements = elements(g.selected_elements);
  for (const auto& [name, members] : g.element_groups) out.element_groups[name] = elements(members);
  // Nodes: the ones left, renumbered (none: merged away or out of range).
  constexpr std::uint32_t none = Tet_workspace_3<K>::none;
  std::vector<std::uint32_t> renumber(old.number_of_nodes(), none);
  for (std::uint32_t n = 0; n < old_of_node.size(); ++n)
    if (old_of_node[n] < renumber.size()) renumber[old_of_node[n]] = n;
  auto node = [&](std::uint32_t n) { return n < renumber.size() ? renumber[n] : none; };
  auto nodes = [&](const std::vector<std::uint32_t>& members) {
    std::vector<std::uint32_t> now;
    for (std::uint32_t n : members)
      if (node(n) != none) now.push_back(node(n));
    return now;
  };
  out.selected_nodes = nodes(g.selected_nodes);
  for (const auto& [name, members] : g.node_groups) out.node_groups[name] = nodes(members);
  // Segments and faces: those still in the mesh.
  std::vector<std::vector<std::uint32_t>> around(result.number_of_nodes());
  for (std::uint32_t e = 0; e < result.number_of_elements(); ++e)
    for (std::uint32_t n : result.element(e)) around[n].push_back(e);
  auto segments = [&](const std::vector<Skeleton_3_groups::Segment>& members) {
    std::vector<Skeleton_3_groups::Segment> now;
    for (const auto& s : members) {
      const std::uint32_t a = node(s[0]), b = node(s[1]);
      if (a == none || b == none || sorted_intersection(around[a], around[b]).empty()) continue;
      now.push_back({a, b});
    }
    return now;
  };
  out.selected_segments = segments(g.selected_segments);
  for (const auto& [name, members] : g.segment_groups) out.segment_groups[name] = segments(members);
  auto faces = [&](const std::vector<Skeleton_3_groups::Face>& members) {
    std::vector<Skeleton_3_groups::Face> now;
    for (const auto& f : members) {
      const std::uint32_t a = node(f[0]), b = node(f[1]), c = node(f[2]);
      if (a == none || b == none || c == none ||
          sorted_intersection(sorted_intersection(around[a], around[b]), around[c]).empty())
        continue;
      now.push_back({a, b, c});
    }
    return now;
  };
  out.selected_faces = faces(g.selected_faces);
  for (const auto& [name, members] : g.face_groups) out.face_groups[name] = faces(members);
}
} // namespace internal

/// Removes badly shaped tetrahedra of `skeleton` (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Rationalize_3_report rationalize_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                                   const NamedParameters& np = parameters::default_values()) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  internal::check_named_parameters<internal::Rationalize_3_reads>(np);
  const Element_targets targets =
      choose_parameter(get_parameter(np, internal_np::element_targets), Element_targets::all_elements());
  Acceptance_criterion criterion =
      choose_parameter(get_parameter(np, internal_np::acceptance_criterion), Acceptance_criterion::average_energy());
  criterion.alpha = choose_parameter(get_parameter(np, internal_np::alpha), criterion.alpha);
  const Rationalizers_3 rationalizers = choose_parameter(get_parameter(np, internal_np::rationalizers), Rationalizers_3());
  const unsigned int seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 17u);
  const bool float_positions = choose_parameter(get_parameter(np, internal_np::float_positions), false);
  targets.check();
  criterion.check();
  rationalizers.check();
  if (criterion.limited())
    throw Invalid_parameter("rationalize_3: the Limited criteria are not available in 3D (average_energy or "
                            "unconditional)");
  if (targets.kind == Element_targets::Kind::selected_elements)
    for (std::size_t e : targets.selected)
      if (e >= skeleton.number_of_elements())
        throw Invalid_parameter("rationalize_3: the target element " + std::to_string(e) + " is not in the skeleton (" +
                                std::to_string(skeleton.number_of_elements()) + " elements)");
  internal::check_volume_of_skeleton(skeleton, runs, "rationalize_3");

  const char* name = "rationalize_3";
  auto visitor = internal::visitor_of(np);
  internal::unwrap_visitor(visitor).started(name);
  using W = internal::Tet_workspace_3<K>;
  W w(skeleton, runs, criterion.alpha, float_positions);
  internal::Bad_tetrahedra_fixer_3<K> fixer(w, rationalizers.acute_angle_deg, rationalizers.obtuse_angle_deg);
  Rationalize_3_report report;
  report.nodes_before = skeleton.number_of_nodes();
  report.elements_before = skeleton.number_of_elements();
  for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e) report.energy_before += w.energy(e);

  std::vector<std::uint32_t> order;
  using Kind = Element_targets::Kind;
  switch (targets.kind) {
  case Kind::all_elements:
    for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e) order.push_back(e);
    break;
  case Kind::selected_elements:
    for (std::size_t e : targets.selected) order.push_back(std::uint32_t(e));
    std::sort(order.begin(), order.end());
    order.erase(std::unique(order.begin(), order.end()), order.end());
    break;
  case Kind::heterogeneous_elements:
    for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e)
      if (w.measure(e).h.homogeneity < targets.threshold) order.push_back(e);
    break;
  case Kind::badly_shaped_elements:
    for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e)
      if (w.measure(e).shape > targets.threshold) order.push_back(e);
    break;
  }
  internal::Oof_random random(seed);
  random.shuffle(order);
  const bool needs_decrease = criterion.needs_decrease();
  std::size_t visited = 0;
  for (std::uint32_t e : order) {
    ++visited;
    if (visited % 64 == 0) internal::unwrap_visitor(visitor).progress(name, visited, order.size());
    if (w.dead(e)) continue;
    ++report.targets;
    std::vector<typename W::Tet_change> changes = fixer.changes(e, rationalizers.automatic);
    if (!changes.empty()) ++report.candidates;
    // OOF3D's getBestChange: the last legal change at or below the best so far.
    double best = needs_decrease ? 0.0 : std::numeric_limits<double>::max();
    std::size_t chosen = changes.size();
    for (std::size_t k = 0; k < changes.size(); ++k) {
      w.evaluate(changes[k]);
      const auto& c = changes[k];
      if (!c.legal || c.more_suspect || !std::isfinite(c.delta)) continue;
      if (c.delta <= best) {
        best = c.delta;
        chosen = k;
      }
    }
    // The nodes the other changes added are not used.
    for (std::size_t k = 0; k < changes.size(); ++k)
      if (k != chosen)
        for (auto n : changes[k].added_nodes) w.kill_node(n);
    if (chosen == changes.size()) continue;
    w.accept(changes[chosen]);
    ++report.accepted;
    report.removed += changes[chosen].removed.size();
  }
  internal::unwrap_visitor(visitor).progress(name, order.size(), order.size());

  std::vector<std::uint32_t> old_of_node, old_of_tet;
  Skeleton_3<K> result = w.compact(old_of_node, old_of_tet);
  internal::carry_rationalized_groups(skeleton, result, w, old_of_node, old_of_tet);
  internal::name_box_boundaries(result);
  for (std::uint32_t e = 0; e < result.number_of_elements(); ++e)
    report.energy_after += effective_energy_3(criterion.alpha, result.homogeneity(e), result.shape_energy(e));
  report.nodes_after = result.number_of_nodes();
  report.elements_after = result.number_of_elements();
  internal::unwrap_visitor(visitor).finished(name);
  skeleton.swap(result);
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_RATIONALIZE_3_H
