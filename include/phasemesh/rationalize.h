// phasemesh/rationalize.h -- Rationalize: remove badly shaped features
// (OOF2's Rationalize in rationalize.py, rationalshort.py, rationalwide.py
// and rationalsharp.py; doc/method.md section 3.12; the paper's
// Table I "Fixers").
//
//   rationalize(mesh, runs, np) -> Topology_report
//
// Each iteration runs each rationalizer once, in the order given. A
// rationalizer shuffles the target elements and, for each one not removed or
// replaced earlier in its pass, proposes changes; the acceptance criterion
// picks one or none. The elements a change makes (including an element
// replaced by itself less a merged node) are not in the pass: they wait for
// the next rationalizer or iteration. This is OOF2 2.3's rule
// (doc/method.md section 3.12); OOF2 2.1 appended the replacing
// elements to the pass, which could loop forever, and 2.2 replaced that with
// `iterations`.
// - Remove Short Sides (quads; ratio, OOF2 5.0): with the sides sorted
//   L1 <= L2 <= L3 <= L4, if L2 >= ratio L1, merge one node of the shortest
//   side into the other (either way: the quad becomes a triangle, its
//   neighbour across the side loses that node); and, whatever L2 / L1, if
//   L3 >= ratio L2 and the two shortest sides are opposite, the four ways of
//   collapsing both (the quad disappears), in OOF2's order (rationalshort.py).
// - Split Wide Quads (angle, OOF2 150 degrees): a quad whose largest corner
//   is at least the angle is cut along the diagonal through that corner.
// - Remove Bad Triangles (acute, OOF2 15 degrees; obtuse, 150): a triangle
//   with a corner of at least `obtuse` (the anchor): across the long side
//   nothing (the domain's side) -> move the anchor to the side's midpoint and
//   drop the triangle; a triangle -> move the anchor to the midpoint and cut
//   the pair into two triangles, or flip the shared edge; a quad -> move the
//   anchor to the midpoint and cut the pair into three triangles, a quad and
//   a triangle, or a triangle and a quad, then the same cuts without moving
//   (OOF2's candidate order, which decides ties); nothing if both other
//   corners are pinned. A corner of at most
//   `acute`: merge one node of the opposite side into the other.
// Nodes merge only if the merged node may move to the other (not pinned, its
// fixed coordinates equal); midpoints copy a shared coordinate exactly, and a
// node moved onto a side of the domain takes its mobility. With
// Rationalizers::automatic every rationalizer proposes its fix whatever the
// thresholds and the criterion alone decides (OOF2's Automatic method).
//
// Named parameters: element_targets (all), acceptance_criterion
// (average_energy(0.3)), alpha, rationalizers (Rationalizers(): all three
// with OOF2's defaults, 1 iteration), random_seed, visitor, geom_traits.
#ifndef PHASEMESH_RATIONALIZE_H
#define PHASEMESH_RATIONALIZE_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/internal/lazy_double.h>
#include <phasemesh/internal/local_change.h>
#include <phasemesh/split_quads.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace phasemesh {

/// Which rationalizers rationalize() runs, with their parameters.
struct Rationalizers {
  bool remove_short_sides = true;
  double ratio = 5.0;               ///< Remove Short Sides (OOF2: 5.0)
  bool split_wide_quads = true;
  double wide_angle_deg = 150.0;    ///< Split Wide Quads (OOF2: 150, range 90-180)
  bool remove_bad_triangles = true;
  double acute_angle_deg = 15.0;    ///< Remove Bad Triangles (OOF2: 15, range 0-45)
  double obtuse_angle_deg = 150.0;  ///< Remove Bad Triangles (OOF2: 150, range 90-180)
  bool automatic = false;           ///< OOF2's Automatic method: no thresholds
  std::size_t iterations = 1;       ///< OOF2: 1

  /// Throws Invalid_parameter for parameters outside OOF2's ranges.
  void check() const {
    if (!(ratio >= 1) || !std::isfinite(ratio) || !(wide_angle_deg >= 90 && wide_angle_deg <= 180) ||
        !(acute_angle_deg >= 0 && acute_angle_deg <= 45) || !(obtuse_angle_deg >= 90 && obtuse_angle_deg <= 180) ||
        iterations > 10000)
      throw Invalid_parameter("rationalizer parameters out of range: ratio >= 1, wide angle in [90, 180], "
                              "acute angle in [0, 45], obtuse angle in [90, 180], at most 10000 iterations");
  }
};

namespace internal {

template <class Mesh, class Mover>
class Rationalizer_worker {
  using Vertex = typename Mesh::Vertex_index;
  using Face = typename Mesh::Face_index;
  using Halfedge = typename Mesh::Halfedge_index;
  using Point = typename Mesh::Point;
  using Kernel = typename CGAL::Kernel_traits<Point>::Kernel;
  using FT = typename Kernel::FT;
  using Change = Local_change<Mesh>;

public:
  Rationalizer_worker(Mesh& mesh, Mover& mover, const Rationalizers& r) : mesh_(mesh), mover_(mover), r_(r) {}

  bool can_merge(Vertex from, Vertex to) const {
    return mover_.movable(from) && mover_.can_move_to(from, mesh_.point(to));
  }

  Polygon_of<Vertex> corners(Face f) const { return face_vertices(mesh_, f); }

  double angle_deg(const Point& prev, const Point& c, const Point& next) const {
    const double ux = difference_to_double<Kernel, 0>(prev, c), uy = difference_to_double<Kernel, 1>(prev, c);
    const double vx = difference_to_double<Kernel, 0>(next, c), vy = difference_to_double<Kernel, 1>(next, c);
    const double cosine = (ux * vx + uy * vy) / std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
    return std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
  }

  Polygon_of<double> angles(const Polygon_of<Vertex>& n) const {
    Polygon_of<double> a;
    for (std::size_t k = 0; k < n.size(); ++k)
      a.push_back(angle_deg(mesh_.point(n[(k + n.size() - 1) % n.size()]), mesh_.point(n[k]), mesh_.point(n[(k + 1) % n.size()])));
    return a;
  }

  Point midpoint(Vertex a, Vertex b) const {
    const Point& p = mesh_.point(a);
    const Point& q = mesh_.point(b);
    const FT x = p.x() == q.x() ? p.x() : flattened(FT((p.x() + q.x()) / FT(2)));
    const FT y = p.y() == q.y() ? p.y() : flattened(FT((p.y() + q.y()) / FT(2)));
    return Kernel().construct_point_2_object()(x, y);
  }

  void add_merge(std::vector<Change>& out, const Merges<Mesh>& merges) const {
    for (const auto& [from, to] : merges)
      if (!can_merge(from, to)) return;
    out.push_back(merge_change(mesh_, merges));
  }

  std::vector<Change> short_sides(Face f) const {
    std::vector<Change> out;
    const auto n = corners(f);
    if (n.size() != 4) return out;
    std::array<std::pair<double, std::size_t>, 4> L;
    for (std::size_t k = 0; k < 4; ++k)
      L[k] = {std::sqrt(squared_distance_to_double(mesh_.point(n[k]), mesh_.point(n[(k + 1) % 4]), Kernel())), k};
    std::sort(L.begin(), L.end());
    const std::size_t s0 = L[0].second, s1 = L[1].second;
    auto ends = [&](std::size_t k) { return std::make_pair(n[k], n[(k + 1) % 4]); };
    if (r_.automatic || L[1].first >= r_.ratio * L[0].first) {
      const auto [a, b] = ends(s0);
      add_merge(out, {{a, b}});
      add_merge(out, {{b, a}});
    }
    // Two short opposite sides: a test of its own (OOF2's rationalshort.py),
    // not only when the shortest side alone is short.
    if ((r_.automatic || L[2].first >= r_.ratio * L[1].first) && (s0 + 2) % 4 == s1) {
      const auto [a1, b1] = ends(s0);
      const auto [a2, b2] = ends(s1);
      // OOF2's fix2 order: (a1>b1, a2>b2), (b1>a1, a2>b2), (b1>a1, b2>a2), (a1>b1, b2>a2).
      add_merge(out, {{a1, b1}, {a2, b2}});
      add_merge(out, {{b1, a1}, {a2, b2}});
      add_merge(out, {{b1, a1}, {b2, a2}});
      add_merge(out, {{a1, b1}, {b2, a2}});
    }
    return out;
  }

  std::vector<Change> wide_quads(Face f) const {
    std::vector<Change> out;
    const auto n = corners(f);
    if (n.size() != 4) return out;
    const auto a = angles(n);
    const std::size_t k = std::size_t(std::max_element(a.begin(), a.end()) - a.begin());
    if (!r_.automatic && a[k] < r_.wide_angle_deg) return out;
    Change c;
    c.remove = {f};
    c.add = {{n[k], n[(k + 1) % 4], n[(k + 2) % 4]}, {n[(k + 2) % 4], n[(k + 3) % 4], n[k]}};
    out.push_back(c);
    return out;
  }

  /// Replaces f and g (and, if the anchor moves, the other elements at the
  /// anchor) by `pieces`.
  Change replacement(Face f, std::optional<Face> g, Vertex anchor, std::optional<Point> moved_to,
                     std::vector<Polygon_of<Vertex>> pieces) const {
    Change c;
    c.remove = {f};
    if (g) c.remove.push_back(*g);
    if (moved_to) {
      c.moves = {{anchor, *moved_to}};
      for (auto h : CGAL::halfedges_around_target(mesh_.halfedge(anchor), mesh_)) {
        if (mesh_.is_border(h)) continue;
        const Face e = mesh_.face(h);
        if (std::find(c.remove.begin(), c.remove.end(), e) != c.remove.end()) continue;
        c.remove.push_back(e);
        append_face_vertices(mesh_, e, pieces); // the same element, reshaped
      }
    }
    c.add = pieces;
    return c;
  }

  std::vector<Change> bad_triangles(Face f) const {
    std::vector<Change> out;
    const auto n = corners(f);
    if (n.size() != 3) return out;
    const auto a = angles(n);
    const std::size_t wide = std::size_t(std::max_element(a.begin(), a.end()) - a.begin());
    const std::size_t sharp = std::size_t(std::min_element(a.begin(), a.end()) - a.begin());
    if (r_.automatic || a[wide] >= r_.obtuse_angle_deg) {
      const Vertex anchor = n[wide], s1 = n[(wide + 1) % 3], s2 = n[(wide + 2) % 3];
      const auto pinned = pinned_map(const_cast<Mesh&>(mesh_));
      if (!(get(pinned, s1) && get(pinned, s2))) {
        Halfedge long_side = Mesh::null_halfedge(); // from s1 to s2 in f
        for (auto h : CGAL::halfedges_around_face(mesh_.halfedge(f), mesh_))
          if (mesh_.source(h) == s1 && mesh_.target(h) == s2) long_side = h;
        const Point m = midpoint(s1, s2);
        const bool free_anchor = mover_.movable(anchor) && get(mobility_map(const_cast<Mesh&>(mesh_)), anchor) == Mobility::free;
        const Halfedge across = mesh_.opposite(long_side);
        if (mesh_.is_border(across)) {
          if (mover_.movable(anchor) && mover_.can_move_to(anchor, m)) out.push_back(replacement(f, std::nullopt, anchor, m, {}));
        } else {
          const Face g = mesh_.face(across);
          const auto gn = face_vertices(mesh_, g);
          // g's corners after s1 (in g, s2 -> s1 is an edge): the far nodes.
          Polygon_of<Vertex> far;
          std::size_t at = std::size_t(std::find(gn.begin(), gn.end(), s1) - gn.begin());
          for (std::size_t k = 1; k + 1 < gn.size(); ++k) far.push_back(gn[(at + k) % gn.size()]);
          std::vector<std::vector<Polygon_of<Vertex>>> cuts;
          if (far.size() == 1) {
            cuts = {{{anchor, s1, far[0]}, {anchor, far[0], s2}}};
          } else if (far.size() == 2) {
            const Vertex q1 = far[0], q2 = far[1];
            cuts = {{{anchor, s1, q1}, {anchor, q1, q2}, {anchor, q2, s2}},
                    {{anchor, s1, q1, q2}, {anchor, q2, s2}},
                    {{anchor, s1, q1}, {anchor, q1, q2, s2}}};
          }
          // OOF2's order: every cut with the anchor moved, then every cut in
          // place (a flip, for a triangle across).
          if (free_anchor && mover_.can_move_to(anchor, m)) // (not onto a periodic side)
            for (const auto& cut : cuts) out.push_back(replacement(f, g, anchor, m, cut));
          for (const auto& cut : cuts) out.push_back(replacement(f, g, anchor, std::nullopt, cut));
        }
      }
    }
    if (r_.automatic || a[sharp] <= r_.acute_angle_deg) {
      const Vertex p = n[(sharp + 1) % 3], q = n[(sharp + 2) % 3];
      add_merge(out, {{p, q}});
      add_merge(out, {{q, p}});
    }
    return out;
  }

private:
  Mesh& mesh_;
  Mover& mover_;
  Rationalizers r_;
};

} // namespace internal

namespace internal {

/// Rationalize without the strong guarantee; `stored_homogeneity_current` as
/// in Node_mover::adopt_stored_homogeneity.
template <class Mesh, class NamedParameters>
Topology_report rationalize_elements(Mesh& mesh, const Category_runs& runs, const NamedParameters& np,
                                     bool stored_homogeneity_current) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Face = typename Mesh::Face_index;
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  const internal::Topology_parameters p = internal::topology_parameters(np);
  const Element_targets& targets = p.targets;
  const Acceptance_criterion& criterion = p.criterion;
  const Rationalizers rationalizers = choose_parameter(get_parameter(np, internal_np::rationalizers), Rationalizers());
  rationalizers.check();
  const unsigned int seed = p.seed;
  // Removed elements and nodes keep their indices (and are not reused) until
  // the garbage is collected at the end, so the sets of indices below stay true.
  const internal::No_recycling<Mesh> no_recycling(mesh);
  internal::Node_mover<Mesh, Kernel> mover(mesh, runs, gt, criterion);
  if (stored_homogeneity_current) mover.adopt_stored_homogeneity();
  internal::Random random(seed);
  internal::Rationalizer_worker<Mesh, decltype(mover)> worker(mesh, mover, rationalizers);
  const internal::Group_membership<Mesh> groups(mesh); // kept by every change (phasemesh/groups.h)
  auto visitor = internal::visitor_of(np);
  internal::unwrap_visitor(visitor).started("rationalize");
  Topology_report report;
  report.elements_before = mesh.number_of_faces();
  report.energy_before = mover.total_energy();
  for (std::size_t iteration = 0; iteration < rationalizers.iterations; ++iteration) {
    for (int which = 0; which < 3; ++which) {
      if ((which == 0 && !rationalizers.remove_short_sides) || (which == 1 && !rationalizers.split_wide_quads) ||
          (which == 2 && !rationalizers.remove_bad_triangles))
        continue;
      std::vector<Face> order = internal::element_target_list(mover, targets);
      random.shuffle(order);
      for (const Face f : order) {
        if (mesh.is_removed(f)) continue; // removed or replaced earlier in this pass
        const auto candidates = which == 0 ? worker.short_sides(f) : which == 1 ? worker.wide_quads(f) : worker.bad_triangles(f);
        if (candidates.empty()) continue;
        ++report.candidates;
        std::vector<Trial_change> changes;
        std::vector<std::vector<typename decltype(mover)::Measure>> measures(candidates.size());
        // A candidate must go below `beat` to be chosen: the best so far, and
        // 0 if the criterion needs a decrease (ties keep the first). Never
        // under the Limited criteria, whose choice needs every measure.
        std::optional<double> beat;
        if (!criterion.limited() && criterion.needs_decrease()) beat = 0.0;
        for (std::size_t k = 0; k < candidates.size(); ++k) {
          changes.push_back(internal::evaluate_local_change(mover, mesh, candidates[k], &measures[k], beat));
          const Trial_change& last = changes.back();
          if (!criterion.limited() && last.legal && std::isfinite(last.delta_energy) && (!beat || last.delta_energy < *beat))
            beat = last.delta_energy;
        }
        const auto choice = choose_change(criterion, changes);
        if (!choice) continue;
        const auto& chosen = candidates[*choice];
        if (internal::apply_local_change(mover, mesh, chosen, groups, &measures[*choice])) ++report.accepted;
      }
    }
    internal::unwrap_visitor(visitor).progress("rationalize", iteration + 1, rationalizers.iterations);
  }
  // The cache is true for every element left (each change measured its
  // new elements); the face maps move with the elements when the garbage
  // is collected.
  report.energy_after = mover.total_energy();
  mover.store_measures();
  mesh.collect_garbage();
  report.elements_after = mesh.number_of_faces();
  internal::unwrap_visitor(visitor).finished("rationalize");
  return report;
}

} // namespace internal

namespace internal {
/// The named parameters rationalize reads (doc/named_parameters.md).
struct Rationalize_reads : Reads<internal_np::element_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t, internal_np::rationalizers_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Topology_report rationalize(Mesh& mesh, const Category_runs& runs,
                            const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Rationalize_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  return internal::rationalize_elements(mesh, runs, np, false);
}

} // namespace phasemesh

#endif // PHASEMESH_RATIONALIZE_H
