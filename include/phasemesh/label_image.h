// phasemesh/label_image.h -- Label_image, the default model of the
// ImageSamplingTraits concept (doc/concepts.md): a grid of pixel categories
// with a physical size.
//
// Pixel (i, j) is column i and row j counted from the bottom: j = 0 is the
// last row of an image file, so y points up as in OOF2. Categories are the
// integers 0 .. number_of_categories() - 1.
#ifndef PHASEMESH_LABEL_IMAGE_H
#define PHASEMESH_LABEL_IMAGE_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <utility>
#include <vector>

namespace phasemesh {

/// The largest number of categories an image may have.
constexpr std::size_t max_categories = std::size_t(1) << 16;

namespace internal {
/// One more than the largest of `categories` (1 if empty). Throws
/// Invalid_parameter if a category is not below max_categories.
inline std::size_t checked_number_of_categories(const std::vector<std::uint32_t>& categories) {
  std::uint32_t top = 0;
  for (std::uint32_t c : categories) top = std::max(top, c);
  if (std::size_t(top) >= max_categories) {
    std::ostringstream s;
    s << "category " << top << " is out of range: at most " << max_categories << " categories are supported";
    throw Invalid_parameter(s.str());
  }
  return std::size_t(top) + 1;
}
} // namespace internal

/// A label image: width() x height() pixel categories and a physical size.
/// Model of ImageSamplingTraits.
class Label_image {
public:
  using Category = std::uint32_t;

  /// An image of `width` x `height` pixels, every pixel in category 0,
  /// one unit of physical length per pixel.
  Label_image(std::size_t width, std::size_t height)
    : Label_image(width, height, checked_zeros(width, height)) {}

  /// An image from its categories, row by row from the bottom row (j = 0):
  /// the category of pixel (i, j) is categories[j * width + i]. The physical
  /// size defaults to one unit per pixel.
  /// Throws Invalid_parameter if the sizes are out of range, if
  /// categories.size() != width * height, or if a category is not below
  /// max_categories.
  Label_image(std::size_t width, std::size_t height, std::vector<Category> categories)
    : width_(width), height_(height), categories_(std::move(categories)) {
    check_pixel_counts(width, height);
    if (categories_.size() != width * height) {
      std::ostringstream s;
      s << "a " << width << " x " << height << " label image needs " << width * height
        << " categories, got " << categories_.size();
      throw Invalid_parameter(s.str());
    }
    number_of_categories_ = internal::checked_number_of_categories(categories_);
    physical_width_ = double(width);
    physical_height_ = double(height);
  }

  /// Number of pixel columns.
  std::size_t width() const { return width_; }
  /// Number of pixel rows.
  std::size_t height() const { return height_; }
  /// Category of pixel (i, j), j counted from the bottom row.
  /// Precondition: i < width(), j < height().
  Category category(std::size_t i, std::size_t j) const { return categories_[j * width_ + i]; }
  /// One more than the largest category (categories need not all occur).
  std::size_t number_of_categories() const { return number_of_categories_; }
  /// Physical width W of the whole image.
  double physical_width() const { return physical_width_; }
  /// Physical height H of the whole image.
  double physical_height() const { return physical_height_; }
  /// Physical width of one pixel, W / width().
  double pixel_width() const { return physical_width_ / double(width_); }
  /// Physical height of one pixel, H / height().
  double pixel_height() const { return physical_height_ / double(height_); }

  /// Sets the physical size of the whole image (pixels may become
  /// non-square). Throws Invalid_parameter, leaving the image unchanged,
  /// unless the domain it makes passes check_domain (both finite, in
  /// [min_physical_length, max_physical_length], pixels at least
  /// min_physical_length on a side).
  void set_physical_size(double width, double height) {
    check_domain(Domain{width, height, width_, height_});
    physical_width_ = width;
    physical_height_ = height;
  }

  /// The categories, row by row from the bottom row.
  const std::vector<Category>& categories() const { return categories_; }

  /// The colour (0xRRGGBB) each category had in the file it was read from,
  /// if known; empty otherwise. Used by pictures.
  const std::vector<std::uint32_t>& category_colours() const { return colours_; }
  /// Sets the colours of the categories. Throws Invalid_parameter unless
  /// there is one colour per category (or none).
  void set_category_colours(std::vector<std::uint32_t> colours) {
    if (!colours.empty() && colours.size() != number_of_categories_)
      throw Invalid_parameter("an image with " + std::to_string(number_of_categories_) +
                              " categories needs as many colours, got " +
                              std::to_string(colours.size()));
    colours_ = std::move(colours);
  }

private:
  static std::vector<Category> checked_zeros(std::size_t width, std::size_t height) {
    check_pixel_counts(width, height);
    return std::vector<Category>(width * height, 0);
  }

  std::size_t width_;
  std::size_t height_;
  std::vector<Category> categories_;
  std::size_t number_of_categories_ = 1;
  double physical_width_ = 1.0;
  double physical_height_ = 1.0;
  std::vector<std::uint32_t> colours_;
};

} // namespace phasemesh

#endif // PHASEMESH_LABEL_IMAGE_H
