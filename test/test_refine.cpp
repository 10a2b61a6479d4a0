// test/test_refine.cpp -- Refine and Snap Refine against OOF2's reference
// results (CHK3, CHK4), and the invariants after repeated refinement, over
// Epick, Epeck and Simple_cartesian<double>.
#include "test_support.h"

#include <phasemesh/category_areas.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/internal/element_points.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/groups.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/refine.h>

#include <catch2/catch.hpp>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;
using phasemesh::Category_runs;
using phasemesh::Refinement_divider;
using phasemesh::Refinement_targets;

namespace {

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

TEMPLATE_TEST_CASE("periodic Refine reproduces OOF2's periodic reference skeletons, partners and all",
                   "[refine][periodic][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  // test/data/oof2-reference/periodic/README.md: modbase with both periodicities.
  const std::vector<Reference_case> cases{
      {"modbase", 20, 0.9, Refinement_divider::trisection, 0.0, "refine_1", 367, 76, 298},
      {"modbase", 20, 0.9, Refinement_divider::bisection, 0.0, "refine_2", 196, 90, 127},
      {"modbase", 20, 0.9, Refinement_divider::transition_points, 0.01, "snaprefine_1", 153, 82, 87},
  };
  auto path = [](const std::string& name) { return test_data("oof2-reference/periodic/" + name + ".json"); };
  // (coordinates to 1e-9, as element_key compares them: OOF2 may round a
  // third of a segment differently in the last bit)
  using Pair = std::pair<std::pair<long long, long long>, std::pair<long long, long long>>;
  auto key = [](double x, double y) { return std::make_pair(std::llround(x * 1e9), std::llround(y * 1e9)); };
  auto file_pairs = [&](const nlohmann::json& file) {
    std::vector<Pair> pairs;
    for (const auto& p : file["partners"]) {
      const auto& a = file["nodes"][p[0].get<std::size_t>()];
      const auto& b = file["nodes"][p[1].get<std::size_t>()];
      pairs.push_back(std::minmax(key(a[0].get<double>(), a[1].get<double>()), key(b[0].get<double>(), b[1].get<double>())));
    }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  };
  for (const auto& c : cases) {
    INFO(c.reference);
    const phasemesh::Label_image image = small_label_image(c.size);
    const Category_runs runs(image);
    const phasemesh::Domain domain = phasemesh::domain_of(image);
    Mesh mesh;
    phasemesh::read_skeleton_json(path(c.input), mesh);
    REQUIRE(phasemesh::periodicity(mesh) == phasemesh::Periodicity::xy);
    phasemesh::refine(mesh, runs,
                      params::refinement_targets(Refinement_targets::heterogeneous_elements(c.threshold))
                          .divider(c.divider)
                          .minlength(c.minlength)
                          .alpha(0.5));
    require_valid(mesh, domain); // the partners among the checks
    CHECK(phasemesh::periodicity(mesh) == phasemesh::Periodicity::xy);
    CHECK(mesh.number_of_vertices() == c.nodes);
    CHECK(phasemesh::number_of_faces_of_degree(mesh, 3) == c.triangles);
    CHECK(phasemesh::number_of_faces_of_degree(mesh, 4) == c.quads);
    const nlohmann::json reference = read_json(path(c.reference));
    CHECK(element_keys(mesh) == element_keys(reference));
    std::vector<Pair> ours;
    for (const auto& [a, b] : phasemesh::partner_pairs(mesh, domain))
      ours.push_back(std::minmax(key(CGAL::to_double(mesh.point(a).x()), CGAL::to_double(mesh.point(a).y())),
                                 key(CGAL::to_double(mesh.point(b).x()), CGAL::to_double(mesh.point(b).y()))));
    std::sort(ours.begin(), ours.end());
    CHECK(ours == file_pairs(reference));
  }
  // refine_3: the elements of modgroups' "elementgroup" (OOF2's CheckElementsInGroup), bisected.
  const phasemesh::Label_image image = small_label_image(20);
  const Category_runs runs(image);
  const nlohmann::json modgroups = read_json(path("modgroups"));
  Mesh mesh;
  phasemesh::read_skeleton_json(path("modgroups"), mesh);
  // the reader's groups are the file's (phasemesh/groups.h)
  std::vector<std::size_t> group;
  for (auto f : phasemesh::element_group(mesh, "elementgroup")) group.push_back(std::size_t(f));
  std::vector<std::size_t> file_group = modgroups["element_groups"]["elementgroup"].get<std::vector<std::size_t>>();
  std::sort(file_group.begin(), file_group.end());
  CHECK(group == file_group);
  CHECK(phasemesh::node_group(mesh, "nodegroup").size() == 85);
  phasemesh::refine(mesh, runs,
                    params::refinement_targets(Refinement_targets::selected_elements(group))
                        .divider(Refinement_divider::bisection)
                        .minlength(0.0)
                        .alpha(0.5));
  require_valid(mesh, phasemesh::domain_of(image));
  CHECK(mesh.number_of_vertices() == 412);
  CHECK(phasemesh::number_of_faces_of_degree(mesh, 3) == 348);
  CHECK(phasemesh::number_of_faces_of_degree(mesh, 4) == 199);
  const nlohmann::json refine_3 = read_json(path("refine_3"));
  CHECK(element_keys(mesh) == element_keys(refine_3));
  // OOF2's groups after Refine: each child in its parent's element groups
  // (368 elements), the node group its old nodes (85, no new node)
  std::multiset<Element_key> ours, theirs;
  for (auto f : phasemesh::element_group(mesh, "elementgroup")) {
    std::vector<std::pair<double, double>> corners;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      corners.push_back({CGAL::to_double(mesh.point(v).x()), CGAL::to_double(mesh.point(v).y())});
    ours.insert(element_key(corners));
  }
  for (const auto& e : refine_3["element_groups"]["elementgroup"]) {
    std::vector<std::pair<double, double>> corners;
    for (const auto& id : refine_3["elements"][e.get<std::size_t>()])
      corners.push_back({refine_3["nodes"][id.get<std::size_t>()][0].get<double>(),
                         refine_3["nodes"][id.get<std::size_t>()][1].get<double>()});
    theirs.insert(element_key(corners));
  }
  CHECK(ours.size() == 368);
  CHECK(ours == theirs);
  std::set<std::pair<double, double>> our_nodes, their_nodes;
  for (auto v : phasemesh::node_group(mesh, "nodegroup"))
    our_nodes.insert({CGAL::to_double(mesh.point(v).x()), CGAL::to_double(mesh.point(v).y())});
  for (const auto& id : refine_3["node_groups"]["nodegroup"])
    their_nodes.insert({refine_3["nodes"][id.get<std::size_t>()][0].get<double>(),
                        refine_3["nodes"][id.get<std::size_t>()][1].get<double>()});
  CHECK(our_nodes == their_nodes);
}

TEMPLATE_TEST_CASE("the other refinements match OOF2's node and element counts", "[refine][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  // doc/method.md sections 3.7-3.8 (counts only:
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

TEMPLATE_TEST_CASE("eight successive bisections of small.ppm stay valid and conforming", "[refine]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("small.ppm"));
  image.set_physical_size(20, 20);
  const Category_runs runs(image);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(image), 4, 4);
  auto pinned = phasemesh::pinned_map(mesh);
  put(pinned, typename Mesh::Vertex_index(6), true);
  const auto pinned_point = mesh.point(typename Mesh::Vertex_index(6));
  std::size_t previous = mesh.number_of_faces();
  for (int pass = 0; pass < 8; ++pass) {
    INFO("pass " << pass);
    const auto report = phasemesh::refine(mesh, runs, params::alpha(0.8)); // minlength 2 px
    // check_skeleton fails on a hanging node: it would leave a border
    // segment inside the domain.
    require_valid(mesh, phasemesh::domain_of(image));
    CHECK(report.elements_after == mesh.number_of_faces());
    CHECK(report.elements_after >= previous);
    previous = report.elements_after;
  }
  CHECK(previous > 1000);
  // The pinned node is still there and still pinned.
  std::size_t found = 0;
  auto after = phasemesh::pinned_map(mesh);
  for (auto v : mesh.vertices())
    if (mesh.point(v) == pinned_point) found += get(after, v) ? 1 : 100;
  CHECK(found == 1);
}

TEMPLATE_TEST_CASE("refinement targets", "[refine]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  auto grid = [](const phasemesh::Domain& d, std::size_t nx, std::size_t ny) {
    Mesh m;
    phasemesh::make_grid_skeleton(m, d, nx, ny);
    return m;
  };
  const phasemesh::Domain square{2, 2, 2, 2};
  const Category_runs uniform(phasemesh::Label_image(2, 2));
  {
    Mesh m = grid(square, 2, 2);
    phasemesh::refine(m, uniform, params::refinement_targets(Refinement_targets::all_elements()).minlength(0.0));
    CHECK(m.number_of_faces() == 16);
    CHECK(m.number_of_vertices() == 25);
    require_valid(m, square);
  }
  {
    // Element 0 gets four marks (1111: four quads); its neighbours see one
    // mark each (1000: three triangles); element 3 is copied.
    Mesh m = grid(square, 2, 2);
    phasemesh::refine(m, uniform, params::refinement_targets(Refinement_targets::selected_elements({0})).minlength(0.0));
    CHECK(m.number_of_faces() == 4 + 3 + 3 + 1);
    CHECK(m.number_of_vertices() == 9 + 4 + 1);
    require_valid(m, square);
    CHECK_THROWS_AS(phasemesh::refine(m, uniform, params::refinement_targets(Refinement_targets::selected_elements({99}))),
                    phasemesh::Invalid_parameter);
  }
  {
    // Heterogeneous segments: only the bottom and top sides cross the
    // category boundary, so the quad is cut in two (1010).
    phasemesh::Label_image image(4, 1, {0, 0, 0, 1});
    const Category_runs runs(image);
    const phasemesh::Domain d = phasemesh::domain_of(image);
    Mesh m = grid(d, 1, 1);
    phasemesh::refine(m, runs, params::refinement_targets(Refinement_targets::heterogeneous_segments(0.9)).minlength(0.0));
    CHECK(m.number_of_faces() == 2);
    CHECK(phasemesh::number_of_faces_of_degree(m, 4) == 2);
    require_valid(m, d);
  }
  {
    // Badly shaped: a 10 x 1 quad has aspect ratio 10 > 5; its two long
    // sides are opposite, so it is cut across them.
    const phasemesh::Domain d{10, 1, 10, 1};
    const Category_runs runs(phasemesh::Label_image(10, 1));
    Mesh m = grid(d, 1, 1);
    phasemesh::refine(m, runs, params::refinement_targets(Refinement_targets::badly_shaped_elements(5.0)).minlength(0.0));
    CHECK(m.number_of_faces() == 2);
    require_valid(m, d);
    Mesh square_one = grid(square, 1, 1);
    phasemesh::refine(square_one, uniform, params::refinement_targets(Refinement_targets::badly_shaped_elements(5.0)).minlength(0.0));
    CHECK(square_one.number_of_faces() == 1);
  }
  {
    // Bad parameters leave the mesh as it was.
    Mesh m = grid(square, 2, 2);
    CHECK_THROWS_AS(phasemesh::refine(m, uniform, params::alpha(1.5)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::refine(m, uniform, params::minlength(-1.0)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::refine(m, uniform, params::minlength(double(NAN))), phasemesh::Invalid_parameter);
    CHECK(m.number_of_faces() == 4);
  }
}

// auto_skeleton's refinements hand their measures to the next one
// (internal::Refine_handover, floating-point kernels only): the skeleton and
// its maps must be what the same refinements give measuring everything
// again, to the last bit, and the maps the elements' own measures.
TEMPLATE_TEST_CASE("refinements that hand their measures over give the same skeleton", "[refine]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("small.ppm"));
  const Category_runs runs(image);
  auto run = [&](bool hand_over) {
    Mesh mesh;
    phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(image), 6, 6);
    phasemesh::internal::Refine_handover handover;
    const auto targets = params::refinement_targets(Refinement_targets::heterogeneous_elements(0.9)).alpha(0.8);
    for (int pass = 0; pass < 4; ++pass)
      phasemesh::internal::refine_skeleton(mesh, runs, targets.minlength(1.0), hand_over ? &handover : nullptr);
    phasemesh::internal::refine_skeleton(mesh, runs, targets.divider(Refinement_divider::transition_points).minlength(0.1),
                                         hand_over ? &handover : nullptr);
    if (hand_over && std::is_floating_point<typename TestType::FT>::value) CHECK(handover.measures.size() == mesh.number_of_faces());
    return mesh;
  };
  Mesh a = run(false), b = run(true);
  require_valid(b, phasemesh::domain_of(image));
  REQUIRE(a.number_of_faces() == b.number_of_faces());
  CHECK(a.number_of_faces() > 500);
  std::vector<typename TestType::Point_2> pa, pb;
  for (auto v : a.vertices()) pa.push_back(a.point(v));
  for (auto v : b.vertices()) pb.push_back(b.point(v));
  CHECK(pa == pb);
  CHECK(element_keys(a) == element_keys(b));
  const auto ha = phasemesh::homogeneity_map(a), hb = phasemesh::homogeneity_map(b);
  const auto ca = phasemesh::category_map(a), cb = phasemesh::category_map(b);
  std::size_t same = 0;
  auto fb = b.faces().begin();
  for (auto f : a.faces()) {
    same += get(ha, f) == get(hb, *fb) && get(ca, f) == get(cb, *fb) ? 1 : 0;
    ++fb;
  }
  CHECK(same == a.number_of_faces());
  // The maps are the elements' own measures (Refine keeps those of the
  // chosen children's trial and of the elements it leaves as they were).
  const TestType gt;
  std::size_t own = 0;
  for (auto f : b.faces()) {
    const auto e = phasemesh::internal::element_points(f, b, b.points());
    const auto m = phasemesh::internal::measured_homogeneity(e.point.data(), e.size, runs, gt);
    own += get(hb, f) == m.homogeneity && get(cb, f) == m.category ? 1 : 0;
  }
  CHECK(own == b.number_of_faces());
}

TEMPLATE_TEST_CASE("snap_refine is refine with transition points, and refine is deterministic",
                   "[refine][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const Category_runs runs(image);
  auto run = [&] {
    Mesh mesh;
    phasemesh::read_skeleton_json(reference_skeleton("modbase"), mesh);
    phasemesh::snap_refine(mesh, runs, params::minlength(0.1).alpha(0.5));
    return mesh;
  };
  const Mesh a = run(), b = run();
  CHECK(element_keys(a) == element_keys(read_json(reference_skeleton("snaprefine_1"))));
  std::vector<typename TestType::Point_2> pa, pb;
  for (auto v : a.vertices()) pa.push_back(a.point(v));
  for (auto v : b.vertices()) pb.push_back(b.point(v));
  CHECK(pa == pb);
}

TEMPLATE_TEST_CASE("snap refine at minlength 2 averages the marks of the two sides", "[refine][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  // doc/method.md section 3.7 (marks merged from a segment's two elements): on segment 22-31 of modbase the
  // two sides give 0.28 and 0.3333 and, at minlength 2.0, are averaged to
  // 0.30667: the node (10, 6.733333), which is in OOF2's snaprefine_2.
  using Mesh = phasemesh::Skeleton<TestType>;
  const Category_runs runs(small_label_image(20));
  Mesh mesh;
  phasemesh::read_skeleton_json(reference_skeleton("modbase"), mesh);
  phasemesh::snap_refine(mesh, runs, params::minlength(2.0).alpha(0.5));
  require_valid(mesh, runs.domain());
  std::size_t found = 0;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    found += CGAL::to_double(p.x()) == 10.0 && std::abs(CGAL::to_double(p.y()) - 6.7333333333) < 1e-9;
  }
  CHECK(found == 1);
}

TEMPLATE_TEST_CASE("selected elements from a face property map", "[refine]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  Mesh m;
  const phasemesh::Domain square{2, 2, 2, 2};
  phasemesh::make_grid_skeleton(m, square, 2, 2);
  auto selected = m.template add_property_map<typename Mesh::Face_index, bool>("f:selected", false).first;
  put(selected, typename Mesh::Face_index(3), true);
  const Category_runs uniform(phasemesh::Label_image(2, 2));
  phasemesh::refine(m, uniform, params::refinement_targets(Refinement_targets::selected_elements(m, selected)).minlength(0.0));
  CHECK(m.number_of_faces() == 4 + 3 + 3 + 1);
  require_valid(m, square);
}
