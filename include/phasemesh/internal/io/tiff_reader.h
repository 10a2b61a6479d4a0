// phasemesh/internal/io/tiff_reader.h -- TIFF decoder on libtiff. Not
// documented API.
//
// Grey, grey + alpha, RGB and RGBA images of 8 or 16 bits per sample stored
// contiguously in strips are read sample for sample (16-bit labels keep their
// values). Every other layout libtiff understands (palette, tiles, planar
// separation, 1 to 4 bits, YCbCr, ...) is read through TIFFReadRGBAImage as
// 8-bit RGBA. Only the first image of a multi-page file is read. Errors and
// warnings go to per-file handlers (TIFFOpenOptions, libtiff >= 4.5), never
// to stderr.
#ifndef PHASEMESH_INTERNAL_IO_TIFF_READER_H
#define PHASEMESH_INTERNAL_IO_TIFF_READER_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/raw_image.h>

#include <tiffio.h>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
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

inline Raw_image decode_tiff(const unsigned char* data, std::size_t size) {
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

  std::uint32_t width = 0, height = 0;
  std::uint16_t samples_per_pixel = 1, bits = 1, photometric = PHOTOMETRIC_MINISBLACK,
                planar = PLANARCONFIG_CONTIG;
  if (!TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &width) ||
      !TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &height))
    throw fail("no image size");
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &samples_per_pixel);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_PLANARCONFIG, &planar);
  if (!TIFFGetField(tif.get(), TIFFTAG_PHOTOMETRIC, &photometric))
    photometric = samples_per_pixel >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
  check_decoded_size("TIFF", width, height, size);

  Raw_image image;
  image.width = width;
  image.height = height;
  const bool grey = (photometric == PHOTOMETRIC_MINISBLACK ||
                     photometric == PHOTOMETRIC_MINISWHITE) &&
                    (samples_per_pixel == 1 || samples_per_pixel == 2);
  const bool rgb = photometric == PHOTOMETRIC_RGB &&
                   (samples_per_pixel == 3 || samples_per_pixel == 4);
  if ((bits == 8 || bits == 16) && (grey || rgb) && planar == PLANARCONFIG_CONTIG &&
      !TIFFIsTiled(tif.get())) {
    image.channels = samples_per_pixel;
    image.max_value = bits == 16 ? 65535u : 255u;
    const tmsize_t line = TIFFScanlineSize(tif.get());
    const std::size_t per_row = image.width * image.channels;
    if (line < tmsize_t(per_row * (bits / 8))) throw fail("inconsistent scanline size");
    std::vector<unsigned char> buffer(static_cast<std::size_t>(line));
    image.samples.resize(per_row * image.height);
    for (std::uint32_t y = 0; y < height; ++y) {
      if (TIFFReadScanline(tif.get(), buffer.data(), y, 0) < 0) throw fail("cannot read a row");
      for (std::size_t k = 0; k < per_row; ++k) {
        std::uint16_t v = buffer[k];
        if (bits == 16) std::memcpy(&v, buffer.data() + 2 * k, 2); // libtiff swaps to host order
        if (photometric == PHOTOMETRIC_MINISWHITE && (k % image.channels) == 0)
          v = std::uint16_t(image.max_value - v);
        image.samples[y * per_row + k] = v;
      }
    }
    return image;
  }

  std::vector<std::uint32_t> raster(std::size_t(width) * height);
  char reason[1024] = {0};
  if (!TIFFRGBAImageOK(tif.get(), reason))
    throw Format_error(std::string("unsupported TIFF layout: ") + reason);
  if (!TIFFReadRGBAImageOriented(tif.get(), width, height, raster.data(), ORIENTATION_TOPLEFT, 0))
    throw fail("cannot decode the image");
  image.channels = 4;
  image.max_value = 255;
  image.samples.resize(raster.size() * 4);
  for (std::size_t k = 0; k < raster.size(); ++k) {
    image.samples[4 * k + 0] = std::uint16_t(TIFFGetR(raster[k]));
    image.samples[4 * k + 1] = std::uint16_t(TIFFGetG(raster[k]));
    image.samples[4 * k + 2] = std::uint16_t(TIFFGetB(raster[k]));
    image.samples[4 * k + 3] = std::uint16_t(TIFFGetA(raster[k]));
  }
  return image;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_TIFF_READER_H
