// phasemesh/internal/mesh_image/boundary_simplification.h -- the second half
// of stage 1 ("boundaries") of mesh_image (phasemesh/mesh_image.h): the
// traced chains simplified under an area budget, with their topology kept
// and no sharp angle made.
//
// A chain node that is not a junction can be removed: its two neighbours are
// then joined by a straight segment. What that costs is the area between the
// new segment and the pixel boundary it replaces (the original corners from
// one kept neighbour to the other), less what the two segments it replaces
// cost: the pixels that change side, which is what homogeneity loses. The
// area between a segment and the original chain is integrated exactly along
// the segment (|offset| over the projection, split where the offset changes
// sign); where the chain folds back along the segment this counts its
// area more than once, so the total is an upper bound of the pixels that
// change side. Nodes are removed cheapest first (a removal changes the price
// of its neighbours) while the total stays within the budget.
//
// A removal is refused when
// - another node lies in the closed triangle of the node and its two
//   neighbours, or the new segment exists already: then the simplified
//   boundaries would cross or overlap (this keeps the topology of the
//   boundaries: no two chains cross, no loop collapses);
// - the new segment would make an angle below `min_angle` with another
//   boundary segment at either end: a constrained triangulation cannot put
//   triangles of good shape into a sharper corner.
// All coordinates are pixel corners (integers), so the topological tests are
// exact.
#ifndef PHASEMESH_INTERNAL_MESH_IMAGE_BOUNDARY_SIMPLIFICATION_H
#define PHASEMESH_INTERNAL_MESH_IMAGE_BOUNDARY_SIMPLIFICATION_H

#include <phasemesh/internal/mesh_image/pixel_boundaries.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <queue>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {
namespace mesh_image {

/// The simplified boundaries: the nodes kept and the segments between them.
struct Boundary_segments {
  std::vector<Corner> nodes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
  double area_error = 0; ///< the bound of the pixels that changed side
  double marginal_price = 0; ///< the priority of the last node removed (0 if none)
};

class Boundary_simplifier {
public:
  /// `ax` and `ay`: the width and height of a pixel, for the angles (the
  /// topology and the areas do not depend on them).
  Boundary_simplifier(const Boundary_chains& chains, double min_angle_deg, double ax = 1, double ay = 1)
      : b_(chains), cos_min_(std::cos(min_angle_deg * 3.14159265358979323846 / 180)), ax_(ax), ay_(ay) {
    const std::size_t n = b_.nodes.size();
    alive_.assign(n, 1);
    prev_.assign(n, 0);
    next_.assign(n, 0);
    prev_index_.assign(n, 0);
    next_index_.assign(n, 0);
    index_.assign(n, 0);
    chain_.assign(n, 0);
    version_.assign(n, 0);
    adjacent_.resize(n);
    for (std::uint32_t c = 0; c < b_.chains.size(); ++c) {
      const auto& ch = b_.chains[c];
      const std::uint32_t m = std::uint32_t(ch.size());
      for (std::uint32_t k = 0; k + 1 < m; ++k) {
        adjacent_[ch[k]].push_back(ch[k + 1]);
        adjacent_[ch[k + 1]].push_back(ch[k]);
        segments_.insert(key(ch[k], ch[k + 1]));
      }
      for (std::uint32_t k = 0; k < m; ++k) {
        const std::uint32_t v = ch[k];
        if (b_.junction[v]) continue;
        if (k == m - 1) continue; // the start of a closed loop, seen at k = 0
        chain_[v] = c;
        index_[v] = k;
        if (k == 0) { // the start of a closed loop without junction
          prev_index_[v] = m - 2;
          next_index_[v] = 1;
        } else {
          prev_index_[v] = k - 1;
          next_index_[v] = k + 1;
        }
        prev_[v] = ch[prev_index_[v]];
        next_[v] = ch[next_index_[v]];
      }
    }
    // Spatial grid of the nodes.
    long xmax = 1, ymax = 1;
    for (const Corner& p : b_.nodes) {
      xmax = std::max(xmax, p.x);
      ymax = std::max(ymax, p.y);
    }
    cell_ = std::max(4.0, std::sqrt(double(xmax) * double(ymax) / std::max<std::size_t>(1, n)) * 2);
    nx_ = std::size_t(double(xmax) / cell_) + 1;
    ny_ = std::size_t(double(ymax) / cell_) + 1;
    cells_.resize(nx_ * ny_);
    for (std::uint32_t v = 0; v < n; ++v) cells_[cell_of(b_.nodes[v])].push_back(v);
  }

  /// Removes nodes cheapest first while the area error stays within `budget`
  /// pixels; returns the simplified boundaries.
  Boundary_segments simplify(double budget, double short_length = 0) {
    using Entry = std::tuple<double, std::uint32_t, std::uint32_t>; // priority, node, version
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    auto priority = [&](std::uint32_t v) {
      const double c = cost(v);
      if (short_length <= 0) return c;
      const double shortest = std::sqrt(double(std::min(length2(prev_[v], v), length2(v, next_[v]))));
      return c / (1 + short_length / shortest);
    };
    for (std::uint32_t v = 0; v < b_.nodes.size(); ++v)
      if (!b_.junction[v]) queue.emplace(priority(v), v, version_[v]);
    double spent = 0, last_price = 0;
    while (!queue.empty()) {
      const auto [p, v, version] = queue.top();
      queue.pop();
      if (!alive_[v] || version != version_[v]) continue;
      const double c = cost(v);
      if (spent + c > budget) {
        if (short_length <= 0) break; // in cost order nothing after fits either
        continue;
      }
      if (!removable(v)) continue; // priced again when a neighbour changes
      remove(v);
      spent += c;
      last_price = p;
      for (std::uint32_t u : {prev_[v], next_[v]})
        if (!b_.junction[u]) queue.emplace(priority(u), u, ++version_[u]);
    }
    Boundary_segments out;
    out.area_error = std::max(0.0, spent);
    out.marginal_price = last_price;
    std::vector<std::uint32_t> id(b_.nodes.size(), std::uint32_t(-1));
    for (std::uint32_t v = 0; v < b_.nodes.size(); ++v)
      if (alive_[v]) {
        id[v] = std::uint32_t(out.nodes.size());
        out.nodes.push_back(b_.nodes[v]);
      }
    for (std::uint64_t k : segments_) out.segments.emplace_back(id[std::uint32_t(k >> 32)], id[std::uint32_t(k)]);
    std::sort(out.segments.begin(), out.segments.end());
    return out;
  }

private:
  static std::uint64_t key(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(a) << 32) | b;
  }
  std::size_t cell_of(const Corner& p) const {
    return std::min(ny_ - 1, std::size_t(double(p.y) / cell_)) * nx_ + std::min(nx_ - 1, std::size_t(double(p.x) / cell_));
  }

  long long length2(std::uint32_t a, std::uint32_t b) const {
    const long long dx = b_.nodes[a].x - b_.nodes[b].x, dy = b_.nodes[a].y - b_.nodes[b].y;
    return dx * dx + dy * dy;
  }

  const Corner& point(std::uint32_t c, std::uint32_t k) const { return b_.nodes[b_.chains[c][k]]; }

  /// The area between the segment from chain index a to b (walking forward,
  /// wrapping on a closed loop) and the original corners between them.
  double area_between(std::uint32_t c, std::uint32_t a, std::uint32_t b) const {
    const auto& ch = b_.chains[c];
    const std::uint32_t m = std::uint32_t(ch.size());
    const bool closed = ch.front() == ch.back(); // index m - 1 is index 0
    auto same = [&](std::uint32_t k, std::uint32_t l) {
      return k == l || (closed && ((k == 0 && l == m - 1) || (k == m - 1 && l == 0)));
    };
    const Corner& pa = point(c, a);
    const Corner& pb = point(c, b);
    const double ux = double(pb.x - pa.x), uy = double(pb.y - pa.y);
    const double length = std::sqrt(ux * ux + uy * uy);
    if (length == 0) return 0;
    const double dx = ux / length, dy = uy / length;
    double area = 0, t0 = 0, h0 = 0;
    for (std::uint32_t k = a; !same(k, b);) {
      k = closed && k == m - 1 ? 1 : k + 1;
      const Corner& q = point(c, k);
      const double qx = double(q.x - pa.x), qy = double(q.y - pa.y);
      const double t1 = qx * dx + qy * dy, h1 = qx * dy - qy * dx;
      const double dt = std::abs(t1 - t0);
      if ((h0 >= 0) == (h1 >= 0) || h0 == 0 || h1 == 0)
        area += dt * (std::abs(h0) + std::abs(h1)) / 2;
      else
        area += dt * (h0 * h0 + h1 * h1) / (2 * (std::abs(h0) + std::abs(h1)));
      t0 = t1;
      h0 = h1;
    }
    return area;
  }

  double cost(std::uint32_t v) const {
    const std::uint32_t c = chain_[v];
    return area_between(c, prev_index_[v], next_index_[v]) - area_between(c, prev_index_[v], index_[v]) -
           area_between(c, index_[v], next_index_[v]);
  }

  static long long orient(const Corner& a, const Corner& b, const Corner& c) {
    return (long long)(b.x - a.x) * (c.y - a.y) - (long long)(b.y - a.y) * (c.x - a.x);
  }

  static bool in_closed_triangle(const Corner& q, const Corner& a, const Corner& b, const Corner& c) {
    const long long o = orient(a, b, c);
    if (o == 0) {
      if (orient(a, c, q) != 0 && orient(a, b, q) != 0) return false;
      return q.x >= std::min({a.x, b.x, c.x}) && q.x <= std::max({a.x, b.x, c.x}) &&
             q.y >= std::min({a.y, b.y, c.y}) && q.y <= std::max({a.y, b.y, c.y});
    }
    const long long o1 = orient(a, b, q), o2 = orient(b, c, q), o3 = orient(c, a, q);
    return o > 0 ? (o1 >= 0 && o2 >= 0 && o3 >= 0) : (o1 <= 0 && o2 <= 0 && o3 <= 0);
  }

  /// Whether the segment from `at` to `to` keeps at least the minimum angle
  /// with the other segments at `at` (except the one to `gone`).
  bool angles_kept(std::uint32_t at, std::uint32_t to, std::uint32_t gone) const {
    const Corner& p = b_.nodes[at];
    const double ux = double(b_.nodes[to].x - p.x) * ax_, uy = double(b_.nodes[to].y - p.y) * ay_;
    const double lu = std::sqrt(ux * ux + uy * uy);
    for (std::uint32_t x : adjacent_[at]) {
      if (x == gone) continue;
      const double vx = double(b_.nodes[x].x - p.x) * ax_, vy = double(b_.nodes[x].y - p.y) * ay_;
      const double cosine = (ux * vx + uy * vy) / (lu * std::sqrt(vx * vx + vy * vy));
      if (cosine > cos_min_) return false;
    }
    return true;
  }

  bool removable(std::uint32_t v) const {
    const std::uint32_t u = prev_[v], w = next_[v];
    if (u == w || segments_.count(key(u, w))) return false;
    if (!angles_kept(u, w, v) || !angles_kept(w, u, v)) return false;
    const Corner &a = b_.nodes[u], &p = b_.nodes[v], &c = b_.nodes[w];
    const std::size_t i0 = std::size_t(double(std::min({a.x, p.x, c.x})) / cell_),
                      i1 = std::min(nx_ - 1, std::size_t(double(std::max({a.x, p.x, c.x})) / cell_));
    const std::size_t j0 = std::size_t(double(std::min({a.y, p.y, c.y})) / cell_),
                      j1 = std::min(ny_ - 1, std::size_t(double(std::max({a.y, p.y, c.y})) / cell_));
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i)
        for (std::uint32_t q : cells_[j * nx_ + i])
          if (q != u && q != v && q != w && in_closed_triangle(b_.nodes[q], a, p, c)) return false;
    return true;
  }

  void remove(std::uint32_t v) {
    const std::uint32_t u = prev_[v], w = next_[v];
    alive_[v] = 0;
    auto& cell = cells_[cell_of(b_.nodes[v])];
    cell.erase(std::find(cell.begin(), cell.end(), v));
    segments_.erase(key(u, v));
    segments_.erase(key(v, w));
    segments_.insert(key(u, w));
    std::replace(adjacent_[u].begin(), adjacent_[u].end(), v, w);
    std::replace(adjacent_[w].begin(), adjacent_[w].end(), v, u);
    if (!b_.junction[u]) {
      next_[u] = w;
      next_index_[u] = next_index_[v];
    }
    if (!b_.junction[w]) {
      prev_[w] = u;
      prev_index_[w] = prev_index_[v];
    }
  }

  const Boundary_chains& b_;
  double cos_min_, ax_, ay_;
  std::vector<char> alive_;
  std::vector<std::uint32_t> prev_, next_, prev_index_, next_index_, index_, chain_, version_;
  std::vector<std::vector<std::uint32_t>> adjacent_;
  std::unordered_set<std::uint64_t> segments_;
  double cell_ = 8;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
};

/// Periodic sides (issue 21, doc/periodicity.md): every node on a periodic
/// side of the image's rectangle [0, width] x [0, height] (pixel corners) gets
/// a node at the same place on the opposite side, and each of these sides'
/// segments runs between consecutive nodes, so that the two sides have the
/// same nodes. `periodic_x` pairs the left and right sides, `periodic_y` the
/// bottom and top. The added nodes lie on straight border segments: the
/// boundaries' topology and the area error do not change.
inline void match_periodic_sides(Boundary_segments& b, long width, long height, bool periodic_x, bool periodic_y) {
  auto match = [&](bool vertical, long extent) {
    // vertical: the sides x = 0 and x = extent, nodes ordered by y
    auto across = [&](const Corner& c) { return vertical ? c.x : c.y; };
    auto along = [&](const Corner& c) { return vertical ? c.y : c.x; };
    std::vector<long> at;
    for (const Corner& c : b.nodes)
      if (across(c) == 0 || across(c) == extent) at.push_back(along(c));
    std::sort(at.begin(), at.end());
    at.erase(std::unique(at.begin(), at.end()), at.end());
    b.segments.erase(std::remove_if(b.segments.begin(), b.segments.end(),
                                    [&](const std::pair<std::uint32_t, std::uint32_t>& s) {
                                      const long u = across(b.nodes[s.first]), v = across(b.nodes[s.second]);
                                      return u == v && (u == 0 || u == extent);
                                    }),
                     b.segments.end());
    for (const long side : {0L, extent}) {
      std::vector<std::pair<long, std::uint32_t>> nodes; // (along, node) on this side
      for (std::uint32_t k = 0; k < b.nodes.size(); ++k)
        if (across(b.nodes[k]) == side) nodes.emplace_back(along(b.nodes[k]), k);
      std::sort(nodes.begin(), nodes.end());
      std::vector<std::uint32_t> chain;
      std::size_t next = 0;
      for (const long a : at) {
        while (next < nodes.size() && nodes[next].first < a) ++next;
        if (next < nodes.size() && nodes[next].first == a) {
          chain.push_back(nodes[next].second);
        } else {
          chain.push_back(std::uint32_t(b.nodes.size()));
          b.nodes.push_back(vertical ? Corner{side, a} : Corner{a, side});
        }
      }
      for (std::size_t k = 1; k < chain.size(); ++k) b.segments.emplace_back(chain[k - 1], chain[k]);
    }
  };
  if (periodic_x) match(true, width);
  if (periodic_y) match(false, height);
  std::sort(b.segments.begin(), b.segments.end());
}

} // namespace mesh_image
} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_MESH_IMAGE_BOUNDARY_SIMPLIFICATION_H
