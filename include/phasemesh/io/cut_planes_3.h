// phasemesh/io/cut_planes_3.h -- a PNG picture of a 3D skeleton: three
// orthogonal cut planes through its volume, each with the voxels' categories
// and the skeleton's intersection with the plane drawn on them.
//
// write_cut_planes_png(out, skeleton, volume, options) paints three panels
// side by side, 10 pixels apart:
// - the plane z = c_z seen from +z (x to the right, y up),
// - the plane y = c_y seen from -y (x to the right, z up),
// - the plane x = c_x seen from +x (y to the right, z up),
// c = options.position (fractions of the box, default the centre; a plane
// exactly on a voxel boundary shows the voxels on its high side). Each
// panel's pixels take the colour of the voxel under their centre: the
// category's name when every name is a colour "#rrggbb" (as volumes read
// from colour images have), otherwise a fixed palette (io/svg.h's). Then each
// tetrahedron face that crosses the plane is drawn as the segment where it
// does (a face lying in the plane as its three edges), in black, about
// options.line_width_px wide: the outlines of the tetrahedra's sections.
// The largest side of a panel is options.panel_px pixels, the others in
// proportion (at least 1). 8-bit RGB.
//
// Throws Invalid_parameter for a panel size outside [16, 4096] pixels, a
// position outside [0, 1], or a volume whose physical size is not the
// skeleton's box; Error if libpng fails. The path overload writes
// atomically.
#ifndef PHASEMESH_IO_CUT_PLANES_3_H
#define PHASEMESH_IO_CUT_PLANES_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/io/png_picture.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace phasemesh {

/// The options of write_cut_planes_png.
struct Cut_planes_options {
  double panel_px = 320;                        ///< the largest side of a panel, in pixels
  std::array<double, 3> position = {0.5, 0.5, 0.5}; ///< the planes x, y, z as fractions of the box
  double line_width_px = 1;                     ///< the section outlines' width
};

namespace internal {

/// The colour of each category of `volume`: its name when every name is
/// "#rrggbb", the palette otherwise.
template <class Volume>
std::vector<std::uint32_t> volume_colours(const Volume& volume) {
  std::vector<std::uint32_t> colours;
  const std::size_t n = volume.number_of_categories();
  bool named = false;
  if constexpr (std::is_same<Volume, Label_volume_3>::value) {
    const auto& names = volume.category_names();
    named = names.size() == n;
    for (std::size_t c = 0; named && c < n; ++c) {
      const std::string& s = names[c];
      named = s.size() == 7 && s[0] == '#' && s.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
      if (named) colours.push_back(std::uint32_t(std::stoul(s.substr(1), nullptr, 16)));
    }
  }
  if (!named) {
    colours.clear();
    for (std::size_t c = 0; c < n; ++c) colours.push_back(palette_colour(c));
  }
  return colours;
}

} // namespace internal

/// Paints the three cut planes of `skeleton` over `volume` (see the file
/// comment). Volume is a model of VolumeSamplingTraits.
template <class K, class Volume>
void write_cut_planes_png(std::ostream& out, const Skeleton_3<K>& skeleton, const Volume& volume,
                          const Cut_planes_options& options = {}) {
  if (!(options.panel_px >= 16 && options.panel_px <= 4096))
    throw Invalid_parameter("the cut planes' panel size must be in [16, 4096] pixels");
  for (double p : options.position)
    if (!(p >= 0 && p <= 1)) throw Invalid_parameter("a cut plane's position must be a fraction in [0, 1]");
  internal::check_volume_of_skeleton(skeleton, volume, "write_cut_planes_png");
  const std::array<double, 3> size = {volume.physical_width(), volume.physical_height(), volume.physical_depth()};
  const std::array<std::size_t, 3> n = {volume.width(), volume.height(), volume.depth()};
  const std::vector<std::uint32_t> colours = internal::volume_colours(volume);
  // Panel p cuts axis normal[p]; its picture's right and up axes.
  const int normal[3] = {2, 1, 0}, right[3] = {0, 0, 1}, up[3] = {1, 2, 2};
  const double largest = *std::max_element(size.begin(), size.end());
  const double scale = options.panel_px / largest; // pixels per physical unit
  const long gap = 10;
  std::array<long, 3> w{}, h{}, left{};
  long total = 0;
  for (int p = 0; p < 3; ++p) {
    w[p] = std::max(1L, std::lround(size[right[p]] * scale));
    h[p] = std::max(1L, std::lround(size[up[p]] * scale));
    left[p] = total;
    total += w[p] + (p < 2 ? gap : 0);
  }
  const long height = *std::max_element(h.begin(), h.end());
  internal::Raster raster{std::size_t(total), std::size_t(height)};
  std::array<double, 3> cut{};
  for (int a = 0; a < 3; ++a) cut[a] = options.position[a] * size[a];
  auto voxel_index = [&](int a, double x) {
    return std::min(n[a] - 1, std::size_t(std::max(0.0, std::floor(x / size[a] * double(n[a])))));
  };
  for (int p = 0; p < 3; ++p) {
    const int a = normal[p], r = right[p], u = up[p];
    std::array<std::size_t, 3> index{};
    index[a] = voxel_index(a, cut[a]);
    for (long y = 0; y < h[p]; ++y) {
      index[u] = voxel_index(u, (double(h[p]) - (double(y) + 0.5)) / scale);
      for (long x = 0; x < w[p]; ++x) {
        index[r] = voxel_index(r, (double(x) + 0.5) / scale);
        raster.set(left[p] + x, height - h[p] + y,
                   colours[std::size_t(volume.category(index[0], index[1], index[2]))]);
      }
    }
  }
  // The sections: each face's segment in each plane.
  std::vector<std::array<double, 3>> points(skeleton.number_of_nodes());
  for (std::uint32_t v = 0; v < skeleton.number_of_nodes(); ++v) {
    const auto& q = skeleton.point(v);
    points[v] = {CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())};
  }
  for (int p = 0; p < 3; ++p) {
    const int a = normal[p], r = right[p], u = up[p];
    auto draw = [&](const std::array<double, 3>& s, const std::array<double, 3>& t) {
      raster.line(double(left[p]) + s[r] * scale, double(height) - s[u] * scale, double(left[p]) + t[r] * scale,
                  double(height) - t[u] * scale, options.line_width_px, 0x000000);
    };
    for (const auto& element : skeleton.elements()) {
      double lo = points[element[0]][a], hi = lo;
      for (auto v : element) {
        lo = std::min(lo, points[v][a]);
        hi = std::max(hi, points[v][a]);
      }
      if (lo > cut[a] || hi < cut[a]) continue;
      for (int f = 0; f < 4; ++f) {
        std::array<std::uint32_t, 3> face{};
        for (int k = 0, m = 0; k < 4; ++k)
          if (k != f) face[m++] = element[k];
        std::array<double, 3> d{};
        for (int k = 0; k < 3; ++k) d[k] = points[face[k]][a] - cut[a];
        if (d[0] == 0 && d[1] == 0 && d[2] == 0) {
          for (int k = 0; k < 3; ++k) draw(points[face[k]], points[face[(k + 1) % 3]]);
          continue;
        }
        std::vector<std::array<double, 3>> crossing;
        for (int k = 0; k < 3; ++k) {
          const int l = (k + 1) % 3;
          if (d[k] == 0) crossing.push_back(points[face[k]]);
          if ((d[k] < 0 && d[l] > 0) || (d[k] > 0 && d[l] < 0)) {
            const double t = d[k] / (d[k] - d[l]);
            std::array<double, 3> x{};
            for (int c = 0; c < 3; ++c) x[c] = points[face[k]][c] + t * (points[face[l]][c] - points[face[k]][c]);
            crossing.push_back(x);
          }
        }
        if (crossing.size() == 2) draw(crossing[0], crossing[1]);
      }
    }
  }
  internal::encode_png(out, raster);
}

/// Writes the picture to a file, atomically.
template <class K, class Volume>
void write_cut_planes_png(const std::string& path, const Skeleton_3<K>& skeleton, const Volume& volume,
                          const Cut_planes_options& options = {}) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_cut_planes_png(out, skeleton, volume, options); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_CUT_PLANES_3_H
