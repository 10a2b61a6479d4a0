// phasemesh/io/svg.h -- an SVG picture of a skeleton over its image.
//
// write_svg(out, mesh, image, options) draws the pixels of `image` (any model
// of ImageSamplingTraits), one rectangle per run of equal pixels in a row,
// coloured by category, then every element edge as a line and every pinned
// node as a dot. The picture is options.width_px wide and keeps the domain's
// aspect ratio; y points up as in the domain. Category colours: the image's
// own (Label_image::category_colours(), the colours of the file it was read
// from) when it has them and options.use_image_colours is set, otherwise a
// fixed palette of 12 colours (repeating). write_svg(out, mesh, domain,
// options) draws the mesh alone. The path overloads write atomically.
#ifndef PHASEMESH_IO_SVG_H
#define PHASEMESH_IO_SVG_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/internal/property_maps.h>
#include <phasemesh/skeleton.h>

#include <CGAL/number_utils.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace phasemesh {

/// Options of write_svg.
struct Svg_options {
  double width_px = 800;         ///< width of the picture in SVG pixels
  bool use_image_colours = true; ///< colour categories as in the image file
  double line_width_px = 1.0;    ///< width of the element edges
};

namespace internal {

/// The fixed category palette of pictures (Tableau 10 plus two).
inline std::uint32_t palette_colour(std::size_t category) {
  static const std::uint32_t palette[12] = {0x4e79a7, 0xf28e2b, 0xe15759, 0x76b7b2,
                                            0x59a14f, 0xedc948, 0xb07aa1, 0xff9da7,
                                            0x9c755f, 0xbab0ac, 0x86bcb6, 0xd37295};
  return palette[category % 12];
}

inline std::string svg_colour(std::uint32_t rgb) {
  char text[8];
  std::snprintf(text, sizeof(text), "#%06x", unsigned(rgb & 0xffffffu));
  return text;
}

template <class Image, class = void>
struct Has_category_colours : std::false_type {};
template <class Image>
struct Has_category_colours<Image, std::void_t<decltype(std::declval<const Image&>().category_colours())>>
    : std::true_type {};

template <class Image>
std::vector<std::uint32_t> category_colours(const Image& image, bool use_image_colours) {
  std::vector<std::uint32_t> colours;
  if constexpr (Has_category_colours<Image>::value)
    if (use_image_colours) colours.assign(image.category_colours().begin(), image.category_colours().end());
  if (colours.size() != std::size_t(image.number_of_categories())) {
    colours.clear();
    for (std::size_t c = 0; c < std::size_t(image.number_of_categories()); ++c)
      colours.push_back(palette_colour(c));
  }
  return colours;
}

struct Svg_frame {
  double scale_x, scale_y, height_px;
  double x(double v) const { return v * scale_x; }
  double y(double v) const { return height_px - v * scale_y; }
};

inline Svg_frame svg_begin(std::ostream& out, const Domain& domain, const Svg_options& options) {
  check_domain(domain);
  if (!(options.width_px > 0) || !(options.width_px < 1e6))
    throw Invalid_parameter("the picture width must be in (0, 1e6) pixels");
  const double scale = options.width_px / domain.width;
  const Svg_frame frame{scale, scale, domain.height * scale};
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << options.width_px
      << "\" height=\"" << frame.height_px << "\" viewBox=\"0 0 " << options.width_px << ' '
      << frame.height_px << "\">\n";
  return frame;
}

template <class Mesh>
void svg_mesh(std::ostream& out, const Mesh& mesh, const Svg_frame& frame,
              const Svg_options& options) {
  out << "<g stroke=\"#000000\" stroke-width=\"" << options.line_width_px
      << "\" stroke-linecap=\"round\" fill=\"none\">\n<path d=\"";
  for (auto e : mesh.edges()) {
    const auto& a = mesh.point(mesh.vertex(e, 0));
    const auto& b = mesh.point(mesh.vertex(e, 1));
    out << 'M' << frame.x(CGAL::to_double(a.x())) << ' ' << frame.y(CGAL::to_double(a.y()))
        << 'L' << frame.x(CGAL::to_double(b.x())) << ' ' << frame.y(CGAL::to_double(b.y()));
  }
  out << "\"/>\n</g>\n";
  if (const auto pinned =
          internal::find_property_map<typename Mesh::Vertex_index, bool>(mesh, "v:pinned")) {
    out << "<g fill=\"#d00000\">\n";
    for (auto v : mesh.vertices())
      if (get(*pinned, v)) {
        const auto& p = mesh.point(v);
        out << "<circle cx=\"" << frame.x(CGAL::to_double(p.x())) << "\" cy=\""
            << frame.y(CGAL::to_double(p.y())) << "\" r=\"" << 2 * options.line_width_px
            << "\"/>\n";
      }
    out << "</g>\n";
  }
}

} // namespace internal

/// Draws `mesh` over the pixels of `image` (see the file comment).
template <class Mesh, class ImageSamplingTraits>
void write_svg(std::ostream& out, const Mesh& mesh, const ImageSamplingTraits& image,
               const Svg_options& options = {}) {
  const Domain domain = domain_of(image);
  const std::vector<std::uint32_t> colours = internal::category_colours(image, options.use_image_colours);
  const auto old_precision = out.precision(6);
  const internal::Svg_frame frame = internal::svg_begin(out, domain, options);
  const double px = domain.pixel_width() * frame.scale_x;
  const double py = domain.pixel_height() * frame.scale_y;
  out << "<g shape-rendering=\"crispEdges\">\n";
  for (std::size_t j = 0; j < domain.pixels_y; ++j) {
    std::size_t i = 0;
    while (i < domain.pixels_x) {
      const auto c = image.category(i, j);
      std::size_t end = i + 1;
      while (end < domain.pixels_x && image.category(end, j) == c) ++end;
      out << "<rect x=\"" << double(i) * px << "\" y=\"" << frame.height_px - double(j + 1) * py
          << "\" width=\"" << double(end - i) * px << "\" height=\"" << py << "\" fill=\""
          << internal::svg_colour(colours[std::size_t(c)]) << "\"/>\n";
      i = end;
    }
  }
  out << "</g>\n";
  internal::svg_mesh(out, mesh, frame, options);
  out << "</svg>\n";
  out.precision(old_precision);
}

/// Draws `mesh` alone over a white `domain`.
template <class Mesh>
void write_svg(std::ostream& out, const Mesh& mesh, const Domain& domain,
               const Svg_options& options = {}) {
  const auto old_precision = out.precision(6);
  const internal::Svg_frame frame = internal::svg_begin(out, domain, options);
  out << "<rect x=\"0\" y=\"0\" width=\"" << options.width_px << "\" height=\"" << frame.height_px
      << "\" fill=\"#ffffff\"/>\n";
  internal::svg_mesh(out, mesh, frame, options);
  out << "</svg>\n";
  out.precision(old_precision);
}

/// Writes the picture to a file, atomically.
template <class Mesh, class ImageOrDomain>
void write_svg(const std::string& path, const Mesh& mesh, const ImageOrDomain& image_or_domain,
               const Svg_options& options = {}) {
  internal::write_file_atomically(
      path, [&](std::ostream& out) { write_svg(out, mesh, image_or_domain, options); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_SVG_H
