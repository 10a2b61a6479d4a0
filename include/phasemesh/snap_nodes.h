// phasemesh/snap_nodes.h -- Snap Nodes: move nodes onto the transition points
// of their segments (OOF2 2.3's segment-based SnapNodes,
// doc/method.md section 3.5; the paper's Table I).
//
//   snap_nodes(mesh, runs, np) -> Node_move_report
//
// phasemesh implements the 2.3 variant. Each target node's candidates are,
// for every segment at it, the first transition point along the segment from
// the node (phasemesh/transition_points.h with minlength 0), when the move
// keeps the node's fixed coordinates. The targets are shuffled and walked as
// a queue; a node that has just moved goes back to the front. For each of a
// node's segments (node0, node1) not handled yet, the trial changes are:
// node0 to each of its candidates; node0 and node1 together to every pair of
// candidates; node1 alone to each of its candidates -- node1's only if it is
// a target too. The acceptance criterion picks one (or none); a moved node's
// candidates are found anew. Every segment is handled once, so the walk ends.
//
// Named parameters: node_targets, acceptance_criterion, alpha, random_seed,
// visitor, geom_traits (as for anneal). Writes f:homogeneity, f:category,
// f:shape_energy.
#ifndef PHASEMESH_SNAP_NODES_H
#define PHASEMESH_SNAP_NODES_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/internal/node_mover.h>
#include <phasemesh/transition_points.h>

#include <deque>
#include <map>
#include <set>

namespace phasemesh {

namespace internal {

/// A node's snap candidates: per segment at it, the first transition point
/// from the node, if moving there keeps its fixed coordinates.
template <class Mover>
std::vector<typename Mover::Point> snap_candidates(Mover& mover, typename Mover::Vertex v) {
  std::vector<typename Mover::Point> candidates;
  const auto& mesh = mover.mesh();
  for (auto n : mover.neighbours(v)) {
    const auto sections = segment_sections(mesh.point(v), mesh.point(n), mover.runs(), 0.0, mover.traits());
    if (sections.size() > 1 && mover.can_move_to(v, sections.front().end)) {
      const auto p = mover.clamp(v, sections.front().end);
      if (std::find(candidates.begin(), candidates.end(), p) == candidates.end()) candidates.push_back(p);
    }
  }
  return candidates;
}

} // namespace internal

namespace internal {
/// The named parameters snap_nodes reads (doc/named_parameters.md).
struct Snap_nodes_reads : Reads<internal_np::node_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Node_move_report snap_nodes(Mesh& mesh, const Category_runs& runs,
                            const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Snap_nodes_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Vertex = typename Mesh::Vertex_index;
  const Kernel gt = parameters::choose_parameter<Kernel>(parameters::get_parameter(np, CGAL::internal_np::geom_traits));
  const internal::Node_mover_parameters p = internal::node_mover_parameters(np);
  internal::Node_mover<Mesh, Kernel> mover(mesh, runs, gt, p.criterion);
  mover.move_partners(true); // on a periodic skeleton, side nodes move with their partners
  using Mover = decltype(mover);
  internal::Random random(p.seed);
  auto visitor = internal::visitor_of(np);
  internal::unwrap_visitor(visitor).started("snap_nodes");
  Node_move_report report;
  report.energy_before = mover.total_energy();
  std::vector<Vertex> targets = mover.targets(p.targets);
  random.shuffle(targets);
  std::set<Vertex> is_target(targets.begin(), targets.end());
  std::map<Vertex, std::vector<typename Mesh::Point>> cache;
  auto candidates = [&](Vertex v) -> const std::vector<typename Mesh::Point>& {
    auto found = cache.find(v);
    if (found == cache.end()) found = cache.emplace(v, internal::snap_candidates(mover, v)).first;
    return found->second;
  };
  std::set<std::pair<Vertex, Vertex>> handled;
  std::deque<Vertex> queue(targets.begin(), targets.end());
  std::size_t cap = 4 * (mesh.number_of_edges() + targets.size()) + 16; // every segment once
  while (!queue.empty() && cap-- > 0) {
    const Vertex v = queue.front();
    queue.pop_front();
    for (Vertex n : mover.neighbours(v)) {
      const auto key = std::minmax(v, n);
      if (!handled.insert({key.first, key.second}).second) continue;
      std::vector<typename Mover::Moves> trials;
      for (const auto& c : candidates(v)) trials.push_back({{v, c}});
      if (is_target.count(n)) {
        for (const auto& c : candidates(v))
          for (const auto& d : candidates(n)) trials.push_back({{v, c}, {n, d}});
        for (const auto& d : candidates(n)) trials.push_back({{n, d}});
      }
      if (trials.empty()) continue;
      std::vector<Trial_change> changes;
      for (const auto& t : trials) changes.push_back(mover.evaluate(t));
      ++report.moves_tried;
      const auto choice = choose_change(p.criterion, changes);
      if (!choice) {
        const bool all_illegal = std::all_of(changes.begin(), changes.end(), [](const Trial_change& c) { return !c.legal; });
        ++(all_illegal ? report.rejected_illegal : report.rejected);
        continue;
      }
      if (*choice + 1 != trials.size()) mover.evaluate(trials[*choice]);
      mover.commit(trials[*choice]);
      ++report.accepted;
      for (const auto& [moved, where] : trials[*choice]) {
        cache.erase(moved);
        queue.push_front(moved);
      }
    }
  }
  report.iterations = 1;
  report.energy_after = mover.total_energy();
  mover.store_measures();
  internal::unwrap_visitor(visitor).progress("snap_nodes", 1, 1);
  internal::unwrap_visitor(visitor).finished("snap_nodes");
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_SNAP_NODES_H
