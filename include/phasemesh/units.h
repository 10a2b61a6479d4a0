// phasemesh/units.h -- the units in which the automatic skeleton
// (phasemesh/auto_skeleton.h) and the image mesh (phasemesh/mesh_image.h)
// take their lengths: OOF2's Units.
#ifndef PHASEMESH_UNITS_H
#define PHASEMESH_UNITS_H

#include <phasemesh/domain.h>

#include <algorithm>

namespace phasemesh {

/// The units of a length parameter (OOF2's Units): pixels, the image's
/// physical units, or fractions of the domain (which is then 1 x 1).
enum class Units { pixel, physical, fractional };

/// The extent of `domain` in `units` along x and y, and the size of a pixel
/// (the smaller side) in those units.
struct Domain_extent {
  double x, y, pixel;
};

inline Domain_extent extent_in(const Domain& domain, Units units) {
  const double x = units == Units::pixel ? double(domain.pixels_x) : units == Units::physical ? domain.width : 1.0;
  const double y = units == Units::pixel ? double(domain.pixels_y) : units == Units::physical ? domain.height : 1.0;
  return {x, y, std::min(x / double(domain.pixels_x), y / double(domain.pixels_y))};
}

} // namespace phasemesh

#endif // PHASEMESH_UNITS_H
