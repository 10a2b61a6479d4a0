// phasemesh/internal/io/pnm_reader.h -- decoder of Netpbm files: PBM, PGM and
// PPM, plain (P1, P2, P3) and binary (P4, P5, P6), maxval up to 65535.
// Not documented API.
//
// Boost.GIL's PNM reader accepts only maxval <= 255 and stops silently on a
// truncated plain file, so phasemesh decodes Netpbm itself: the format is a
// few lines of header and a raster, and every way it can be broken is
// reported as a Format_error here.
#ifndef PHASEMESH_INTERNAL_IO_PNM_READER_H
#define PHASEMESH_INTERNAL_IO_PNM_READER_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/image_rows.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace phasemesh {
namespace internal {

class Pnm_decoder {
public:
  Pnm_decoder(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}

  template <class Sink>
  void decode(Sink& sink) {
    if (size_ < 2 || data_[0] != 'P' || data_[1] < '1' || data_[1] > '6')
      throw Format_error("not a PNM file (expected P1 to P6)");
    const int kind = data_[1] - '0';
    position_ = 2;
    Image_layout layout;
    layout.width = header_number("width");
    layout.height = header_number("height");
    check_decoded_size("PNM", layout.width, layout.height, size_);
    const bool bitmap = kind == 1 || kind == 4;
    const std::size_t max_value = bitmap ? 1u : header_number("maxval");
    if (max_value < 1 || max_value > 65535)
      throw Format_error("PNM maxval " + std::to_string(max_value) + " is out of range [1, 65535]");
    layout.max_value = double(max_value);
    layout.channels = (kind == 3 || kind == 6) ? 3u : 1u;
    const std::size_t per_row = layout.width * layout.channels;
    auto too_large = [&](std::size_t v) {
      return Format_error("PNM sample " + std::to_string(v) + " exceeds maxval " + std::to_string(max_value));
    };
    if (kind <= 3) {
      sink.start(layout);
      std::vector<std::uint16_t> row(per_row);
      for (std::size_t y = 0; y < layout.height; ++y) {
        for (std::size_t k = 0; k < per_row; ++k) {
          const std::size_t v = kind == 1 ? plain_bit() : header_number("sample");
          if (v > max_value) throw too_large(v);
          row[k] = std::uint16_t(kind == 1 ? 1 - v : v); // PBM: 1 is black
        }
        sink.row(y, static_cast<const std::uint16_t*>(row.data()));
      }
      return;
    }
    // Binary rasters start after exactly one whitespace character.
    if (position_ >= size_ || !is_space(data_[position_]))
      throw Format_error("PNM header must end with one whitespace character");
    ++position_;
    if (kind == 4) {
      const std::size_t row_bytes = (layout.width + 7) / 8;
      need(row_bytes * layout.height);
      sink.start(layout);
      std::vector<std::uint8_t> row(layout.width);
      for (std::size_t y = 0; y < layout.height; ++y) {
        const unsigned char* bits = data_ + position_ + y * row_bytes;
        for (std::size_t x = 0; x < layout.width; ++x)
          row[x] = std::uint8_t(1 - ((bits[x / 8] >> (7 - x % 8)) & 1u));
        sink.row(y, static_cast<const std::uint8_t*>(row.data()));
      }
      return;
    }
    const std::size_t bytes_per_sample = max_value > 255 ? 2 : 1;
    need(per_row * layout.height * bytes_per_sample);
    sink.start(layout);
    const unsigned char* p = data_ + position_;
    if (bytes_per_sample == 1) {
      for (std::size_t y = 0; y < layout.height; ++y) {
        const std::uint8_t* row = p + y * per_row;
        if (max_value < 255)
          for (std::size_t k = 0; k < per_row; ++k)
            if (row[k] > max_value) throw too_large(row[k]);
        sink.row(y, row);
      }
      return;
    }
    std::vector<std::uint16_t> row(per_row);
    for (std::size_t y = 0; y < layout.height; ++y) {
      const unsigned char* bytes = p + 2 * y * per_row;
      for (std::size_t k = 0; k < per_row; ++k) {
        const unsigned v = (unsigned(bytes[2 * k]) << 8) | bytes[2 * k + 1];
        if (v > max_value) throw too_large(v);
        row[k] = std::uint16_t(v);
      }
      sink.row(y, static_cast<const std::uint16_t*>(row.data()));
    }
  }

private:
  static bool is_space(unsigned char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }

  void skip_space_and_comments() {
    while (position_ < size_) {
      if (is_space(data_[position_])) {
        ++position_;
      } else if (data_[position_] == '#') {
        while (position_ < size_ && data_[position_] != '\n' && data_[position_] != '\r')
          ++position_;
      } else {
        break;
      }
    }
  }

  std::size_t header_number(const char* what) {
    skip_space_and_comments();
    if (position_ >= size_)
      throw Format_error(std::string("PNM file is truncated: no ") + what);
    if (data_[position_] < '0' || data_[position_] > '9')
      throw Format_error(std::string("PNM file has no valid ") + what);
    std::size_t value = 0;
    while (position_ < size_ && data_[position_] >= '0' && data_[position_] <= '9') {
      value = value * 10 + std::size_t(data_[position_] - '0');
      if (value > (std::size_t(1) << 40))
        throw Format_error(std::string("PNM ") + what + " is too large");
      ++position_;
    }
    return value;
  }

  std::size_t plain_bit() {
    skip_space_and_comments();
    if (position_ >= size_) throw Format_error("PNM file is truncated: too few samples");
    const unsigned char c = data_[position_++];
    if (c != '0' && c != '1') throw Format_error("PBM sample must be 0 or 1");
    return std::size_t(c - '0');
  }

  void need(std::size_t bytes) const {
    if (size_ - position_ < bytes)
      throw Format_error("PNM file is truncated: the raster needs " + std::to_string(bytes) +
                         " bytes, the file has " + std::to_string(size_ - position_));
  }

  const unsigned char* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

/// Decodes a Netpbm file into `sink` (image_rows.h), row by row.
template <class Sink>
void decode_pnm(const unsigned char* data, std::size_t size, Sink& sink) {
  Pnm_decoder(data, size).decode(sink);
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_PNM_READER_H
