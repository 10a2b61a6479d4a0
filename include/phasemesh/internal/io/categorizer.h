// phasemesh/internal/io/categorizer.h -- the sink of the image decoders
// (image_rows.h) that turns each row of samples into categories as it is
// decoded, so that no copy of the file's samples is ever made. Not
// documented API; the rules are read_image.h's.
#ifndef PHASEMESH_INTERNAL_IO_CATEGORIZER_H
#define PHASEMESH_INTERNAL_IO_CATEGORIZER_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/huge_pages.h>
#include <phasemesh/internal/io/image_rows.h>
#include <phasemesh/label_image.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace phasemesh {

/// The default of Image_read_options::max_pixels: 2^28 pixels (16,384 x
/// 16,384), about 1 GiB of categories.
constexpr std::size_t default_max_read_pixels = std::size_t(1) << 28;

/// How read_label_image turns pixels into categories (see phasemesh/io/read_image.h).
struct Image_read_options {
  /// The grey value is the category. Default: false.
  bool labels = false;
  /// Two phases split at this grey value. Default: none.
  std::optional<double> threshold_grey;
  /// The largest image read, in pixels; a larger one is refused before its
  /// pixels are decoded. Default: default_max_read_pixels. At most
  /// max_image_pixels.
  std::size_t max_pixels = default_max_read_pixels;
};

namespace internal {

/// The sink of the decoders; its options are the ones check_image_read_options
/// (phasemesh/io/read_image.h) accepted.
class Categorizer {
public:
  using Category = Label_image::Category;

  explicit Categorizer(const Image_read_options& options) : options_(options) {}

  /// Starts an image; a second call starts the next slice of a volume
  /// (read_volume_3.h), which must have the first one's size and samples,
  /// and its categories are numbered with the first one's.
  void start(const Image_layout& layout) {
    const std::size_t wf = layout.width, hf = layout.height;
    const bool transposed = layout.orientation >= 5 && layout.orientation <= 8;
    const std::size_t w_new = transposed ? hf : wf, h_new = transposed ? wf : hf;
    if (slices_ > 0) {
      if (w_new != width_ || h_new != height_)
        throw Format_error("slice " + std::to_string(slices_) + " is " + std::to_string(w_new) + " x " +
                           std::to_string(h_new) + " pixels, the first slice " + std::to_string(width_) + " x " +
                           std::to_string(height_) + ": the slices of a volume must have one size");
      if (layout.channels != layout_.channels || layout.format != layout_.format ||
          layout.max_value != layout_.max_value)
        throw Format_error("slice " + std::to_string(slices_) +
                           " stores its samples unlike the first slice (channels, bits or sample format): "
                           "the slices of a volume must have one layout");
    }
    layout_ = layout;
    width_ = w_new;
    height_ = h_new;
    const std::size_t n = width_ * height_;
    if (n > options_.max_pixels || (slices_ + 1) > options_.max_pixels / n) {
      if (slices_ > 0) {
        std::ostringstream s;
        s << "the volume has more than " << options_.max_pixels << " voxels at slice " << slices_ << " ("
          << width_ << " x " << height_ << " per slice), above the limit; raise the limit "
          << "(--max-voxels, Image_read_options::max_pixels) if the machine has the memory";
        throw Format_error(s.str());
      }
      std::ostringstream s;
      s.precision(2);
      s << "the image has " << width_ << " x " << height_ << " = " << n
        << " pixels, above the limit of " << options_.max_pixels << " pixels (reading it needs about "
        << std::fixed << double(n) * 8 / double(1u << 30)
        << " GiB, meshing it more); raise the limit (--max-pixels, Image_read_options::max_pixels) "
           "if the machine has the memory";
      throw Format_error(s.str());
    }
    if (layout.channels < 1 || layout.channels > 4) throw Format_error("unsupported number of channels");
    if (layout.channels > 1 && layout.format != Sample_format::unsigned_integer)
      throw Format_error("unsupported sample layout: signed or floating-point samples are read only "
                         "with one sample per pixel (grey)");
    // (x, y from the top) of file row r, column c is (x0 + xr r + xc c, y0 + yr r + yc c).
    const long W = long(wf), H = long(hf);
    long x0 = 0, xr = 0, xc = 1, y0 = 0, yr = 1, yc = 0;
    switch (layout.orientation) {
    case 1: break;
    case 2: x0 = W - 1; xc = -1; break;
    case 3: x0 = W - 1; xc = -1; y0 = H - 1; yr = -1; break;
    case 4: y0 = H - 1; yr = -1; break;
    case 5: xr = 1; xc = 0; yr = 0; yc = 1; break;
    case 6: x0 = H - 1; xr = -1; xc = 0; yr = 0; yc = 1; break;
    case 7: x0 = H - 1; xr = -1; xc = 0; y0 = W - 1; yr = 0; yc = -1; break;
    case 8: xr = 1; xc = 0; y0 = W - 1; yr = 0; yc = -1; break;
    default: throw Format_error("invalid orientation " + std::to_string(layout.orientation));
    }
    // Category index of (x, y from the top): (height - 1 - y) * width + x.
    const long w = long(width_), h = long(height_);
    base_ = long(slices_ * n) + (h - 1 - y0) * w + x0;
    stride_row_ = xr - yr * w;
    stride_column_ = xc - yc * w;
    if (slices_ == 0) assign_in_huge_pages(categories_, n, Category(0));
    else categories_.resize((slices_ + 1) * n, Category(0));
    ++slices_;
  }

  /// The number of images started (the slices of a volume).
  std::size_t slices() const { return slices_; }

  template <class T>
  void row(std::size_t r, const T* samples) {
    const unsigned c = layout_.channels;
    Category* out = categories_.data() + base_ + long(r) * stride_row_;
    const long step = stride_column_;
    const std::size_t w = layout_.width;
    if (options_.labels || options_.threshold_grey) {
      if (c >= 3)
        for (std::size_t k = 0; k < w; ++k)
          if (samples[k * c] != samples[k * c + 1] || samples[k * c] != samples[k * c + 2])
            throw Invalid_parameter(std::string(options_.labels ? "labels" : "a grey threshold") +
                                    " needs a grey image, and this one has colours");
      if (options_.labels) {
        for (std::size_t k = 0; k < w; ++k, out += step) {
          const T v = samples[k * c];
          if constexpr (!std::is_integral<T>::value || std::is_signed<T>::value) {
            if (!(v >= 0) || double(v) != std::floor(double(v)) || double(v) >= double(max_categories))
              throw Format_error(label_problem(double(v), r, k));
          } else if (double(v) >= double(max_categories)) {
            throw Format_error(label_problem(double(v), r, k));
          }
          *out = Category(v);
          top_ = std::max(top_, Category(v));
        }
      } else {
        const double g = *options_.threshold_grey;
        for (std::size_t k = 0; k < w; ++k, out += step) {
          const double v = double(samples[k * c]);
          if (std::isnan(v)) throw Format_error(nan_problem(r, k));
          *out = v >= g ? 1u : 0u;
          lowest_ = std::min(lowest_, v);
          highest_ = std::max(highest_, v);
        }
      }
      return;
    }
    for (std::size_t k = 0; k < w; ++k, out += step) {
      const T* p = samples + k * c;
      std::uint64_t key;
      if (c == 1) {
        key = order_key(p[0], r, k);
      } else {
        const std::uint64_t v0 = std::uint64_t(p[0]);
        const std::uint64_t alpha = c == 2 ? std::uint64_t(p[1]) : c == 4 ? std::uint64_t(p[3]) : 0;
        const std::uint64_t rgb = c <= 2 ? (v0 << 32) | (v0 << 16) | v0
                                         : (v0 << 32) | (std::uint64_t(p[1]) << 16) | std::uint64_t(p[2]);
        key = (rgb << 16) | alpha;
      }
      if (key != last_key_ || keys_.empty()) {
        last_key_ = key;
        last_id_ = id_of(key, p);
      }
      *out = last_id_;
    }
  }

  /// The categories, in phasemesh's order (row 0 at the bottom).
  Label_image finish() {
    std::vector<std::uint32_t> colours = finish_categories();
    Label_image image(width_, height_, std::move(categories_));
    image.set_category_colours(std::move(colours));
    return image;
  }

  /// Numbers the categories (see read_image.h) and returns the colour of
  /// each; categories() then holds them, slice after slice.
  std::vector<std::uint32_t> finish_categories() {
    std::vector<std::uint32_t> colours;
    if (options_.labels) {
      for (std::uint32_t v = 0; v <= top_; ++v) colours.push_back(grey(double(v)));
    } else if (options_.threshold_grey) {
      if (!(lowest_ < *options_.threshold_grey && highest_ >= *options_.threshold_grey)) {
        std::ostringstream s;
        s.precision(10);
        s << "the grey threshold " << *options_.threshold_grey << " puts every pixel in one phase: "
          << "the image's grey values run from " << lowest_ << " to " << highest_
          << " (a threshold G makes phase 1 of the values >= G)";
        throw Invalid_parameter(s.str());
      }
      colours = {0x000000u, 0xffffffu};
    } else {
      // First-seen numbering to increasing colour value.
      const std::size_t k = keys_.size();
      std::vector<Category> order(k);
      for (std::size_t m = 0; m < k; ++m) order[m] = Category(m);
      std::sort(order.begin(), order.end(), [&](Category a, Category b) { return keys_[a] < keys_[b]; });
      std::vector<Category> rank(k);
      bool identity = true;
      for (std::size_t m = 0; m < k; ++m) {
        rank[order[m]] = Category(m);
        identity = identity && order[m] == m;
      }
      if (!identity)
        for (Category& category : categories_) category = rank[category];
      colours.resize(k);
      const bool ramp = layout_.format != Sample_format::unsigned_integer;
      for (std::size_t m = 0; m < k; ++m)
        colours[m] = ramp ? grey(k == 1 ? 0.0 : 255.0 * double(m) / double(k - 1), 255.0) : colours_[order[m]];
    }
    return colours;
  }

  /// The categories of every slice, x fastest, then y from the bottom, then
  /// the slice (valid after finish_categories()).
  std::vector<Category>& categories() { return categories_; }
  std::size_t width() const { return width_; }
  std::size_t height() const { return height_; }

private:
  std::uint32_t grey(double v, double max) const {
    const double s = std::clamp(std::round(v * 255.0 / max), 0.0, 255.0);
    const std::uint32_t g = std::uint32_t(s);
    return (g << 16) | (g << 8) | g;
  }
  std::uint32_t grey(double v) const { return grey(v, layout_.max_value); }

  template <class T>
  std::uint32_t rgb8(const T* p) const {
    if (layout_.format != Sample_format::unsigned_integer) return 0; // ramp in finish()
    auto scale = [&](T v) {
      return std::uint32_t(std::clamp(std::round(double(v) * 255.0 / layout_.max_value), 0.0, 255.0));
    };
    if (layout_.channels <= 2) {
      const std::uint32_t g = scale(p[0]);
      return (g << 16) | (g << 8) | g;
    }
    return (scale(p[0]) << 16) | (scale(p[1]) << 8) | scale(p[2]);
  }

  /// The category id of `key` (in order of first appearance), a new one if
  /// it is new: an open-addressing table, linear probing, at most half full.
  template <class T>
  Category id_of(std::uint64_t key, const T* pixel) {
    if (2 * (keys_.size() + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(key) & mask;; i = (i + 1) & mask) {
      Slot& slot = slots_[i];
      if (slot.id == empty_slot) {
        if (keys_.size() == max_categories)
          throw Format_error("the image has more than " + std::to_string(max_categories) +
                             " distinct colours, the most categories phasemesh supports; segment it "
                             "first or use a grey threshold");
        slot = {key, Category(keys_.size())};
        keys_.push_back(key);
        colours_.push_back(rgb8(pixel));
        return slot.id;
      }
      if (slot.key == key) return slot.id;
    }
  }

  static std::size_t hash(std::uint64_t key) {
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdULL;
    key ^= key >> 33;
    return std::size_t(key);
  }

  void grow() {
    std::vector<Slot> old(std::max<std::size_t>(1024, 2 * slots_.size()), Slot{0, empty_slot});
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old)
      if (s.id != empty_slot) {
        std::size_t i = hash(s.key) & mask;
        while (slots_[i].id != empty_slot) i = (i + 1) & mask;
        slots_[i] = s;
      }
  }

  /// An unsigned key in the order of the sample values.
  template <class T>
  std::uint64_t order_key(T v, std::size_t r, std::size_t k) const {
    if constexpr (std::is_floating_point<T>::value) {
      double d = double(v);
      if (std::isnan(d)) throw Format_error(nan_problem(r, k));
      if (d == 0) d = 0; // -0 is 0
      std::uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      return (bits >> 63) ? ~bits : bits | (std::uint64_t(1) << 63);
    } else if constexpr (std::is_signed<T>::value) {
      return std::uint64_t(std::int64_t(v)) ^ (std::uint64_t(1) << 63);
    } else {
      return std::uint64_t(v);
    }
  }

  /// (x, y from the top) of file row r, column k, for messages.
  std::string where(std::size_t r, std::size_t k) const {
    const long n = long(width_ * height_);
    const long index = (base_ + long(r) * stride_row_ + long(k) * stride_column_) % n;
    const long w = long(width_);
    return "pixel (" + std::to_string(index % w) + ", " + std::to_string(long(height_) - 1 - index / w) +
           ") from the top left" + (slices_ > 1 ? " of slice " + std::to_string(slices_ - 1) : std::string());
  }
  std::string label_problem(double v, std::size_t r, std::size_t k) const {
    std::ostringstream s;
    s.precision(10);
    s << "labels: the value " << v << " at " << where(r, k) << " is not a category (an integer in [0, "
      << max_categories << "))";
    return s.str();
  }
  std::string nan_problem(std::size_t r, std::size_t k) const {
    return "the sample at " + where(r, k) + " is not a number (NaN)";
  }

  Image_read_options options_;
  Image_layout layout_;
  std::size_t width_ = 0, height_ = 0, slices_ = 0;
  long base_ = 0, stride_row_ = 0, stride_column_ = 0;
  std::vector<Category> categories_;
  // labels
  Category top_ = 0;
  // threshold
  double lowest_ = HUGE_VAL, highest_ = -HUGE_VAL;
  // colours
  struct Slot {
    std::uint64_t key;
    Category id;
  };
  static constexpr Category empty_slot = ~Category(0);
  std::vector<Slot> slots_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> colours_;
  std::uint64_t last_key_ = 0;
  Category last_id_ = 0;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_CATEGORIZER_H
