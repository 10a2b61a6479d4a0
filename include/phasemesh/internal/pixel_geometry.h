// phasemesh/internal/pixel_geometry.h -- the worker behind category_areas():
// exact category areas of a convex polygon over the pixel grid, at a cost that
// grows with the number of bands of pixel rows the polygon meets plus the runs
// of equal pixels it crosses. Not documented API.
//
// Method. Work in pixel coordinates (u, v) = (x / dx, y / dy), shifted by an
// integer offset so that the polygon starts near the origin (for the
// precision of doubles; shifting changes no closed-contour integral). The area
// of the part of polygon P inside the pixels of category c is the contour
// integral of u dv around P n R_c. That contour consists of
//  (a) the pieces of P's boundary that lie in pixels of category c, and
//  (b) the pieces of vertical pixel lines inside P that separate category c
//      from another one (horizontal pixel lines have dv = 0 and add nothing).
// For (a) a straight piece from (u0, v0) to (u1, v1) inside pixels of one
// category adds (u0 + u1) / 2 * (v1 - v0) to it, however many pixel columns it
// crosses; so each edge of P is cut only at the pixel rows and, within a row,
// at the run boundaries (Category_runs) it crosses, at exact crossings. An
// edge lying on a vertical pixel line belongs to the pixels on the polygon's
// side: the column to the left when going up, to the right when going down.
// For (b), in each pixel row j the vertical line u = L strictly inside P
// covers a length len of the row; it adds +L len to the category on its left
// and -L len to the one on its right. Only run boundaries separate different
// categories, so each row visits the run boundaries between its extreme
// lines: a line covering the whole row adds L, one near P's boundary L times
// its exact length inside the row.
// A "row" above is really a band: consecutive pixel rows that are the same
// within the columns of P's bounding box (Category_runs notes where
// neighbouring rows differ), measured as one tall row; a polygon spanning 200
// rows of a staircase that steps elsewhere meets a few bands, not 200 rows.
// Before all this, uniform_bounding_box() settles the common case of a
// polygon whose bounding box lies in one category: one shoelace area.
// Cost: O(bands + runs crossed), each step a few arithmetic operations; one
// binary search per band, a few comparisons per band of the image's rows
// that P spans.
#ifndef PHASEMESH_INTERNAL_PIXEL_GEOMETRY_H
#define PHASEMESH_INTERNAL_PIXEL_GEOMETRY_H

#include <phasemesh/assertions.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/internal/pixel_geometry_types.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

/// Per-category sums, kept sorted by category: in place for the first few
/// categories (an element rarely meets more), on the heap beyond.
template <class NT>
class Category_sums {
public:
  using Entry = std::pair<std::uint32_t, NT>;

  void add(std::uint32_t category, const NT& value) {
    Entry* first = data();
    Entry* last = first + size_;
    Entry* it = std::lower_bound(first, last, category, [](const Entry& e, std::uint32_t c) { return e.first < c; });
    if (it != last && it->first == category) {
      it->second += value;
      return;
    }
    const std::size_t at = std::size_t(it - first);
    if (size_ == in_place && heap_.empty()) heap_.assign(local_, local_ + in_place);
    if (size_ >= in_place) {
      heap_.insert(heap_.begin() + std::ptrdiff_t(at), Entry{category, value});
    } else {
      for (std::size_t k = size_; k > at; --k) local_[k] = local_[k - 1];
      local_[at] = Entry{category, value};
    }
    ++size_;
  }
  /// The (category, sum) pairs by increasing category.
  const Entry* begin() const { return data(); }
  const Entry* end() const { return data() + size_; }
  void clear() {
    size_ = 0;
    heap_.clear();
  }

private:
  static constexpr std::size_t in_place = 6;
  // The heap holds the entries once there were more than in_place of them.
  Entry* data() { return heap_.empty() ? local_ : heap_.data(); }
  const Entry* data() const { return heap_.empty() ? local_ : heap_.data(); }

  Entry local_[in_place];
  std::size_t size_ = 0;
  std::vector<Entry> heap_;
};

/// A convex polygon (3 or 4 corners, counter-clockwise) in pixel coordinates
/// relative to the pixel (i0, j0).
template <class NT>
struct Pixel_polygon {
  Pixel_point<NT> p[4]{};
  std::size_t n = 0;
  long i0 = 0, j0 = 0;
  NT umin{0}, umax{0}, vmin{0}, vmax{0};
  /// Edge k's du/dv and dv/du (0 where undefined), set by slopes().
  NT du_dv[4]{}, dv_du[4]{};

  /// The corner after corner k (`%` by a runtime n would be an integer
  /// division, and the sections run once per band).
  std::size_t next(std::size_t k) const { return k + 1 == n ? 0 : k + 1; }

  /// The polygon's area (shoelace formula, exact in NT).
  NT area() const {
    NT twice(0);
    for (std::size_t k = 0; k < n; ++k) {
      const Pixel_point<NT>& a = p[k];
      const Pixel_point<NT>& b = p[next(k)];
      twice += a.u * b.v - b.u * a.v;
    }
    return twice / NT(2);
  }

  /// Divides once what every section needs (after the last move of p).
  void slopes() {
    for (std::size_t k = 0; k < n; ++k) {
      const Pixel_point<NT>& a = p[k];
      const Pixel_point<NT>& b = p[next(k)];
      const NT du = b.u - a.u, dv = b.v - a.v;
      du_dv[k] = dv != NT(0) ? NT(du / dv) : NT(0);
      dv_du[k] = du != NT(0) ? NT(dv / du) : NT(0);
    }
  }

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
  /// Precondition: slopes() was called.
  bool horizontal_section(const NT& v, NT& lo, NT& hi) const {
    return section(v, lo, hi, &Pixel_point<NT>::v, &Pixel_point<NT>::u, du_dv);
  }
  /// The v-interval where the line u = const meets the polygon.
  bool vertical_section(const NT& u, NT& lo, NT& hi) const {
    return section(u, lo, hi, &Pixel_point<NT>::u, &Pixel_point<NT>::v, dv_du);
  }

private:
  bool section(const NT& level, NT& lo, NT& hi, NT Pixel_point<NT>::*along,
               NT Pixel_point<NT>::*across, const NT* slope) const {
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
      const Pixel_point<NT>& b = p[next(k)];
      const NT& a1 = a.*along;
      const NT& b1 = b.*along;
      if (a1 == level) take(a.*across);
      if ((a1 < level && level < b1) || (b1 < level && level < a1))
        take(a.*across + (level - a1) * slope[k]);
    }
    return found;
  }
};

/// The fast path for an element inside one category: if the pixels of the
/// polygon's bounding box all have one category, adds the polygon's area
/// (shoelace formula, exact in NT) to it and returns true. Costs one binary
/// search per pixel row of the box.
template <class NT>
bool uniform_bounding_box(const Pixel_polygon<NT>& P, const Category_runs& runs, Category_sums<NT>& sums) {
  const long w = long(runs.width()), h = long(runs.height());
  const long i_first = std::clamp(floor_to_long(P.umin) + P.i0, 0L, w - 1);
  const long i_last = std::clamp(ceil_to_long(P.umax) - 1 + P.i0, i_first, w - 1);
  const long j_first = std::clamp(floor_to_long(P.vmin) + P.j0, 0L, h - 1);
  const long j_last = std::clamp(ceil_to_long(P.vmax) - 1 + P.j0, j_first, h - 1);
  Category_runs::Category c = 0;
  if (!runs.uniform_box(std::size_t(i_first), std::size_t(i_last), std::size_t(j_first),
                        std::size_t(j_last), c))
    return false;
  sums.add(c, P.area());
  return true;
}

/// The bands of a polygon: image rows [g_lo, g_hi) cut where two
/// neighbouring rows differ within given columns
/// (Category_runs::for_each_change), so that each band has the pixels of its
/// first row there. A few cuts are kept in place, more on the heap.
class Column_bands {
public:
  void fill(const Category_runs& runs, long g_lo, long g_hi, long i_first, long i_last) {
    size_ = 0;
    at_ = 0;
    push_back(g_lo);
    runs.for_each_change(std::size_t(g_lo), std::size_t(g_hi), std::size_t(i_first), std::size_t(i_last),
                         [&](std::size_t j) {
                           push_back(long(j));
                           return true;
                         });
    if (g_hi > back()) push_back(g_hi);
  }
  /// Whether row gj lies in [g_lo, g_hi).
  bool covers(long gj) const { return gj >= (*this)[0] && gj < back(); }
  /// The band [first(gj), end(gj)) holding row gj. Precondition: covers(gj).
  long first(long gj) { return (*this)[band_of(gj)]; }
  long end(long gj) { return (*this)[band_of(gj) + 1]; }

private:
  void push_back(long row) {
    if (size_ < in_place) {
      first_[size_] = row;
    } else {
      if (size_ == in_place) more_.assign(first_, first_ + in_place);
      more_.push_back(row);
    }
    ++size_;
  }
  long operator[](std::size_t k) const { return size_ <= in_place ? first_[k] : more_[k]; }
  long back() const { return (*this)[size_ - 1]; }
  // k with cut k <= gj < cut k + 1; the walks go band by band, so the search
  // starts from the last answer.
  std::size_t band_of(long gj) {
    while ((*this)[at_] > gj) --at_;
    while ((*this)[at_ + 1] <= gj) ++at_;
    return at_;
  }

  static constexpr std::size_t in_place = 32;
  long first_[in_place];
  std::vector<long> more_;
  std::size_t size_ = 0, at_ = 0;
};

template <class NT>
class Category_area_worker {
public:
  Category_area_worker(const Pixel_polygon<NT>& polygon, const Category_runs& runs,
                       Category_sums<NT>& sums)
    : P_(polygon), runs_(runs), sums_(sums) {}

  void run() {
    // The polygon's bands: within its bounding box's columns (and one more on
    // each side, where an edge on a pixel line looks) every band has the
    // pixels of its first row.
    fill_bands(P_.vmin, P_.vmax, P_.umin - NT(1), P_.umax + NT(1));
    for (std::size_t k = 0; k < P_.n; ++k) boundary_edge(P_.p[k], P_.p[P_.next(k)]);
    flush();
    vertical_lines();
  }

private:
  using Run = Category_runs::Run;

  // bands_: the local rows [v0, v1) of the image cut where they differ within
  // the local columns [u0, u1) (clamped to the image).
  void fill_bands(const NT& v0, const NT& v1, const NT& u0, const NT& u1) {
    const long w = long(runs_.width()), h = long(runs_.height());
    const long g_lo = std::clamp(floor_to_long(v0) + P_.j0, 0L, h);
    const long g_hi = std::clamp(ceil_to_long(v1) + P_.j0, g_lo, h);
    const long i_first = std::clamp(floor_to_long(u0) + P_.i0, 0L, w - 1);
    const long i_last = std::clamp(ceil_to_long(u1) - 1 + P_.i0, i_first, w - 1);
    bands_.fill(runs_, g_lo, g_hi, i_first, i_last);
  }

  // The band around local row j: [band_first, band_end) (rows outside the
  // image, or outside the bands' rows, are bands of one row).
  long band_end(long j) {
    const long gj = j + P_.j0;
    return bands_.covers(gj) ? bands_.end(gj) - P_.j0 : j + 1;
  }
  long band_first(long j) {
    const long gj = j + P_.j0;
    return bands_.covers(gj) ? bands_.first(gj) - P_.j0 : j;
  }

  // The category of local pixel (i, j), clamped to the image. Remembers the
  // run of the last lookup: the boundary walk moves one pixel at a time, so
  // most lookups stay in that run or step to its neighbour.
  const Run* run_at(long i, long j) {
    long gi = i + P_.i0, gj = j + P_.j0;
    gi = std::clamp(gi, 0L, long(runs_.width()) - 1);
    gj = std::clamp(gj, 0L, long(runs_.height()) - 1);
    const std::uint32_t column = std::uint32_t(gi);
    if (gj != cursor_row_) {
      cursor_row_ = gj;
      std::tie(row_first_, row_last_) = runs_.row(std::size_t(gj));
      cursor_ = std::upper_bound(row_first_, row_last_, column,
                                 [](std::uint32_t c, const Run& run) { return c < run.start; }) - 1;
      return cursor_;
    }
    while (cursor_->start > column) --cursor_;
    while (cursor_ + 1 != row_last_ && (cursor_ + 1)->start <= column) ++cursor_;
    return cursor_;
  }

  // Boundary pieces are summed per category while the category stays the
  // same, and added to sums_ (halved) when it changes.
  void add_piece(std::uint32_t c, const NT& twice_value) {
    if (pending_ && c == pending_category_) {
      pending_value_ += twice_value;
      return;
    }
    flush();
    pending_ = true;
    pending_category_ = c;
    pending_value_ = twice_value;
  }
  void flush() {
    if (pending_) sums_.add(pending_category_, pending_value_ / NT(2));
    pending_ = false;
  }

  // (a): the contour integral of u dv along one edge. A straight piece in
  // pixels of one category adds (u0 + u1) / 2 (v1 - v0) whatever pixel lines
  // it crosses, so the edge is split only where its category can change: at
  // the pixel rows, and within a row at the run boundaries it crosses.
  void boundary_edge(const Pixel_point<NT>& a, const Pixel_point<NT>& b) {
    if (a.v == b.v) return; // dv = 0
    const bool up = b.v > a.v;
    const NT du = b.u - a.u;
    // The rows of the first and the last piece (a row [j, j + 1] holds the
    // pieces leaving its bottom line going up and its top line going down).
    // A band of identical rows is crossed as one row: it ends at `line`.
    long j = up ? floor_to_long(a.v) : ceil_to_long(a.v) - 1;
    const long j_last = up ? ceil_to_long(b.v) - 1 : floor_to_long(b.v);
    long line = 0;
    auto band = [&] {
      line = up ? band_end(j) : band_first(j);
      return up ? j_last < line : j_last >= line; // the last band?
    };
    auto next_band = [&] { j = up ? line : line - 1; };
    if (du == NT(0)) {
      // Vertical: on a column line, the column on the left of the direction
      // of travel (inside the counter-clockwise polygon).
      long column = floor_to_long(a.u);
      if (up && NT(column) == a.u) --column;
      NT from = a.v;
      for (;; next_band()) {
        const bool last = band();
        const NT to = last ? b.v : NT(line);
        add_piece(run_at(column, j)->category, (a.u + a.u) * (to - from));
        if (last) return;
        from = to;
      }
    }
    const NT du_dv = du / (b.v - a.v), dv_du = (b.v - a.v) / du;
    const bool right = du > NT(0);
    Pixel_point<NT> from = a;
    for (;; next_band()) {
      const bool last = band();
      Pixel_point<NT> to = b;
      if (!last) {
        to.v = NT(line);
        to.u = a.u + (to.v - a.v) * du_dv;
      }
      // The run of the row's first piece, then the run boundaries strictly
      // between the row's entry and exit.
      const Run* run = run_at(right ? floor_to_long(from.u) : ceil_to_long(from.u) - 1, j);
      for (;;) {
        long boundary;
        if (right) {
          if (run + 1 == row_last_) break;
          boundary = long((run + 1)->start) - P_.i0;
          if (!(NT(boundary) < to.u)) break;
        } else {
          if (run == row_first_) break;
          boundary = long(run->start) - P_.i0;
          if (!(NT(boundary) > to.u)) break;
        }
        const Pixel_point<NT> cut{NT(boundary), a.v + (NT(boundary) - a.u) * dv_du};
        add_piece(run->category, (from.u + cut.u) * (cut.v - from.v));
        from = cut;
        run += right ? 1 : -1;
      }
      add_piece(run->category, (from.u + to.u) * (to.v - from.v));
      if (last) return;
      from = to;
    }
  }

  // (b): the vertical pixel lines strictly inside the polygon. Only the
  // lines that separate two runs of a row contribute, so each row visits the
  // run boundaries between its extreme lines (the runs are maximal, so the
  // categories on the two sides of a run boundary always differ).
  void vertical_lines() {
    const long L_first = floor_to_long(P_.umin) + 1;
    const long L_last = ceil_to_long(P_.umax) - 1;
    if (L_first > L_last) return;
    const long j_begin = floor_to_long(P_.vmin), j_end = ceil_to_long(P_.vmax);
    // The section at the bottom of row j is the one at the top of row j - 1.
    NT lo1(0), hi1(0);
    bool s1 = P_.horizontal_section(NT(j_begin), lo1, hi1);
    for (long j = j_begin, next = 0; j < j_end; j = next) {
      // A band of identical rows is measured as one tall row.
      next = (std::min)(j_end, band_end(j));
      const NT bottom(j), top(next);
      const NT lo0 = lo1, hi0 = hi1;
      const bool s0 = s1;
      s1 = P_.horizontal_section(top, lo1, hi1);
      const long gj = j + P_.j0;
      if (gj < 0 || gj >= long(runs_.height())) continue;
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
      // The run boundaries at the lines e_first..e_last (global columns
      // 1..width-1: the image's sides separate nothing).
      const long g_first = (std::max)(1L, e_first + P_.i0);
      const long g_last = (std::min)(long(runs_.width()) - 1, e_last + P_.i0);
      if (g_first > g_last) continue;
      // The run holding column g_first - 1; the boundaries follow it.
      const Run* first = run_at(g_first - 1 - P_.i0, j) + 1;
      if (first == row_last_ || long(first->start) > g_last) continue;
      // Lines covering the whole row: inside both sections.
      long f_first = 1, f_last = 0;
      if (s0 && s1) {
        f_first = ceil_to_long((std::max)(lo0, lo1));
        f_last = floor_to_long((std::min)(hi0, hi1));
      }
      for (const Run* run = first; run != row_last_ && long(run->start) <= g_last; ++run) {
        const long L = long(run->start) - P_.i0;
        NT value(L * (next - j));
        if (L < f_first || L > f_last) {
          value = NT(L);
          NT lo, hi;
          if (!P_.vertical_section(value, lo, hi)) continue;
          const NT length = (std::min)(hi, top) - (std::max)(lo, bottom);
          if (!(length > NT(0))) continue;
          value *= length;
        }
        sums_.add((run - 1)->category, value);
        sums_.add(run->category, -value);
      }
    }
  }

  const Pixel_polygon<NT>& P_;
  const Category_runs& runs_;
  Category_sums<NT>& sums_;
  Column_bands bands_;
  long cursor_row_ = -1;
  const Run* row_first_ = nullptr;
  const Run* row_last_ = nullptr;
  const Run* cursor_ = nullptr;
  bool pending_ = false;
  std::uint32_t pending_category_ = 0;
  NT pending_value_{0};
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_PIXEL_GEOMETRY_H
