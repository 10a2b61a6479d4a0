// phasemesh/internal/mesh_image/mesh_optimization.h -- stages 3 ("optimize")
// and 4 ("quads") of mesh_image (phasemesh/mesh_image.h): fewer and better
// triangles, without ever going below the angle floor or above the size
// bound, then pairs of them joined into quads.
//
// Delaunay refinement inserts more points than a mesh of its quality needs.
// Rounds of three local operations take them out, each done only when every
// triangle it makes keeps the smallest angle >= the floor and the longest
// edge <= the size bound (and has positive area):
// - collapse: an edge shorter than the size bound, shortest first, is
//   contracted into one of its nodes (a free node into any neighbour, or
//   both into their midpoint; a point on a boundary segment only along the
//   segment, so the boundaries do not move; boundary nodes never);
// - flip: an edge that is not a boundary segment is swapped when that raises
//   the smaller of its two triangles' smallest angles;
// - smooth: a free node moves to the average of its neighbours when that
//   raises the smallest angle around it.
// Every test is on the triangles an operation makes, so whatever the mesh
// satisfied before (angles, sizes, orientation, conformity to the
// boundaries) it satisfies after. Smoothing visits the free nodes in an
// order drawn from the seed.
// recombine() then joins pairs of triangles across an edge that is not a
// boundary into quads with every angle within [30, 150] degrees, the
// squarest first.
#ifndef PHASEMESH_INTERNAL_MESH_IMAGE_MESH_OPTIMIZATION_H
#define PHASEMESH_INTERNAL_MESH_IMAGE_MESH_OPTIMIZATION_H

#include <phasemesh/internal/mesh_image/quality_triangulation.h>
#include <phasemesh/internal/random.h>

#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <queue>
#include <tuple>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {
namespace mesh_image {

class Mesh_optimizer {
public:
  using Point = Work_mesh::Point;
  using V = Work_mesh::Vertex_index;
  using H = Work_mesh::Halfedge_index;
  using F = Work_mesh::Face_index;

  Mesh_optimizer(Working_mesh& w, double min_angle_deg, double max_size, unsigned int seed = 0)
      : w_(w), m_(w.mesh), random_(seed),
        min_sine2_(std::pow(std::sin(min_angle_deg * 3.14159265358979323846 / 180), 2)),
        size2_(max_size > 0 ? max_size * max_size : std::numeric_limits<double>::infinity()) {}

  /// sin^2 of the smallest angle of the CCW triangle a, b, c; -1 if it is
  /// not positively oriented or too large.
  double quality(const Point& a, const Point& b, const Point& c) const { return detail::triangle_quality(a, b, c, size2_); }
  bool acceptable(double q) const { return q >= min_sine2_; }

  /// Runs `rounds` rounds of collapses, flips and smoothing.
  void run(int rounds) {
    for (int r = 0; r < rounds; ++r) {
      const std::size_t collapsed = collapse_pass();
      flip_pass();
      smooth_pass();
      flip_pass();
      if (collapsed == 0) break;
    }
  }

  std::size_t collapse_pass() {
    using Entry = std::pair<double, H>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    for (auto e : m_.edges()) {
      const H h = m_.halfedge(e);
      queue.emplace(length2(h), h);
    }
    std::size_t done = 0;
    while (!queue.empty()) {
      const auto [l2, h] = queue.top();
      queue.pop();
      if (m_.is_removed(h) || m_.is_removed(m_.edge(h)) || l2 != length2(h)) continue;
      if (l2 > size2_) break;
      V kept;
      if (!try_collapse(h, kept) && !try_collapse(m_.opposite(h), kept)) continue;
      ++done;
      for (H g : CGAL::halfedges_around_target(m_.halfedge(kept), m_)) queue.emplace(length2(g), g);
    }
    return done;
  }

  void flip_pass() {
    for (int sweep = 0; sweep < 4; ++sweep) {
      std::size_t flipped = 0;
      for (auto e : m_.edges()) {
        const H h = m_.halfedge(e);
        V a, b, c, d;
        if (!triangle_pair(h, a, b, c, d)) continue;
        const double before = std::min(quality(P(a), P(b), P(c)), quality(P(b), P(a), P(d)));
        const double after = std::min(quality(P(c), P(d), P(b)), quality(P(d), P(c), P(a)));
        if (after > before * (1 + 1e-9) && acceptable(after)) {
          CGAL::Euler::flip_edge(h, m_);
          ++flipped;
        }
      }
      if (flipped == 0) break;
    }
  }

  void smooth_pass() {
    for (int sweep = 0; sweep < 2; ++sweep)
      for (V v : free_nodes()) {
        double x = 0, y = 0;
        int n = 0;
        for (V u : CGAL::vertices_around_target(m_.halfedge(v), m_)) {
          x += P(u).x();
          y += P(u).y();
          ++n;
        }
        const Point target(x / n, y / n);
        const double before = star_quality(v, P(v));
        const double after = star_quality(v, target);
        if (after > before && acceptable(after)) m_.point(v) = target;
      }
  }

  /// Joins pairs of triangles across an edge that is not a boundary into
  /// quads whose four angles lie within [min_deg, max_deg], the squarest
  /// first; returns the number of quads made.
  std::size_t recombine(double min_deg, double max_deg) {
    const double pi = 3.14159265358979323846;
    struct Candidate {
      double score;
      H h;
    };
    std::vector<Candidate> candidates;
    auto angle = [](const Point& p, const Point& a, const Point& b) { // at p, between a and b
      const double ux = a.x() - p.x(), uy = a.y() - p.y(), vx = b.x() - p.x(), vy = b.y() - p.y();
      return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy);
    };
    for (auto e : m_.edges()) {
      const H h = m_.halfedge(e);
      V a, b, c, d;
      if (!triangle_pair(h, a, b, c, d)) continue;
      const Point q[4] = {P(a), P(d), P(b), P(c)}; // the quad, counter-clockwise
      double worst = 0;
      bool ok = true;
      for (int k = 0; k < 4 && ok; ++k) {
        const Point &p = q[k], &prev = q[(k + 3) % 4], &next = q[(k + 1) % 4];
        const double cross = (next.x() - p.x()) * (prev.y() - p.y()) - (next.y() - p.y()) * (prev.x() - p.x());
        const double t = angle(p, prev, next) * 180 / pi;
        ok = cross > 0 && t >= min_deg && t <= max_deg;
        worst = std::max(worst, std::abs(t - 90));
      }
      if (ok) candidates.push_back({worst, h});
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
      return x.score < y.score || (x.score == y.score && x.h < y.h);
    });
    std::vector<char> used(m_.num_faces(), 0);
    std::size_t made = 0;
    for (const Candidate& c : candidates) {
      const F f = m_.face(c.h), g = m_.face(m_.opposite(c.h));
      if (used[std::size_t(f)] || used[std::size_t(g)]) continue;
      used[std::size_t(f)] = used[std::size_t(g)] = 1;
      CGAL::Euler::join_face(c.h, m_);
      ++made;
    }
    return made;
  }

private:
  const Point& P(V v) const { return m_.point(v); }

  /// Whether h's edge is not a boundary and lies between two triangles:
  /// then a, b are its source and target, c and d the far corners of h's
  /// face and of the opposite one.
  bool triangle_pair(H h, V& a, V& b, V& c, V& d) const {
    if (m_.is_border(m_.edge(h)) || w_.is_constrained(m_.source(h), m_.target(h))) return false;
    const H o = m_.opposite(h);
    if (m_.degree(m_.face(h)) != 3 || m_.degree(m_.face(o)) != 3) return false;
    a = m_.source(h);
    b = m_.target(h);
    c = m_.target(m_.next(h));
    d = m_.target(m_.next(o));
    return true;
  }
  Node_kind kind(V v) const { return w_.kind[std::size_t(v)]; }
  double length2(H h) const { return CGAL::squared_distance(P(m_.source(h)), P(m_.target(h))); }

  /// The smallest quality of the triangles around v with v at p.
  double star_quality(V v, const Point& p) const {
    double q = std::numeric_limits<double>::infinity();
    for (H h : CGAL::halfedges_around_target(m_.halfedge(v), m_)) {
      if (m_.is_border(h)) continue;
      const V a = m_.target(m_.next(h)), b = m_.source(h);
      q = std::min(q, quality(p, P(a), P(b)));
    }
    return q;
  }

  /// Collapses h's source into h's target (or both free: into their
  /// midpoint) if the triangles made are acceptable; `kept` is the node left.
  bool try_collapse(H h, V& kept) {
    const V gone = m_.source(h), stays = m_.target(h);
    const Node_kind kg = kind(gone);
    if (kg == Node_kind::fixed) return false;
    const bool along = w_.is_constrained(gone, stays);
    if (kg == Node_kind::on_boundary && !along) return false;
    if (kg == Node_kind::free && along) return false;
    std::array<Point, 2> targets{P(stays), CGAL::midpoint(P(gone), P(stays))};
    const std::size_t choices = kg == Node_kind::free && kind(stays) == Node_kind::free ? 2 : 1;
    bool linked = false, checked = false; // the link condition, tested once and only when needed
    for (std::size_t t = 0; t < choices; ++t) {
      const Point p = targets[t];
      if (!collapse_acceptable(h, p)) continue;
      if (!checked) {
        linked = CGAL::Euler::does_satisfy_link_condition(m_.edge(h), m_);
        checked = true;
      }
      if (!linked) return false;
      // The boundary segments at either end, to be renamed to the node kept
      // (collapse_edge keeps the target of the edge's own halfedge).
      std::vector<V> ends;
      for (V v : {gone, stays})
        for (V u : CGAL::vertices_around_target(m_.halfedge(v), m_))
          if (u != gone && u != stays && w_.is_constrained(u, v)) {
            ends.push_back(u);
            w_.constrained.erase(pair_key(std::uint32_t(u), std::uint32_t(v)));
          }
      w_.constrained.erase(pair_key(std::uint32_t(gone), std::uint32_t(stays)));
      const Node_kind k = kind(stays);
      kept = CGAL::Euler::collapse_edge(m_.edge(h), m_);
      m_.point(kept) = p;
      w_.kind[std::size_t(kept)] = k;
      for (V u : ends) w_.constrained.insert(pair_key(std::uint32_t(kept), std::uint32_t(u)));
      return true;
    }
    return false;
  }

  /// Whether the triangles around both ends of h, except the two on h, are
  /// acceptable with both ends at p.
  bool collapse_acceptable(H h, const Point& p) const {
    const V a = m_.source(h), b = m_.target(h);
    for (V v : {a, b})
      for (H g : CGAL::halfedges_around_target(m_.halfedge(v), m_)) {
        if (m_.is_border(g)) continue;
        const F f = m_.face(g);
        if (f == m_.face(h) || f == m_.face(m_.opposite(h))) continue;
        if (m_.degree(f) != 3) return false;
        const V x = m_.target(m_.next(g)), y = m_.source(g);
        const Point& px = x == a || x == b ? p : P(x);
        const Point& py = y == a || y == b ? p : P(y);
        if (!acceptable(quality(p, px, py))) return false;
      }
    return true;
  }

  /// The free nodes, in an order of the seed's: shuffled within blocks of 64
  /// consecutive nodes (the nodes are in the order of a Hilbert curve, so a
  /// block is a small patch of the mesh and of memory).
  std::vector<V> free_nodes() {
    std::vector<V> nodes;
    for (V v : m_.vertices())
      if (kind(v) == Node_kind::free) nodes.push_back(v);
    constexpr std::size_t block = 64;
    for (std::size_t b = 0; b < nodes.size(); b += block) {
      std::vector<V> part(nodes.begin() + std::ptrdiff_t(b), nodes.begin() + std::ptrdiff_t(std::min(nodes.size(), b + block)));
      random_.shuffle(part);
      std::copy(part.begin(), part.end(), nodes.begin() + std::ptrdiff_t(b));
    }
    return nodes;
  }

  Working_mesh& w_;
  Work_mesh& m_;
  Random random_;
  double min_sine2_, size2_;
};

} // namespace mesh_image
} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_MESH_IMAGE_MESH_OPTIMIZATION_H
