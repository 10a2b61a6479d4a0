// phasemesh/internal/io/raw_image.h -- the decoded samples of an image file,
// before they become categories. Not documented API.
#ifndef PHASEMESH_INTERNAL_IO_RAW_IMAGE_H
#define PHASEMESH_INTERNAL_IO_RAW_IMAGE_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace phasemesh {
namespace internal {

/// Samples of a decoded image, top row first, `channels` interleaved samples
/// per pixel: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA. Every sample is in
/// [0, max_value] (255 for 8-bit files, 65535 for 16-bit, a PNM's maxval).
struct Raw_image {
  std::size_t width = 0;
  std::size_t height = 0;
  unsigned channels = 1;
  unsigned max_value = 255;
  std::vector<std::uint16_t> samples;
};

/// Throws Format_error unless a decoded header's sizes are acceptable.
inline void check_decoded_size(const char* format, std::size_t width, std::size_t height) {
  if (width == 0 || height == 0)
    throw Format_error(std::string(format) + " image has no pixels (" + std::to_string(width) +
                       " x " + std::to_string(height) + ")");
  if (width > max_image_side || height > max_image_side || width * height > max_image_pixels)
    throw Format_error(std::string(format) + " image of " + std::to_string(width) + " x " +
                       std::to_string(height) + " pixels is larger than phasemesh accepts (" +
                       std::to_string(max_image_side) + " per side, " +
                       std::to_string(max_image_pixels) + " in all)");
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_RAW_IMAGE_H
