// phasemesh/internal/io/png_reader.h -- PNG decoder on libpng: palette, grey,
// grey + alpha, RGB and RGBA, 1 to 16 bits, interlaced or not. Not
// documented API.
//
// Palette images are expanded here rather than by libpng, whose expansion
// maps an index outside the palette silently: such a pixel is refused.
//
// libpng reports errors by longjmp. The functions that call libpng under
// setjmp hold only trivially destructible locals, and every C++ object lives
// in the caller's frame, so no destructor is ever skipped. libpng's default
// handlers print to stderr; phasemesh installs its own, which keep the
// message (errors) or drop it (warnings), so the library prints nothing.
#ifndef PHASEMESH_INTERNAL_IO_PNG_READER_H
#define PHASEMESH_INTERNAL_IO_PNG_READER_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/image_rows.h>

#include <png.h>

#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace phasemesh {
namespace internal {

struct Png_read_state {
  const unsigned char* data;
  std::size_t size;
  std::size_t position;
  char message[256];
};

struct Png_header {
  png_uint_32 width;
  png_uint_32 height;
  int bit_depth;
  int channels;
  std::size_t row_bytes;
  bool interlaced;
  int palette_size; ///< a palette image: its colours (0 otherwise)
  png_color palette[256];
  int alpha_size; ///< tRNS alphas of the first palette entries
  png_byte alpha[256];
};

inline void png_error_handler(png_structp png, png_const_charp message) {
  auto* state = static_cast<Png_read_state*>(png_get_error_ptr(png));
  std::strncpy(state->message, message ? message : "unknown libpng error",
               sizeof(state->message) - 1);
  state->message[sizeof(state->message) - 1] = '\0';
  png_longjmp(png, 1);
}

inline void png_warning_handler(png_structp, png_const_charp) {}

inline void png_read_from_memory(png_structp png, png_bytep out, png_size_t count) {
  auto* state = static_cast<Png_read_state*>(png_get_io_ptr(png));
  if (state->size - state->position < count) png_error(png, "the file is truncated");
  std::memcpy(out, state->data + state->position, count);
  state->position += count;
}

// Reads the header and sets up the expansion to 8 or 16 bits per sample.
inline bool png_read_header_guarded(png_structp png, png_infop info, Png_header* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, 0x7fffffffU, 0x7fffffffU);
  png_read_info(png, info);
  header->palette_size = 0;
  if (png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE) {
    // Indices unpacked to a byte each and expanded here, so that an index
    // outside the palette is seen (libpng's expansion maps it silently).
    png_colorp colours = nullptr;
    int count = 0;
    if (png_get_PLTE(png, info, &colours, &count) != 0 && count > 0) {
      header->palette_size = count;
      for (int k = 0; k < count && k < 256; ++k) header->palette[k] = colours[k];
    }
    png_bytep alpha = nullptr;
    int alphas = 0;
    header->alpha_size = 0;
    if (png_get_tRNS(png, info, &alpha, &alphas, nullptr) != 0 && alpha) {
      header->alpha_size = alphas;
      for (int k = 0; k < alphas && k < 256; ++k) header->alpha[k] = alpha[k];
    }
    png_set_packing(png);
  } else {
    png_set_expand(png); // grey < 8 bits -> 8 bits, tRNS -> alpha
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  header->width = png_get_image_width(png, info);
  header->height = png_get_image_height(png, info);
  header->bit_depth = png_get_bit_depth(png, info);
  header->channels = png_get_channels(png, info);
  header->row_bytes = png_get_rowbytes(png, info);
  header->interlaced = png_get_interlace_type(png, info) != PNG_INTERLACE_NONE;
  return true;
}

inline bool png_read_rows_guarded(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

inline bool png_read_row_guarded(png_structp png, png_bytep row) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_row(png, row, nullptr);
  return true;
}

inline bool png_read_end_guarded(png_structp png) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_end(png, nullptr);
  return true;
}

/// Decodes a PNG file into `sink` (image_rows.h), row by row: 8-bit rows
/// straight from libpng's buffer, 16-bit ones through a row of host-order
/// samples. An interlaced file is decoded whole first (its passes need it).
template <class Sink>
void decode_png(const unsigned char* data, std::size_t size, Sink& sink) {
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0) throw Format_error("not a PNG file");
  Png_read_state state{data, size, 8, {0}};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, &png_error_handler,
                                           &png_warning_handler);
  if (!png) throw Format_error("cannot initialise libpng");
  png_infop info = png_create_info_struct(png);
  struct Guard {
    png_structp* png;
    png_infop* info;
    ~Guard() { png_destroy_read_struct(png, info, nullptr); }
  } guard{&png, &info};
  if (!info) throw Format_error("cannot initialise libpng");
  png_set_sig_bytes(png, 8);
  png_set_read_fn(png, &state, &png_read_from_memory);

  Png_header header{};
  if (!png_read_header_guarded(png, info, &header))
    throw Format_error(std::string("invalid PNG file: ") + state.message);
  check_decoded_size("PNG", header.width, header.height, size);
  if ((header.bit_depth != 8 && header.bit_depth != 16) || header.channels < 1 ||
      header.channels > 4)
    throw Format_error("unsupported PNG sample layout");

  const bool indexed = header.palette_size > 0;
  if (!indexed && png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE)
    throw Format_error("invalid PNG file: a palette image without a palette");
  Image_layout layout;
  layout.width = header.width;
  layout.height = header.height;
  layout.channels = indexed ? (header.alpha_size > 0 ? 4u : 3u) : unsigned(header.channels);
  layout.max_value = header.bit_depth == 16 ? 65535 : 255;
  sink.start(layout);

  const std::size_t per_row = layout.width * layout.channels;
  std::vector<std::uint16_t> wide(header.bit_depth == 16 ? per_row : 0);
  std::vector<std::uint8_t> colours(indexed ? per_row : 0);
  auto deliver = [&](std::size_t y, const unsigned char* row) {
    if (indexed) {
      const unsigned c = layout.channels;
      for (std::size_t x = 0; x < layout.width; ++x) {
        const int k = row[x];
        if (k >= header.palette_size)
          throw Format_error("invalid PNG file: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                             ") from the top left has palette index " + std::to_string(k) +
                             ", outside the palette of " + std::to_string(header.palette_size) + " colours");
        colours[x * c] = header.palette[k].red;
        colours[x * c + 1] = header.palette[k].green;
        colours[x * c + 2] = header.palette[k].blue;
        if (c == 4) colours[x * c + 3] = k < header.alpha_size ? header.alpha[k] : 255;
      }
      sink.row(y, static_cast<const std::uint8_t*>(colours.data()));
    } else if (header.bit_depth == 8) {
      sink.row(y, static_cast<const std::uint8_t*>(row));
    } else {
      for (std::size_t k = 0; k < per_row; ++k)
        wide[k] = std::uint16_t((unsigned(row[2 * k]) << 8) | row[2 * k + 1]);
      sink.row(y, static_cast<const std::uint16_t*>(wide.data()));
    }
  };
  auto failed = [&] { return Format_error(std::string("invalid PNG file: ") + state.message); };
  if (header.interlaced) {
    std::vector<unsigned char> pixels(header.row_bytes * header.height);
    std::vector<png_bytep> rows(header.height);
    for (std::size_t y = 0; y < header.height; ++y) rows[y] = pixels.data() + y * header.row_bytes;
    if (!png_read_rows_guarded(png, rows.data())) throw failed();
    for (std::size_t y = 0; y < header.height; ++y) deliver(y, rows[y]);
    return;
  }
  std::vector<unsigned char> row(header.row_bytes);
  for (std::size_t y = 0; y < header.height; ++y) {
    if (!png_read_row_guarded(png, row.data())) throw failed();
    deliver(y, row.data());
  }
  if (!png_read_end_guarded(png)) throw failed();
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_PNG_READER_H
