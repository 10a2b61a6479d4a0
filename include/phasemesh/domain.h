// phasemesh/domain.h -- the microstructure rectangle a skeleton covers.
//
// OOF2 calls it the microstructure: a physical size W x H divided into
// nx x ny pixels. Pixel (i, j) covers [i*W/nx, (i+1)*W/nx] x [j*H/ny, (j+1)*H/ny],
// so pixels may be non-square. The domain is kept as the physical extent and
// the pixel counts (not as a pixel size), so that the right and top sides are
// exactly W and H in every kernel, and pixel lines are exact rationals under
// an exact kernel.
#ifndef PHASEMESH_DOMAIN_H
#define PHASEMESH_DOMAIN_H

#include <phasemesh/concepts.h>
#include <phasemesh/exceptions.h>

#include <cmath>
#include <cstddef>
#include <iomanip>
#include <limits>
#include <sstream>

namespace phasemesh {

/// The largest number of pixels along one side of an image that phasemesh
/// accepts (readers and Domain refuse larger ones rather than allocate).
constexpr std::size_t max_image_side = std::size_t(1) << 20;
/// The largest number of pixels of an image that phasemesh accepts
/// (2^31: 8 GiB of 32-bit categories).
constexpr std::size_t max_image_pixels = std::size_t(1) << 31;

/// The microstructure rectangle [0, width] x [0, height], divided into
/// pixels_x x pixels_y pixels.
struct Domain {
  double width = 1.0;       ///< physical width W
  double height = 1.0;      ///< physical height H
  std::size_t pixels_x = 1; ///< number of pixel columns nx
  std::size_t pixels_y = 1; ///< number of pixel rows ny

  double pixel_width() const { return width / double(pixels_x); }
  double pixel_height() const { return height / double(pixels_y); }

  friend bool operator==(const Domain& a, const Domain& b) {
    return a.width == b.width && a.height == b.height && a.pixels_x == b.pixels_x &&
           a.pixels_y == b.pixels_y;
  }
  friend bool operator!=(const Domain& a, const Domain& b) { return !(a == b); }
};

/// The range of physical lengths phasemesh accepts for a domain's sides and
/// its pixels' sides: [1e-30, 1e30]. Within it every area, energy and
/// squared length phasemesh computes in doubles stays far from overflow and
/// underflow (the fourth power of a length stays within 1e+-120), so the
/// mesh does not depend on the unit; outside it a size is refused.
constexpr double min_physical_length = 1e-30;
constexpr double max_physical_length = 1e30;

/// Throws Invalid_parameter unless `width` and `height` are finite and in
/// [min_physical_length, max_physical_length].
inline void check_physical_size(double width, double height) {
  if (!(std::isfinite(width) && std::isfinite(height) && width > 0 && height > 0)) {
    std::ostringstream s;
    s.precision(17);
    s << "invalid physical size " << width << " x " << height
      << ": width and height must be finite and positive";
    throw Invalid_parameter(s.str());
  }
  if (!(width >= min_physical_length && width <= max_physical_length && height >= min_physical_length &&
        height <= max_physical_length)) {
    std::ostringstream s;
    s.precision(17);
    s << "invalid physical size " << width << " x " << height << ": width and height must be in ";
    s.precision(6);
    s << "[" << min_physical_length << ", " << max_physical_length << "]; choose another unit";
    throw Invalid_parameter(s.str());
  }
}

/// Throws Invalid_parameter unless nx x ny is a pixel count phasemesh accepts:
/// at least 1 x 1, at most max_image_side per side and max_image_pixels in all.
inline void check_pixel_counts(std::size_t nx, std::size_t ny) {
  if (nx == 0 || ny == 0 || nx > max_image_side || ny > max_image_side ||
      nx * ny > max_image_pixels) {
    std::ostringstream s;
    s << "invalid image size " << nx << " x " << ny << " pixels: each side must be in [1, "
      << max_image_side << "] and the image at most " << max_image_pixels << " pixels";
    throw Invalid_parameter(s.str());
  }
}

/// Throws Invalid_parameter unless `d` is a valid domain.
inline void check_domain(const Domain& d) {
  check_physical_size(d.width, d.height);
  check_pixel_counts(d.pixels_x, d.pixels_y);
  if (!(d.pixel_width() >= min_physical_length && d.pixel_height() >= min_physical_length)) {
    std::ostringstream s;
    s.precision(17);
    s << "invalid physical size " << d.width << " x " << d.height << " for " << d.pixels_x << " x "
      << d.pixels_y << " pixels: a pixel's sides must be at least " << std::setprecision(6) << min_physical_length
      << "; choose another unit";
    throw Invalid_parameter(s.str());
  }
}

/// The domain of an image: any model of ImageSamplingTraits.
template <class ImageSamplingTraits>
Domain domain_of(const ImageSamplingTraits& image) {
  Domain d;
  if constexpr (check_image_sampling_traits<ImageSamplingTraits>()) {
    d.width = double(image.physical_width());
    d.height = double(image.physical_height());
    d.pixels_x = std::size_t(image.width());
    d.pixels_y = std::size_t(image.height());
    check_domain(d);
  }
  return d;
}

} // namespace phasemesh

#endif // PHASEMESH_DOMAIN_H
