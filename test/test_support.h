// test/test_support.h -- what the test translation units share: the kernels
// every test runs over, the image archetype, and independent readers of the
// OOF2 reference files.
#ifndef PHASEMESH_TEST_SUPPORT_H
#define PHASEMESH_TEST_SUPPORT_H

#include <phasemesh/image_sampling_archetype.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/internal/property_maps.h>
#include <phasemesh/label_image.h>
#include <phasemesh/rationalize.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <random>
#include <sstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh_test {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Cartesian = CGAL::Simple_cartesian<double>;

#define PHASEMESH_TEST_KERNELS phasemesh_test::Epick, phasemesh_test::Epeck, phasemesh_test::Cartesian

inline std::string test_data(const std::string& name) { return PHASEMESH_TEST_DATA_DIR "/" + name; }
inline std::string bundled(const std::string& name) { return PHASEMESH_DATA_DIR "/" + name; }
inline std::string reference_skeleton(const std::string& name) {
  return test_data("oof2-reference/skeletons/" + name + ".json");
}

/// small.ppm with OOF2's category numbering (small_categories.pgm read with
/// labels) at a physical size of size x size, as OOF2's skeleton tests use it.
inline phasemesh::Label_image small_label_image(double size) {
  phasemesh::Image_read_options labels;
  labels.labels = true;
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("small_categories.pgm"), labels);
  image.set_physical_size(size, size);
  return image;
}

/// The installed archetype of ImageSamplingTraits (exactly what the concept
/// documents and nothing more), built from a Label_image.
using phasemesh::Image_sampling_archetype;

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// An element as OOF2's reference README says to compare them: its vertex
/// coordinates rotated to start at the lexicographically largest vertex and
/// rounded to 1e-9.
using Element_key = std::vector<std::pair<long long, long long>>;

inline Element_key element_key(const std::vector<std::pair<double, double>>& corners) {
  // Round first, so that coordinates equal to 1e-9 pick the same start.
  Element_key key;
  for (const auto& c : corners)
    key.push_back({std::llround(c.first * 1e9), std::llround(c.second * 1e9)});
  std::rotate(key.begin(), std::max_element(key.begin(), key.end()), key.end());
  return key;
}

/// The element keys of a skeleton JSON document, read without phasemesh.
inline std::multiset<Element_key> element_keys(const nlohmann::json& skeleton) {
  std::multiset<Element_key> keys;
  const auto& nodes = skeleton["nodes"];
  for (const auto& e : skeleton["elements"]) {
    std::vector<std::pair<double, double>> corners;
    for (const auto& id : e)
      corners.push_back({nodes[id.get<std::size_t>()][0].get<double>(),
                         nodes[id.get<std::size_t>()][1].get<double>()});
    keys.insert(element_key(corners));
  }
  return keys;
}

/// The element keys of a mesh.
template <class Mesh>
std::multiset<Element_key> element_keys(const Mesh& mesh) {
  std::multiset<Element_key> keys;
  for (auto f : mesh.faces()) {
    std::vector<std::pair<double, double>> corners;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      corners.push_back({CGAL::to_double(mesh.point(v).x()), CGAL::to_double(mesh.point(v).y())});
    keys.insert(element_key(corners));
  }
  return keys;
}

/// The names of OOF2's reference skeletons.
inline const std::vector<std::string>& reference_names() {
  static const std::vector<std::string> names{
      "anneal",     "autoskel",    "illegal_fixed", "illegal_skeleton", "mergetriangles",
      "modbase",    "modsecond",   "modtriangle",   "rationalize",      "refine_1",
      "refine_2",   "refine_7",    "smooth",        "snaprefine_1",     "splitquads",
      "swapedges"};
  return names;
}


/// The rationalizers of OOF2's rationalize tests: Remove Short Sides (5.0),
/// Split Wide Quads (150), Remove Bad Triangles (30, 130), three iterations.
inline phasemesh::Rationalizers oof2_test_rationalizers() {
  phasemesh::Rationalizers r;
  r.ratio = 5.0;
  r.wide_angle_deg = 150;
  r.acute_angle_deg = 30;
  r.obtuse_angle_deg = 130;
  r.iterations = 3;
  return r;
}

using Rng = std::mt19937;

inline double uniform(Rng& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
inline std::size_t pick(Rng& rng, std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); }

/// A random label image: 1 to 5 categories as discs and rectangles on a
/// background, sometimes a degenerate one (1 x 1, 1 x N, single-pixel checks).
inline phasemesh::Label_image random_image(Rng& rng, std::string& what) {
  const std::size_t kind = pick(rng, 10);
  std::size_t w = 4 + pick(rng, 60), h = 4 + pick(rng, 60);
  if (kind == 0) w = h = 1;
  if (kind == 1) (pick(rng, 2) ? w : h) = 1;
  std::vector<phasemesh::Label_image::Category> c(w * h, 0);
  const std::size_t categories = 1 + pick(rng, 5);
  if (kind == 2) {
    for (std::size_t j = 0; j < h; ++j)
      for (std::size_t i = 0; i < w; ++i) c[j * w + i] = (i + j) % 2;
  } else {
    for (std::size_t s = 0, shapes = pick(rng, 6); s < shapes && categories > 1; ++s) {
      const double cx = uniform(rng, 0, double(w)), cy = uniform(rng, 0, double(h));
      const double r = uniform(rng, 0.5, double(std::max(w, h)) / 2);
      const auto cat = phasemesh::Label_image::Category(1 + pick(rng, categories - 1));
      const bool disc = pick(rng, 2);
      for (std::size_t j = 0; j < h; ++j)
        for (std::size_t i = 0; i < w; ++i) {
          const double dx = double(i) + 0.5 - cx, dy = double(j) + 0.5 - cy;
          if (disc ? dx * dx + dy * dy < r * r : std::abs(dx) < r && std::abs(dy) < r / 2) c[j * w + i] = cat;
        }
    }
  }
  phasemesh::Label_image image(w, h, std::move(c));
  if (pick(rng, 3) == 0) image.set_physical_size(uniform(rng, 0.1, 100), uniform(rng, 0.1, 100));
  else if (pick(rng, 2) == 0) { // 1e-6 to 1e6 units, pixels of aspect 1/2 to 2
    const double unit = std::pow(10.0, uniform(rng, -6, 6));
    image.set_physical_size(unit * double(w) * uniform(rng, 0.7, 1.4), unit * double(h) * uniform(rng, 0.7, 1.4));
  }
  std::ostringstream s;
  s << w << "x" << h << " pixels (kind " << kind << ", physical " << image.physical_width() << " x "
    << image.physical_height() << ")";
  what = s.str();
  return image;
}

/// Everything a modifier may change: points, faces, pinned flags, mobility.
template <class Mesh>
std::string fingerprint(const Mesh& mesh) {
  std::ostringstream s;
  s.precision(17);
  using Vertex = typename Mesh::Vertex_index;
  const auto pinned = phasemesh::internal::find_property_map<Vertex, bool>(mesh, "v:pinned");
  const auto mobility = phasemesh::internal::find_property_map<Vertex, phasemesh::Mobility>(mesh, "v:mobility");
  for (auto v : mesh.vertices())
    s << CGAL::to_double(mesh.point(v).x()) << ' ' << CGAL::to_double(mesh.point(v).y()) << ' '
      << (pinned ? int(get(*pinned, v)) : -1) << ' ' << (mobility ? int(get(*mobility, v)) : -1) << ';';
  for (auto f : mesh.faces()) {
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) s << std::size_t(v) << ',';
    s << '|';
  }
  return s.str();
}

} // namespace phasemesh_test

#endif // PHASEMESH_TEST_SUPPORT_H
