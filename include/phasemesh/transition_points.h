// phasemesh/transition_points.h -- where a segment crosses from one pixel
// category into another (OOF2 2.3's segmentPixels, getInitialCat,
// getSegmentSections and segmentCats; doc/method.md section 1.6 and,
// doc/method.md section 1.6 (its steps numbered 10.3-10.7 below, as in OOF2's rule notes); the paper's
// transition points).
//
// segment_sections(p, q, runs, minlength, gt) splits the directed segment
// p -> q into sections of one category each, as OOF2 does:
// 1. Pixels under the segment (10.3): the 4-connected pixel list, with an
//    endpoint on a pixel line taken in the pixel the segment heads into, and
//    a segment lying on a pixel line reading the layer on its left (inside
//    the counter-clockwise element that has p -> q as an edge) -- so sections
//    depend on the direction for such segments.
// 2. The start category (10.4), then one section per category change, ending
//    at the exact crossing with the pixel edge between the two pixels (10.5);
//    each section also records its step category (the side of a stair step).
// 3. Stair steps (10.6): runs of sections alternating between two categories
//    with unit risers or treads, as OOF2 recognises them, become one section
//    of the first one's step category.
// 4. Short sections (10.7), shorter than `minlength` pixels, are absorbed
//    into their neighbours, split between them, or kept as one section of
//    their dominant category, by OOF2's table.
// Points are computed in the kernel's exact number type under Epeck (exact
// rationals) and in doubles otherwise, where every step is OOF2's; lengths
// (square roots) are doubles.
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

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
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

/// A section in pixel coordinates, with OOF2's step category (-1: none).
template <class NT>
struct Pixel_section {
  Pixel_point<NT> start, end;
  long category;
  long step_category;
  double length() const {
    const double du = CGAL::to_double(end.u - start.u), dv = CGAL::to_double(end.v - start.v);
    return std::sqrt(du * du + dv * dv);
  }
};

struct Pixel_index {
  long i, j;
  friend bool operator==(const Pixel_index& a, const Pixel_index& b) { return a.i == b.i && a.j == b.j; }
  friend bool operator!=(const Pixel_index& a, const Pixel_index& b) { return !(a == b); }
};

template <class NT>
bool is_integer(const NT& x) {
  return NT(floor_to_long(x)) == x;
}

/// x truncated toward zero (C++'s int conversion).
template <class NT>
long truncate_to_long(const NT& x) {
  const long f = floor_to_long(x);
  return (x < NT(0) && NT(f) != x) ? f + 1 : f;
}

/// OOF2's segmentPixels (rules 10.3): the pixels under q0 -> q1, and whether
/// the list runs from q1 to q0.
template <class NT>
std::vector<Pixel_index> segment_pixels(const Pixel_point<NT>& q0_in, const Pixel_point<NT>& q1_in,
                                        long nx, long ny, bool& flipped) {
  Pixel_point<NT> q0 = q0_in, q1 = q1_in;
  Pixel_index i0{floor_to_long(q0.u), floor_to_long(q0.v)};
  Pixel_index i1{floor_to_long(q1.u), floor_to_long(q1.v)};
  if (NT(i0.i) == q0.u && i1.i < i0.i) --i0.i;
  if (NT(i1.i) == q1.u && i0.i < i1.i) --i1.i;
  if (NT(i0.j) == q0.v && i1.j < i0.j) --i0.j;
  if (NT(i1.j) == q1.v && i0.j < i1.j) --i1.j;
  auto clamp = [](long& k, long n) {
    if (k == n) --k;
    if (k < 0) k = 0;
  };
  clamp(i0.i, nx); clamp(i1.i, nx); clamp(i0.j, ny); clamp(i1.j, ny);
  if (q0.v == q1.v && q0.v == NT(i0.j) && q0.u > q1.u) {
    if (i0.j >= 1) --i0.j;
    if (i1.j >= 1) --i1.j;
  }
  if (q0.u == q1.u && q0.u == NT(i0.i) && q0.v < q1.v) {
    if (i0.i >= 1) --i0.i;
    if (i1.i >= 1) --i1.i;
  }
  flipped = false;
  std::vector<Pixel_index> pixels;
  const long di = i1.i - i0.i, dj = i1.j - i0.j;
  if (di == 0 && dj == 0) return {i0};
  if (di == 0) {
    for (long j = (std::min)(i0.j, i1.j); j <= (std::max)(i0.j, i1.j); ++j) pixels.push_back({i0.i, j});
    flipped = i1.j < i0.j;
    return pixels;
  }
  if (dj == 0) {
    for (long i = (std::min)(i0.i, i1.i); i <= (std::max)(i0.i, i1.i); ++i) pixels.push_back({i, i0.j});
    flipped = i1.i < i0.i;
    return pixels;
  }
  const NT span_u = q1.u > q0.u ? NT(q1.u - q0.u) : NT(q0.u - q1.u);
  const NT span_v = q1.v > q0.v ? NT(q1.v - q0.v) : NT(q0.v - q1.v);
  const bool along_u = span_u >= span_v;
  if ((along_u && i0.i > i1.i) || (!along_u && i0.j > i1.j)) {
    std::swap(i0, i1);
    std::swap(q0, q1);
    flipped = true;
  }
  pixels.push_back(i0);
  if (along_u) {
    const NT slope = (q1.v - q0.v) / (q1.u - q0.u);
    long last = i0.j;
    for (long i = i0.i + 1; i <= i1.i; ++i) {
      const long j = floor_to_long(NT(q0.v + slope * (NT(i) - q0.u)));
      if (j >= 0 && j < ny) {
        if (j != last) pixels.push_back({i - 1, j});
        pixels.push_back({i, j});
      }
      last = j;
    }
  } else {
    const NT slope = (q1.u - q0.u) / (q1.v - q0.v);
    long last = i0.i;
    for (long j = i0.j + 1; j <= i1.j; ++j) {
      const long i = floor_to_long(NT(q0.u + slope * (NT(j) - q0.v)));
      if (i >= 0 && i < nx) {
        if (i != last) pixels.push_back({i, j - 1});
        pixels.push_back({i, j});
      }
      last = i;
    }
  }
  if (pixels.back() != i1) pixels.push_back(i1);
  return pixels;
}

/// OOF2's getInitialCat (rules 10.4).
template <class NT>
long initial_category(const Pixel_point<NT>& q0, const Pixel_point<NT>& q1, const Category_runs& runs) {
  NT x0 = q0.u, y0 = q0.v;
  const NT half(0.5);
  if (is_integer(x0) && (x0 > q1.u || (x0 == q1.u && y0 < q1.v))) x0 -= half;
  if (is_integer(y0) && (y0 >= q1.v || (y0 == q1.v && x0 > q1.u))) y0 -= half;
  if (x0 >= NT(double(runs.width()))) x0 -= NT(1);
  if (y0 >= NT(double(runs.height()))) y0 -= NT(1);
  const long i = std::clamp(truncate_to_long(x0), 0L, long(runs.width()) - 1);
  const long j = std::clamp(truncate_to_long(y0), 0L, long(runs.height()) - 1);
  return long(runs.category(std::size_t(i), std::size_t(j)));
}

/// The raw sections of q0 -> q1 (rules 10.5), and the pixel list's first and
/// last pixels.
template <class NT>
std::vector<Pixel_section<NT>> raw_sections(const Pixel_point<NT>& q0, const Pixel_point<NT>& q1,
                                            const Category_runs& runs, Pixel_index& first_pixel,
                                            Pixel_index& last_pixel) {
  bool flipped = false;
  std::vector<Pixel_index> pixels = segment_pixels(q0, q1, long(runs.width()), long(runs.height()), flipped);
  first_pixel = pixels.front();
  last_pixel = pixels.back();
  if (flipped) std::reverse(pixels.begin(), pixels.end());
  auto category = [&](const Pixel_index& p) {
    return long(runs.category(std::size_t(std::clamp(p.i, 0L, long(runs.width()) - 1)),
                              std::size_t(std::clamp(p.j, 0L, long(runs.height()) - 1))));
  };
  const bool vertical = q0.u == q1.u;
  const NT zero(0);
  const NT slope = vertical ? zero : NT((q1.v - q0.v) / (q1.u - q0.u));
  const bool rising = slope > zero;
  std::vector<Pixel_section<NT>> sections;
  Pixel_index prev = pixels.front();
  long prev_category = initial_category(q0, q1, runs);
  Pixel_point<NT> current = q0;
  long step = -1;
  for (std::size_t k = 1; k < pixels.size(); ++k) {
    const Pixel_index& p = pixels[k];
    const long c = category(p);
    if (c != prev_category) {
      const long di = p.i - prev.i, dj = p.j - prev.j;
      Pixel_point<NT> t;
      if (di != 0) { // a move along u: the crossing is on the column line between
        const NT line(double(di > 0 ? p.i : prev.i));
        t = {line, NT(q0.v + slope * (line - q0.u))};
        step = rising ? prev_category : c;
      } else { // a move along v: the crossing is on the row line between
        const NT line(double(dj > 0 ? p.j : prev.j));
        if (vertical) {
          t = {q0.u, line};
          if (dj > 0) step = -1;
        } else {
          t = {NT(q0.u + (line - q0.v) / slope), line};
          step = rising ? c : prev_category;
        }
      }
      sections.push_back({current, t, prev_category, step});
      current = t;
      prev_category = c;
    }
    prev = p;
  }
  if (sections.empty()) return {{q0, q1, prev_category, -1}};
  sections.push_back({current, q1, prev_category, sections.back().step_category});
  return sections;
}

/// OOF2's stair-step merge (rules 10.6), as written there.
template <class NT>
std::vector<Pixel_section<NT>> merge_stair_steps(const std::vector<Pixel_section<NT>>& s,
                                                 const Pixel_point<NT>& q0, const Pixel_point<NT>& q1,
                                                 const Pixel_index& first_pixel,
                                                 const Pixel_index& last_pixel, const NT& dx,
                                                 const NT& dy) {
  const std::size_t n = s.size();
  if (n <= 2 || first_pixel.i == last_pixel.i || first_pixel.j == last_pixel.j) return s;
  const NT span_u = q1.u > q0.u ? NT(q1.u - q0.u) : NT(q0.u - q1.u);
  const NT span_v = q1.v > q0.v ? NT(q1.v - q0.v) : NT(q0.v - q1.v);
  const bool along_v = span_u > span_v; // comp = 1 (y)
  auto coordinate = [&](const Pixel_point<NT>& p) -> const NT& { return along_v ? p.v : p.u; };
  auto physical = [&](const Pixel_point<NT>& p) { return Pixel_point<NT>{NT(p.u * dx), NT(p.v * dy)}; };
  auto span_two = [&](const Pixel_section<NT>& a, const Pixel_section<NT>& b) -> NT {
    const Pixel_point<NT> a0 = physical(a.start), a1 = physical(a.end);
    const Pixel_point<NT> b0 = physical(b.start), b1 = physical(b.end);
    const NT d = (a0.u == b1.u && a0.v == b1.v) ? NT(coordinate(a1) - coordinate(b0))
                                                 : NT(coordinate(a0) - coordinate(b1));
    return d < NT(0) ? NT(-d) : d;
  };
  const NT one(1);
  std::vector<Pixel_section<NT>> out;
  std::size_t k = 0;
  do {
    while (k < n && !(k + 2 < n && is_integer(coordinate(s[k].start)) && span_two(s[k], s[k + 1]) == one))
      out.push_back(s[k++]);
    if (k + 2 < n) {
      const long c0 = s[k].category, c1 = s[k + 1].category;
      std::size_t j = k + 2;
      while (j + 2 < n && is_integer(coordinate(s[j + 1].end)) && s[j].category == c0 &&
             s[j + 1].category == c1 && span_two(s[j], s[j + 1]) == one)
        j += 2;
      if (j == k + 2) {
        out.push_back(s[k]);
        out.push_back(s[k + 1]);
      } else {
        out.push_back({s[k].start, s[j - 1].end, s[k].step_category, s[k].step_category});
      }
      k = j;
    }
  } while (k < n);
  return out;
}

/// OOF2's segmentCats: the dominant category of a run of sections (the lowest
/// index among the longest) and its total length.
template <class NT>
std::pair<long, double> run_categories(const std::vector<Pixel_section<NT>>& run) {
  std::vector<std::pair<long, double>> lengths; // by category
  for (const auto& x : run) {
    auto it = std::find_if(lengths.begin(), lengths.end(), [&](const auto& e) { return e.first == x.category; });
    if (it == lengths.end()) lengths.push_back({x.category, x.length()});
    else it->second += x.length();
  }
  std::sort(lengths.begin(), lengths.end());
  long dominant = -1;
  double longest = -1, total = 0;
  for (const auto& [c, l] : lengths) {
    total += l;
    if (l > longest) {
      longest = l;
      dominant = c;
    }
  }
  return {dominant, total};
}

/// OOF2's short-section rules (10.7).
template <class NT>
std::vector<Pixel_section<NT>> merge_short_sections(const std::vector<Pixel_section<NT>>& sections,
                                                    double minlength) {
  std::vector<Pixel_section<NT>> result, run;
  for (const auto& section : sections) {
    if (section.length() < minlength) {
      run.push_back(section);
      continue;
    }
    Pixel_section<NT> s = section;
    const long last = result.empty() ? -1 : result.back().category;
    if (run.empty()) {
      if (s.category == last) result.back().end = s.end;
      else result.push_back(s);
      continue;
    }
    const auto [dominant, total] = run_categories(run);
    if ((dominant == last && dominant == s.category) || (total < minlength && last == s.category)) {
      result.back().end = s.end;
    } else if (dominant == last) {
      result.back().end = run.back().end;
      result.push_back(s);
    } else if (dominant == s.category) {
      s.start = run.front().start;
      result.push_back(s);
    } else if (total < minlength) {
      if (!result.empty()) {
        const Pixel_point<NT> middle{NT((result.back().end.u + s.start.u) / NT(2)),
                                     NT((result.back().end.v + s.start.v) / NT(2))};
        result.back().end = middle;
        s.start = middle;
      } else {
        s.start = run.front().start;
      }
      result.push_back(s);
    } else {
      result.push_back({run.front().start, run.back().end, dominant, -1});
      result.push_back(s);
    }
    run.clear();
  }
  if (!run.empty()) {
    const auto [dominant, total] = run_categories(run);
    if (result.empty() || (total > minlength && dominant != result.back().category))
      result.push_back({run.front().start, run.back().end, dominant, -1});
    else
      result.back().end = run.back().end;
  }
  return result;
}

template <class NT, class Point, class GeomTraits>
std::vector<Pixel_section<NT>> pixel_sections(const Point& p, const Point& q, const Category_runs& runs,
                                              double minlength, const GeomTraits& gt) {
  auto x = gt.compute_x_2_object();
  auto y = gt.compute_y_2_object();
  const Domain& d = runs.domain();
  const NT dx = NT(d.width) / NT(double(d.pixels_x)), dy = NT(d.height) / NT(double(d.pixels_y));
  const Pixel_point<NT> q0{NT(NT(exact_value(x(p))) / dx), NT(NT(exact_value(y(p))) / dy)};
  const Pixel_point<NT> q1{NT(NT(exact_value(x(q))) / dx), NT(NT(exact_value(y(q))) / dy)};
  Pixel_index first_pixel{0, 0}, last_pixel{0, 0};
  const auto raw = raw_sections(q0, q1, runs, first_pixel, last_pixel);
  const auto stairs = merge_stair_steps(raw, q0, q1, first_pixel, last_pixel, dx, dy);
  return merge_short_sections(stairs, minlength);
}

} // namespace internal

/// The sections of p -> q (see the file comment). `minlength` is in pixel
/// units. Throws Invalid_parameter if minlength is negative or not finite.
template <class Point, class GeomTraits>
std::vector<Segment_section<Point>> segment_sections(const Point& p, const Point& q,
                                                     const Category_runs& runs, double minlength,
                                                     const GeomTraits& gt) {
  using FT = typename GeomTraits::FT;
  using NT = internal::Exact_value_type<FT>;
  if (!(minlength >= 0) || !std::isfinite(minlength))
    throw Invalid_parameter("minlength must be a finite number >= 0 (in pixels)");
  const auto sections = internal::pixel_sections<NT>(p, q, runs, minlength, gt);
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
                      std::size_t(sections[k].category)});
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
    const auto s = direction == 0 ? internal::pixel_sections<NT>(p, q, runs, 0.0, gt)
                                  : internal::pixel_sections<NT>(q, p, runs, 0.0, gt);
    const auto [dominant, total] = internal::run_categories(s);
    double longest = 0;
    for (const auto& section : s)
      if (section.category == dominant) longest += section.length();
    const double h = total > 0 ? longest / total : 1.0;
    if (h < result.homogeneity) {
      result.homogeneity = h;
      result.category = std::size_t(dominant);
    }
  }
  return result;
}

} // namespace phasemesh

#endif // PHASEMESH_TRANSITION_POINTS_H
