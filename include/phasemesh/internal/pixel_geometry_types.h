// phasemesh/internal/pixel_geometry_types.h -- floor and ceil for any number
// type, and a point in pixel coordinates. Not documented API.
#ifndef PHASEMESH_INTERNAL_PIXEL_GEOMETRY_TYPES_H
#define PHASEMESH_INTERNAL_PIXEL_GEOMETRY_TYPES_H

#include <CGAL/number_utils.h>

#include <cmath>
#include <type_traits>

namespace phasemesh {
namespace internal {

/// floor(x) for any exact or floating number type.
template <class NT>
long floor_to_long(const NT& x) {
  if constexpr (std::is_floating_point<NT>::value) {
    // floor without a library call (pixel coordinates are far below 2^63)
    const long t = static_cast<long>(x);
    return static_cast<NT>(t) > x ? t - 1 : t;
  }
  long f = static_cast<long>(std::floor(CGAL::to_double(x)));
  while (NT(f) > x) --f;
  while (NT(f + 1) <= x) ++f;
  return f;
}

/// ceil(x) for any exact or floating number type.
template <class NT>
long ceil_to_long(const NT& x) {
  const long f = floor_to_long(x);
  return NT(f) == x ? f : f + 1;
}

template <class NT>
struct Pixel_point {
  NT u, v;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_PIXEL_GEOMETRY_TYPES_H
