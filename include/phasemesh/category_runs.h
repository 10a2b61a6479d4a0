// phasemesh/category_runs.h -- Category_runs: an image's pixel categories as
// run-length rows, built once from any model of ImageSamplingTraits and then
// shared by everything that measures elements against the image (category
// areas, homogeneity, transition points).
//
// Row j (from the bottom) is stored as the columns where a run of equal pixels
// starts and the category of each run, and bands of consecutive identical
// rows are noted (measuring then goes band by band). Building costs one pass
// over the pixels; memory is 8 bytes per run and 8 per row (a 150 x 150 image
// with 8 grains has a few hundred runs). category(i, j) is a binary search in row j; runs_in(j, a, b)
// lists the run starts in [a, b) in order.
#ifndef PHASEMESH_CATEGORY_RUNS_H
#define PHASEMESH_CATEGORY_RUNS_H

#include <phasemesh/assertions.h>
#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

class Category_runs {
public:
  using Category = std::uint32_t;

  /// One run: the first column and the category of its pixels.
  struct Run {
    std::uint32_t start;
    Category category;
  };

  /// Builds the runs of `image`, a model of ImageSamplingTraits. Throws
  /// Invalid_parameter if the image's sizes are out of range or a category
  /// is not below number_of_categories().
  template <class ImageSamplingTraits>
  explicit Category_runs(const ImageSamplingTraits& image) : domain_(domain_of(image)) {
    number_of_categories_ = std::size_t(image.number_of_categories());
    const std::size_t nx = domain_.pixels_x, ny = domain_.pixels_y;
    row_begin_.reserve(ny + 1);
    for (std::size_t j = 0; j < ny; ++j) {
      row_begin_.push_back(runs_.size());
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t c = std::size_t(image.category(i, j));
        if (c >= number_of_categories_)
          throw Invalid_parameter("pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                                  ") has category " + std::to_string(c) + ", but the image has " +
                                  std::to_string(number_of_categories_) + " categories");
        if (i == 0 || runs_.back().category != c)
          runs_.push_back(Run{std::uint32_t(i), Category(c)});
      }
    }
    row_begin_.push_back(runs_.size());
    // Groups of consecutive rows with the same runs.
    group_first_.resize(ny);
    group_end_.resize(ny);
    for (std::size_t j = 0; j < ny; ++j)
      group_first_[j] = std::uint32_t(j > 0 && same_runs(j - 1, j) ? group_first_[j - 1] : j);
    for (std::size_t j = ny; j-- > 0;)
      group_end_[j] = std::uint32_t(j + 1 < ny && group_first_[j + 1] == group_first_[j] ? group_end_[j + 1] : j + 1);
  }

  /// The image's domain: physical size and pixel counts.
  const Domain& domain() const { return domain_; }
  std::size_t width() const { return domain_.pixels_x; }
  std::size_t height() const { return domain_.pixels_y; }
  std::size_t number_of_categories() const { return number_of_categories_; }
  /// Total number of runs in all rows.
  std::size_t number_of_runs() const { return runs_.size(); }

  /// The runs of row j, left to right.
  std::pair<const Run*, const Run*> row(std::size_t j) const {
    PHASEMESH_precondition(j < height());
    return {runs_.data() + row_begin_[j], runs_.data() + row_begin_[j + 1]};
  }

  /// Category of pixel (i, j). Precondition: i < width(), j < height().
  Category category(std::size_t i, std::size_t j) const {
    PHASEMESH_precondition(i < width() && j < height());
    const auto r = row(j);
    const Run* after = std::upper_bound(r.first, r.second, i, [](std::size_t column, const Run& run) {
      return column < run.start;
    });
    return (after - 1)->category;
  }

  /// The runs of row j whose first column lies in [a, b), in order.
  std::pair<const Run*, const Run*> runs_starting_in(std::size_t j, std::size_t a, std::size_t b) const {
    const auto r = row(j);
    auto by_start = [](const Run& run, std::size_t column) { return run.start < column; };
    const Run* first = std::lower_bound(r.first, r.second, a, by_start);
    const Run* last = std::lower_bound(first, r.second, b, by_start);
    return {first, last};
  }

  /// The rows [group_first(j), group_end(j)) around row j all have the same
  /// runs as row j (a band of identical rows, as in upscaled images).
  std::size_t group_first(std::size_t j) const {
    PHASEMESH_precondition(j < height());
    return group_first_[j];
  }
  std::size_t group_end(std::size_t j) const {
    PHASEMESH_precondition(j < height());
    return group_end_[j];
  }

  /// Whether the pixels of columns [i0, i1] and rows [j0, j1] all have one
  /// category; if so it is written to `c`. One binary search per band of
  /// identical rows.
  /// Precondition: i0 <= i1 < width(), j0 <= j1 < height().
  bool uniform_box(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1,
                   Category& c) const {
    PHASEMESH_precondition(i0 <= i1 && i1 < width() && j0 <= j1 && j1 < height());
    for (std::size_t j = j0; j <= j1; j = group_end_[j]) {
      const auto r = row(j);
      const Run* after = std::upper_bound(r.first, r.second, i0, [](std::size_t column, const Run& run) {
        return column < run.start;
      });
      if (after != r.second && after->start <= i1) return false;
      const Category here = (after - 1)->category;
      if (j == j0)
        c = here;
      else if (here != c)
        return false;
    }
    return true;
  }

private:
  bool same_runs(std::size_t a, std::size_t b) const {
    const auto ra = row(a), rb = row(b);
    if (ra.second - ra.first != rb.second - rb.first) return false;
    for (const Run *x = ra.first, *y = rb.first; x != ra.second; ++x, ++y)
      if (x->start != y->start || x->category != y->category) return false;
    return true;
  }

  Domain domain_;
  std::size_t number_of_categories_ = 0;
  std::vector<Run> runs_;
  std::vector<std::size_t> row_begin_;
  std::vector<std::uint32_t> group_first_, group_end_;
};

} // namespace phasemesh

#endif // PHASEMESH_CATEGORY_RUNS_H
