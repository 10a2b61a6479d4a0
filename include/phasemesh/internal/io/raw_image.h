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

/// The most pixels a file may declare per byte of its size (beyond the first
/// 2^20 pixels): no lossless coder of these formats packs more (deflate's
/// ratio is at most about 1032 : 1, times 8 pixels per byte at 1 bit).
constexpr std::size_t max_pixels_per_file_byte = 8192;

/// Throws Format_error unless a decoded header's sizes are acceptable: not
/// zero, within max_image_side and max_image_pixels, and not more than
/// 2^20 + max_pixels_per_file_byte * file_size pixels (a small file that
/// declares a huge image is refused before anything is allocated).
inline void check_decoded_size(const char* format, std::size_t width, std::size_t height,
                               std::size_t file_size) {
  if (width == 0 || height == 0)
    throw Format_error(std::string(format) + " image has no pixels (" + std::to_string(width) +
                       " x " + std::to_string(height) + ")");
  if (width > max_image_side || height > max_image_side || width * height > max_image_pixels)
    throw Format_error(std::string(format) + " image of " + std::to_string(width) + " x " +
                       std::to_string(height) + " pixels is larger than phasemesh accepts (" +
                       std::to_string(max_image_side) + " per side, " +
                       std::to_string(max_image_pixels) + " in all)");
  if (width * height > (std::size_t(1) << 20) + max_pixels_per_file_byte * file_size)
    throw Format_error(std::string(format) + " file of " + std::to_string(file_size) + " bytes declares " +
                       std::to_string(width) + " x " + std::to_string(height) +
                       " pixels, more than it can hold: the file is corrupt");
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_RAW_IMAGE_H
