// phasemesh/io/read_image.h -- reading label images from PNG, PGM/PPM/PBM and
// TIFF files.
//
// read_label_image(path, options) decodes the file (the format is recognised
// by its first bytes, not by its name) and turns its pixels into categories:
//
// - by default, one category per distinct colour, numbered in increasing
//   colour value: grey images by grey value, colour images by (R, G, B)
//   compared in that order, with the alpha channel taken into account only
//   when some pixel is not opaque. This is OOF2's AutoGroup, with a fixed
//   numbering.
// - options.labels: the grey value *is* the category, so a label image whose
//   values are 0..k-1 gives categories 0..k-1 even when some value does not
//   occur (number_of_categories() is the largest value + 1).
// - options.threshold_grey = G: two phases, category 1 for grey values >= G
//   and category 0 below, G on the file's own scale (0..255 for 8-bit files,
//   0..65535 for 16-bit, 0..maxval for PNM).
//
// "Grey" means a grey or grey + alpha file, or a colour file whose every
// pixel has R = G = B. Palette PNGs are expanded to their colours first.
// TIFF samples are read as the numbers SampleFormat says (unsigned, signed,
// floating point; see internal/io/tiff_reader.h), in the orientation its
// Orientation tag gives. With labels, a sample that is not an integer in
// [0, max_categories) is refused; with a threshold, a threshold that puts
// every pixel in one phase is refused (the message gives the image's grey
// range).
// File row 0 (the top) becomes pixel row j = height - 1: y points up.
// The physical size is one unit per pixel; change it with
// Label_image::set_physical_size.
//
// The pixels are categorised row by row as they are decoded: no copy of the
// file's samples is made (only interlaced PNGs and the TIFF layouts read
// through libtiff's RGBA reader are decoded whole first), and the colour of
// a pixel is looked up only when it differs from its left neighbour's.
//
// Errors: File_error if the file cannot be read; Format_error if it is empty,
// not PNG/PNM/TIFF, truncated or corrupt (a PNG palette index outside the
// palette included), larger than max_image_side / max_image_pixels or than
// options.max_pixels (default default_max_read_pixels, 2^28; checked from the
// header, before the pixels are decoded), or has more than max_categories
// colours; Invalid_parameter for contradictory options, labels /
// threshold_grey on an image that is not grey, or a threshold outside the
// image's grey range.
#ifndef PHASEMESH_IO_READ_IMAGE_H
#define PHASEMESH_IO_READ_IMAGE_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/png_reader.h>
#include <phasemesh/internal/io/pnm_reader.h>
#include <phasemesh/internal/io/categorizer.h>
#include <phasemesh/internal/io/read_file.h>
#include <phasemesh/internal/io/tiff_reader.h>
#include <phasemesh/label_image.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace phasemesh {

namespace internal {

/// Decodes any supported file into `sink`, the format recognised by its
/// first bytes.
template <class Sink>
void decode_any(const unsigned char* data, std::size_t size, Sink& sink) {
  if (size == 0) throw Format_error("the file is empty");
  if (size >= 8 && data[0] == 0x89 && data[1] == 'P' && data[2] == 'N' && data[3] == 'G')
    return decode_png(data, size, sink);
  if (size >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '6') return decode_pnm(data, size, sink);
  if (size >= 4 && (data[0] == 'I' || data[0] == 'M') && data[1] == data[0])
    return decode_tiff(data, size, sink);
  throw Format_error("unsupported image format: phasemesh reads PNG, PNM (PBM, PGM, PPM) and "
                     "TIFF files");
}

} // namespace internal

/// Checks that `options` are consistent; throws Invalid_parameter otherwise.
inline void check_image_read_options(const Image_read_options& options) {
  if (options.labels && options.threshold_grey)
    throw Invalid_parameter("labels and a grey threshold exclude each other");
  if (options.threshold_grey && !std::isfinite(*options.threshold_grey))
    throw Invalid_parameter("the grey threshold must be a finite number");
  if (options.max_pixels < 1 || options.max_pixels > max_image_pixels)
    throw Invalid_parameter("the pixel limit must be in [1, " + std::to_string(max_image_pixels) + "]");
}

/// Decodes an image file held in memory (see the file comment).
inline Label_image decode_label_image(const void* data, std::size_t size,
                                      const Image_read_options& options = {}) {
  check_image_read_options(options);
  internal::Categorizer categorizer(options);
  internal::decode_any(static_cast<const unsigned char*>(data), size, categorizer);
  return categorizer.finish();
}

/// Reads a label image from a PNG, PNM or TIFF file (see the file comment).
inline Label_image read_label_image(const std::string& path, const Image_read_options& options = {}) {
  check_image_read_options(options);
  const std::vector<unsigned char> bytes = internal::read_file_bytes(path);
  try {
    return decode_label_image(bytes.data(), bytes.size(), options);
  } catch (const Format_error& e) {
    throw Format_error(path + ": " + e.what());
  }
}

} // namespace phasemesh

#endif // PHASEMESH_IO_READ_IMAGE_H
