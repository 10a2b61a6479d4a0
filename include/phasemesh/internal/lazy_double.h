// phasemesh/internal/lazy_double.h -- the doubles that CGAL::to_double gives
// for a lazy kernel's numbers, computed on the kernel's interval
// approximations without building the lazy expression.
//
// Under CGAL::Epeck every p.x(), every difference and every area is a node of
// a lazy expression graph: an allocation, a reference count and, at its first
// exact evaluation, a std::call_once. Where phasemesh only wants a double (the
// shape energy, an angle, a length), it evaluates the same expression on the
// interval approximations of the points, in the order the lazy kernel would,
// and applies CGAL's own to_double rule: the point value of an exact interval,
// the midpoint of an interval narrower than Lazy_exact_nt's relative precision
// of to_double. Where CGAL would instead evaluate the number exactly, the
// quantity is computed from the exact points, as CGAL's exact evaluation
// would compute it, and rounded as CGAL rounds it then. Either way the double
// is the one CGAL::to_double of the lazy expression returns, to the bit.
//
// For kernels without lazy constructions `Is_lazy_kernel` is false and none of
// this is used. Not documented API.
#ifndef PHASEMESH_INTERNAL_LAZY_DOUBLE_H
#define PHASEMESH_INTERNAL_LAZY_DOUBLE_H

#include <phasemesh/internal/exact_number.h>

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Lazy_exact_nt.h>
#include <CGAL/Uncertain.h>

#include <optional>
#include <type_traits>

namespace phasemesh {
namespace internal {

/// Whether K is a CGAL lazy kernel: it names its Approximate_kernel and
/// Exact_kernel, and its FT is a Lazy_exact_nt.
template <class K, class = void>
struct Is_lazy_kernel : std::false_type {};

template <class NT>
struct Is_lazy_exact_nt : std::false_type {};
template <class ET>
struct Is_lazy_exact_nt<CGAL::Lazy_exact_nt<ET>> : std::true_type {};

template <class K>
struct Is_lazy_kernel<K, std::void_t<typename K::Approximate_kernel, typename K::Exact_kernel>>
  : Is_lazy_exact_nt<typename K::FT> {};

using Interval = CGAL::Interval_nt<false>;

/// CGAL::to_double of a Lazy_exact_nt<ET> whose approximation is `i`, or
/// nothing where CGAL would evaluate the number exactly first. Call it with
/// the rounding mode to nearest (outside any Protect_FPU_rounding).
template <class ET>
std::optional<double> lazy_to_double(const Interval& i) {
  double r;
  if (CGAL::fit_in_double(i, r)) return r;
  if (CGAL::has_smaller_relative_precision(i, CGAL::Lazy_exact_nt<ET>::get_relative_precision_of_to_double()))
    return CGAL::to_double(i);
  return std::nullopt;
}

/// The exact number type behind a lazy kernel's FT.
template <class K>
using Lazy_exact_type = typename K::FT::ET;

/// CGAL::to_double(p.x()) and (p.y()) for any kernel; for a lazy kernel
/// without making p.x() and p.y() where the point's intervals decide.
template <class K, class Point>
double x_to_double(const Point& p) {
  if constexpr (Is_lazy_kernel<K>::value)
    if (const auto d = lazy_to_double<Lazy_exact_type<K>>(CGAL::approx(p).x())) return *d;
  return CGAL::to_double(p.x());
}
template <class K, class Point>
double y_to_double(const Point& p) {
  if constexpr (Is_lazy_kernel<K>::value)
    if (const auto d = lazy_to_double<Lazy_exact_type<K>>(CGAL::approx(p).y())) return *d;
  return CGAL::to_double(p.y());
}

/// CGAL::to_double of a lazy number once CGAL has evaluated it exactly to e
/// (its approximation is then the interval around e).
template <class ET>
double exact_to_double(const ET& e) {
  return CGAL::to_double(Interval(CGAL::to_interval(e)));
}

/// CGAL::to_double(a.x() - b.x()) (coordinate 0) or CGAL::to_double(a.y() -
/// b.y()) (coordinate 1) for any kernel. For a lazy kernel it makes no lazy
/// number: the intervals decide, or else the exact points (which CGAL's
/// exact evaluation of the difference would compute as well).
template <class K, int coordinate, class Point>
double difference_to_double(const Point& a, const Point& b) {
  static_assert(coordinate == 0 || coordinate == 1, "a coordinate of a 2D point");
  if constexpr (Is_lazy_kernel<K>::value) {
    Interval d;
    {
      CGAL::Protect_FPU_rounding<true> upward;
      d = CGAL::approx(a)[coordinate] - CGAL::approx(b)[coordinate];
    }
    if (const auto r = lazy_to_double<Lazy_exact_type<K>>(d)) return *r;
    const auto& ea = exact_point(a)[coordinate];
    const auto& eb = exact_point(b)[coordinate];
    return ea == eb ? 0.0 : exact_to_double(ea - eb);
  } else {
    return CGAL::to_double(a[coordinate] - b[coordinate]);
  }
}

/// CGAL::to_double of the traits' squared distance of a and b, without a
/// lazy number under a lazy kernel (the intervals decide, or else the exact
/// points).
template <class K, class Point>
double squared_distance_to_double(const Point& a, const Point& b, const K& k) {
  if constexpr (Is_lazy_kernel<K>::value) {
    Interval d;
    {
      CGAL::Protect_FPU_rounding<true> upward;
      d = typename K::Approximate_kernel().compute_squared_distance_2_object()(CGAL::approx(a), CGAL::approx(b));
    }
    if (const auto r = lazy_to_double<Lazy_exact_type<K>>(d)) return *r;
    return exact_to_double(
        typename K::Exact_kernel().compute_squared_distance_2_object()(exact_point(a), exact_point(b)));
  }
  return CGAL::to_double(k.compute_squared_distance_2_object()(a, b));
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_LAZY_DOUBLE_H
