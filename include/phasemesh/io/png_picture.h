// phasemesh/io/png_picture.h -- a PNG picture of a skeleton over its image:
// the raster twin of phasemesh/io/svg.h.
//
// write_png(out, mesh, image, options) paints, with the same Svg_options
// (fill, width_px, use_image_colours, line_width_px) and the same colours as
// write_svg:
// - Svg_fill::pixels: every picture pixel takes the category colour of the
//   image pixel under its centre;
// - Svg_fill::categories / homogeneity: every element is filled (scanline,
//   even-odd rule, sampled at picture pixel centres) by its dominant
//   category's colour or its homogeneity (f:category, f:homogeneity; without
//   them Invalid_parameter);
// then every element edge as a black line of about line_width_px pixels and
// every pinned node as a red square. The picture is round(width_px) pixels
// wide and keeps the domain's aspect ratio (at least 1 pixel high); 8-bit
// RGB. Throws Invalid_parameter for a width outside [1, 16384] pixels, and
// Error if libpng fails. The path overload writes atomically.
#ifndef PHASEMESH_IO_PNG_PICTURE_H
#define PHASEMESH_IO_PNG_PICTURE_H

#include <phasemesh/io/svg.h>

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

namespace phasemesh {

namespace internal {

/// An RGB raster with y pointing down.
class Raster {
public:
  Raster(std::size_t width, std::size_t height) : width_(width), height_(height), rgb_(width * height * 3, 255) {}
  std::size_t width() const { return width_; }
  std::size_t height() const { return height_; }
  void set(long x, long y, std::uint32_t colour) {
    if (x < 0 || y < 0 || std::size_t(x) >= width_ || std::size_t(y) >= height_) return;
    unsigned char* p = &rgb_[(std::size_t(y) * width_ + std::size_t(x)) * 3];
    p[0] = (colour >> 16) & 0xff;
    p[1] = (colour >> 8) & 0xff;
    p[2] = colour & 0xff;
  }
  unsigned char* row(std::size_t y) { return &rgb_[y * width_ * 3]; }

  /// Fills the polygon (picture coordinates) by the even-odd rule at pixel centres.
  void fill_polygon(const std::vector<std::pair<double, double>>& polygon, std::uint32_t colour) {
    double ymin = 1e300, ymax = -1e300;
    for (const auto& p : polygon) {
      ymin = std::min(ymin, p.second);
      ymax = std::max(ymax, p.second);
    }
    const long y0 = std::max(0L, long(std::ceil(ymin - 0.5)));
    const long y1 = std::min(long(height_) - 1, long(std::floor(ymax - 0.5)));
    std::vector<double> crossings;
    for (long y = y0; y <= y1; ++y) {
      const double yc = double(y) + 0.5;
      crossings.clear();
      for (std::size_t k = 0; k < polygon.size(); ++k) {
        const auto& a = polygon[k];
        const auto& b = polygon[(k + 1) % polygon.size()];
        if ((a.second <= yc) != (b.second <= yc))
          crossings.push_back(a.first + (yc - a.second) / (b.second - a.second) * (b.first - a.first));
      }
      std::sort(crossings.begin(), crossings.end());
      for (std::size_t k = 0; k + 1 < crossings.size(); k += 2)
        for (long x = long(std::ceil(crossings[k] - 0.5)); double(x) + 0.5 < crossings[k + 1]; ++x)
          set(x, y, colour);
    }
  }

  /// A line of the given width in pixels (a square brush along a DDA walk).
  void line(double xa, double ya, double xb, double yb, double width, std::uint32_t colour) {
    const double steps = std::max(1.0, std::ceil(std::max(std::abs(xb - xa), std::abs(yb - ya))));
    const long r = std::max(0L, long(std::floor((width - 1) / 2 + 0.5)));
    for (double s = 0; s <= steps; ++s) {
      const long x = long(std::floor(xa + (xb - xa) * s / steps));
      const long y = long(std::floor(ya + (yb - ya) * s / steps));
      for (long dy = -r; dy <= r; ++dy)
        for (long dx = -r; dx <= r; ++dx) set(x + dx, y + dy, colour);
    }
  }

private:
  std::size_t width_, height_;
  std::vector<unsigned char> rgb_;
};

struct Png_write_state {
  std::ostream* out;
  char message[256];
};

inline void png_write_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<Png_write_state*>(png_get_error_ptr(png));
  std::strncpy(state->message, message ? message : "unknown libpng error", sizeof(state->message) - 1);
  state->message[sizeof(state->message) - 1] = '\0';
  png_longjmp(png, 1);
}

inline void png_write_to_stream(png_structp png, png_bytep data, png_size_t size) {
  auto* state = static_cast<Png_write_state*>(png_get_io_ptr(png));
  state->out->write(reinterpret_cast<const char*>(data), std::streamsize(size));
  if (!*state->out) png_error(png, "the output stream failed");
}

inline void png_flush_stream(png_structp png) {
  static_cast<Png_write_state*>(png_get_io_ptr(png))->out->flush();
}

inline bool png_write_guarded(png_structp png, png_infop info, Raster& raster, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, png_uint_32(raster.width()), png_uint_32(raster.height()), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  return true;
}

inline void encode_png(std::ostream& out, Raster& raster) {
  Png_write_state state{&out, {0}};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, png_write_error, nullptr);
  if (!png) throw Error("libpng could not start writing");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("libpng could not start writing");
  }
  png_set_write_fn(png, &state, png_write_to_stream, png_flush_stream);
  std::vector<png_bytep> rows(raster.height());
  for (std::size_t y = 0; y < raster.height(); ++y) rows[y] = raster.row(y);
  const bool ok = png_write_guarded(png, info, raster, rows);
  png_destroy_write_struct(&png, &info);
  if (!ok) throw Error(std::string("PNG writing failed: ") + state.message);
}

} // namespace internal

/// Paints `mesh` over `image` as a PNG (see the file comment).
template <class Mesh, class ImageSamplingTraits>
void write_png(std::ostream& out, const Mesh& mesh, const ImageSamplingTraits& image,
               const Svg_options& options = {}) {
  using Face = typename Mesh::Face_index;
  const Domain domain = domain_of(image);
  check_domain(domain);
  if (!(options.width_px >= 1 && options.width_px <= 16384))
    throw Invalid_parameter("the picture width must be in [1, 16384] pixels");
  const std::vector<std::uint32_t> colours = internal::category_colours(image, options.use_image_colours);
  const internal::Element_fills<Mesh> fill_of(mesh, options, colours, "a picture");
  const std::size_t width = std::size_t(std::lround(options.width_px));
  const double scale = double(width) / domain.width;
  const std::size_t height = std::max<std::size_t>(1, std::size_t(std::lround(domain.height * scale)));
  if (height > 16384) throw Invalid_parameter("the picture would be more than 16384 pixels high");
  internal::Raster raster(width, height);
  auto px = [&](double x) { return x * scale; };
  auto py = [&](double y) { return double(height) - y * scale; };

  if (options.fill == Svg_fill::pixels) {
    for (std::size_t y = 0; y < height; ++y) {
      const double dy = (double(height) - (double(y) + 0.5)) / scale; // domain y of the centre
      const std::size_t j =
          std::min(domain.pixels_y - 1, std::size_t(std::max(0.0, std::floor(dy / domain.pixel_height()))));
      for (std::size_t x = 0; x < width; ++x) {
        const double dx = (double(x) + 0.5) / scale;
        const std::size_t i =
            std::min(domain.pixels_x - 1, std::size_t(std::max(0.0, std::floor(dx / domain.pixel_width()))));
        raster.set(long(x), long(y), colours[std::size_t(image.category(i, j))]);
      }
    }
  } else {
    std::vector<std::pair<double, double>> polygon;
    for (Face f : mesh.faces()) {
      const std::uint32_t rgb = fill_of(f);
      polygon.clear();
      for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
        polygon.emplace_back(px(CGAL::to_double(mesh.point(v).x())), py(CGAL::to_double(mesh.point(v).y())));
      raster.fill_polygon(polygon, rgb);
    }
  }
  for (auto e : mesh.edges()) {
    const auto& a = mesh.point(mesh.vertex(e, 0));
    const auto& b = mesh.point(mesh.vertex(e, 1));
    raster.line(px(CGAL::to_double(a.x())), py(CGAL::to_double(a.y())), px(CGAL::to_double(b.x())),
                py(CGAL::to_double(b.y())), options.line_width_px, 0x000000);
  }
  if (const auto pinned = internal::find_property_map<typename Mesh::Vertex_index, bool>(mesh, "v:pinned")) {
    const long r = std::max(1L, long(std::lround(options.line_width_px)));
    for (auto v : mesh.vertices())
      if (get(*pinned, v)) {
        const long x = long(std::floor(px(CGAL::to_double(mesh.point(v).x()))));
        const long y = long(std::floor(py(CGAL::to_double(mesh.point(v).y()))));
        for (long dy = -r; dy <= r; ++dy)
          for (long dx = -r; dx <= r; ++dx) raster.set(x + dx, y + dy, 0xd00000);
      }
  }
  internal::encode_png(out, raster);
}

/// Writes the picture to a file, atomically.
template <class Mesh, class ImageSamplingTraits>
void write_png(const std::string& path, const Mesh& mesh, const ImageSamplingTraits& image,
               const Svg_options& options = {}) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_png(out, mesh, image, options); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_PNG_PICTURE_H
