// phasemesh/internal/mesh_image/pixel_boundaries.h -- the first half of stage
// 1 ("boundaries") of mesh_image (phasemesh/mesh_image.h): the label image
// cleaned of small components under an area budget, and its phase
// boundaries traced into chains of pixel corners.
//
// Labels: the image as runs of equal pixels, row j from the bottom
// (Category_runs' rows). Everything here works on the runs and on the pixel
// corners where a run starts or ends in the row below or above, never pixel
// by pixel, so its cost follows the length of the boundaries, not the
// image's area (on big.png, 25 million pixels in 22,035 runs).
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

/// Pixel categories as runs: row j (from the bottom) holds the runs
/// row_begin[j] to row_begin[j + 1] - 1, left to right, each the first column
/// and the category of a maximal run of equal pixels (two neighbouring runs
/// of a row differ), so that equal grids have equal runs.
struct Run_grid {
  std::size_t width = 0, height = 0;
  std::vector<std::uint32_t> start, label; ///< per run
  std::vector<std::size_t> row_begin;      ///< per row, and the end

  std::size_t number_of_runs() const { return start.size(); }
  /// One past the last column of run r of row j.
  std::size_t end(std::size_t r, std::size_t j) const { return r + 1 < row_begin[j + 1] ? start[r + 1] : width; }
  /// The category of pixel (i, j).
  std::uint32_t operator()(std::size_t i, std::size_t j) const {
    const auto first = start.begin() + std::ptrdiff_t(row_begin[j]), last = start.begin() + std::ptrdiff_t(row_begin[j + 1]);
    return label[std::size_t(std::upper_bound(first, last, std::uint32_t(i)) - start.begin()) - 1];
  }
  /// Appends a run to the row being built (joined with the last run of the
  /// row if it has the same category); open_row() starts a row.
  void open_row() { row_begin.push_back(start.size()); }
  void append(std::uint32_t column, std::uint32_t category) {
    if (start.size() > row_begin.back() && label.back() == category) return;
    start.push_back(column);
    label.push_back(category);
  }
  void close() { row_begin.push_back(start.size()); }

  friend bool operator==(const Run_grid& a, const Run_grid& b) {
    return a.width == b.width && a.height == b.height && a.row_begin == b.row_begin && a.start == b.start &&
           a.label == b.label;
  }
};

inline Run_grid run_grid(const Category_runs& runs) {
  Run_grid g;
  g.width = runs.width();
  g.height = runs.height();
  g.start.reserve(runs.number_of_runs());
  g.label.reserve(runs.number_of_runs());
  g.row_begin.reserve(g.height + 1);
  for (std::size_t j = 0; j < g.height; ++j) {
    g.open_row();
    const auto row = runs.row(j);
    for (const auto* r = row.first; r != row.second; ++r) g.append(r->start, r->category);
  }
  g.close();
  return g;
}

namespace detail {

constexpr std::size_t no_run = std::size_t(-1);

inline std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

/// Walks pixel-corner line y (between row y - 1 and row y; rows outside the
/// image have no runs) from left to right: corner(x, below_left,
/// below_right, above_right, above_left) at x = 0, at x = width and at every
/// column where a run of either row starts (the runs of the four pixels
/// around the corner, no_run outside the image; every other corner of the
/// line has equal pixels on its left and right), and segment(x0, x1, below,
/// above) for the stretch between two such corners.
template <class Corner_function, class Segment_function>
void walk_line(const Run_grid& g, std::size_t y, Corner_function corner, Segment_function segment) {
  const std::size_t w = g.width;
  std::size_t below = y > 0 ? g.row_begin[y - 1] : no_run, above = y < g.height ? g.row_begin[y] : no_run;
  const std::size_t below_end = y > 0 ? g.row_begin[y] : 0, above_end = y < g.height ? g.row_begin[y + 1] : 0;
  std::size_t below_left = no_run, above_left = no_run, x = 0;
  for (;;) {
    corner(x, below_left, below, above, above_left);
    if (x == w) break;
    const std::size_t eb = below != no_run ? g.end(below, y - 1) : w, ea = above != no_run ? g.end(above, y) : w;
    const std::size_t next = std::min(eb, ea);
    segment(x, next, below, above);
    below_left = below;
    above_left = above;
    if (below != no_run && eb == next) below = below + 1 < below_end ? below + 1 : no_run;
    if (above != no_run && ea == next) above = above + 1 < above_end ? above + 1 : no_run;
    x = next;
  }
}

} // namespace detail

/// The 4-connected components of a run grid, with what cleaning needs of
/// those that could be given away (area up to `largest`): the corners of
/// their boundaries and the boundary lengths they share with their
/// neighbours. Analysed once; clean() then works for any budget.
class Small_components {
public:
  Small_components(const Run_grid& grid, double largest) : grid_(grid) {
    const std::size_t h = grid.height, n = grid.number_of_runs();
    // Components, by union-find over the runs: a run joins the runs of the
    // row below that it overlaps and that have its category.
    std::vector<std::uint32_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    for (std::size_t j = 1; j < h; ++j)
      detail::walk_line(grid, j, [](std::size_t, std::size_t, std::size_t, std::size_t, std::size_t) {},
                        [&](std::size_t, std::size_t, std::size_t below, std::size_t above) {
                          if (grid.label[below] != grid.label[above]) return;
                          const std::uint32_t a = detail::find_root(parent, std::uint32_t(below)),
                                              b = detail::find_root(parent, std::uint32_t(above));
                          if (a != b) parent[std::max(a, b)] = std::min(a, b);
                        });
    component_.assign(n, 0);
    std::vector<std::uint32_t> id(n, std::uint32_t(-1));
    std::uint32_t count = 0;
    for (std::uint32_t r = 0; r < n; ++r) {
      const std::uint32_t root = detail::find_root(parent, r);
      if (id[root] == std::uint32_t(-1)) id[root] = count++;
      component_[r] = id[root];
    }
    area_.assign(count, 0.0);
    category_.assign(count, 0);
    for (std::size_t j = 0; j < h; ++j)
      for (std::size_t r = grid.row_begin[j]; r < grid.row_begin[j + 1]; ++r) {
        area_[component_[r]] += double(grid.end(r, j) - grid.start[r]);
        category_[component_[r]] = grid.label[r];
      }
    small_.assign(count, 0);
    for (std::uint32_t c = 0; c < count; ++c) small_[c] = area_[c] <= largest;
    corners_.assign(count, 0.0);
    shared_.resize(count);
    auto comp = [&](std::size_t run) { return run == detail::no_run ? std::uint32_t(-1) : component_[run]; };
    // A pixel corner is a corner of component c's boundary where c holds one
    // or three of the four pixels around it, or two diagonal ones: only
    // where a run starts or ends.
    auto note = [&](std::uint32_t a, std::uint32_t b, double length) {
      for (std::uint32_t x : {a, b}) {
        if (!small_[x]) continue;
        const std::uint32_t y = x == a ? b : a;
        auto& s = shared_[x];
        auto it = std::find_if(s.begin(), s.end(), [&](const auto& e) { return e.first == y; });
        if (it == s.end()) s.emplace_back(y, length);
        else it->second += length;
      }
    };
    for (std::size_t y = 0; y <= h; ++y)
      detail::walk_line(
          grid, y,
          [&](std::size_t, std::size_t bl, std::size_t br, std::size_t tr, std::size_t tl) {
            const std::uint32_t q[4] = {comp(bl), comp(br), comp(tr), comp(tl)};
            if (q[0] == q[1] && q[1] == q[2] && q[2] == q[3]) return;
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
            // The pixel edge north of the corner, between two runs of row y.
            if (y < h && tl != detail::no_run && tr != detail::no_run && tl != tr) note(comp(tl), comp(tr), 1);
          },
          [&](std::size_t x0, std::size_t x1, std::size_t below, std::size_t above) {
            if (below != detail::no_run && above != detail::no_run && grid.label[below] != grid.label[above])
              note(comp(below), comp(above), double(x1 - x0));
          });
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
  Run_grid clean(double budget, std::size_t& changed) const {
    changed = 0;
    const std::size_t count = area_.size();
    if (budget < 1 || count < 2) return grid_;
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
    Run_grid out;
    out.width = grid_.width;
    out.height = grid_.height;
    out.start.reserve(grid_.number_of_runs());
    out.label.reserve(grid_.number_of_runs());
    out.row_begin.reserve(grid_.height + 1);
    for (std::size_t j = 0; j < grid_.height; ++j) {
      out.open_row();
      for (std::size_t r = grid_.row_begin[j]; r < grid_.row_begin[j + 1]; ++r) {
        const std::uint32_t c = category_[detail::find_root(owner, component_[r])];
        if (c != grid_.label[r]) changed += grid_.end(r, j) - grid_.start[r];
        out.append(grid_.start[r], c);
      }
    }
    out.close();
    return out;
  }

private:
  const Run_grid& grid_;
  std::vector<std::uint32_t> component_, category_; ///< per run, per component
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
inline Boundary_chains trace_boundaries(const Run_grid& grid) {
  const std::size_t w = grid.width, h = grid.height;
  // The corners of each line (pixel corner row y, between pixel rows y - 1
  // and y) where a boundary edge ends: those of detail::walk_line with an
  // edge. Between two neighbouring ones a line's horizontal edges are all
  // boundary or none; every other corner has no edge or a straight
  // horizontal pass.
  enum : std::uint8_t { east = 1, north = 2, west = 4, south = 8 };
  struct Line_corner {
    std::uint32_t x;
    std::uint8_t edges;
    std::uint8_t seen = 0;               ///< east, north: traced
    std::uint32_t node = std::uint32_t(-1); ///< junction's node index
  };
  std::vector<Line_corner> corners;
  std::vector<std::size_t> line_begin(h + 2, 0);
  auto label = [&](std::size_t run) { return run == detail::no_run ? std::uint32_t(-1) : grid.label[run]; };
  for (std::size_t y = 0; y <= h; ++y) {
    line_begin[y] = corners.size();
    detail::walk_line(
        grid, y,
        [&](std::size_t x, std::size_t bl, std::size_t br, std::size_t tr, std::size_t tl) {
          const bool side = x == 0 || x == w, border = y == 0 || y == h;
          std::uint8_t e = 0;
          if (x < w && (border || label(br) != label(tr))) e |= east;
          if (y < h && (side || label(tl) != label(tr))) e |= north;
          if (x > 0 && (border || label(bl) != label(tl))) e |= west;
          if (y > 0 && (side || label(bl) != label(br))) e |= south;
          if (e != 0) corners.push_back(Line_corner{std::uint32_t(x), e});
        },
        [](std::size_t, std::size_t, std::size_t, std::size_t) {});
  }
  line_begin[h + 1] = corners.size();
  auto degree = [](std::uint8_t e) { return ((e & east) != 0) + ((e & north) != 0) + ((e & west) != 0) + ((e & south) != 0); };
  auto is_junction = [&](std::size_t k, std::size_t y) {
    const std::uint32_t x = corners[k].x;
    return ((x == 0 || x == w) && (y == 0 || y == h)) || degree(corners[k].edges) != 2;
  };
  auto find = [&](std::size_t y, std::uint32_t x) {
    const auto first = corners.begin() + std::ptrdiff_t(line_begin[y]), last = corners.begin() + std::ptrdiff_t(line_begin[y + 1]);
    return std::size_t(std::lower_bound(first, last, x, [](const Line_corner& c, std::uint32_t v) { return c.x < v; }) -
                       corners.begin());
  };
  Boundary_chains b;
  for (std::size_t y = 0; y <= h; ++y)
    for (std::size_t k = line_begin[y]; k < line_begin[y + 1]; ++k)
      if (is_junction(k, y)) {
        corners[k].node = std::uint32_t(b.nodes.size());
        b.nodes.push_back({long(corners[k].x), long(y)});
        b.junction.push_back(1);
      }
  const std::uint8_t bit[4] = {east, north, west, south};
  // Walks from corner k of line y in direction d (0 east, 1 north, 2 west,
  // 3 south) to the next junction, or back to the start.
  auto walk = [&](std::size_t k, std::size_t y, int d, std::uint32_t first) {
    std::vector<std::uint32_t> chain{first};
    const std::size_t start = k;
    for (;;) {
      switch (d) {
      case 0: corners[k].seen |= east; ++k; break;
      case 1: corners[k].seen |= north; k = find(++y, corners[k].x); break;
      case 2: --k; corners[k].seen |= east; break;
      default: k = find(--y, corners[k].x); corners[k].seen |= north; break;
      }
      if (is_junction(k, y)) {
        chain.push_back(corners[k].node);
        break;
      }
      if (k == start) {
        chain.push_back(first);
        break;
      }
      // The one other edge at this corner.
      int next = -1;
      for (int m = 0; m < 4; ++m)
        if (m != (d + 2) % 4 && (corners[k].edges & bit[m])) next = m;
      if (next != d) { // a turn is a node
        chain.push_back(std::uint32_t(b.nodes.size()));
        b.nodes.push_back({long(corners[k].x), long(y)});
        b.junction.push_back(0);
      }
      d = next;
    }
    b.chains.push_back(std::move(chain));
  };
  auto seen = [&](std::size_t k, std::size_t y, int d) -> bool {
    switch (d) {
    case 0: return corners[k].seen & east;
    case 1: return corners[k].seen & north;
    case 2: return corners[k - 1].seen & east;
    default: return corners[find(y - 1, corners[k].x)].seen & north;
    }
  };
  for (std::size_t y = 0; y <= h; ++y)
    for (std::size_t k = line_begin[y]; k < line_begin[y + 1]; ++k)
      if (corners[k].node != std::uint32_t(-1))
        for (int d = 0; d < 4; ++d)
          if ((corners[k].edges & bit[d]) && !seen(k, y, d)) walk(k, y, d, corners[k].node);
  // Closed loops without a junction: start at their lowest-leftmost corner,
  // which is a turn (east and north edges).
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t k = line_begin[y]; k < line_begin[y + 1]; ++k) {
      const Line_corner& c = corners[k];
      if (c.x < w && (c.edges & east) && (c.edges & north) && !(c.seen & (east | north)) && degree(c.edges) == 2) {
        const std::uint32_t first = std::uint32_t(b.nodes.size());
        b.nodes.push_back({long(c.x), long(y)});
        b.junction.push_back(0);
        walk(k, y, 0, first);
      }
    }
  return b;
}

} // namespace mesh_image
} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_MESH_IMAGE_PIXEL_BOUNDARIES_H
