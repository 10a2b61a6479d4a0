// phasemesh/internal/mesh_image/pixel_boundaries.h -- the first half of stage
// 1 ("boundaries") of mesh_image (phasemesh/mesh_image.h): the label grid
// cleaned of small components under an area budget, and its phase
// boundaries traced into chains of pixel corners.
//
// Labels: one category per pixel, row j from the bottom (Category_runs'
// rows), stored densely.
//
// Cleaning (`Small_components`): the 4-connected components of equal
// category; a component is given to the neighbouring component with which it
// shares the longest boundary, cheapest first, where the price of a
// component is its area over the number of corners of its boundary (the
// nodes it costs), as long as the areas given away add up to at most the
// budget. The pixels that change category are the ones the mesh will get
// wrong, and the count returned is exact (a pixel given away and back again
// does not count).
//
// Tracing (`trace_boundaries`): every pixel edge between two categories and
// every edge of the image's border is a boundary edge. A pixel corner where
// the boundary does not pass straight through (a turn, a junction of three
// or four edges, an image corner) is a node of the chains; a straight run of
// edges between two such corners is one segment. A chain goes from junction
// to junction (a corner of degree 3 or 4, or an image corner); a closed loop
// with no junction is a chain that ends where it starts.
#ifndef PHASEMESH_INTERNAL_MESH_IMAGE_PIXEL_BOUNDARIES_H
#define PHASEMESH_INTERNAL_MESH_IMAGE_PIXEL_BOUNDARIES_H

#include <phasemesh/category_runs.h>
#include <phasemesh/internal/huge_pages.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <queue>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {
namespace mesh_image {

/// Pixel categories, dense, row j from the bottom.
struct Label_grid {
  std::size_t width = 0, height = 0;
  std::vector<std::uint32_t> label;

  std::uint32_t operator()(std::size_t i, std::size_t j) const { return label[j * width + i]; }
};

inline Label_grid label_grid(const Category_runs& runs) {
  Label_grid g;
  g.width = runs.width();
  g.height = runs.height();
  assign_in_huge_pages(g.label, g.width * g.height, std::uint32_t(0));
  for (std::size_t j = 0; j < g.height; ++j) {
    const auto row = runs.row(j);
    for (const auto* r = row.first; r != row.second; ++r) {
      const std::size_t end = r + 1 != row.second ? r[1].start : g.width;
      std::fill(g.label.begin() + std::ptrdiff_t(j * g.width + r->start),
                g.label.begin() + std::ptrdiff_t(j * g.width + end), r->category);
    }
  }
  return g;
}

namespace detail {

inline std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

/// Whether pixel corner (i, j) lies inside a w x h grid of `values` (row j
/// from the bottom) with four equal values around it: the common case, in
/// which a corner is on no boundary, tested without bounds-checked look-ups.
inline bool four_equal_around(const std::vector<std::uint32_t>& values, std::size_t w, std::size_t h,
                              std::size_t i, std::size_t j) {
  if (i == 0 || j == 0 || i >= w || j >= h) return false;
  const std::uint32_t* below = &values[(j - 1) * w + (i - 1)];
  const std::uint32_t* above = below + w;
  return below[0] == below[1] && above[0] == above[1] && below[0] == above[0];
}

} // namespace detail

/// The 4-connected components of a label grid, with what cleaning needs of
/// those that could be given away (area up to `largest`): the corners of
/// their boundaries and the boundary lengths they share with their
/// neighbours. Analysed once; clean() then works for any budget.
class Small_components {
public:
  Small_components(const Label_grid& grid, double largest) : grid_(grid) {
    const std::size_t w = grid.width, h = grid.height, n = w * h;
    // Components, by union-find over the runs of equal pixels in each row.
    assign_in_huge_pages(component_, n, std::uint32_t(0));
    std::vector<std::uint32_t> parent;
    for (std::size_t j = 0; j < h; ++j)
      for (std::size_t i = 0; i < w; ++i) {
        const std::size_t p = j * w + i;
        if (i > 0 && grid.label[p - 1] == grid.label[p]) {
          component_[p] = component_[p - 1];
        } else {
          component_[p] = std::uint32_t(parent.size());
          parent.push_back(std::uint32_t(parent.size()));
        }
        // (Inside a run whose row below continues the same run under it, the
        // union was made at the pixel on the left.)
        const bool joined_on_the_left = i > 0 && j > 0 && grid.label[p - 1] == grid.label[p] &&
                                        grid.label[p - w - 1] == grid.label[p] && grid.label[p - w] == grid.label[p];
        if (j > 0 && !joined_on_the_left && grid.label[p - w] == grid.label[p]) {
          const std::uint32_t a = detail::find_root(parent, component_[p - w]), b = detail::find_root(parent, component_[p]);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    std::vector<std::uint32_t> id(parent.size(), std::uint32_t(-1));
    std::uint32_t count = 0;
    for (std::uint32_t r = 0; r < parent.size(); ++r) {
      const std::uint32_t root = detail::find_root(parent, r);
      if (id[root] == std::uint32_t(-1)) id[root] = count++;
      id[r] = id[root];
    }
    for (std::uint32_t& c : component_) c = id[c];
    area_.assign(count, 0.0);
    category_.assign(count, 0);
    for (std::size_t p = 0; p < n; ++p) {
      area_[component_[p]] += 1;
      category_[component_[p]] = grid.label[p];
    }
    small_.assign(count, 0);
    for (std::uint32_t c = 0; c < count; ++c) small_[c] = area_[c] <= largest;
    corners_.assign(count, 0.0);
    shared_.resize(count);
    // A pixel corner is a corner of component c's boundary where c holds one
    // or three of the four pixels around it, or two diagonal ones.
    auto comp = [&](std::size_t i, std::size_t j) -> std::uint32_t { // i, j shifted by one
      if (i == 0 || j == 0 || i > w || j > h) return std::uint32_t(-1);
      return component_[(j - 1) * w + (i - 1)];
    };
    for (std::size_t j = 0; j <= h; ++j)
      for (std::size_t i = 0; i <= w; ++i) {
        if (detail::four_equal_around(component_, w, h, i, j)) continue;
        const std::uint32_t q[4] = {comp(i, j), comp(i + 1, j), comp(i + 1, j + 1), comp(i, j + 1)};
        if (q[0] == q[1] && q[1] == q[2] && q[2] == q[3]) continue;
        for (int k = 0; k < 4; ++k) {
          const std::uint32_t c = q[k];
          if (c == std::uint32_t(-1) || !small_[c]) continue;
          bool first = true;
          for (int m = 0; m < k; ++m) first = first && q[m] != c;
          if (!first) continue;
          int held = 0;
          for (int m = 0; m < 4; ++m) held += q[m] == c;
          const bool diagonal = held == 2 && q[(k + 2) % 4] == c;
          if (held == 1 || held == 3 || diagonal) corners_[c] += diagonal ? 2 : 1;
        }
      }
    auto note = [&](std::uint32_t a, std::uint32_t b) {
      for (std::uint32_t x : {a, b}) {
        if (!small_[x]) continue;
        const std::uint32_t y = x == a ? b : a;
        auto& s = shared_[x];
        auto it = std::find_if(s.begin(), s.end(), [&](const auto& e) { return e.first == y; });
        if (it == s.end()) s.emplace_back(y, 1.0);
        else it->second += 1;
      }
    };
    for (std::size_t j = 0; j < h; ++j)
      for (std::size_t i = 0; i < w; ++i) {
        const std::size_t p = j * w + i;
        if (i > 0 && component_[p - 1] != component_[p]) note(component_[p - 1], component_[p]);
        if (j > 0 && component_[p - w] != component_[p]) note(component_[p - w], component_[p]);
      }
  }

  std::size_t number_of_components() const { return area_.size(); }

  /// The area of the components whose price (see clean()) is at most `price`.
  double area_priced_at_most(double price) const {
    double area = 0;
    for (std::size_t c = 0; c < area_.size(); ++c)
      if (small_[c] && area_[c] / std::max(4.0, corners_[c]) <= price) area += area_[c];
    return area;
  }

  /// The grid with small components given to their neighbours, cheapest
  /// first (the price of a component: its area over the corners of its
  /// boundary, at least 4), while the areas given away add up to at most
  /// `budget` pixels; `changed` gets the number of pixels whose category
  /// changed (exact: a pixel given away and back again does not count).
  Label_grid clean(double budget, std::size_t& changed) const {
    changed = 0;
    const std::size_t count = area_.size();
    if (budget < 1 || count < 2) return grid_;
    Label_grid out;
    out.width = grid_.width;
    out.height = grid_.height;
    assign_in_huge_pages(out.label, grid_.label.size(), std::uint32_t(0));
    std::vector<double> area = area_, corners = corners_;
    std::vector<std::vector<std::pair<std::uint32_t, double>>> shared = shared_;
    std::vector<std::uint32_t> owner(count);
    std::iota(owner.begin(), owner.end(), 0u);
    using Entry = std::pair<double, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    auto price = [&](std::uint32_t c) { return area[c] / std::max(4.0, corners[c]); };
    for (std::uint32_t c = 0; c < count; ++c)
      if (small_[c] && area[c] <= budget) queue.emplace(price(c), c);
    double spent = 0;
    std::vector<std::pair<std::uint32_t, double>> merged;
    while (!queue.empty()) {
      const auto [p, c] = queue.top();
      queue.pop();
      if (detail::find_root(owner, c) != c || p != price(c)) continue;
      if (spent + area[c] > budget) continue;
      // The neighbour with the longest shared boundary (after earlier merges).
      merged.clear();
      for (const auto& [o, length] : shared[c]) {
        const std::uint32_t r = detail::find_root(owner, o);
        if (r == c) continue;
        auto it = std::find_if(merged.begin(), merged.end(), [&](const auto& e) { return e.first == r; });
        if (it == merged.end()) merged.emplace_back(r, length);
        else it->second += length;
      }
      if (merged.empty()) continue; // the whole image
      const auto best = std::max_element(merged.begin(), merged.end(), [](const auto& a, const auto& b) {
        return a.second < b.second || (a.second == b.second && a.first > b.first);
      });
      const std::uint32_t to = best->first;
      owner[c] = to;
      spent += area[c];
      area[to] += area[c];
      if (small_[to]) {
        for (const auto& e : merged)
          if (e.first != to) shared[to].push_back(e);
        corners[to] += std::max(0.0, corners[c] - 2);
        if (area[to] <= budget) queue.emplace(price(to), to);
      }
    }
    for (std::size_t p = 0; p < out.label.size(); ++p) {
      const std::uint32_t c = category_[detail::find_root(owner, component_[p])];
      changed += c != grid_.label[p];
      out.label[p] = c;
    }
    return out;
  }

private:
  const Label_grid& grid_;
  std::vector<std::uint32_t> component_, category_;
  std::vector<double> area_, corners_;
  std::vector<char> small_;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> shared_;
};

/// A pixel corner (x = column, y = row from the bottom).
struct Corner {
  long x, y;
  friend bool operator==(const Corner& a, const Corner& b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(const Corner& a, const Corner& b) { return !(a == b); }
};

/// The traced boundaries: nodes, and chains of node indices.
struct Boundary_chains {
  std::vector<Corner> nodes;
  std::vector<char> junction;                 ///< per node
  std::vector<std::vector<std::uint32_t>> chains; ///< closed: front() == back()
};

/// Traces the boundaries of `grid` (see the file comment).
inline Boundary_chains trace_boundaries(const Label_grid& grid) {
  const long w = long(grid.width), h = long(grid.height);
  auto label = [&](long i, long j) -> std::uint32_t {
    if (i < 0 || j < 0 || i >= w || j >= h) return std::uint32_t(-1);
    return grid(std::size_t(i), std::size_t(j));
  };
  // Edges leaving corner (x, y): 0 east, 1 north, 2 west, 3 south.
  auto edge = [&](long x, long y, int d) -> bool {
    switch (d) {
    case 0: return x < w && (y == 0 || y == h || label(x, y - 1) != label(x, y));
    case 1: return y < h && (x == 0 || x == w || label(x - 1, y) != label(x, y));
    case 2: return x > 0 && (y == 0 || y == h || label(x - 1, y - 1) != label(x - 1, y));
    default: return y > 0 && (x == 0 || x == w || label(x - 1, y - 1) != label(x, y - 1));
    }
  };
  const long dx[4] = {1, 0, -1, 0}, dy[4] = {0, 1, 0, -1};
  auto degree = [&](long x, long y) {
    int d = 0;
    for (int k = 0; k < 4; ++k) d += edge(x, y, k);
    return d;
  };
  auto is_junction = [&](long x, long y) {
    return ((x == 0 || x == w) && (y == 0 || y == h)) || degree(x, y) != 2;
  };
  // Visited edges: horizontal edge from (x, y) east, vertical from (x, y) north.
  std::vector<char> seen_h, seen_v;
  assign_in_huge_pages(seen_h, std::size_t(w) * std::size_t(h + 1), char(0));
  assign_in_huge_pages(seen_v, std::size_t(w + 1) * std::size_t(h), char(0));
  auto seen = [&](long x, long y, int d) -> char& {
    switch (d) {
    case 0: return seen_h[std::size_t(y) * std::size_t(w) + std::size_t(x)];
    case 1: return seen_v[std::size_t(y) * std::size_t(w + 1) + std::size_t(x)];
    case 2: return seen_h[std::size_t(y) * std::size_t(w) + std::size_t(x - 1)];
    default: return seen_v[std::size_t(y - 1) * std::size_t(w + 1) + std::size_t(x)];
    }
  };
  Boundary_chains b;
  std::vector<std::uint32_t> junction_id; // by corner, only for junctions (sparse map below)
  std::vector<std::pair<long long, std::uint32_t>> junction_index;
  auto key = [&](long x, long y) { return (long long)y * (w + 1) + x; };
  auto junction_node = [&](long x, long y) -> std::uint32_t {
    const long long k = key(x, y);
    auto it = std::lower_bound(junction_index.begin(), junction_index.end(), std::make_pair(k, std::uint32_t(0)));
    return it->second;
  };
  // A corner inside the image with four equal pixels around it has no edge.
  auto uniform = [&](long x, long y) {
    return x >= 0 && y >= 0 && detail::four_equal_around(grid.label, grid.width, grid.height, std::size_t(x), std::size_t(y));
  };
  for (long y = 0; y <= h; ++y)
    for (long x = 0; x <= w; ++x)
      if (!uniform(x, y) && degree(x, y) > 0 && is_junction(x, y)) {
        junction_index.emplace_back(key(x, y), std::uint32_t(b.nodes.size()));
        b.nodes.push_back({x, y});
        b.junction.push_back(1);
      }
  auto walk = [&](long x, long y, int d, std::uint32_t first) {
    std::vector<std::uint32_t> chain{first};
    const Corner start{x, y};
    for (;;) {
      seen(x, y, d) = 1;
      x += dx[d];
      y += dy[d];
      if (is_junction(x, y)) {
        chain.push_back(junction_node(x, y));
        break;
      }
      if (Corner{x, y} == start) {
        chain.push_back(first);
        break;
      }
      // The one other edge at this corner.
      int next = -1;
      for (int k = 0; k < 4; ++k)
        if (k != (d + 2) % 4 && edge(x, y, k)) next = k;
      if (next != d) { // a turn is a node
        chain.push_back(std::uint32_t(b.nodes.size()));
        b.nodes.push_back({x, y});
        b.junction.push_back(0);
      }
      d = next;
    }
    b.chains.push_back(std::move(chain));
  };
  for (const auto& [k, id] : junction_index) {
    const long x = long(k % (w + 1)), y = long(k / (w + 1));
    for (int d = 0; d < 4; ++d)
      if (edge(x, y, d) && !seen(x, y, d)) walk(x, y, d, id);
  }
  // Closed loops without a junction: start at their lowest-leftmost corner,
  // which is a turn (east and north edges).
  for (long y = 0; y < h; ++y)
    for (long x = 0; x < w; ++x)
      if (!uniform(x, y) && edge(x, y, 0) && !seen(x, y, 0) && edge(x, y, 1) && !seen(x, y, 1) && degree(x, y) == 2) {
        const std::uint32_t first = std::uint32_t(b.nodes.size());
        b.nodes.push_back({x, y});
        b.junction.push_back(0);
        walk(x, y, 0, first);
      }
  return b;
}

} // namespace mesh_image
} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_MESH_IMAGE_PIXEL_BOUNDARIES_H
