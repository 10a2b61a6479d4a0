// phasemesh/internal/volume_mesh_moves_3.h -- the node moves of
// mesh_volume_3: each node of a heterogeneous tetrahedron tries the
// transition points of its segments (where a segment's voxel category
// changes once, category_volumes_3.h), keeping its fixed coordinates on the
// box, and takes the one that raises sum V H over its tetrahedra most, if
// every one of them stays positively oriented with all its dihedral angles
// within [floor, 180 - floor] and no edge of the node longer than
// `max_edge` (doc/mesh_volume_3.md); a move must raise the sum by more than
// round-off (1e-12 of the star's volume), so a tie goes to the first
// candidate. A candidate's sum is given up as soon as it could not win with
// H = 1 on its tetrahedra not measured yet (the most impure measured
// first), and a node is tried again only if it or a node of its
// tetrahedra moved since its last try. Not documented API.
#ifndef PHASEMESH_INTERNAL_VOLUME_MESH_MOVES_3_H
#define PHASEMESH_INTERNAL_VOLUME_MESH_MOVES_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace phasemesh {
namespace internal {

/// Moves nodes of `s` (elements' homogeneity written) for `passes` passes in
/// node order; returns the number of moves. Homogeneity, category and shape
/// energy of every element moved are written again.
template <class K>
std::size_t move_volume_mesh_nodes(Skeleton_3<K>& s, const Voxel_runs_3& runs, double floor_deg, double max_edge,
                                   int passes) {
  using Point = typename K::Point_3;
  using Node = std::uint32_t;
  std::vector<std::vector<std::uint32_t>> elements_of(s.number_of_nodes());
  std::vector<double> volume(s.number_of_elements());
  for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
    const auto& t = s.element(e);
    for (Node n : t) elements_of[n].push_back(e);
    volume[e] = CGAL::to_double(signed_volume_3(s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])));
  }
  const K kernel;
  std::size_t moves = 0;
  std::vector<Node> neighbours;
  std::vector<std::array<Point, 4>> moved, best_moved;
  std::vector<Element_homogeneity_3> measures, best_measures;
  std::vector<double> volumes, best_volumes;
  std::vector<std::size_t> order;
  // A node is tried again in a later pass only if it or a node of its
  // tetrahedra moved since its last try (else it would find what it found).
  std::vector<char> dirty(s.number_of_nodes(), 1);
  for (int pass = 0; pass < passes; ++pass)
    for (Node n = 0; n < s.number_of_nodes(); ++n) {
      if (!dirty[n]) continue;
      dirty[n] = 0;
      const auto& around = elements_of[n];
      if (s.mobility(n) == 7 || s.pinned(n)) continue;
      double current = 0, total = 0;
      bool mixed = false;
      for (std::uint32_t e : around) {
        current += volume[e] * s.homogeneity(e);
        total += volume[e];
        mixed = mixed || s.homogeneity(e) < 1;
      }
      if (!mixed) continue;
      neighbours.clear();
      for (std::uint32_t e : around)
        for (Node m : s.element(e))
          if (m != n) neighbours.push_back(m);
      std::sort(neighbours.begin(), neighbours.end());
      neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
      const Point p = s.point(n);
      const Mobility_3 fixed = s.mobility(n);
      // A move is taken if it raises sum V H by more than round-off (ties: the first).
      const double margin = 1e-12 * total;
      double best = current;
      // The most impure tetrahedra first: the bound below tightens soonest.
      order.resize(around.size());
      for (std::size_t i = 0; i < around.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const double ia = volume[around[a]] * (1 - s.homogeneity(around[a]));
        const double ib = volume[around[b]] * (1 - s.homogeneity(around[b]));
        return ia != ib ? ia > ib : a < b;
      });
      std::optional<Point> best_point;
      for (Node m : neighbours) {
        const std::optional<Point> q = segment_transition_point_3(runs, p, s.point(m));
        if (!q) continue;
        const Point c(fixed & 1 ? p.x() : q->x(), fixed & 2 ? p.y() : q->y(), fixed & 4 ? p.z() : q->z());
        if (c == p) continue;
        bool short_enough = true;
        for (Node k : neighbours)
          short_enough = short_enough && CGAL::to_double(CGAL::squared_distance(c, s.point(k))) <= max_edge * max_edge;
        if (!short_enough) continue;
        // The shapes first (cheap), then the homogeneity.
        moved.clear();
        volumes.clear();
        bool fits = true;
        for (std::uint32_t e : around) {
          std::array<Point, 4> x;
          for (int i = 0; i < 4; ++i) x[std::size_t(i)] = s.element(e)[std::size_t(i)] == n ? c : s.point(s.element(e)[std::size_t(i)]);
          if (kernel.orientation_3_object()(x[0], x[1], x[2], x[3]) != CGAL::POSITIVE) {
            fits = false;
            break;
          }
          for (double a : dihedral_angles_3(x[0], x[1], x[2], x[3]))
            fits = fits && a >= floor_deg && a <= 180 - floor_deg;
          if (!fits) break;
          moved.push_back(x);
          volumes.push_back(CGAL::to_double(signed_volume_3(x[0], x[1], x[2], x[3])));
        }
        if (!fits) continue;
        // sum V H, given up as soon as H = 1 for the rest could not beat the
        // best (the star's volume does not change: the rest is known).
        double rest = total;
        double sum = 0;
        measures.resize(moved.size());
        std::size_t measured = 0;
        for (; measured < moved.size() && sum + rest > best + margin; ++measured) {
          const std::size_t i = order[measured];
          const auto& x = moved[i];
          measures[i] = homogeneity_3(runs, x[0], x[1], x[2], x[3]);
          sum += volumes[i] * measures[i].homogeneity;
          rest -= volumes[i];
        }
        if (measured == moved.size() && sum > best + margin) {
          best = sum;
          best_point = c;
          best_moved.swap(moved);
          best_measures.swap(measures);
          best_volumes.swap(volumes);
        }
      }
      if (!best_point) continue;
      s.move_node(n, *best_point);
      ++moves;
      dirty[n] = 1;
      for (Node m : neighbours) dirty[m] = 1;
      for (std::size_t i = 0; i < around.size(); ++i) {
        const std::uint32_t e = around[i];
        const auto& x = best_moved[i];
        volume[e] = best_volumes[i];
        s.set_homogeneity(e, best_measures[i].homogeneity);
        s.set_category(e, best_measures[i].category);
        s.set_shape_energy(e, Oof3d_shape_energy_3()(x[0], x[1], x[2], x[3]));
      }
    }
  return moves;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_VOLUME_MESH_MOVES_3_H
