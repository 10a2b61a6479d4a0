// phasemesh/io/svg.h -- an SVG picture of a skeleton over its image.
//
// write_svg(out, mesh, image, options) draws, by options.fill,
// - Svg_fill::pixels (default): the pixels of `image` (any model of
//   ImageSamplingTraits), one rectangle per run of equal pixels in a row,
//   coloured by category;
// - Svg_fill::categories: every element filled with the colour of its
//   dominant category (f:category; grey for -1, illegal);
// - Svg_fill::homogeneity: every element filled by its homogeneity
//   (f:homogeneity) on a ramp from red (0) over orange (0.6) and pale yellow
//   (0.9) to green (1);
// then every element edge as a line and every pinned node as a dot. The
// element fills need the maps that compute_homogeneity or
// assign_element_measures write; without them Invalid_parameter is thrown. The picture is options.width_px wide and keeps the domain's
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

/// What write_svg paints under the element edges.
enum class Svg_fill { pixels, categories, homogeneity };

/// Options of write_svg.
struct Svg_options {
  Svg_fill fill = Svg_fill::pixels; ///< pixels, or elements by category or homogeneity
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

/// The homogeneity ramp of pictures: red, orange, pale yellow, green.
inline std::uint32_t homogeneity_colour(double h) {
  static const double stops[4] = {0.0, 0.6, 0.9, 1.0};
  static const std::uint32_t colours[4] = {0xd7191c, 0xfdae61, 0xffffbf, 0x1a9641};
  if (!(h > 0)) return colours[0];
  if (h >= 1) return colours[3];
  std::size_t k = 0;
  while (h > stops[k + 1]) ++k;
  const double t = (h - stops[k]) / (stops[k + 1] - stops[k]);
  std::uint32_t rgb = 0;
  for (int shift = 16; shift >= 0; shift -= 8) {
    const double a = double((colours[k] >> shift) & 0xff), b = double((colours[k + 1] >> shift) & 0xff);
    rgb |= std::uint32_t(a + t * (b - a) + 0.5) << shift;
  }
  return rgb;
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

/// The fill colour of each element of a picture (Svg_fill::categories or
/// homogeneity), from the maps compute_homogeneity or assign_element_measures
/// write. Throws Invalid_parameter, naming `picture`, when a map is missing.
template <class Mesh>
class Element_fills {
  using Face = typename Mesh::Face_index;

public:
  Element_fills(const Mesh& mesh, const Svg_options& options, const std::vector<std::uint32_t>& colours,
                const std::string& picture)
    : fill_(options.fill), colours_(colours),
      category_(internal::find_property_map<Face, int>(mesh, "f:category")),
      homogeneity_(internal::find_property_map<Face, double>(mesh, "f:homogeneity")) {
    if (fill_ == Svg_fill::categories && !category_)
      throw Invalid_parameter(picture + " filled by category needs the element categories (f:category)");
    if (fill_ == Svg_fill::homogeneity && !homogeneity_)
      throw Invalid_parameter(picture + " filled by homogeneity needs the element homogeneities (f:homogeneity)");
  }

  std::uint32_t operator()(Face f) const {
    if (fill_ == Svg_fill::homogeneity) return homogeneity_colour(get(*homogeneity_, f));
    const int c = get(*category_, f);
    if (c < 0) return 0x808080; // illegal
    return std::size_t(c) < colours_.size() ? colours_[std::size_t(c)] : palette_colour(std::size_t(c));
  }

private:
  Svg_fill fill_;
  const std::vector<std::uint32_t>& colours_;
  decltype(internal::find_property_map<Face, int>(std::declval<const Mesh&>(), "")) category_;
  decltype(internal::find_property_map<Face, double>(std::declval<const Mesh&>(), "")) homogeneity_;
};

template <class Mesh>
void svg_element_fills(std::ostream& out, const Mesh& mesh, const Svg_frame& frame,
                       const Svg_options& options, const std::vector<std::uint32_t>& colours) {
  using Face = typename Mesh::Face_index;
  const Element_fills<Mesh> fill_of(mesh, options, colours, "an SVG");
  out << "<g stroke=\"none\">\n";
  for (Face f : mesh.faces()) {
    const std::uint32_t rgb = fill_of(f);
    out << "<path fill=\"" << svg_colour(rgb) << "\" d=\"";
    char command = 'M';
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      const auto& p = mesh.point(v);
      out << command << frame.x(CGAL::to_double(p.x())) << ' ' << frame.y(CGAL::to_double(p.y()));
      command = 'L';
    }
    out << "Z\"/>\n";
  }
  out << "</g>\n";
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
  if (options.fill != Svg_fill::pixels) {
    internal::svg_element_fills(out, mesh, frame, options, colours);
  } else {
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
  }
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
