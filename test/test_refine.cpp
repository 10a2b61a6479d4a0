// test/test_refine.cpp -- Refine and Snap Refine against OOF2's reference
// results (CHK3, CHK4), and the invariants after repeated refinement, over
// Epick, Epeck and Simple_cartesian<double>.
#include "test_support.h"

#include <phasemesh/category_runs.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/refine.h>

#include <catch2/catch.hpp>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;
using phasemesh::Category_runs;
using phasemesh::Refinement_divider;
using phasemesh::Refinement_targets;

namespace {

phasemesh::Label_image small_label_image(double size) {
  phasemesh::Image_read_options labels;
  labels.labels = true;
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("small_categories.pgm"), labels);
  image.set_physical_size(size, size);
  return image;
}

template <class Mesh>
void require_valid(const Mesh& mesh, const phasemesh::Domain& domain) {
  const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, domain);
  INFO(check.problem);
  REQUIRE(check.valid());
}

struct Reference_case {
  const char* input;
  double size;
  double threshold;
  Refinement_divider divider;
  double minlength;
  const char* reference;
  std::size_t nodes, triangles, quads;
};

} // namespace

TEMPLATE_TEST_CASE("CHK3/CHK4: Refine reproduces OOF2's reference skeletons", "[refine][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const std::vector<Reference_case> cases{
      {"modbase", 20, 0.9, Refinement_divider::bisection, 0.0, "refine_2", 191, 91, 124},
      {"modbase", 20, 0.9, Refinement_divider::trisection, 0.0, "refine_1", 357, 74, 294},
      {"modtriangle", 5, 0.6, Refinement_divider::bisection, 0.0, "refine_7", 96, 150, 5},
      {"modbase", 20, 0.9, Refinement_divider::transition_points, 0.1, "snaprefine_1", 147, 73, 89},
  };
  for (const auto& c : cases) {
    INFO(c.reference);
    const phasemesh::Label_image image = small_label_image(c.size);
    const Category_runs runs(image);
    Mesh mesh;
    phasemesh::read_skeleton_json(reference_skeleton(c.input), mesh);
    const auto report = phasemesh::refine(mesh, runs,
                                          params::refinement_targets(Refinement_targets::heterogeneous_elements(c.threshold))
                                              .divider(c.divider)
                                              .minlength(c.minlength)
                                              .alpha(0.5));
    require_valid(mesh, phasemesh::domain_of(image));
    CHECK(mesh.number_of_vertices() == c.nodes);
    CHECK(phasemesh::number_of_faces_of_degree(mesh, 3) == c.triangles);
    CHECK(phasemesh::number_of_faces_of_degree(mesh, 4) == c.quads);
    CHECK(report.elements_after == c.triangles + c.quads);
    CHECK(element_keys(mesh) == element_keys(read_json(reference_skeleton(c.reference))));
  }
}

TEMPLATE_TEST_CASE("the other refinements match OOF2's node and element counts", "[refine][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  // reference/oof2-refinement-rules.md, sections 9 and 10.12 (counts only:
  // these reference skeletons are not in the repository).
  using Mesh = phasemesh::Skeleton<TestType>;
  struct Count_case {
    const char* input;
    double size, threshold;
    Refinement_divider divider;
    double minlength;
    phasemesh::Refinement_rule_set rules;
    const char* name;
    std::size_t nodes, triangles, quads;
  };
  using R = phasemesh::Refinement_rule_set;
  const std::vector<Count_case> cases{
      {"modtriangle", 5, 0.6, Refinement_divider::trisection, 0.0, R::quick, "refine_8", 175, 126, 93},
      {"modbase", 20, 0.9, Refinement_divider::bisection, 0.0, R::large, "refine_2L", 201, 121, 119},
      {"modbase", 20, 0.9, Refinement_divider::trisection, 0.0, R::large, "refine_1L", 403, 114, 320},
      {"modtriangle", 5, 0.6, Refinement_divider::bisection, 0.0, R::large, "refine_7L", 97, 142, 10},
      {"modtriangle", 5, 0.6, Refinement_divider::trisection, 0.0, R::large, "refine_8L", 173, 256, 26},
      {"modbase", 20, 0.9, Refinement_divider::transition_points, 0.1, R::large, "snaprefine_1L", 152, 153, 54},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const phasemesh::Label_image image = small_label_image(c.size);
    const Category_runs runs(image);
    Mesh mesh;
    phasemesh::read_skeleton_json(reference_skeleton(c.input), mesh);
    phasemesh::refine(mesh, runs,
                      params::refinement_targets(Refinement_targets::heterogeneous_elements(c.threshold))
                          .divider(c.divider)
                          .minlength(c.minlength)
                          .rule_set(c.rules)
                          .alpha(0.5));
    require_valid(mesh, phasemesh::domain_of(image));
    CHECK(mesh.number_of_vertices() == c.nodes);
    CHECK(phasemesh::number_of_faces_of_degree(mesh, 3) == c.triangles);
    CHECK(phasemesh::number_of_faces_of_degree(mesh, 4) == c.quads);
  }
}
