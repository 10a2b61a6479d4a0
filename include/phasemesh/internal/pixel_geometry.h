// phasemesh/internal/pixel_geometry.h -- the worker behind category_areas():
// exact category areas of a convex polygon over the pixel grid, at a cost that
// grows with the polygon's perimeter in pixels plus the runs it crosses. Not
// documented API.
//
// Method. Work in pixel coordinates (u, v) = (x / dx, y / dy), shifted by an
// integer offset so that the polygon starts near the origin (for the
// precision of doubles; shifting changes no closed-contour integral). The area
// of the part of polygon P inside the pixels of category c is the contour
// integral of u dv around P n R_c. That contour consists of
//  (a) the pieces of P's boundary that lie in pixels of category c, and
//  (b) the pieces of vertical pixel lines inside P that separate category c
//      from another one (horizontal pixel lines have dv = 0 and add nothing).
// For (a) every edge of P is walked through the pixels it crosses (exact
// crossings with pixel lines, phasemesh/internal/segment_walk.h); a piece from (u0, v0) to (u1, v1) in pixel
// (i, j) adds (u0 + u1) / 2 * (v1 - v0) to the category of (i, j). A piece
// lying on a vertical pixel line belongs to the pixel on the polygon's side:
// the column to the left when going up, to the right when going down.
// For (b), in each pixel row j the vertical line u = L strictly inside P
// covers a length len of the row; it adds +L len to the category on its left
// and -L len to the one on its right when they differ. Lines that cover the
// whole row are a contiguous range (P is convex); there only the run
// boundaries of the row contribute, read from Category_runs. The other lines
// of the row are near P's boundary, so their number is bounded by the
// boundary's length.
// Cost: O(perimeter in pixels + runs crossed), each step a few arithmetic
// operations and a binary search in one row of runs.
#ifndef PHASEMESH_INTERNAL_PIXEL_GEOMETRY_H
#define PHASEMESH_INTERNAL_PIXEL_GEOMETRY_H

#include <phasemesh/assertions.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/internal/pixel_geometry_types.h>
#include <phasemesh/internal/segment_walk.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

/// Per-category sums, kept as a small vector sorted by category.
template <class NT>
class Category_sums {
public:
  void add(std::uint32_t category, const NT& value) {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), category,
                               [](const auto& e, std::uint32_t c) { return e.first < c; });
    if (it == entries_.end() || it->first != category)
      it = entries_.insert(it, {category, NT(0)});
    it->second += value;
  }
  const std::vector<std::pair<std::uint32_t, NT>>& entries() const { return entries_; }
  void clear() { entries_.clear(); }

private:
  std::vector<std::pair<std::uint32_t, NT>> entries_;
};

/// A convex polygon (3 or 4 corners, counter-clockwise) in pixel coordinates
/// relative to the pixel (i0, j0).
template <class NT>
struct Pixel_polygon {
  Pixel_point<NT> p[4]{};
  std::size_t n = 0;
  long i0 = 0, j0 = 0;
  NT umin{0}, umax{0}, vmin{0}, vmax{0};

  void bound() {
    umin = umax = p[0].u;
    vmin = vmax = p[0].v;
    for (std::size_t k = 1; k < n; ++k) {
      umin = (std::min)(umin, p[k].u);
      umax = (std::max)(umax, p[k].u);
      vmin = (std::min)(vmin, p[k].v);
      vmax = (std::max)(vmax, p[k].v);
    }
  }

  /// The u-interval where the line v = const meets the polygon.
  bool horizontal_section(const NT& v, NT& lo, NT& hi) const {
    return section(v, lo, hi, &Pixel_point<NT>::v, &Pixel_point<NT>::u);
  }
  /// The v-interval where the line u = const meets the polygon.
  bool vertical_section(const NT& u, NT& lo, NT& hi) const {
    return section(u, lo, hi, &Pixel_point<NT>::u, &Pixel_point<NT>::v);
  }

private:
  bool section(const NT& level, NT& lo, NT& hi, NT Pixel_point<NT>::*along,
               NT Pixel_point<NT>::*across) const {
    bool found = false;
    auto take = [&](const NT& x) {
      if (!found) {
        lo = hi = x;
        found = true;
      } else {
        lo = (std::min)(lo, x);
        hi = (std::max)(hi, x);
      }
    };
    for (std::size_t k = 0; k < n; ++k) {
      const Pixel_point<NT>& a = p[k];
      const Pixel_point<NT>& b = p[(k + 1) % n];
      const NT& a1 = a.*along;
      const NT& b1 = b.*along;
      if (a1 == level) take(a.*across);
      if ((a1 < level && level < b1) || (b1 < level && level < a1))
        take(a.*across + (level - a1) * (b.*across - a.*across) / (b1 - a1));
    }
    return found;
  }
};

template <class NT>
class Category_area_worker {
public:
  Category_area_worker(const Pixel_polygon<NT>& polygon, const Category_runs& runs,
                       Category_sums<NT>& sums)
    : P_(polygon), runs_(runs), sums_(sums) {}

  void run() {
    for (std::size_t k = 0; k < P_.n; ++k) boundary_edge(P_.p[k], P_.p[(k + 1) % P_.n]);
    vertical_lines();
  }

private:
  std::uint32_t category(long i, long j) const {
    long gi = i + P_.i0, gj = j + P_.j0;
    gi = std::clamp(gi, 0L, long(runs_.width()) - 1);
    gj = std::clamp(gj, 0L, long(runs_.height()) - 1);
    return runs_.category(std::size_t(gi), std::size_t(gj));
  }

  // (a): the contour integral of u dv along one edge, split at pixel lines.
  void boundary_edge(const Pixel_point<NT>& a, const Pixel_point<NT>& b) {
    if (a.v == b.v) return; // dv = 0
    walk_segment(a, b, [this](long i, long j, const Pixel_point<NT>& from, const Pixel_point<NT>& to) {
      sums_.add(category(i, j), (from.u + to.u) * (to.v - from.v) / NT(2));
    });
  }

  void line_term(long L, long j, const NT& length) {
    const std::uint32_t left = category(L - 1, j), right = category(L, j);
    if (left == right) return;
    const NT value = NT(L) * length;
    sums_.add(left, value);
    sums_.add(right, -value);
  }

  // (b): the vertical pixel lines strictly inside the polygon.
  void vertical_lines() {
    const long L_first = floor_to_long(P_.umin) + 1;
    const long L_last = ceil_to_long(P_.umax) - 1;
    if (L_first > L_last) return;
    const long j_begin = floor_to_long(P_.vmin), j_end = ceil_to_long(P_.vmax);
    for (long j = j_begin; j < j_end; ++j) {
      const NT bottom(j), top(j + 1);
      NT lo0, hi0, lo1, hi1;
      const bool s0 = P_.horizontal_section(bottom, lo0, hi0);
      const bool s1 = P_.horizontal_section(top, lo1, hi1);
      // The u-extent of the polygon within the row.
      bool any = false;
      NT ext_lo, ext_hi;
      auto take = [&](const NT& lo, const NT& hi) {
        if (!any) {
          ext_lo = lo;
          ext_hi = hi;
          any = true;
        } else {
          ext_lo = (std::min)(ext_lo, lo);
          ext_hi = (std::max)(ext_hi, hi);
        }
      };
      if (s0) take(lo0, hi0);
      if (s1) take(lo1, hi1);
      for (std::size_t k = 0; k < P_.n; ++k)
        if (bottom < P_.p[k].v && P_.p[k].v < top) take(P_.p[k].u, P_.p[k].u);
      if (!any) continue;
      const long e_first = (std::max)(L_first, ceil_to_long(ext_lo));
      const long e_last = (std::min)(L_last, floor_to_long(ext_hi));
      if (e_first > e_last) continue;
      // Lines covering the whole row: inside both sections.
      long f_first = 1, f_last = 0;
      if (s0 && s1) {
        f_first = (std::max)(e_first, ceil_to_long((std::max)(lo0, lo1)));
        f_last = (std::min)(e_last, floor_to_long((std::min)(hi0, hi1)));
      }
      auto partial = [&](long L) {
        NT lo, hi;
        if (!P_.vertical_section(NT(L), lo, hi)) return;
        const NT length = (std::min)(hi, top) - (std::max)(lo, bottom);
        if (length > NT(0)) line_term(L, j, length);
      };
      if (f_first > f_last) {
        for (long L = e_first; L <= e_last; ++L) partial(L);
        continue;
      }
      for (long L = e_first; L < f_first; ++L) partial(L);
      for (long L = f_last + 1; L <= e_last; ++L) partial(L);
      full_lines(j, f_first, f_last);
    }
  }

  // Run boundaries of row j at the lines f_first..f_last (local), each
  // covering the whole row.
  void full_lines(long j, long f_first, long f_last) {
    const long gj = j + P_.j0;
    if (gj < 0 || gj >= long(runs_.height())) return;
    const long g_first = (std::max)(1L, f_first + P_.i0);
    const long g_last = (std::min)(long(runs_.width()) - 1, f_last + P_.i0);
    if (g_first > g_last) return;
    const auto [first, last] = runs_.runs_starting_in(std::size_t(gj), std::size_t(g_first),
                                                      std::size_t(g_last) + 1);
    for (const auto* run = first; run != last; ++run) {
      const NT value(long(run->start) - P_.i0);
      sums_.add((run - 1)->category, value);
      sums_.add(run->category, -value);
    }
  }

  const Pixel_polygon<NT>& P_;
  const Category_runs& runs_;
  Category_sums<NT>& sums_;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_PIXEL_GEOMETRY_H
