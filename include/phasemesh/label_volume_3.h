// phasemesh/label_volume_3.h -- Label_volume_3, the default model of the
// VolumeSamplingTraits concept (doc/concept_volume_sampling_traits.md): a
// box of voxel categories with a physical size.
//
// Voxel (i, j, k) is column i (x), row j (y, counted from the bottom of a
// slice image, so y points up) and slice k (z); it covers
// [i dx, (i+1) dx] x [j dy, (j+1) dy] x [k dz, (k+1) dz] with the box's
// corner at the origin. This is OOF3D's convention (doc/method_3.md).
// Categories are the integers 0 .. number_of_categories() - 1.
#ifndef PHASEMESH_LABEL_VOLUME_3_H
#define PHASEMESH_LABEL_VOLUME_3_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/label_image.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

/// The largest number of voxels a volume may have (2^31).
constexpr std::size_t max_volume_voxels = std::size_t(1) << 31;

/// Throws Invalid_parameter unless nx, ny, nz are each in
/// [1, max_image_side] and the volume has at most max_volume_voxels voxels.
inline void check_voxel_counts(std::size_t nx, std::size_t ny, std::size_t nz) {
  const bool sides = nx >= 1 && ny >= 1 && nz >= 1 && nx <= max_image_side && ny <= max_image_side &&
                     nz <= max_image_side;
  if (!sides || double(nx) * double(ny) * double(nz) > double(max_volume_voxels)) {
    std::ostringstream s;
    s << "a volume of " << nx << " x " << ny << " x " << nz << " voxels is out of range: each side must be in [1, "
      << max_image_side << "] and the volume at most " << max_volume_voxels << " voxels";
    throw Invalid_parameter(s.str());
  }
}

/// A label volume: width() x height() x depth() voxel categories and a
/// physical size. Model of VolumeSamplingTraits.
class Label_volume_3 {
public:
  using Category = std::uint32_t;

  /// A volume from its categories, x fastest, then y from the bottom, then
  /// z: the category of voxel (i, j, k) is categories[i + nx (j + ny k)].
  /// The physical size defaults to one unit per voxel.
  /// Throws Invalid_parameter if the sizes are out of range, if
  /// categories.size() != nx ny nz, or if a category is not below
  /// max_categories.
  Label_volume_3(std::size_t nx, std::size_t ny, std::size_t nz, std::vector<Category> categories)
    : nx_(nx), ny_(ny), nz_(nz), categories_(std::move(categories)) {
    check_voxel_counts(nx, ny, nz);
    if (categories_.size() != nx * ny * nz) {
      std::ostringstream s;
      s << "a " << nx << " x " << ny << " x " << nz << " label volume needs " << nx * ny * nz
        << " categories, got " << categories_.size();
      throw Invalid_parameter(s.str());
    }
    number_of_categories_ = internal::checked_number_of_categories(categories_);
    size_[0] = double(nx);
    size_[1] = double(ny);
    size_[2] = double(nz);
  }

  /// Voxels along x.
  std::size_t width() const { return nx_; }
  /// Voxels along y.
  std::size_t height() const { return ny_; }
  /// Voxels along z (slices).
  std::size_t depth() const { return nz_; }
  /// Category of voxel (i, j, k). Precondition: i < width(), j < height(),
  /// k < depth().
  Category category(std::size_t i, std::size_t j, std::size_t k) const {
    return categories_[i + nx_ * (j + ny_ * k)];
  }
  /// One more than the largest category (categories need not all occur).
  std::size_t number_of_categories() const { return number_of_categories_; }
  /// Physical extent of the box along x.
  double physical_width() const { return size_[0]; }
  /// Physical extent of the box along y.
  double physical_height() const { return size_[1]; }
  /// Physical extent of the box along z.
  double physical_depth() const { return size_[2]; }

  /// Sets the physical size of the box. Throws Invalid_parameter, leaving
  /// the volume unchanged, unless each side is finite, within
  /// [min_physical_length, max_physical_length], and every voxel is at least
  /// min_physical_length on a side.
  void set_physical_size(double x, double y, double z) {
    const double sides[3] = {x, y, z};
    const std::size_t counts[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) {
      const double s = sides[a];
      if (!(std::isfinite(s) && s >= min_physical_length && s <= max_physical_length &&
            s / double(counts[a]) >= min_physical_length)) {
        std::ostringstream m;
        m.precision(10);
        m << "the physical size " << s << " along " << "xyz"[a] << " is out of range: it must be finite, in ["
          << min_physical_length << ", " << max_physical_length << "], and give voxels of at least "
          << min_physical_length;
        throw Invalid_parameter(m.str());
      }
    }
    size_[0] = x;
    size_[1] = y;
    size_[2] = z;
  }

  /// The categories, x fastest, then y from the bottom, then z.
  const std::vector<Category>& categories() const { return categories_; }

  /// The name (a colour "#rrggbb", or a pixel group's name) of each
  /// category, if known; empty otherwise.
  const std::vector<std::string>& category_names() const { return names_; }
  /// Sets the names of the categories. Throws Invalid_parameter unless
  /// there is one name per category (or none).
  void set_category_names(std::vector<std::string> names) {
    if (!names.empty() && names.size() != number_of_categories_)
      throw Invalid_parameter("a volume with " + std::to_string(number_of_categories_) +
                              " categories needs as many names, got " + std::to_string(names.size()));
    names_ = std::move(names);
  }

private:
  std::size_t nx_, ny_, nz_;
  std::vector<Category> categories_;
  std::size_t number_of_categories_ = 1;
  double size_[3] = {1, 1, 1};
  std::vector<std::string> names_;
};

} // namespace phasemesh

#endif // PHASEMESH_LABEL_VOLUME_3_H
