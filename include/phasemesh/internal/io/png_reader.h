// phasemesh/internal/io/png_reader.h -- PNG decoder on libpng: palette, grey,
// grey + alpha, RGB and RGBA, 1 to 16 bits, interlaced or not. Not
// documented API.
//
// libpng reports errors by longjmp. The two functions that call libpng under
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
  bool bad_palette_index;
};

struct Png_header {
  png_uint_32 width;
  png_uint_32 height;
  int bit_depth;
  int channels;
  std::size_t row_bytes;
  bool interlaced;
};

inline void png_error_handler(png_structp png, png_const_charp message) {
  auto* state = static_cast<Png_read_state*>(png_get_error_ptr(png));
  std::strncpy(state->message, message ? message : "unknown libpng error",
               sizeof(state->message) - 1);
  state->message[sizeof(state->message) - 1] = '\0';
  png_longjmp(png, 1);
}

// Warnings are dropped, except the one that says a pixel's palette index is
// outside the palette (libpng reports it as a benign error).
inline void png_warning_handler(png_structp png, png_const_charp message) {
  if (message && std::strstr(message, "palette index"))
    static_cast<Png_read_state*>(png_get_error_ptr(png))->bad_palette_index = true;
}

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
  png_set_check_for_invalid_index(png, 1);
  png_read_info(png, info);
  png_set_expand(png); // palette -> RGB, grey < 8 bits -> 8 bits, tRNS -> alpha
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
  Png_read_state state{data, size, 8, {0}, false};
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

  Image_layout layout;
  layout.width = header.width;
  layout.height = header.height;
  layout.channels = unsigned(header.channels);
  layout.max_value = header.bit_depth == 16 ? 65535 : 255;
  sink.start(layout);

  const std::size_t per_row = layout.width * layout.channels;
  std::vector<std::uint16_t> wide(header.bit_depth == 16 ? per_row : 0);
  auto deliver = [&](std::size_t y, const unsigned char* row) {
    if (header.bit_depth == 8) {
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
    if (state.bad_palette_index) throw Format_error("invalid PNG file: a pixel's palette index is outside the palette");
    for (std::size_t y = 0; y < header.height; ++y) deliver(y, rows[y]);
    return;
  }
  std::vector<unsigned char> row(header.row_bytes);
  for (std::size_t y = 0; y < header.height; ++y) {
    if (!png_read_row_guarded(png, row.data())) throw failed();
    deliver(y, row.data());
  }
  if (!png_read_end_guarded(png)) throw failed();
  if (state.bad_palette_index) throw Format_error("invalid PNG file: a pixel's palette index is outside the palette");
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_PNG_READER_H
