// test/test_support.h -- what the test translation units share: the kernels
// every test runs over, the image archetype, and independent readers of the
// OOF2 reference files.
#ifndef PHASEMESH_TEST_SUPPORT_H
#define PHASEMESH_TEST_SUPPORT_H

#include <phasemesh/io/read_image.h>
#include <phasemesh/label_image.h>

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

/// A model of ImageSamplingTraits with exactly what the concept documents and
/// nothing more: no copy, no default construction, no colours, no raw data.
class Image_sampling_archetype {
public:
  explicit Image_sampling_archetype(const phasemesh::Label_image& image)
    : image_(image) {}
  Image_sampling_archetype(const Image_sampling_archetype&) = delete;
  Image_sampling_archetype& operator=(const Image_sampling_archetype&) = delete;

  std::size_t width() const { return image_.width(); }
  std::size_t height() const { return image_.height(); }
  std::size_t category(std::size_t i, std::size_t j) const { return image_.category(i, j); }
  std::size_t number_of_categories() const { return image_.number_of_categories(); }
  double physical_width() const { return image_.physical_width(); }
  double physical_height() const { return image_.physical_height(); }

private:
  phasemesh::Label_image image_;
};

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

} // namespace phasemesh_test

#endif // PHASEMESH_TEST_SUPPORT_H
