// phasemesh/internal/io/image_rows.h -- what an image decoder tells the code
// that turns pixels into categories: the layout of the samples, then every
// row of the file in file order. Not documented API.
//
// A decoder is a function decode_X(data, size, sink) that calls
//   sink.start(layout)                  once, before any row;
//   sink.row(r, samples)                for every file row r, in any order,
//                                       samples: layout.width * channels values
//                                       of one arithmetic type (uint8_t,
//                                       uint16_t, uint32_t, int8_t, int16_t,
//                                       int32_t, float or double);
// and throws Format_error for a broken file. The sink owns the pixels; no
// decoder keeps a copy of the whole image unless its format needs it (PNG
// interlacing, TIFF layouts that only libtiff's RGBA reader understands).
#ifndef PHASEMESH_INTERNAL_IO_IMAGE_ROWS_H
#define PHASEMESH_INTERNAL_IO_IMAGE_ROWS_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace phasemesh {
namespace internal {

/// How the samples of a file are numbers.
enum class Sample_format { unsigned_integer, signed_integer, floating_point };

/// The layout of a decoded image's samples.
struct Image_layout {
  std::size_t width = 0;  ///< samples per row / channels, as stored
  std::size_t height = 0; ///< rows, as stored
  unsigned channels = 1;  ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  double max_value = 255; ///< the largest unsigned sample (an opaque alpha): 255, 65535, a PNM's maxval
  Sample_format format = Sample_format::unsigned_integer;
  /// TIFF's Orientation (1: row 0 at the top, column 0 at the left; 2-8 the
  /// other flips and transpositions, TIFF 6.0 section 8).
  int orientation = 1;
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

#endif // PHASEMESH_INTERNAL_IO_IMAGE_ROWS_H
