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
#include <phasemesh/internal/io/raw_image.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace phasemesh {
namespace internal {

class Pnm_decoder {
public:
  Pnm_decoder(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}

  Raw_image decode() {
    if (size_ < 2 || data_[0] != 'P' || data_[1] < '1' || data_[1] > '6')
      throw Format_error("not a PNM file (expected P1 to P6)");
    const int kind = data_[1] - '0';
    position_ = 2;
    Raw_image image;
    image.width = header_number("width");
    image.height = header_number("height");
    check_decoded_size("PNM", image.width, image.height, size_);
    const bool bitmap = kind == 1 || kind == 4;
    image.max_value = bitmap ? 1u : unsigned(header_number("maxval"));
    if (image.max_value < 1 || image.max_value > 65535)
      throw Format_error("PNM maxval " + std::to_string(image.max_value) +
                         " is out of range [1, 65535]");
    image.channels = (kind == 3 || kind == 6) ? 3u : 1u;
    const std::size_t count = image.width * image.height * image.channels;
    image.samples.resize(count);
    if (kind <= 3) {
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t v = kind == 1 ? plain_bit() : header_number("sample");
        if (v > image.max_value)
          throw Format_error("PNM sample " + std::to_string(v) + " exceeds maxval " +
                             std::to_string(image.max_value));
        image.samples[k] = std::uint16_t(kind == 1 ? 1 - v : v); // PBM: 1 is black
      }
      return image;
    }
    // Binary rasters start after exactly one whitespace character.
    if (position_ >= size_ || !is_space(data_[position_]))
      throw Format_error("PNM header must end with one whitespace character");
    ++position_;
    if (kind == 4) {
      const std::size_t row_bytes = (image.width + 7) / 8;
      need(row_bytes * image.height);
      for (std::size_t y = 0; y < image.height; ++y)
        for (std::size_t x = 0; x < image.width; ++x) {
          const unsigned char byte = data_[position_ + y * row_bytes + x / 8];
          const unsigned bit = (byte >> (7 - x % 8)) & 1u;
          image.samples[y * image.width + x] = std::uint16_t(1 - bit);
        }
      return image;
    }
    const std::size_t bytes_per_sample = image.max_value > 255 ? 2 : 1;
    need(count * bytes_per_sample);
    const unsigned char* p = data_ + position_;
    for (std::size_t k = 0; k < count; ++k) {
      const unsigned v = bytes_per_sample == 2 ? (unsigned(p[2 * k]) << 8) | p[2 * k + 1] : p[k];
      if (v > image.max_value)
        throw Format_error("PNM sample " + std::to_string(v) + " exceeds maxval " +
                           std::to_string(image.max_value));
      image.samples[k] = std::uint16_t(v);
    }
    return image;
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

inline Raw_image decode_pnm(const unsigned char* data, std::size_t size) {
  return Pnm_decoder(data, size).decode();
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_PNM_READER_H
