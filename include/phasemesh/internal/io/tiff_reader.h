// phasemesh/internal/io/tiff_reader.h -- TIFF decoder on libtiff. Not
// documented API.
//
// Grey, grey + alpha, RGB and RGBA images of 8 or 16 bits per unsigned
// sample stored contiguously in strips are read sample for sample (16-bit
// labels keep their values), and so are grey images of signed integers (8,
// 16, 32 bits), unsigned 32-bit integers and IEEE floating point (32, 64
// bits): SampleFormat is honoured, a signed label -5 is refused rather than
// read as 65531, a float threshold compares the float values. Every other
// layout libtiff understands (palette, tiles, planar separation, 1 to 4
// bits, YCbCr, ...) is read through TIFFReadRGBAImage as 8-bit RGBA;
// signed or floating-point samples in any other layout are refused. The
// Orientation tag is honoured in both paths (all eight values in the sample
// path; 1 to 4 through libtiff's RGBA reader, which cannot transpose, so 5 to
// 8 are refused there). Only the first image of a multi-page file is read,
// unless the caller asks for every page (a volume).
// Errors and warnings go to per-file handlers (TIFFOpenOptions, libtiff >=
// 4.5), never to stderr.
#ifndef PHASEMESH_INTERNAL_IO_TIFF_READER_H
#define PHASEMESH_INTERNAL_IO_TIFF_READER_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/image_rows.h>

#include <tiffio.h>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace phasemesh {
namespace internal {

struct Tiff_memory {
  const unsigned char* data;
  std::size_t size;
  std::size_t position;
  char message[256];
};

inline tmsize_t tiff_read(thandle_t handle, void* buffer, tmsize_t count) {
  auto* m = static_cast<Tiff_memory*>(handle);
  if (count < 0) return 0;
  std::size_t n = std::size_t(count);
  if (m->position >= m->size) return 0;
  if (n > m->size - m->position) n = m->size - m->position;
  std::memcpy(buffer, m->data + m->position, n);
  m->position += n;
  return tmsize_t(n);
}

inline tmsize_t tiff_write(thandle_t, void*, tmsize_t) { return 0; }

inline toff_t tiff_seek(thandle_t handle, toff_t offset, int whence) {
  auto* m = static_cast<Tiff_memory*>(handle);
  std::uint64_t base = whence == SEEK_CUR ? m->position : whence == SEEK_END ? m->size : 0;
  std::uint64_t target = base + offset;
  if (target > m->size) target = m->size; // reads past the end then return 0 bytes
  m->position = std::size_t(target);
  return toff_t(target);
}

inline int tiff_close(thandle_t) { return 0; }
inline toff_t tiff_size(thandle_t handle) { return toff_t(static_cast<Tiff_memory*>(handle)->size); }
inline int tiff_map(thandle_t, void**, toff_t*) { return 0; }
inline void tiff_unmap(thandle_t, void*, toff_t) {}

inline int tiff_error_handler(TIFF*, void* user, const char* module, const char* format,
                              va_list arguments) {
  auto* m = static_cast<Tiff_memory*>(user);
  if (m->message[0] == '\0') {
    char text[200];
    std::vsnprintf(text, sizeof(text), format, arguments);
    std::snprintf(m->message, sizeof(m->message), "%s%s%s", module ? module : "",
                  module ? ": " : "", text);
  }
  return 1;
}

inline int tiff_warning_handler(TIFF*, void*, const char*, const char*, va_list) { return 1; }

/// Decodes the first image of a TIFF file into `sink` (image_rows.h), row by
/// row where the layout allows it; with `all_pages`, every image of the file
/// in turn (sink.start once per page: the pages of a volume).
template <class Sink>
void decode_tiff(const unsigned char* data, std::size_t size, Sink& sink, bool all_pages = false) {
  const bool little = size >= 4 && data[0] == 'I' && data[1] == 'I' && data[2] == 42 && data[3] == 0;
  const bool big = size >= 4 && data[0] == 'M' && data[1] == 'M' && data[2] == 0 && data[3] == 42;
  const bool big_tiff = size >= 4 && ((data[0] == 'I' && data[1] == 'I' && data[2] == 43) ||
                                      (data[0] == 'M' && data[1] == 'M' && data[3] == 43));
  if (!little && !big && !big_tiff) throw Format_error("not a TIFF file");

  Tiff_memory memory{data, size, 0, {0}};
  std::unique_ptr<TIFFOpenOptions, void (*)(TIFFOpenOptions*)> options(TIFFOpenOptionsAlloc(),
                                                                       &TIFFOpenOptionsFree);
  if (!options) throw Format_error("cannot initialise libtiff");
  TIFFOpenOptionsSetErrorHandlerExtR(options.get(), &tiff_error_handler, &memory);
  TIFFOpenOptionsSetWarningHandlerExtR(options.get(), &tiff_warning_handler, &memory);
  TIFFOpenOptionsSetMaxSingleMemAlloc(options.get(), tmsize_t(1) << 34);
  std::unique_ptr<TIFF, void (*)(TIFF*)> tif(
      TIFFClientOpenExt("image", "rm", &memory, &tiff_read, &tiff_write, &tiff_seek, &tiff_close,
                        &tiff_size, &tiff_map, &tiff_unmap, options.get()),
      &TIFFClose);
  auto fail = [&](const char* what) {
    return Format_error(std::string("invalid TIFF file: ") +
                        (memory.message[0] ? memory.message : what));
  };
  if (!tif) throw fail("cannot read the header");

  auto one_page = [&]() {
  std::uint32_t width = 0, height = 0;
  std::uint16_t samples_per_pixel = 1, bits = 1, photometric = PHOTOMETRIC_MINISBLACK,
                planar = PLANARCONFIG_CONTIG, sample_format = SAMPLEFORMAT_UINT, orientation = ORIENTATION_TOPLEFT;
  if (!TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &width) ||
      !TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &height))
    throw fail("no image size");
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &samples_per_pixel);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_PLANARCONFIG, &planar);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &sample_format);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_ORIENTATION, &orientation);
  if (!TIFFGetField(tif.get(), TIFFTAG_PHOTOMETRIC, &photometric))
    photometric = samples_per_pixel >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
  check_decoded_size("TIFF", width, height, size);
  if (orientation < 1 || orientation > 8) orientation = ORIENTATION_TOPLEFT; // as libtiff does
  if (sample_format != SAMPLEFORMAT_UINT && sample_format != SAMPLEFORMAT_INT &&
      sample_format != SAMPLEFORMAT_IEEEFP)
    throw Format_error("unsupported TIFF sample format " + std::to_string(sample_format) +
                       " (phasemesh reads unsigned and signed integers and IEEE floating point)");

  const bool grey = (photometric == PHOTOMETRIC_MINISBLACK ||
                     photometric == PHOTOMETRIC_MINISWHITE) &&
                    (samples_per_pixel == 1 || samples_per_pixel == 2);
  const bool rgb = photometric == PHOTOMETRIC_RGB &&
                   (samples_per_pixel == 3 || samples_per_pixel == 4);
  const bool contiguous_strips = planar == PLANARCONFIG_CONTIG && !TIFFIsTiled(tif.get());
  const bool unsigned_8_16 = sample_format == SAMPLEFORMAT_UINT && (bits == 8 || bits == 16) && (grey || rgb);
  const bool numeric_grey = samples_per_pixel == 1 && grey &&
                            ((sample_format == SAMPLEFORMAT_INT && (bits == 8 || bits == 16 || bits == 32)) ||
                             (sample_format == SAMPLEFORMAT_UINT && bits == 32) ||
                             (sample_format == SAMPLEFORMAT_IEEEFP && (bits == 32 || bits == 64)));
  if (sample_format != SAMPLEFORMAT_UINT && !(numeric_grey && contiguous_strips))
    throw Format_error(std::string("unsupported TIFF layout: ") +
                       (sample_format == SAMPLEFORMAT_INT ? "signed" : "floating-point") +
                       " samples are read only as one grey sample per pixel in strips (8, 16 or 32-bit "
                       "integers, 32 or 64-bit floats)");

  Image_layout layout;
  layout.width = width;
  layout.height = height;
  layout.orientation = orientation;
  if ((unsigned_8_16 || numeric_grey) && contiguous_strips) {
    layout.channels = samples_per_pixel;
    layout.format = sample_format == SAMPLEFORMAT_INT      ? Sample_format::signed_integer
                    : sample_format == SAMPLEFORMAT_IEEEFP ? Sample_format::floating_point
                                                           : Sample_format::unsigned_integer;
    layout.max_value = bits == 8 ? 255.0 : bits == 16 ? 65535.0 : 4294967295.0;
    const bool invert = photometric == PHOTOMETRIC_MINISWHITE;
    if (invert && layout.format != Sample_format::unsigned_integer)
      throw Format_error("unsupported TIFF layout: MinIsWhite with signed or floating-point samples");
    const tmsize_t line = TIFFScanlineSize(tif.get());
    const std::size_t per_row = layout.width * layout.channels;
    if (line < tmsize_t(per_row * (bits / 8))) throw fail("inconsistent scanline size");
    sink.start(layout);
    std::vector<unsigned char> buffer(static_cast<std::size_t>(line));
    auto each_row = [&](auto sample) {
      using T = decltype(sample);
      std::vector<T> row(per_row);
      for (std::uint32_t y = 0; y < height; ++y) {
        if (TIFFReadScanline(tif.get(), buffer.data(), y, 0) < 0)
          throw Format_error("invalid TIFF file: row " + std::to_string(y) + " of " + std::to_string(height) +
                             " cannot be read (a strip is missing, short or corrupt)");
        std::memcpy(row.data(), buffer.data(), per_row * sizeof(T)); // libtiff swaps to host order
        if constexpr (std::is_unsigned<T>::value)
          if (invert)
            for (std::size_t k = 0; k < per_row; k += layout.channels) row[k] = T(T(layout.max_value) - row[k]);
        sink.row(y, static_cast<const T*>(row.data()));
      }
    };
    if (layout.format == Sample_format::unsigned_integer) {
      if (bits == 8) each_row(std::uint8_t());
      else if (bits == 16) each_row(std::uint16_t());
      else each_row(std::uint32_t());
    } else if (layout.format == Sample_format::signed_integer) {
      if (bits == 8) each_row(std::int8_t());
      else if (bits == 16) each_row(std::int16_t());
      else each_row(std::int32_t());
    } else {
      if (bits == 32) each_row(float());
      else each_row(double());
    }
    return;
  }

  if (orientation >= 5)
    throw Format_error("unsupported TIFF layout: orientation " + std::to_string(orientation) +
                       " (transposed) is read only for 8 or 16-bit grey or RGB samples in strips");
  std::vector<std::uint32_t> raster(std::size_t(width) * height);
  char reason[1024] = {0};
  if (!TIFFRGBAImageOK(tif.get(), reason))
    throw Format_error(std::string("unsupported TIFF layout: ") + reason);
  if (!TIFFReadRGBAImageOriented(tif.get(), width, height, raster.data(), ORIENTATION_TOPLEFT, 0))
    throw fail("cannot decode the image");
  layout.channels = 4;
  layout.max_value = 255;
  layout.orientation = ORIENTATION_TOPLEFT; // libtiff has applied it
  sink.start(layout);
  std::vector<std::uint8_t> row(std::size_t(width) * 4);
  for (std::uint32_t y = 0; y < height; ++y) {
    const std::uint32_t* pixels = raster.data() + std::size_t(y) * width;
    for (std::uint32_t x = 0; x < width; ++x) {
      row[4 * x + 0] = std::uint8_t(TIFFGetR(pixels[x]));
      row[4 * x + 1] = std::uint8_t(TIFFGetG(pixels[x]));
      row[4 * x + 2] = std::uint8_t(TIFFGetB(pixels[x]));
      row[4 * x + 3] = std::uint8_t(TIFFGetA(pixels[x]));
    }
    sink.row(y, static_cast<const std::uint8_t*>(row.data()));
  }
  };
  for (;;) {
    one_page();
    if (!all_pages) break;
    memory.message[0] = '\0';
    if (!TIFFReadDirectory(tif.get())) {
      if (memory.message[0]) throw fail("cannot read the next page");
      break;
    }
  }
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_TIFF_READER_H
