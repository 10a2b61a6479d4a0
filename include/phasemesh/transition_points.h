// phasemesh/transition_points.h -- where a segment crosses from one pixel
// category into another (reference/oof2-method.md section 1.6, OOF2 2.3's
// segmentPixels and getSegmentSections; the paper's transition points).
//
// segment_sections(p, q, runs, minlength, gt) splits the segment p -> q into
// sections of one category each:
// 1. The segment is walked through the pixels it crosses; consecutive pieces
//    of one category form a section, whose ends are exact crossings of the
//    segment with pixel lines (exact rationals under Epeck). A segment lying
//    on a pixel line reads the pixels on its left (inside the
//    counter-clockwise element that has p -> q as an edge), so the result
//    depends on the direction for such segments, as in OOF2.
// 2. Stair steps: a run of three or more consecutive sections, each within
//    one pixel step (|du| <= 1 and |dv| <= 1) and alternating between two
//    categories, is a segment running along a jagged (staircase) boundary; it
//    becomes one section of the step category, the category on the left of
//    the staircase (read half a pixel to the left of the run's middle).
// 3. Short sections, shorter than `minlength` pixels: a run of consecutive
//    short sections joins the long section before it if its dominant
//    category (longest in the run, ties to the lowest) is that one's, else
//    the one after it if it is that one's; if it matches neither and is
//    shorter than minlength in all it is split at its middle between the two
//    neighbours; otherwise it stays, as one section of its dominant category.
// Steps 2 and 3 decide on lengths in double precision; the points stay exact.
// This is phasemesh's reading of OOF2 2.3's rules (its source text for the
// stair-step rule is not public in full); minlength = 0 skips step 3.
//
// transition_points(...) returns the interior section ends, from p to q.
// segment_homogeneity(p, q, runs, gt) is OOF2's edgeHomogeneity: the longest
// total length of one category over the segment's length, the smaller of the
// two directions, with its dominant category.
#ifndef PHASEMESH_TRANSITION_POINTS_H
#define PHASEMESH_TRANSITION_POINTS_H

#include <phasemesh/category_runs.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/internal/pixel_geometry_types.h>
#include <phasemesh/internal/segment_walk.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <vector>

namespace phasemesh {

/// A part of a segment inside pixels of one category.
template <class Point>
struct Segment_section {
  Point start;
  Point end;
  std::size_t category;
};

/// The homogeneity of a segment and its dominant category.
struct Segment_homogeneity {
  double homogeneity = 1;
  std::size_t category = 0;
};

namespace internal {

template <class NT>
struct Pixel_section {
  Pixel_point<NT> start, end;
  std::size_t category;
  double length() const {
    const double du = CGAL::to_double(end.u - start.u), dv = CGAL::to_double(end.v - start.v);
    return std::sqrt(du * du + dv * dv);
  }
  bool within_one_step() const {
    const NT du = end.u > start.u ? NT(end.u - start.u) : NT(start.u - end.u);
    const NT dv = end.v > start.v ? NT(end.v - start.v) : NT(start.v - end.v);
    return du <= NT(1) && dv <= NT(1);
  }
};

template <class NT>
std::size_t clamped_category(const Category_runs& runs, long i, long j) {
  i = std::clamp(i, 0L, long(runs.width()) - 1);
  j = std::clamp(j, 0L, long(runs.height()) - 1);
  return runs.category(std::size_t(i), std::size_t(j));
}

/// The sections of a -> b before any merging: the walk's pieces, consecutive
/// pieces of one category joined. Pixel (i, j) of the walk is pixel
/// (i + ou, j + ov) of the image.
template <class NT>
std::vector<Pixel_section<NT>> raw_sections(const Pixel_point<NT>& a, const Pixel_point<NT>& b,
                                            const Category_runs& runs, long ou, long ov) {
  std::vector<Pixel_section<NT>> sections;
  walk_segment(a, b, [&](long i, long j, const Pixel_point<NT>& from, const Pixel_point<NT>& to) {
    const std::size_t c = clamped_category<NT>(runs, i + ou, j + ov);
    if (!sections.empty() && sections.back().category == c) sections.back().end = to;
    else sections.push_back({from, to, c});
  });
  if (sections.empty()) // p == q
    sections.push_back({a, b, clamped_category<NT>(runs, floor_to_long(a.u) + ou, floor_to_long(a.v) + ov)});
  return sections;
}

template <class NT>
void merge_equal_neighbours(std::vector<Pixel_section<NT>>& s) {
  std::vector<Pixel_section<NT>> out;
  for (const auto& x : s) {
    if (!out.empty() && out.back().category == x.category) out.back().end = x.end;
    else out.push_back(x);
  }
  s.swap(out);
}

template <class NT>
void merge_stair_steps(std::vector<Pixel_section<NT>>& s, const Pixel_point<NT>& a,
                       const Pixel_point<NT>& b, const Category_runs& runs) {
  if (s.size() <= 2 || a.u == b.u || a.v == b.v) return;
  const double du = CGAL::to_double(b.u - a.u), dv = CGAL::to_double(b.v - a.v);
  const double norm = std::sqrt(du * du + dv * dv);
  std::vector<Pixel_section<NT>> out;
  std::size_t k = 0;
  while (k < s.size()) {
    std::size_t end = k;
    if (s[k].within_one_step()) {
      end = k + 1;
      while (end < s.size() && s[end].within_one_step() &&
             (end < k + 2 ? true : s[end].category == s[end - 2].category))
        ++end;
      // [k, end) alternates between s[k] and s[k + 1]'s categories
    }
    if (end - k >= 3) {
      const Pixel_point<NT>& from = s[k].start;
      const Pixel_point<NT>& to = s[end - 1].end;
      const double mu = (CGAL::to_double(from.u) + CGAL::to_double(to.u)) / 2 - 0.5 * dv / norm;
      const double mv = (CGAL::to_double(from.v) + CGAL::to_double(to.v)) / 2 + 0.5 * du / norm;
      std::size_t step = clamped_category<NT>(runs, long(std::floor(mu)), long(std::floor(mv)));
      if (step != s[k].category && step != s[k + 1].category) {
        double first = 0, second = 0;
        for (std::size_t m = k; m < end; ++m)
          (s[m].category == s[k].category ? first : second) += s[m].length();
        step = first >= second ? s[k].category : s[k + 1].category;
      }
      out.push_back({from, to, step});
      k = end;
    } else {
      out.push_back(s[k]);
      ++k;
    }
  }
  s.swap(out);
  merge_equal_neighbours(s);
}

template <class NT>
void merge_short_sections(std::vector<Pixel_section<NT>>& s, double minlength) {
  if (!(minlength > 0)) return;
  std::vector<Pixel_section<NT>> out;
  std::size_t k = 0;
  while (k < s.size()) {
    if (s[k].length() >= minlength) {
      out.push_back(s[k]);
      ++k;
      continue;
    }
    std::size_t end = k;
    std::map<std::size_t, double> lengths;
    double total = 0;
    while (end < s.size() && s[end].length() < minlength) {
      lengths[s[end].category] += s[end].length();
      total += s[end].length();
      ++end;
    }
    std::size_t dominant = lengths.begin()->first;
    for (const auto& [c, l] : lengths)
      if (l > lengths[dominant]) dominant = c;
    const bool has_prev = !out.empty(), has_next = end < s.size();
    const Pixel_point<NT> from = s[k].start, to = s[end - 1].end;
    if (has_prev && out.back().category == dominant) {
      out.back().end = to;
    } else if (has_next && s[end].category == dominant) {
      s[end].start = from;
    } else if (total < minlength && has_prev && has_next) {
      const Pixel_point<NT> middle{NT((from.u + to.u) / NT(2)), NT((from.v + to.v) / NT(2))};
      out.back().end = middle;
      s[end].start = middle;
    } else if (total < minlength && (has_prev || has_next)) {
      if (has_prev) out.back().end = to;
      else s[end].start = from;
    } else {
      out.push_back({from, to, dominant});
    }
    k = end;
  }
  s.swap(out);
  merge_equal_neighbours(s);
}

template <class NT, class Point, class GeomTraits>
std::vector<Pixel_section<NT>> pixel_sections(const Point& p, const Point& q, const Category_runs& runs,
                                              double minlength, const GeomTraits& gt,
                                              Pixel_point<NT>& origin) {
  auto x = gt.compute_x_2_object();
  auto y = gt.compute_y_2_object();
  const Domain& d = runs.domain();
  const NT dx = NT(d.width) / NT(double(d.pixels_x)), dy = NT(d.height) / NT(double(d.pixels_y));
  Pixel_point<NT> a{NT(exact_value(x(p))) / dx, NT(exact_value(y(p))) / dy};
  Pixel_point<NT> b{NT(exact_value(x(q))) / dx, NT(exact_value(y(q))) / dy};
  // An integer shift keeps doubles precise; it moves no pixel line.
  origin = {NT(floor_to_long((std::min)(a.u, b.u))), NT(floor_to_long((std::min)(a.v, b.v)))};
  a = {NT(a.u - origin.u), NT(a.v - origin.v)};
  b = {NT(b.u - origin.u), NT(b.v - origin.v)};
  std::vector<Pixel_section<NT>> s =
      raw_sections(a, b, runs, floor_to_long(origin.u), floor_to_long(origin.v));
  // The stair-step and short-section rules read categories in absolute pixels.
  for (auto& section : s) {
    section.start = {NT(section.start.u + origin.u), NT(section.start.v + origin.v)};
    section.end = {NT(section.end.u + origin.u), NT(section.end.v + origin.v)};
  }
  const Pixel_point<NT> a_abs{NT(a.u + origin.u), NT(a.v + origin.v)};
  const Pixel_point<NT> b_abs{NT(b.u + origin.u), NT(b.v + origin.v)};
  merge_stair_steps(s, a_abs, b_abs, runs);
  merge_short_sections(s, minlength);
  return s;
}

} // namespace internal

/// The sections of the segment p -> q (see the file comment). `minlength` is
/// in pixel units. Throws Invalid_parameter if minlength is negative or not
/// finite.
template <class Point, class GeomTraits>
std::vector<Segment_section<Point>> segment_sections(const Point& p, const Point& q,
                                                     const Category_runs& runs, double minlength,
                                                     const GeomTraits& gt) {
  using FT = typename GeomTraits::FT;
  using NT = internal::Exact_value_type<FT>;
  if (!(minlength >= 0) || !std::isfinite(minlength))
    throw Invalid_parameter("minlength must be a finite number >= 0 (in pixels)");
  internal::Pixel_point<NT> origin;
  const auto sections = internal::pixel_sections<NT>(p, q, runs, minlength, gt, origin);
  const Domain& d = runs.domain();
  const NT dx = NT(d.width) / NT(double(d.pixels_x)), dy = NT(d.height) / NT(double(d.pixels_y));
  auto point = gt.construct_point_2_object();
  auto physical = [&](const internal::Pixel_point<NT>& c) {
    return point(FT(NT(c.u * dx)), FT(NT(c.v * dy)));
  };
  std::vector<Segment_section<Point>> result;
  for (std::size_t k = 0; k < sections.size(); ++k)
    result.push_back({k == 0 ? p : physical(sections[k].start),
                      k + 1 == sections.size() ? q : physical(sections[k].end),
                      sections[k].category});
  return result;
}

/// The transition points of p -> q: the interior ends of its sections.
template <class Point, class GeomTraits>
std::vector<Point> transition_points(const Point& p, const Point& q, const Category_runs& runs,
                                     double minlength, const GeomTraits& gt) {
  const auto sections = segment_sections(p, q, runs, minlength, gt);
  std::vector<Point> points;
  for (std::size_t k = 0; k + 1 < sections.size(); ++k) points.push_back(sections[k].end);
  return points;
}

/// OOF2's segment homogeneity (see the file comment).
template <class Point, class GeomTraits>
Segment_homogeneity segment_homogeneity(const Point& p, const Point& q, const Category_runs& runs,
                                        const GeomTraits& gt) {
  using NT = internal::Exact_value_type<typename GeomTraits::FT>;
  Segment_homogeneity result;
  result.homogeneity = 2;
  for (int direction = 0; direction < 2; ++direction) {
    internal::Pixel_point<NT> origin;
    const auto s = direction == 0 ? internal::pixel_sections<NT>(p, q, runs, 0.0, gt, origin)
                                  : internal::pixel_sections<NT>(q, p, runs, 0.0, gt, origin);
    std::map<std::size_t, double> lengths;
    double total = 0;
    for (const auto& section : s) {
      lengths[section.category] += section.length();
      total += section.length();
    }
    std::size_t dominant = lengths.begin()->first;
    for (const auto& [c, l] : lengths)
      if (l > lengths[dominant]) dominant = c;
    const double h = total > 0 ? lengths[dominant] / total : 1.0;
    if (h < result.homogeneity) {
      result.homogeneity = h;
      result.category = dominant;
    }
  }
  return result;
}

} // namespace phasemesh

#endif // PHASEMESH_TRANSITION_POINTS_H
