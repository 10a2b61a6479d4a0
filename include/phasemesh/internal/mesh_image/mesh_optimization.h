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
// When quads are allowed, run_with_quads() then does rounds in which a
// collapse may also make triangles below the floor, as long as each of them
// can be joined at once with a neighbour (made by the same collapse, or
// outside it) into a good quad: convex, every angle within [30, 150]
// degrees, every edge within the bound. A quad's angles are looser than a
// triangle pair's (a trapezoid with sides 1 and 3 and height 1 is a good
// quad, though either of its diagonals cuts off a triangle of 18.4
// degrees), so a band of elements can triple its node spacing from one row
// to the next where triangles at 20 degrees only double it: fewer nodes,
// and a mesh has two triangles-equivalent per node inside. These quads stay quads:
// later collapses and smoothing keep them good.
// recombine() then joins the remaining pairs of triangles across an edge that
// is not a boundary into good quads, the squarest first.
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

  /// Runs `rounds` rounds in which a collapse may make triangles below the
  /// floor that it joins at once into good quads (see the file comment).
  void run_with_quads(int rounds) {
    into_quads_ = true;
    run(rounds);
    into_quads_ = false;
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
      if (m_.degree(m_.face(h)) == 4) { // a quad only has to stay good
        if (!good_quad_with(h, v, v, p)) return -1;
        continue;
      }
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
    for (H g : {h, m_.opposite(h)}) // the faces on h go: they must be triangles
      if (!m_.is_border(g) && m_.degree(m_.face(g)) != 3) return false;
    const bool along = w_.is_constrained(gone, stays);
    if (kg == Node_kind::on_boundary && !along) return false;
    if (kg == Node_kind::free && along) return false;
    std::array<Point, 2> targets{P(stays), CGAL::midpoint(P(gone), P(stays))};
    const std::size_t choices = kg == Node_kind::free && kind(stays) == Node_kind::free ? 2 : 1;
    bool linked = false, checked = false; // the link condition, tested once and only when needed
    for (std::size_t t = 0; t < choices; ++t) {
      const Point p = targets[t];
      std::vector<Quad_join>& joins = joins_;
      joins.clear();
      if (!collapse_acceptable(h, p) && !(into_quads_ && collapse_into_quads(h, p, joins))) continue;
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
      for (const Quad_join& j : joins) {
        const H e = m_.halfedge(j.at_kept ? kept : j.from, j.to);
        CGAL_assertion(e.is_valid() && m_.degree(m_.face(e)) == 3 && m_.degree(m_.face(m_.opposite(e))) == 3);
        CGAL::Euler::join_face(e, m_);
      }
      return true;
    }
    return false;
  }

  /// Whether the quad q0, q1, q2, q3 (counter-clockwise) is good: convex,
  /// every angle within [30, 150] degrees (with 0.1 degree to spare for the
  /// round-off of later measures), every edge within the bound.
  bool good_quad(const Point& q0, const Point& q1, const Point& q2, const Point& q3) const {
    const Point* q[4] = {&q0, &q1, &q2, &q3};
    for (int k = 0; k < 4; ++k) {
      const Point &prev = *q[(k + 3) % 4], &at = *q[k], &next = *q[(k + 1) % 4];
      const double ux = next.x() - at.x(), uy = next.y() - at.y(), vx = prev.x() - at.x(), vy = prev.y() - at.y();
      const double lu = ux * ux + uy * uy, lv = vx * vx + vy * vy;
      if (!(ux * vy - uy * vx > 0) || lu > size2_) return false;
      const double cosine = (ux * vx + uy * vy) / std::sqrt(lu * lv);
      if (cosine < cos_largest_quad_angle_ || cosine > cos_smallest_quad_angle_) return false;
    }
    return true;
  }

  /// Whether the quad of g has exactly one node that is a or b, and is good
  /// with that node at p.
  bool good_quad_with(H g, V a, V b, const Point& p) const {
    Point q[4];
    int n = 0, ends = 0;
    for (H t : CGAL::halfedges_around_face(g, m_)) {
      const V u = m_.source(t);
      const bool end = u == a || u == b;
      ends += end;
      q[n++] = end ? p : P(u);
    }
    return ends == 1 && good_quad(q[0], q[1], q[2], q[3]);
  }

  /// An edge to join after a collapse: from the node kept (at_kept) or from
  /// `from`, to `to`.
  struct Quad_join {
    bool at_kept;
    V from, to;
  };

  /// Whether collapsing h with the node kept at p makes only elements that
  /// are good, or triangles below the floor that can each be joined with a
  /// neighbour into a good quad: then `joins` (empty on entry) lists the
  /// edges to join after the collapse. The faces on h are triangles
  /// (try_collapse checks).
  bool collapse_into_quads(H h, const Point& p, std::vector<Quad_join>& joins) {
    const V a = m_.source(h), b = m_.target(h);
    const F on_h = m_.face(h), on_opposite = m_.face(m_.opposite(h));
    // The faces around the node kept, clockwise, each as its nodes after the
    // node kept, counter-clockwise (nodes[j][1..degree - 1]): the star of b
    // from h's face on, then a's. Face j and face j + 1 share the edge from
    // the node kept to nodes[j][1] (the last node of face j + 1).
    std::vector<std::array<V, 4>>& nodes = star_nodes_;
    std::vector<int>& degree = star_degree_;
    nodes.clear();
    degree.clear();
    for (H start : {h, m_.opposite(h)})
      for (H g : CGAL::halfedges_around_target(start, m_)) {
        if (m_.is_border(g)) return false;
        const F f = m_.face(g);
        if (f == on_h || f == on_opposite) continue;
        const int d = int(m_.degree(f));
        if (d > 4) return false;
        std::array<V, 4> face{};
        H t = m_.next(g);
        for (int i = 1; i < d; ++i, t = m_.next(t)) {
          face[std::size_t(i)] = m_.target(t);
          if (face[std::size_t(i)] == a || face[std::size_t(i)] == b) return false;
        }
        nodes.push_back(face);
        degree.push_back(d);
      }
    const std::size_t k = nodes.size();
    if (k < 3) return false;
    { // the link condition: the ring of the node kept visits each node once
      std::vector<V>& ring = ring_;
      ring.clear();
      for (std::size_t j = 0; j < k; ++j)
        for (int i = 1; i + 1 < degree[j]; ++i) ring.push_back(nodes[j][std::size_t(i)]);
      std::sort(ring.begin(), ring.end());
      if (std::adjacent_find(ring.begin(), ring.end()) != ring.end()) return false;
    }
    auto at = [&](std::size_t j, int i) -> const Point& { return P(nodes[j][std::size_t(i)]); };
    std::vector<char>&low = low_, &taken = taken_;
    low.assign(k, 0);
    taken.assign(k, 0);
    for (std::size_t j = 0; j < k; ++j) {
      if (degree[j] == 4) {
        if (!good_quad(p, at(j, 1), at(j, 2), at(j, 3))) return false;
        taken[j] = 1;
        continue;
      }
      const double q = quality(p, at(j, 1), at(j, 2));
      if (q < 0) return false;
      low[j] = !acceptable(q);
    }
    auto free_spoke = [&](V r) { return !w_.is_constrained(a, r) && !w_.is_constrained(b, r); };
    // Triangles j = (p, x, y) and j + 1 = (p, z, x) make the quad p, z, x, y.
    auto pair_with_next = [&](std::size_t j) {
      const std::size_t n = (j + 1) % k;
      return !taken[n] && degree[n] == 3 && free_spoke(nodes[j][1]) && good_quad(p, at(n, 1), at(j, 1), at(j, 2));
    };
    std::vector<F>& outside_taken = outside_taken_;
    outside_taken.clear();
    // First two low triangles together, then a low one with a good one
    // (around the node kept, or the triangle across its far edge).
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t j = 0; j < k; ++j) {
        if (!low[j] || taken[j]) continue;
        const std::size_t next = (j + 1) % k, previous = (j + k - 1) % k;
        if ((pass == 1 || low[next]) && pair_with_next(j)) {
          taken[j] = taken[next] = 1;
          joins.push_back({true, V(), nodes[j][1]});
        } else if ((pass == 1 || low[previous]) && !taken[previous] && degree[previous] == 3 && pair_with_next(previous)) {
          taken[j] = taken[previous] = 1;
          joins.push_back({true, V(), nodes[previous][1]});
        } else if (pass == 1) {
          const V x = nodes[j][1], y = nodes[j][2];
          const H o = m_.halfedge(y, x);
          if (!o.is_valid() || m_.is_border(o) || m_.degree(m_.face(o)) != 3 || w_.is_constrained(x, y)) continue;
          if (std::find(outside_taken.begin(), outside_taken.end(), m_.face(o)) != outside_taken.end()) continue;
          const V z = m_.target(m_.next(o));
          if (z == a || z == b || !good_quad(p, P(x), P(z), P(y))) continue;
          taken[j] = 1;
          outside_taken.push_back(m_.face(o));
          joins.push_back({false, x, y});
        }
      }
    for (std::size_t j = 0; j < k; ++j)
      if (low[j] && !taken[j]) return false;
    return true;
  }

  /// Whether the elements around both ends of h, except the two triangles on
  /// h, are acceptable (a quad: good) with both ends at p.
  bool collapse_acceptable(H h, const Point& p) const {
    const V a = m_.source(h), b = m_.target(h);
    for (V v : {a, b})
      for (H g : CGAL::halfedges_around_target(m_.halfedge(v), m_)) {
        if (m_.is_border(g)) continue;
        const F f = m_.face(g);
        if (f == m_.face(h) || f == m_.face(m_.opposite(h))) continue;
        if (m_.degree(f) == 4) { // it keeps its four nodes, one of them at p
          if (!good_quad_with(g, a, b, p)) return false;
          continue;
        }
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
  double cos_smallest_quad_angle_ = std::cos(30.1 * 3.14159265358979323846 / 180), cos_largest_quad_angle_ = std::cos(149.9 * 3.14159265358979323846 / 180);
  bool into_quads_ = false; ///< in run_with_quads
  // collapse_into_quads's work space, kept between calls
  std::vector<std::array<V, 4>> star_nodes_;
  std::vector<int> star_degree_;
  std::vector<V> ring_;
  std::vector<char> low_, taken_;
  std::vector<F> outside_taken_;
  std::vector<Quad_join> joins_;
};

} // namespace mesh_image
} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_MESH_IMAGE_MESH_OPTIMIZATION_H
