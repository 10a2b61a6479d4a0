// phasemesh/snap_nodes_3.h -- Snap Nodes on a 3D skeleton: move nodes onto the
// transition points of their elements' edges (OOF3D's SnapNodes,
// doc/method_3.md section 10).
//
//   snap_nodes_3(skeleton, runs, np) -> Snap_nodes_3_report
//
// For every target element not in one category, the transition point of
// each of its six edges (segment_transition_point_3: exactly one category
// change along it), measured once per segment on the skeleton as it was,
// gives its signature, the edges that have one. A signature of one to four
// edges has a pattern (internal/snap_nodes_3_tables.h): a priority and an
// ordered list of candidate moves, each snapping some of the element's
// corners to some of its transition points (or their mean). The snappers
// are grouped by priority, each group shuffled with OOF3D's generator, and
// taken in ascending priority; when a snapper moves nodes, the snappers
// still waiting whose elements share one of those nodes are taken next, in
// their order. A snapper measures its candidates that move no node snapped
// before and no pinned node, and only to positions its nodes' fixed
// coordinates allow: a candidate is kept if it is legal, makes no more
// suspect elements, and lowers the mean effective energy of the elements
// around the moved nodes at least as much as every other (ties: the later
// one, deltaE <= 0 required). The nodes it moves are not snapped again.
//
// Named parameters: node_targets (the elements to snap:
// Node_targets_3::all_nodes() for all elements, the default;
// selected_elements(); heterogeneous_elements(threshold), H < threshold),
// alpha (0.3, OOF3D's default; its regression test snaps at 1.0),
// float_positions (false; anneal_3.h), random_seed (17),
// visitor (started, progress once, finished). Writes every element's
// homogeneity, category and shape energy. Throws Invalid_parameter for
// parameters out of range, other node targets, or a volume whose physical
// size is not the skeleton's box, leaving the skeleton untouched (the work is
// done on a copy swapped in at the end).
#ifndef PHASEMESH_SNAP_NODES_3_H
#define PHASEMESH_SNAP_NODES_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/internal/node_mover_3.h>
#include <phasemesh/internal/snap_nodes_3_tables.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

namespace phasemesh {

/// What snap_nodes_3 did.
struct Snap_nodes_3_report {
  std::size_t snappers = 0;     ///< elements with a pattern
  std::size_t applied = 0;      ///< snappers that moved nodes
  std::size_t nodes_snapped = 0;
  double energy_before = 0;     ///< sum of element energies before
  double energy_after = 0;      ///< and after
};

namespace internal {
struct Snap_nodes_3_reads : Reads<internal_np::node_targets_t, internal_np::alpha_t, internal_np::float_positions_t,
                                  CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

/// Snaps nodes of `skeleton` to transition points (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Snap_nodes_3_report snap_nodes_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                                 const NamedParameters& np = parameters::default_values()) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Point = typename K::Point_3;
  using FT = typename K::FT;
  internal::check_named_parameters<internal::Snap_nodes_3_reads>(np);
  const Node_targets_3 targets = choose_parameter(get_parameter(np, internal_np::node_targets), Node_targets_3());
  const double alpha = choose_parameter(get_parameter(np, internal_np::alpha), 0.3);
  const bool float_positions = choose_parameter(get_parameter(np, internal_np::float_positions), false);
  const unsigned int seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 17u);
  if (!(alpha >= 0 && alpha <= 1)) throw Invalid_parameter("alpha must be in [0, 1]");
  using Kind = Node_targets_3::Kind;
  if (targets.kind != Kind::all_nodes && targets.kind != Kind::selected_elements &&
      targets.kind != Kind::heterogeneous_elements)
    throw Invalid_parameter("snap_nodes_3 snaps elements: its targets are all_nodes() (every element), "
                            "selected_elements() or heterogeneous_elements(threshold)");
  targets.check();
  internal::check_volume_of_skeleton(skeleton, runs, "snap_nodes_3");
  for (std::uint32_t e : skeleton.groups().selected_elements)
    if (e >= skeleton.number_of_elements()) throw Invalid_parameter("a selected element is not an element");

  const char* name = "snap_nodes_3";
  auto visitor = internal::visitor_of(np);
  internal::unwrap_visitor(visitor).started(name);
  Skeleton_3<K> work(skeleton);
  internal::Node_mover_3<K> mover(work, runs, alpha, float_positions);
  Snap_nodes_3_report report;
  report.energy_before = mover.total_energy();

  // The target elements, in index order.
  std::vector<std::uint32_t> elements;
  if (targets.kind == Kind::selected_elements) {
    elements = work.groups().selected_elements;
    std::sort(elements.begin(), elements.end());
    elements.erase(std::unique(elements.begin(), elements.end()), elements.end());
  } else {
    for (std::uint32_t e = 0; e < work.number_of_elements(); ++e)
      if (targets.kind == Kind::all_nodes || mover.homogeneity(e).homogeneity < targets.threshold) elements.push_back(e);
  }

  // The snappers: an element, its pattern and its points.
  struct Snapper {
    std::uint32_t element;
    const internal::Snap_3_pattern* pattern;
    std::vector<Point> points;
  };
  std::unordered_map<std::uint64_t, std::optional<Point>> transition; // per segment
  std::map<int, std::vector<Snapper>> by_priority;
  for (std::uint32_t e : elements) {
    if (mover.homogeneity(e).homogeneity == 1.0) continue;
    const auto& t = work.element(e);
    std::array<std::optional<Point>, 6> tp;
    unsigned signature = 0;
    for (int k = 0; k < 6; ++k) {
      const std::uint32_t a = t[std::size_t(internal::tetrahedron_edges[k][0])],
                          b = t[std::size_t(internal::tetrahedron_edges[k][1])];
      const std::uint64_t key = internal::segment_key(a, b);
      auto found = transition.find(key);
      if (found == transition.end())
        found = transition.emplace(key, segment_transition_point_3(runs, work.point(a), work.point(b))).first;
      tp[std::size_t(k)] = found->second;
      if (tp[std::size_t(k)]) signature |= 1u << k;
    }
    const internal::Snap_3_pattern* pattern = internal::snap_3_pattern(signature);
    if (!pattern) continue;
    Snapper s{e, pattern, {}};
    for (auto k : pattern->edges) s.points.push_back(*tp[k]);
    if (pattern->family == internal::Snap_3_family::two_adjacent) {
      const Point &c0 = s.points[0], &c1 = s.points[1];
      s.points.push_back(Point((c0.x() + c1.x()) * FT(0.5), (c0.y() + c1.y()) * FT(0.5), (c0.z() + c1.z()) * FT(0.5)));
    } else if (pattern->family == internal::Snap_3_family::one_node) {
      const Point &c0 = s.points[0], &c1 = s.points[1], &c2 = s.points[2];
      const FT third = FT(1.0 / 3.0); // OOF3D's sum times 1/3
      s.points.push_back(Point((c0.x() + c1.x() + c2.x()) * third, (c0.y() + c1.y() + c2.y()) * third,
                               (c0.z() + c1.z() + c2.z()) * third));
    }
    by_priority[pattern->priority].push_back(std::move(s));
  }
  internal::Oof_random random(seed);
  std::deque<Snapper> waiting;
  for (auto& [priority, group] : by_priority) {
    random.shuffle(group);
    for (auto& s : group) waiting.push_back(std::move(s));
  }
  report.snappers = waiting.size();

  std::vector<char> snapped(work.number_of_nodes(), 0);
  auto can_move_to = [&](std::uint32_t n, const Point& p) {
    const Point& q = work.point(n);
    const Mobility_3 m = work.mobility(n);
    return !work.pinned(n) && (!(m & 1) || p.x() == q.x()) && (!(m & 2) || p.y() == q.y()) &&
           (!(m & 4) || p.z() == q.z());
  };
  // Applies one snapper; returns the nodes it moved.
  auto apply = [&](const Snapper& s) {
    const auto& t = work.element(s.element);
    std::optional<typename internal::Node_mover_3<K>::Moves> best;
    double best_delta = 0.0;
    for (const internal::Snap_3_move& move : internal::snap_3_moves(s.pattern->family)) {
      typename internal::Node_mover_3<K>::Moves moves;
      bool ok = true;
      for (const auto& step : move) {
        const std::uint32_t n = t[s.pattern->corners[step.corner]];
        const Point& p = s.points[step.point];
        if (snapped[n] || !can_move_to(n, p)) ok = false;
        moves.push_back({n, p});
      }
      if (!ok) continue;
      const auto trial = mover.evaluate(moves);
      if (trial.legal && !trial.more_suspect && trial.delta <= best_delta) {
        best = moves;
        best_delta = trial.delta;
      }
    }
    std::vector<std::uint32_t> moved;
    if (best) {
      mover.commit(*best);
      for (const auto& [n, p] : *best) {
        snapped[n] = 1;
        moved.push_back(n);
      }
    }
    return moved;
  };
  std::deque<Snapper> next;
  while (!waiting.empty()) {
    next.push_back(std::move(waiting.front()));
    waiting.pop_front();
    while (!next.empty()) {
      const Snapper current = std::move(next.front());
      next.pop_front();
      const std::vector<std::uint32_t> moved = apply(current);
      if (moved.empty()) continue;
      ++report.applied;
      // The waiting snappers on an element with a moved node come next.
      std::deque<Snapper> still;
      for (auto& s : waiting) {
        const auto& t = work.element(s.element);
        const bool shares = std::any_of(t.begin(), t.end(), [&](std::uint32_t n) {
          return std::find(moved.begin(), moved.end(), n) != moved.end();
        });
        (shares ? next : still).push_back(std::move(s));
      }
      waiting.swap(still);
    }
  }
  report.nodes_snapped = std::size_t(std::count(snapped.begin(), snapped.end(), 1));
  report.energy_after = mover.total_energy();
  mover.store();
  internal::unwrap_visitor(visitor).progress(name, 1, 1);
  internal::unwrap_visitor(visitor).finished(name);
  skeleton.swap(work);
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_SNAP_NODES_3_H
