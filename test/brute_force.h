// test/brute_force.h -- category areas by brute force, independent of
// phasemesh's method: every pixel square in the element's bounding box is
// clipped against the element's edges (Sutherland-Hodgman) and its area taken
// by the shoelace formula, in the exact number type. This is how the derived
// reference tables of OOF2's skeletons were made. Used by tests and benchmarks.
#ifndef PHASEMESH_TEST_BRUTE_FORCE_H
#define PHASEMESH_TEST_BRUTE_FORCE_H

#include <phasemesh/category_runs.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/internal/pixel_geometry.h>

#include <CGAL/number_utils.h>

#include <cmath>
#include <map>
#include <vector>

namespace phasemesh_test {

template <class NT>
using Point_nt = std::pair<NT, NT>;

/// The part of `polygon` to the left of the directed line a -> b.
template <class NT>
std::vector<Point_nt<NT>> clip_left(const std::vector<Point_nt<NT>>& polygon, const Point_nt<NT>& a,
                                    const Point_nt<NT>& b) {
  auto side = [&](const Point_nt<NT>& p) -> NT { // NT, not auto: gmpxx expressions would dangle
    return (b.first - a.first) * (p.second - a.second) - (b.second - a.second) * (p.first - a.first);
  };
  std::vector<Point_nt<NT>> out;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const auto& p = polygon[k];
    const auto& q = polygon[(k + 1) % polygon.size()];
    const NT sp = side(p), sq = side(q);
    if (sp >= NT(0)) out.push_back(p);
    if ((sp > NT(0) && sq < NT(0)) || (sp < NT(0) && sq > NT(0))) {
      const NT t = sp / (sp - sq);
      out.push_back({p.first + t * (q.first - p.first), p.second + t * (q.second - p.second)});
    }
  }
  return out;
}

template <class NT>
NT shoelace(const std::vector<Point_nt<NT>>& polygon) {
  NT twice(0);
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const auto& p = polygon[k];
    const auto& q = polygon[(k + 1) % polygon.size()];
    twice += p.first * q.second - q.first * p.second;
  }
  return twice / NT(2);
}

/// Physical area of each category inside the convex CCW polygon given by its
/// physical corners, by clipping every pixel of its bounding box.
template <class NT>
std::map<std::size_t, NT> brute_force_category_areas(const std::vector<Point_nt<NT>>& corners,
                                                     const phasemesh::Category_runs& runs) {
  const phasemesh::Domain& d = runs.domain();
  const NT dx = NT(d.width) / NT(double(d.pixels_x)), dy = NT(d.height) / NT(double(d.pixels_y));
  NT xmin = corners[0].first, xmax = xmin, ymin = corners[0].second, ymax = ymin;
  for (const auto& c : corners) {
    xmin = (std::min)(xmin, c.first);
    xmax = (std::max)(xmax, c.first);
    ymin = (std::min)(ymin, c.second);
    ymax = (std::max)(ymax, c.second);
  }
  const long i0 = (std::max)(0L, phasemesh::internal::floor_to_long(NT(xmin / dx)));
  const long i1 = (std::min)(long(d.pixels_x), phasemesh::internal::ceil_to_long(NT(xmax / dx)));
  const long j0 = (std::max)(0L, phasemesh::internal::floor_to_long(NT(ymin / dy)));
  const long j1 = (std::min)(long(d.pixels_y), phasemesh::internal::ceil_to_long(NT(ymax / dy)));
  std::map<std::size_t, NT> areas;
  for (long j = j0; j < j1; ++j)
    for (long i = i0; i < i1; ++i) {
      const NT x0 = NT(i) * dx, x1 = NT(i + 1) * dx, y0 = NT(j) * dy, y1 = NT(j + 1) * dy;
      std::vector<Point_nt<NT>> pixel{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
      for (std::size_t k = 0; k < corners.size() && !pixel.empty(); ++k)
        pixel = clip_left(pixel, corners[k], corners[(k + 1) % corners.size()]);
      if (pixel.size() < 3) continue;
      const NT a = shoelace(pixel);
      if (a != NT(0)) areas[runs.category(std::size_t(i), std::size_t(j))] += a;
    }
  return areas;
}

} // namespace phasemesh_test

#endif // PHASEMESH_TEST_BRUTE_FORCE_H
