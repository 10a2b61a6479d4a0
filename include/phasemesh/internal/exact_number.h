// phasemesh/internal/exact_number.h -- the exact value behind a number (or a
// point): x.exact() for CGAL's lazy numbers and points, x itself otherwise.
// Sums of many lazy numbers are formed on these values, because a long chain
// of lazy additions recurses as deep as the chain is long when it is finally
// evaluated. Not documented API.
#ifndef PHASEMESH_INTERNAL_EXACT_NUMBER_H
#define PHASEMESH_INTERNAL_EXACT_NUMBER_H

#include <CGAL/Lazy_exact_nt.h>

#include <type_traits>
#include <utility>

namespace phasemesh {
namespace internal {

template <class NT>
const NT& exact_value(const NT& x) {
  return x;
}

template <class ET>
const ET& exact_value(const CGAL::Lazy_exact_nt<ET>& x) {
  return x.exact();
}

/// x as a number without history: for CGAL's lazy numbers a new leaf made
/// from the exact value (so that coordinates computed from coordinates, move
/// after move, do not grow an ever deeper lazy DAG), x itself otherwise.
template <class NT>
NT flattened(const NT& x) {
  return x;
}

template <class ET>
CGAL::Lazy_exact_nt<ET> flattened(const CGAL::Lazy_exact_nt<ET>& x) {
  return CGAL::Lazy_exact_nt<ET>(x.exact());
}

/// Whether T has an exact() member (CGAL's lazy numbers and lazy kernel objects).
template <class T, class = void>
struct Has_exact : std::false_type {};
template <class T>
struct Has_exact<T, std::void_t<decltype(std::declval<const T&>().exact())>> : std::true_type {};

/// The exact point behind a point: p.exact() for a lazy kernel's points
/// (computed once per point), p itself otherwise.
template <class Point>
const auto& exact_point(const Point& p) {
  if constexpr (Has_exact<Point>::value)
    return p.exact();
  else
    return p;
}

template <class NT>
using Exact_value_type = std::decay_t<decltype(exact_value(std::declval<NT>()))>;

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_EXACT_NUMBER_H
