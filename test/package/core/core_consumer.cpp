// A program that uses only phasemesh's component core: an in-memory label
// buffer fed through a small traits struct, meshed by auto_skeleton under two
// CGAL kernels. Prints the two element counts (they may differ by the
// inexact kernel's round-off) and whether both meshes are valid.
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/is_valid_skeleton.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstddef>
#include <cstdint>
#include <iostream>
#include <vector>

// The user's own image: bytes, row 0 at the top, as most buffers are.
struct Buffer_image {
  std::size_t w, h;
  std::vector<std::uint8_t> bytes;
  std::size_t width() const { return w; }
  std::size_t height() const { return h; }
  std::size_t category(std::size_t i, std::size_t j) const { return bytes[(h - 1 - j) * w + i]; } // j from the bottom
  std::size_t number_of_categories() const { return 2; }
  double physical_width() const { return 1.0; }
  double physical_height() const { return double(h) / double(w); }
};

template <class Kernel>
std::size_t mesh_elements(const Buffer_image& image, bool& valid) {
  phasemesh::Skeleton<Kernel> mesh;
  phasemesh::auto_skeleton(mesh, image, phasemesh::parameters::maxscale(15).minscale(3));
  valid = valid && phasemesh::is_valid_skeleton(mesh, phasemesh::domain_of(image));
  return mesh.number_of_faces();
}

int main() {
  Buffer_image image{60, 40, std::vector<std::uint8_t>(60 * 40, 0)};
  for (std::size_t r = 0; r < 40; ++r)
    for (std::size_t c = 0; c < 60; ++c) {
      const double x = double(c) - 24, y = double(r) - 18;
      image.bytes[r * 60 + c] = x * x + y * y < 144 ? 1 : 0; // a disc of radius 12 px
    }
  bool valid = true;
  const std::size_t inexact = mesh_elements<CGAL::Exact_predicates_inexact_constructions_kernel>(image, valid);
  const std::size_t exact = mesh_elements<CGAL::Exact_predicates_exact_constructions_kernel>(image, valid);
  std::cout << inexact << ' ' << exact << ' ' << (valid ? "valid" : "invalid") << '\n';
  return valid && inexact > 0 && exact > 0 ? 0 : 1;
}
