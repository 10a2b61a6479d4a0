// phasemesh/energy.h -- the element energies that drive every modifier
// (doc/method.md section 1.5; the paper's eqs. 1-3 and 6).
//
// - Shape energy, triangle (eq. 1): E = 1 - 4 sqrt(3) A / (L0^2 + L1^2 + L2^2);
//   0 for an equilateral triangle, 1 - sqrt(3)/2 for a right isosceles one.
// - Shape energy, quadrilateral (eqs. 2-3): at each corner k with neighbours
//   p (previous) and n (next), q_k = 4 area(p, k, n) / (|p - k|^2 + |k - n|^2)
//   (1 for a square corner); m is the corner with the smallest q (the first
//   one on ties), o = m + 2 the opposite corner, and
//   E = 1 - [(1 - w) q_m + w q_o] with w = quad_opposite_corner_weight = 1e-5.
// - Homogeneity energy: 1 - H (not squared).
// - Effective energy (eq. 6): alpha (1 - H) + (1 - alpha) E_shape; alpha == 0
//   never computes H, alpha == 1 never computes the shape.
//
// Energies are function objects over an Element_view: the corners of one
// element, the traits to measure them with, and its homogeneity, computed
// only when an energy asks for it (or supplied by a caller's cache). They
// never walk the mesh. Every modifier uses the effective energy with the
// alpha it is given; none takes another energy (a function object of the same
// form) yet, so these are the measures to evaluate elements with, not a
// customisation point.
#ifndef PHASEMESH_ENERGY_H
#define PHASEMESH_ENERGY_H

#include <phasemesh/category_runs.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/homogeneity.h>
#include <phasemesh/legality.h>
#include <phasemesh/internal/lazy_double.h>

#include <CGAL/number_utils.h>

#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>

namespace phasemesh {

/// OOF2's OPPOSITE_NODE_WEIGHT: the weight of the corner opposite the worst
/// one in the quad shape energy, tiny so that every node move changes the
/// energy while a degenerate corner stays near the worst value.
constexpr double quad_opposite_corner_weight = 1.0e-5;

namespace internal {

/// The shape energy below for a lazy kernel K, without its lazy expression:
/// each quantity on the interval approximations of the corners, in the
/// order the lazy expression would evaluate them, and where CGAL would
/// evaluate a quantity (or a comparison) exactly, that quantity from the
/// exact corners. The double is the lazy expression's, to the bit (see
/// internal/lazy_double.h).
template <class K, class Point>
double lazy_shape_energy(const Point* p, std::size_t n) {
  using ET = Lazy_exact_type<K>;
  const typename K::Approximate_kernel ak;
  const typename K::Exact_kernel ek;
  auto area = ak.compute_area_2_object();
  auto squared_distance = ak.compute_squared_distance_2_object();
  auto exact_area = ek.compute_area_2_object();
  auto exact_squared_distance = ek.compute_squared_distance_2_object();
  if (n == 3) {
    Interval a, l;
    {
      CGAL::Protect_FPU_rounding<true> upward;
      const auto &p0 = CGAL::approx(p[0]), &p1 = CGAL::approx(p[1]), &p2 = CGAL::approx(p[2]);
      a = area(p0, p1, p2);
      l = squared_distance(p0, p1) + squared_distance(p1, p2) + squared_distance(p2, p0);
    }
    // The exact corners only where CGAL would evaluate exactly: that also
    // narrows their approximations, which later intervals see.
    const std::optional<double> da = lazy_to_double<ET>(a);
    const double a_d = da ? *da : exact_to_double(exact_area(exact_point(p[0]), exact_point(p[1]), exact_point(p[2])));
    const std::optional<double> dl = lazy_to_double<ET>(l);
    const double l_d =
        dl ? *dl
           : exact_to_double(exact_squared_distance(exact_point(p[0]), exact_point(p[1])) +
                             exact_squared_distance(exact_point(p[1]), exact_point(p[2])) +
                             exact_squared_distance(exact_point(p[2]), exact_point(p[0])));
    return 1.0 - 4.0 * std::sqrt(3.0) * a_d / l_d;
  }
  Interval q[4];
  {
    CGAL::Protect_FPU_rounding<true> upward;
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& prev = CGAL::approx(p[(k + 3) % 4]);
      const auto& c = CGAL::approx(p[k]);
      const auto& next = CGAL::approx(p[(k + 1) % 4]);
      q[k] = Interval(4) * area(prev, c, next) / (squared_distance(prev, c) + squared_distance(c, next));
    }
  }
  std::optional<ET> exact_q[4];
  auto exact = [&](std::size_t k) -> const ET& {
    if (!exact_q[k]) {
      const auto& prev = exact_point(p[(k + 3) % 4]);
      const auto& c = exact_point(p[k]);
      const auto& next = exact_point(p[(k + 1) % 4]);
      exact_q[k] = ET(4) * exact_area(prev, c, next) /
                   (exact_squared_distance(prev, c) + exact_squared_distance(c, next));
    }
    return *exact_q[k];
  };
  std::size_t m = 0;
  for (std::size_t k = 1; k < 4; ++k) {
    const CGAL::Uncertain<bool> smaller = q[k] < q[m];
    if (CGAL::is_certain(smaller) ? CGAL::get_certain(smaller) : exact(k) < exact(m)) m = k;
  }
  // Once evaluated exactly, a lazy number's approximation is the interval
  // around its exact value.
  auto to_double = [&](std::size_t k) {
    if (exact_q[k]) return exact_to_double(*exact_q[k]);
    const std::optional<double> d = lazy_to_double<ET>(q[k]);
    return d ? *d : exact_to_double(exact(k));
  };
  const double qm = to_double(m);
  const double qo = to_double((m + 2) % 4);
  const double w = quad_opposite_corner_weight;
  return 1.0 - ((1.0 - w) * qm + w * qo);
}

/// The shape energy through the traits' constructions (shape_energy for
/// every kernel but a lazy one).
template <class Point, class GeomTraits>
double traits_shape_energy(const Point* p, std::size_t n, const GeomTraits& gt) {
  using FT = typename GeomTraits::FT;
  auto area = gt.compute_area_2_object();
  auto squared_distance = gt.compute_squared_distance_2_object();
  if (n == 3) {
    const FT a = area(p[0], p[1], p[2]);
    const FT l = squared_distance(p[0], p[1]) + squared_distance(p[1], p[2]) +
                 squared_distance(p[2], p[0]);
    return 1.0 - 4.0 * std::sqrt(3.0) * CGAL::to_double(a) / CGAL::to_double(l);
  }
  FT q[4];
  for (std::size_t k = 0; k < 4; ++k) {
    const Point& prev = p[(k + 3) % 4];
    const Point& next = p[(k + 1) % 4];
    q[k] = FT(4) * area(prev, p[k], next) /
           (squared_distance(prev, p[k]) + squared_distance(p[k], next));
  }
  std::size_t m = 0;
  for (std::size_t k = 1; k < 4; ++k)
    if (q[k] < q[m]) m = k;
  const double w = quad_opposite_corner_weight;
  return 1.0 - ((1.0 - w) * CGAL::to_double(q[m]) + w * CGAL::to_double(q[(m + 2) % 4]));
}

} // namespace internal

/// The shape energy of the element with corners p[0..n) (n = 3 or 4,
/// counter-clockwise), through the traits' constructions. Under a lazy
/// kernel (CGAL::Epeck) the same double is computed without building the
/// lazy expression (internal::lazy_shape_energy).
template <class Point, class GeomTraits>
double shape_energy(const Point* p, std::size_t n, const GeomTraits& gt) {
  PHASEMESH_precondition(n == 3 || n == 4);
  if constexpr (internal::Is_lazy_kernel<GeomTraits>::value)
    return internal::lazy_shape_energy<GeomTraits>(p, n);
  else
    return internal::traits_shape_energy(p, n, gt);
}

/// What an energy sees of one element: its corners, the traits, and its
/// homogeneity, computed from the image on first request.
template <class GeomTraits>
class Element_view {
public:
  using Point = typename GeomTraits::Point_2;
  using FT = typename GeomTraits::FT;

  /// `corners` must outlive the view; `runs` may be null if the
  /// homogeneity is supplied with set_homogeneity (or never asked for).
  Element_view(const Point* corners, std::size_t size, const Category_runs* runs,
               const GeomTraits& gt = GeomTraits())
    : corners_(corners), size_(size), runs_(runs), gt_(gt) {}

  const Point* corners() const { return corners_; }
  std::size_t size() const { return size_; }
  const GeomTraits& traits() const { return gt_; }
  bool illegal() const {
    if (!illegal_) illegal_ = is_illegal_polygon(corners_, size_, gt_);
    return *illegal_;
  }
  /// H: 0 for an illegal element, otherwise from the image (exact).
  const Element_homogeneity<FT>& homogeneity() const {
    if (!homogeneity_) {
      if (!runs_)
        throw Invalid_parameter("an energy needs the homogeneity, but no image was given");
      homogeneity_ = phasemesh::homogeneity(corners_, size_, *runs_, gt_);
    }
    return *homogeneity_;
  }
  /// Supplies the homogeneity (from a cache), so that it is not computed.
  void set_homogeneity(const Element_homogeneity<FT>& h) { homogeneity_ = h; }

private:
  const Point* corners_;
  std::size_t size_;
  const Category_runs* runs_;
  GeomTraits gt_;
  mutable std::optional<bool> illegal_;
  mutable std::optional<Element_homogeneity<FT>> homogeneity_;
};

/// The shape energy (eqs. 1-3) as a function object.
struct Shape_energy {
  template <class GeomTraits>
  double operator()(const Element_view<GeomTraits>& e) const {
    return shape_energy(e.corners(), e.size(), e.traits());
  }
};

/// The homogeneity energy 1 - H as a function object.
struct Homogeneity_energy {
  template <class GeomTraits>
  double operator()(const Element_view<GeomTraits>& e) const {
    return 1.0 - CGAL::to_double(e.homogeneity().homogeneity);
  }
};

/// The effective energy alpha (1 - H) + (1 - alpha) E_shape (eq. 6).
class Effective_energy {
public:
  /// OOF2's default alpha (skeletonmodifier.alphaParameter).
  static constexpr double default_alpha = 0.3;

  /// Throws Invalid_parameter unless 0 <= alpha <= 1.
  explicit Effective_energy(double alpha = default_alpha) : alpha_(alpha) {
    if (!(alpha >= 0.0 && alpha <= 1.0)) {
      std::ostringstream s;
      s << "alpha must be in [0, 1], got " << alpha;
      throw Invalid_parameter(s.str());
    }
  }

  double alpha() const { return alpha_; }

  template <class GeomTraits>
  double operator()(const Element_view<GeomTraits>& e) const {
    if (alpha_ == 0.0) return Shape_energy()(e);
    if (alpha_ == 1.0) return Homogeneity_energy()(e);
    return alpha_ * Homogeneity_energy()(e) + (1.0 - alpha_) * Shape_energy()(e);
  }

private:
  double alpha_;
};

} // namespace phasemesh

#endif // PHASEMESH_ENERGY_H
