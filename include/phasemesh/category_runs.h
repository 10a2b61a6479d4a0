// phasemesh/category_runs.h -- Category_runs: an image's pixel categories as
// run-length rows, built once from any model of ImageSamplingTraits and then
// shared by everything that measures elements against the image (category
// areas, homogeneity, transition points).
//
// Row j (from the bottom) is stored as the columns where a run of equal pixels
// starts and the category of each run, and bands of consecutive identical
// rows are noted (measuring then goes band by band), with the columns where
// the rows of two neighbouring bands differ (so that an element spans the
// bands that differ only outside it as one) and in which of 64 strips of
// columns they differ (so that an element passes over the bands that differ
// in other strips with one test each), and which 16 x 16 blocks of pixels
// have one category (so that a large element inside one category is
// recognised at once). Building costs one pass over the runs; memory is 8
// bytes per run, 20 per row, 24 per band, 8 per change between bands and 16
// per block (a 150 x 150 image with 8 grains has a few hundred runs; a
// 5000 x 5000 image 1.6 MB of blocks). category(i, j) is a binary search in
// row j; runs_starting_in(j, a, b) lists the run starts in [a, b) in order.
#ifndef PHASEMESH_CATEGORY_RUNS_H
#define PHASEMESH_CATEGORY_RUNS_H

#include <phasemesh/assertions.h>
#include <phasemesh/concepts.h>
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
  explicit Category_runs(const ImageSamplingTraits& image) {
    if constexpr (check_image_sampling_traits<ImageSamplingTraits>()) build(image);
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

  /// Calls f(j) for each row j in (j_first, j_end), in order, whose pixels in
  /// columns [i0, i1] are not those of row j - 1, until f returns false:
  /// where an element spanning those columns meets new pixels (bands of
  /// identical rows that differ only elsewhere count as one). Costs one test
  /// per band start in the rows, and a binary search in those that differ
  /// within the columns' strips.
  /// Precondition: j_end <= height(), i0 <= i1.
  template <class F>
  void for_each_change(std::size_t j_first, std::size_t j_end, std::size_t i0, std::size_t i1, F&& f) const {
    PHASEMESH_precondition(j_end <= height() && i0 <= i1);
    if (j_end <= j_first + 1) return; // no row strictly between
    const Band_start* starts = band_starts_.data();
    const std::size_t k_first = band_after_[j_first], k_end = band_after_[j_end - 1];
    const std::uint64_t strips = strip_mask(i0, i1);
    for (std::size_t k = k_first; k < k_end; ++k) {
      if (!(band_strips_[k] & strips)) continue; // no change in the columns' strips
      const Band_start* b = starts + k;
      if (b->last < i0 || b->first > i1) continue; // every change lies outside the columns
      const Change* first = changes_.data() + b->changes;
      const Change* last = changes_.data() + (b + 1)->changes;
      const Change* c = std::lower_bound(first, last, i0, [](const Change& x, std::size_t i) { return x.last < i; });
      if (c != last && c->first <= i1 && !f(std::size_t(b->row))) return;
    }
  }

  /// Whether the pixels of columns [i0, i1] and rows [j0, j1] all have one
  /// category; if so it is written to `c`. Constant time when the 16 x 16
  /// blocks that hold the box have one category; otherwise one binary search
  /// per row where the box's columns change.
  /// Precondition: i0 <= i1 < width(), j0 <= j1 < height().
  bool uniform_box(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1,
                   Category& c) const {
    PHASEMESH_precondition(i0 <= i1 && i1 < width() && j0 <= j1 && j1 < height());
    if (uniform_blocks(i0 / block_size, i1 / block_size, j0 / block_size, j1 / block_size, c)) return true;
    // Row j0, then the rows where the columns change.
    auto one_run = [&](std::size_t j, Category& here) {
      const auto r = row(j);
      const Run* after = std::upper_bound(r.first, r.second, i0, [](std::size_t column, const Run& run) {
        return column < run.start;
      });
      here = (after - 1)->category;
      return after == r.second || after->start > i1;
    };
    if (!one_run(j0, c)) return false;
    bool uniform = true;
    for_each_change(j0, j1 + 1, i0, i1, [&](std::size_t j) {
      Category here = 0;
      uniform = one_run(j, here) && here == c;
      return uniform;
    });
    return uniform;
  }

  /// The side of the blocks of pixels whose uniformity is tabulated.
  static constexpr std::size_t block_size = 16;

private:
  template <class ImageSamplingTraits>
  void build(const ImageSamplingTraits& image) {
    domain_ = domain_of(image);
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
    for (std::size_t j = 1; j < ny; ++j)
      if (group_first_[j] == j) note_changes(j - 1, j);
    band_starts_.push_back(Band_start{std::uint32_t(ny), 0, 0, std::uint32_t(changes_.size())}); // sentinel
    build_strips();
    build_blocks();
  }

  static constexpr Category mixed = Category(-1);

  // Blocks of block_size x block_size pixels: the category of each (or
  // `mixed`), and prefix sums over the block grid of the mixed blocks and of
  // the neighbours (left, below) of different categories, so that whether a
  // rectangle of blocks has one category is four lookups per table.
  void build_blocks() {
    const std::size_t nx = width(), ny = height();
    bx_ = (nx + block_size - 1) / block_size;
    by_ = (ny + block_size - 1) / block_size;
    std::vector<Category> block(bx_ * by_, 0);
    std::vector<Category> segment(bx_);
    for (std::size_t j = 0; j < ny; ++j) {
      const auto r = row(j);
      const Run* run = r.first;
      for (std::size_t b = 0; b < bx_; ++b) {
        const std::size_t first = b * block_size, last = (std::min)(nx, first + block_size) - 1;
        while (run + 1 != r.second && (run + 1)->start <= first) ++run;
        segment[b] = run + 1 != r.second && (run + 1)->start <= last ? mixed : run->category;
      }
      Category* out = &block[(j / block_size) * bx_];
      for (std::size_t b = 0; b < bx_; ++b)
        if (j % block_size == 0) out[b] = segment[b];
        else if (out[b] != segment[b]) out[b] = mixed;
    }
    block_category_ = block;
    auto table = [&](auto bad) {
      std::vector<std::uint32_t> t((bx_ + 1) * (by_ + 1), 0);
      for (std::size_t y = 0; y < by_; ++y)
        for (std::size_t x = 0; x < bx_; ++x)
          t[(y + 1) * (bx_ + 1) + x + 1] = std::uint32_t(bad(x, y) ? 1 : 0) + t[y * (bx_ + 1) + x + 1] +
                                           t[(y + 1) * (bx_ + 1) + x] - t[y * (bx_ + 1) + x];
      return t;
    };
    auto at = [&](std::size_t x, std::size_t y) { return block[y * bx_ + x]; };
    mixed_sum_ = table([&](std::size_t x, std::size_t y) { return at(x, y) == mixed; });
    left_sum_ = table([&](std::size_t x, std::size_t y) { return x > 0 && at(x, y) != at(x - 1, y); });
    below_sum_ = table([&](std::size_t x, std::size_t y) { return y > 0 && at(x, y) != at(x, y - 1); });
  }

  // The number of marks of table t in blocks [x0, x1] x [y0, y1].
  std::uint32_t block_count(const std::vector<std::uint32_t>& t, std::size_t x0, std::size_t x1, std::size_t y0,
                            std::size_t y1) const {
    const std::size_t w = bx_ + 1;
    return t[(y1 + 1) * w + x1 + 1] - t[y0 * w + x1 + 1] - t[(y1 + 1) * w + x0] + t[y0 * w + x0];
  }

  // Whether blocks [x0, x1] x [y0, y1] all have one category (written to c).
  bool uniform_blocks(std::size_t x0, std::size_t x1, std::size_t y0, std::size_t y1, Category& c) const {
    if (block_count(mixed_sum_, x0, x1, y0, y1) != 0) return false;
    if (x1 > x0 && block_count(left_sum_, x0 + 1, x1, y0, y1) != 0) return false;
    if (y1 > y0 && block_count(below_sum_, x0, x1, y0 + 1, y1) != 0) return false;
    c = block_category_[y0 * bx_ + x0];
    return true;
  }

  // For each row j, the first band start above j (band_after_: the index of
  // the first with a row > j), and the strips of columns (strip_width_
  // columns each, at most 64 of them) that hold the changes of each band
  // start, as bits: for_each_change passes over the band starts whose
  // changes lie in other strips with one test each.
  void build_strips() {
    band_after_.resize(height());
    for (std::size_t j = 0, k = 0; j < height(); ++j) {
      while (band_starts_[k].row <= j) ++k; // the sentinel's row is height()
      band_after_[j] = std::uint32_t(k);
    }
    strip_width_ = (std::max<std::size_t>)(1, (width() + 63) / 64);
    band_strips_.assign(band_starts_.size(), 0);
    for (std::size_t k = 0; k + 1 < band_starts_.size(); ++k)
      for (std::uint32_t c = band_starts_[k].changes; c < band_starts_[k + 1].changes; ++c)
        band_strips_[k] |= strip_mask(changes_[c].first, changes_[c].last);
  }

  // The bits of the strips that hold columns [i0, i1].
  std::uint64_t strip_mask(std::size_t i0, std::size_t i1) const {
    const std::size_t s0 = (std::min<std::size_t>)(63, i0 / strip_width_);
    const std::size_t s1 = (std::min<std::size_t>)(63, i1 / strip_width_);
    const std::uint64_t up_to_s1 = s1 == 63 ? ~std::uint64_t(0) : (std::uint64_t(1) << (s1 + 1)) - 1;
    return up_to_s1 & ~((std::uint64_t(1) << s0) - 1);
  }

  // Columns [first, last] where two consecutive rows differ.
  struct Change {
    std::uint32_t first, last;
  };

  // The first row of a band (not the bottom one): the columns [first, last]
  // holding every change from the row below, and where its changes begin.
  struct Band_start {
    std::uint32_t row, first, last, changes;
  };

  // Notes the column ranges where rows a and b = a + 1 differ, merged, in
  // order, and b as a band start.
  void note_changes(std::size_t a, std::size_t b) {
    const std::size_t nx = width(), begin = changes_.size();
    const auto ra = row(a), rb = row(b);
    const Run *x = ra.first, *y = rb.first;
    for (std::size_t column = 0; column < nx;) {
      const std::size_t x_end = x + 1 != ra.second ? (x + 1)->start : nx;
      const std::size_t y_end = y + 1 != rb.second ? (y + 1)->start : nx;
      const std::size_t end = (std::min)(x_end, y_end);
      if (x->category != y->category) {
        if (changes_.size() > begin && changes_.back().last + 1 == column)
          changes_.back().last = std::uint32_t(end - 1);
        else
          changes_.push_back(Change{std::uint32_t(column), std::uint32_t(end - 1)});
      }
      column = end;
      if (x_end == end && x + 1 != ra.second) ++x;
      if (y_end == end && y + 1 != rb.second) ++y;
    }
    PHASEMESH_assertion(changes_.size() > begin); // the rows differ
    band_starts_.push_back(Band_start{std::uint32_t(b), changes_[begin].first, changes_.back().last, std::uint32_t(begin)});
  }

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
  std::vector<Band_start> band_starts_; // and a sentinel at row height()
  std::vector<Change> changes_;
  std::vector<std::uint32_t> band_after_;   // per row: the first band start above it
  std::vector<std::uint64_t> band_strips_; // per band start, and 0 for the sentinel
  std::size_t strip_width_ = 1;
  std::size_t bx_ = 0, by_ = 0;
  std::vector<Category> block_category_;
  std::vector<std::uint32_t> mixed_sum_, left_sum_, below_sum_;
};

} // namespace phasemesh

#endif // PHASEMESH_CATEGORY_RUNS_H
