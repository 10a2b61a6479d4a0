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
// File row 0 (the top) becomes pixel row j = height - 1: y points up.
// The physical size is one unit per pixel; change it with
// Label_image::set_physical_size.
//
// Errors: File_error if the file cannot be read; Format_error if it is empty,
// not PNG/PNM/TIFF, truncated or corrupt, larger than max_image_side /
// max_image_pixels, or has more than max_categories colours;
// Invalid_parameter for contradictory options, or labels / threshold_grey on
// an image that is not grey.
#ifndef PHASEMESH_IO_READ_IMAGE_H
#define PHASEMESH_IO_READ_IMAGE_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/png_reader.h>
#include <phasemesh/internal/io/pnm_reader.h>
#include <phasemesh/internal/io/raw_image.h>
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

/// How read_label_image turns pixels into categories (see the file comment).
struct Image_read_options {
  /// The grey value is the category. Default: false.
  bool labels = false;
  /// Two phases split at this grey value. Default: none.
  std::optional<double> threshold_grey;
};

namespace internal {

inline bool is_grey(const Raw_image& raw) {
  if (raw.channels <= 2) return true;
  const std::size_t n = raw.width * raw.height;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint16_t* p = &raw.samples[k * raw.channels];
    if (p[0] != p[1] || p[0] != p[2]) return false;
  }
  return true;
}

inline std::uint32_t to_rgb8(const Raw_image& raw, const std::uint16_t* pixel) {
  auto scale = [&](std::uint16_t v) {
    return std::uint32_t((std::uint64_t(v) * 255 + raw.max_value / 2) / raw.max_value);
  };
  if (raw.channels <= 2) {
    const std::uint32_t g = scale(pixel[0]);
    return (g << 16) | (g << 8) | g;
  }
  return (scale(pixel[0]) << 16) | (scale(pixel[1]) << 8) | scale(pixel[2]);
}

inline Label_image categorize(const Raw_image& raw, const Image_read_options& options) {
  const std::size_t w = raw.width, h = raw.height, n = w * h, c = raw.channels;
  std::vector<Label_image::Category> categories(n);
  auto destination = [&](std::size_t k) { // file order (top row first) -> j from the bottom
    return (h - 1 - k / w) * w + k % w;
  };
  std::vector<std::uint32_t> colours;

  if (options.labels || options.threshold_grey) {
    if (!is_grey(raw))
      throw Invalid_parameter(std::string(options.labels ? "labels" : "a grey threshold") +
                              " needs a grey image, and this one has colours");
    if (options.labels) {
      std::uint16_t top = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const std::uint16_t v = raw.samples[k * c];
        categories[destination(k)] = v;
        top = std::max(top, v);
      }
      for (std::uint32_t v = 0; v <= top; ++v) {
        const std::uint16_t sample = std::uint16_t(v);
        colours.push_back(internal::to_rgb8(Raw_image{1, 1, 1, raw.max_value, {}}, &sample));
      }
    } else {
      const double g = *options.threshold_grey;
      if (!std::isfinite(g))
        throw Invalid_parameter("the grey threshold must be a finite number");
      for (std::size_t k = 0; k < n; ++k)
        categories[destination(k)] = double(raw.samples[k * c]) >= g ? 1u : 0u;
      colours = {0x000000u, 0xffffffu};
    }
  } else {
    const bool grey = is_grey(raw);
    const bool has_alpha = c == 2 || c == 4;
    bool translucent = false;
    if (has_alpha)
      for (std::size_t k = 0; k < n && !translucent; ++k)
        translucent = raw.samples[k * c + c - 1] != raw.max_value;
    std::vector<std::uint64_t> keys(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint16_t* p = &raw.samples[k * c];
      std::uint64_t key = grey ? p[0]
                               : (std::uint64_t(p[0]) << 32) | (std::uint64_t(p[1]) << 16) | p[2];
      if (translucent) key = (key << 16) | p[c - 1];
      keys[k] = key;
    }
    std::vector<std::uint64_t> palette(keys);
    std::sort(palette.begin(), palette.end());
    palette.erase(std::unique(palette.begin(), palette.end()), palette.end());
    if (palette.size() > max_categories)
      throw Format_error("the image has " + std::to_string(palette.size()) +
                         " distinct colours, more than the " + std::to_string(max_categories) +
                         " categories phasemesh supports; segment it first or use a grey "
                         "threshold");
    colours.assign(palette.size(), 0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t category =
          std::size_t(std::lower_bound(palette.begin(), palette.end(), keys[k]) - palette.begin());
      categories[destination(k)] = Label_image::Category(category);
      colours[category] = to_rgb8(raw, &raw.samples[k * c]);
    }
  }
  Label_image image(w, h, std::move(categories));
  image.set_category_colours(std::move(colours));
  return image;
}

inline Raw_image decode_any(const unsigned char* data, std::size_t size) {
  if (size == 0) throw Format_error("the file is empty");
  if (size >= 8 && data[0] == 0x89 && data[1] == 'P' && data[2] == 'N' && data[3] == 'G')
    return decode_png(data, size);
  if (size >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '6') return decode_pnm(data, size);
  if (size >= 4 && (data[0] == 'I' || data[0] == 'M') && data[1] == data[0])
    return decode_tiff(data, size);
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
}

/// Decodes an image file held in memory (see the file comment).
inline Label_image decode_label_image(const void* data, std::size_t size,
                                      const Image_read_options& options = {}) {
  check_image_read_options(options);
  const internal::Raw_image raw =
      internal::decode_any(static_cast<const unsigned char*>(data), size);
  return internal::categorize(raw, options);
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
