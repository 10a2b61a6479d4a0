// phasemesh/energy_3.h -- the shape energies of a tetrahedron, its
// legality, and the effective energy (OOF3D's CSkeletonElement, doc/method_3.md
// sections 3 and 5).
//
// - Oof3d_shape_energy_3 (the default, OOF3D's energyShape):
//   E = 1 - K V / A2^(3/4), V the signed volume, A2 the mean of the four
//   squared face areas, K = 1.5 27^(1/4) / sqrt(2), so E = 0 for a regular
//   tetrahedron, E -> 1 for a flat one and E > 1 for an inverted one.
// - Quality_shape_energy_3 (the paper's measure): E = 1 - q,
//   q = 216 sqrt(3) V^2 / S^3, S the total surface area (q = 1 regular,
//   q = 0 flat). When the four faces have equal areas, 1 - q and OOF3D's E
//   are related by (1 - E)^2 = q; otherwise (1 - E)^2 <= q.
// - effective_energy_3(alpha, homogeneity, shape) = alpha (1 - H) +
//   (1 - alpha) E, with OOF3D's short cuts at alpha = 0 and 1.
// - is_illegal_tetrahedron: OOF3D's illegal(): signed volume <= 0 (the
//   kernel's Orientation_3, exact under Epick's filtered predicates), or a
//   face corner whose squared cosine is within 2 DBL_EPSILON of 1, or a
//   dihedral angle whose cosine is within DBL_EPSILON of +-1.
// - is_suspect_tetrahedron: OOF3D's suspect(): a face corner whose squared
//   cosine is within 2e-6 of 1, or a dihedral angle whose cosine is within
//   1e-6 of +-1 (a nearly flat element; node movers refuse a move that makes
//   more of them).
// - dihedral_angles_3: the six dihedral angles in degrees (statistics).
// The energies and the angle tests are evaluated in double, as OOF3D does.
#ifndef PHASEMESH_ENERGY_3_H
#define PHASEMESH_ENERGY_3_H

#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <array>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

namespace phasemesh {

namespace internal {

struct Vec3 {
  double x, y, z;
};
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// x rounded to the nearest float, ties to even (how VTK stores a point of
/// type float). Computed with exact scalings by powers of two and floor, so
/// it does not depend on the FPU's rounding mode (CGAL's filters change it)
/// and cannot be folded away by the optimiser, as double(float(x)) was seen
/// to be at -O2.
inline double nearest_float(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  int e = 0;
  std::frexp(std::abs(x), &e); // |x| = m 2^e, m in [0.5, 1): a float's last bit is 2^(e - 24)
  const int shift = e - 24 < -149 ? 149 : 24 - e; // below 2^-126, the subnormals' 2^-149
  const double y = std::ldexp(std::abs(x), shift);  // exact
  double r = std::floor(y);
  const double f = y - r; // exact
  if (f > 0.5 || (f == 0.5 && std::fmod(r, 2.0) != 0)) r += 1;
  return std::copysign(std::ldexp(r, -shift), x);
}

template <class Point>
std::array<Vec3, 4> tetrahedron_doubles(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  auto v = [](const Point& p) { return Vec3{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}; };
  return {v(p0), v(p1), v(p2), v(p3)};
}

/// VTK's faces of a tetrahedron (local corners), doc/method_3.md section 3.
constexpr int tetrahedron_faces[4][3] = {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 2, 1}};
/// VTK's edges (edge 2 runs from corner 2 to corner 0).
constexpr int tetrahedron_edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

inline double signed_volume_double(const std::array<Vec3, 4>& p) {
  return dot(p[1] - p[0], cross(p[2] - p[0], p[3] - p[0])) / 6.0;
}

/// The cosines of the six dihedral angles, at the edges in VTK's order; NaN
/// where a face is degenerate.
inline std::array<double, 6> dihedral_cosines(const std::array<Vec3, 4>& p) {
  std::array<double, 6> cosines{};
  for (int e = 0; e < 6; ++e) {
    const int a = tetrahedron_edges[e][0], b = tetrahedron_edges[e][1];
    int c = -1, d = -1;
    for (int k = 0; k < 4; ++k)
      if (k != a && k != b) (c < 0 ? c : d) = k;
    const Vec3 axis = p[b] - p[a];
    const Vec3 nc = cross(axis, p[c] - p[a]), nd = cross(axis, p[d] - p[a]);
    const double denominator = std::sqrt(dot(nc, nc) * dot(nd, nd));
    cosines[e] = denominator > 0 ? dot(nc, nd) / denominator : std::numeric_limits<double>::quiet_NaN();
  }
  return cosines;
}

} // namespace internal

/// The signed volume det[p1 - p0, p2 - p0, p3 - p0] / 6 in the kernel's
/// field type (exact under an exact kernel).
template <class Point>
typename CGAL::Kernel_traits<Point>::Kernel::FT signed_volume_3(const Point& p0, const Point& p1, const Point& p2,
                                                                const Point& p3) {
  using K = typename CGAL::Kernel_traits<Point>::Kernel;
  return K().compute_volume_3_object()(p0, p1, p2, p3);
}

/// OOF3D's shape energy (see the file comment).
struct Oof3d_shape_energy_3 {
  template <class Point>
  double operator()(const Point& p0, const Point& p1, const Point& p2, const Point& p3) const {
    using namespace internal;
    const auto p = tetrahedron_doubles(p0, p1, p2, p3);
    const double volume = signed_volume_double(p);
    double mean_square_area = 0;
    for (const auto& f : tetrahedron_faces) {
      // Heron with squared lengths: 16 A^2 = 4 a c - (a - b + c)^2.
      const Vec3 u = p[f[1]] - p[f[0]], v = p[f[2]] - p[f[1]], w = p[f[0]] - p[f[2]];
      const double a = dot(u, u), b = dot(v, v), c = dot(w, w);
      const double t = a - b + c;
      mean_square_area += (4 * a * c - t * t) / 16.0;
    }
    mean_square_area /= 4.0;
    static const double k = 1.5 * std::pow(27.0, 0.25) / std::sqrt(2.0);
    if (!(mean_square_area > 0)) return 1.0;
    return 1.0 - k * volume / std::pow(mean_square_area, 0.75);
  }
};

/// The paper's tetrahedron quality as an energy, 1 - q (see the file comment).
struct Quality_shape_energy_3 {
  template <class Point>
  double operator()(const Point& p0, const Point& p1, const Point& p2, const Point& p3) const {
    using namespace internal;
    const auto p = tetrahedron_doubles(p0, p1, p2, p3);
    const double volume = signed_volume_double(p);
    double surface = 0;
    for (const auto& f : tetrahedron_faces) {
      const Vec3 n = cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]);
      surface += 0.5 * std::sqrt(dot(n, n));
    }
    if (!(surface > 0)) return 1.0;
    const double q = 216.0 * std::sqrt(3.0) * volume * volume / (surface * surface * surface);
    return volume > 0 ? 1.0 - q : 1.0 + q;
  }
};

/// OOF3D's effective energy alpha (1 - H) + (1 - alpha) E.
inline double effective_energy_3(double alpha, double homogeneity, double shape_energy) {
  if (alpha == 1.0) return 1.0 - homogeneity;
  if (alpha == 0.0) return shape_energy;
  return alpha * (1.0 - homogeneity) + (1.0 - alpha) * shape_energy;
}

/// The six dihedral angles of a tetrahedron in degrees, at its edges in
/// VTK's order (doc/method_3.md section 3).
template <class Point>
std::array<double, 6> dihedral_angles_3(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  const std::array<double, 6> cosines = internal::dihedral_cosines(internal::tetrahedron_doubles(p0, p1, p2, p3));
  std::array<double, 6> angles{};
  for (int e = 0; e < 6; ++e) {
    const double cosine = std::isnan(cosines[e]) ? 1.0 : cosines[e]; // a degenerate face: 0 degrees
    angles[e] = std::acos(std::max(-1.0, std::min(1.0, cosine))) * 180.0 / M_PI;
  }
  return angles;
}

/// OOF3D's legality test (see the file comment).
template <class Point>
bool is_illegal_tetrahedron(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  using K = typename CGAL::Kernel_traits<Point>::Kernel;
  if (K().orientation_3_object()(p0, p1, p2, p3) != CGAL::POSITIVE) return true;
  using namespace internal;
  const auto p = tetrahedron_doubles(p0, p1, p2, p3);
  for (const auto& f : tetrahedron_faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = p[f[(k + 1) % 3]] - p[f[k]], v = p[f[(k + 2) % 3]] - p[f[k]];
      const double uu = dot(u, u), vv = dot(v, v), uv = dot(u, v);
      const double cos2 = uu > 0 && vv > 0 ? uv * uv / (uu * vv) : 1.0;
      if (std::abs(1.0 - cos2) <= 2 * DBL_EPSILON) return true;
    }
  for (double cosine : dihedral_cosines(p))
    if (std::isnan(cosine) || std::abs(1.0 - cosine) <= DBL_EPSILON || std::abs(1.0 + cosine) <= DBL_EPSILON)
      return true;
  return false;
}

/// OOF3D's suspect test (see the file comment).
template <class Point>
bool is_suspect_tetrahedron(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
  using namespace internal;
  const auto p = tetrahedron_doubles(p0, p1, p2, p3);
  for (const auto& f : tetrahedron_faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = p[f[(k + 1) % 3]] - p[f[k]], v = p[f[(k + 2) % 3]] - p[f[k]];
      const double uu = dot(u, u), vv = dot(v, v), uv = dot(u, v);
      const double cos2 = uu > 0 && vv > 0 ? uv * uv / (uu * vv) : 1.0;
      if (1.0 - cos2 < 2e-6) return true;
    }
  for (double cosine : dihedral_cosines(p))
    if (std::isnan(cosine) || 1.0 - cosine < 1e-6 || 1.0 + cosine < 1e-6) return true;
  return false;
}

} // namespace phasemesh

#endif // PHASEMESH_ENERGY_3_H
