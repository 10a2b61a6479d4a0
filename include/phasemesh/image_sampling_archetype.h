// phasemesh/image_sampling_archetype.h -- a model of ImageSamplingTraits
// (doc/concepts.md) with exactly what the concept asks for and nothing
// more: no copy, no assignment, no default construction, no colours, no raw
// data. Compile your own algorithms over it to be sure they need no more than
// the concept; phasemesh's test suite runs its algorithms over it.
//
//   Image_sampling_archetype image(width, height, categories, number_of_categories,
//                                  physical_width, physical_height);
//   Image_sampling_archetype image(any_model);  // a copy of any model's pixels
//
// `categories` holds width x height categories, row by row from the bottom
// row (j = 0), each row left to right.
#ifndef PHASEMESH_IMAGE_SAMPLING_ARCHETYPE_H
#define PHASEMESH_IMAGE_SAMPLING_ARCHETYPE_H

#include <phasemesh/concepts.h>
#include <phasemesh/exceptions.h>

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace phasemesh {

class Image_sampling_archetype {
public:
  /// Throws Invalid_parameter if `categories` does not hold width x height
  /// values.
  Image_sampling_archetype(std::size_t width, std::size_t height, std::vector<std::size_t> categories,
                           std::size_t number_of_categories, double physical_width, double physical_height)
      : width_(width), height_(height), categories_(std::move(categories)),
        number_of_categories_(number_of_categories), physical_width_(physical_width),
        physical_height_(physical_height) {
    if (categories_.size() != width_ * height_)
      throw Invalid_parameter("an image of " + std::to_string(width_) + " x " + std::to_string(height_) +
                              " pixels needs as many categories, got " + std::to_string(categories_.size()));
  }

  /// A copy of the pixels, sizes and categories of any model of
  /// ImageSamplingTraits.
  template <class ImageSamplingTraits,
            class = std::enable_if_t<!std::is_same<ImageSamplingTraits, Image_sampling_archetype>::value>>
  explicit Image_sampling_archetype(const ImageSamplingTraits& image)
      : width_(std::size_t(image.width())), height_(std::size_t(image.height())),
        number_of_categories_(std::size_t(image.number_of_categories())),
        physical_width_(double(image.physical_width())), physical_height_(double(image.physical_height())) {
    static_assert(is_image_sampling_traits<ImageSamplingTraits>::value,
                  "phasemesh: Image_sampling_archetype copies a model of ImageSamplingTraits (doc/concepts.md)");
    categories_.reserve(width_ * height_);
    for (std::size_t j = 0; j < height_; ++j)
      for (std::size_t i = 0; i < width_; ++i) categories_.push_back(std::size_t(image.category(i, j)));
  }

  Image_sampling_archetype(const Image_sampling_archetype&) = delete;
  Image_sampling_archetype& operator=(const Image_sampling_archetype&) = delete;

  std::size_t width() const { return width_; }
  std::size_t height() const { return height_; }
  std::size_t category(std::size_t i, std::size_t j) const { return categories_[j * width_ + i]; }
  std::size_t number_of_categories() const { return number_of_categories_; }
  double physical_width() const { return physical_width_; }
  double physical_height() const { return physical_height_; }

private:
  std::size_t width_, height_;
  std::vector<std::size_t> categories_;
  std::size_t number_of_categories_;
  double physical_width_, physical_height_;
};

} // namespace phasemesh

#endif // PHASEMESH_IMAGE_SAMPLING_ARCHETYPE_H
