// test/test_auto.cpp -- the automatic skeleton (OOF2's Auto, the paper's
// Fig. 12) and the PNG picture: grid sizes of doc/method.md
// section 2.2, OOF2's CHK6, the #7 baseline against OOF2 2.3.3's measured
// Auto on nine images, the invariants after every step, the strong guarantee
// and the parameter checks, over Epick, Epeck and Simple_cartesian<double>.
#include "test_support.h"

#include <phasemesh/auto_skeleton.h>
#include <phasemesh/homogeneity.h>
#include <phasemesh/io/fe_mesh.h>
#include <phasemesh/io/png_picture.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/skeleton_statistics.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;
using phasemesh::Auto_grid;
using phasemesh::Units;

namespace {

phasemesh::Domain domain(double w, double h, std::size_t px, std::size_t py) {
  phasemesh::Domain d;
  d.width = w;
  d.height = h;
  d.pixels_x = px;
  d.pixels_y = py;
  return d;
}

/// Checks every invariant after every step and records the step names.
template <class Mesh>
struct Checking_visitor : phasemesh::Auto_skeleton_visitor {
  phasemesh::Domain domain;
  std::vector<std::string> names;
  std::vector<std::string> problems;
  std::size_t modifier_calls = 0;
  void started(const char*) { ++modifier_calls; }
  void step(const phasemesh::Auto_step& s, const Mesh& mesh) {
    names.push_back(s.name);
    const auto check = phasemesh::check_skeleton(mesh, domain);
    if (!check.valid()) problems.push_back(s.name + ": " + check.problem);
    if (s.elements != mesh.number_of_faces() || s.nodes != mesh.number_of_vertices())
      problems.push_back(s.name + ": the report's counts are not the mesh's");
    if (!(s.homogeneity_index > 0 && s.homogeneity_index <= 1 && s.seconds >= 0))
      problems.push_back(s.name + ": no homogeneity index or time");
  }
};

/// Throws at the n-th event (a step or a modifier's progress call).
struct Throwing_visitor : phasemesh::Auto_skeleton_visitor {
  std::size_t throw_at = 0, events = 0;
  void hit() {
    if (events++ == throw_at) throw std::runtime_error("visitor stops here");
  }
  void progress(const char*, std::size_t, std::size_t) { hit(); }
  template <class Mesh>
  void step(const phasemesh::Auto_step&, const Mesh&) {
    hit();
  }
};

struct Baseline {
  const char* image;
  double index;          // OOF2 2.3.3, 4 decimals
  std::size_t elements;
  double min_angle_deg;  // 1 decimal
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace

TEST_CASE("auto grid sizes follow OOF2's rule", "[auto]") {
  // doc/method.md 2.2: 150 px, maxscale 150, minscale 10 -> 1x1 and ceil(log2 15) = 4
  Auto_grid g = phasemesh::auto_grid(domain(20, 20, 150, 150), 150, 10, Units::pixel);
  CHECK(g.x_elements == 1);
  CHECK(g.y_elements == 1);
  CHECK(g.refinements == 4);
  // the paper's parameters on a 484 x 484 image: 484/60 = 8.07 -> 9, log2(3) -> 2
  g = phasemesh::auto_grid(domain(484, 484, 484, 484), 60, 20, Units::pixel);
  CHECK(g.x_elements == 9);
  CHECK(g.refinements == 2);
  // an exact power of two is not rounded up: 100/50 = 2, 100/12.5 = 8, log2(4) = 2
  g = phasemesh::auto_grid(domain(1, 1, 100, 100), 50, 12.5, Units::pixel);
  CHECK(g.x_elements == 2);
  CHECK(g.refinements == 2);
  // a non-square domain: the larger ratio decides, n0 clamped at 1 along the short side
  g = phasemesh::auto_grid(domain(300, 40, 300, 40), 100, 10, Units::pixel);
  CHECK(g.x_elements == 3);
  CHECK(g.y_elements == 1);
  CHECK(g.refinements == 4); // x: 30 / 3 = 10, log2 3.32; y: 4 / 1, log2 2; the larger, rounded up
  // units: 100 x 50 pixels of physical size 10 x 5; maxscale 1 physical = 10 pixels
  const Auto_grid physical = phasemesh::auto_grid(domain(10, 5, 100, 50), 1, 0.25, Units::physical);
  const Auto_grid pixel = phasemesh::auto_grid(domain(10, 5, 100, 50), 10, 2.5, Units::pixel);
  const Auto_grid fractional = phasemesh::auto_grid(domain(10, 5, 100, 50), 0.1, 0.025, Units::fractional);
  CHECK(physical.x_elements == 10);
  CHECK(physical.y_elements == 5);
  CHECK(physical.refinements == 2);
  CHECK(pixel.x_elements == physical.x_elements);
  CHECK(pixel.refinements == physical.refinements);
  CHECK(fractional.x_elements == 10);
  CHECK(fractional.y_elements == 10); // fractional: the domain is 1 x 1
  CHECK(phasemesh::auto_grid(domain(1, 1, 64, 64), 8, 8, Units::pixel).refinements == 0);
}

TEST_CASE("auto_grid refuses bad scales", "[auto][errors]") {
  const phasemesh::Domain d = domain(1, 1, 100, 100);
  const double nan = std::nan("");
  CHECK_THROWS_AS(phasemesh::auto_grid(d, 0, 0, Units::pixel), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_grid(d, -5, 1, Units::pixel), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_grid(d, nan, 1, Units::pixel), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_grid(d, 10, HUGE_VAL, Units::pixel), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_grid(d, 5, 10, Units::pixel), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_grid(d, 10, 1.0 / 32, Units::pixel), phasemesh::Invalid_parameter);
  CHECK_NOTHROW(phasemesh::auto_grid(d, 10, 1.0 / 16, Units::pixel)); // a grid finer than the pixels is fine
  CHECK_THROWS_AS(phasemesh::auto_grid(domain(1, 1, 100000, 100000), 1, 1, Units::pixel),
                  phasemesh::Invalid_parameter); // 10^10 grid cells
}

TEMPLATE_TEST_CASE("CHK6: auto on small.ppm at 20 x 20 is OOF2's realisation", "[auto][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("small.ppm"));
  image.set_physical_size(20, 20);
  const phasemesh::Category_runs runs(image);
  Mesh mesh;
  Checking_visitor<Mesh> visitor;
  visitor.domain = runs.domain();
  const auto report = phasemesh::auto_skeleton(
      mesh, runs, params::maxscale(150).minscale(10).threshold(0.9).units(Units::pixel).visitor(std::ref(visitor)));
  CHECK(report.x_elements == 1);
  CHECK(report.refinements == 4);
  CHECK(visitor.problems.empty());
  for (const auto& p : visitor.problems) INFO(p);
  CHECK(visitor.names == std::vector<std::string>{"grid", "refine", "refine", "refine", "refine", "snap refine",
                                                  "rationalize", "pin", "smooth", "unpin"});
  CHECK(visitor.modifier_calls == 7); // 4 refine, snap refine, rationalize, smooth
  CHECK(report.steps.size() == 10);
  const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
  INFO("elements " << s.elements << " (" << s.triangles << " T, " << s.quads << " Q), index " << s.homogeneity_index);
  // OOF2: 232 nodes and 329 elements (237 T, 92 Q), homogeneity index 0.982
  CHECK(std::abs(double(s.elements) - 329) <= 0.15 * 329);
  CHECK(s.homogeneity_index >= 0.97);
  CHECK(s.illegal == 0);
  CHECK(phasemesh::is_valid_skeleton(mesh, runs.domain()));
  // unpinned at the end: only the nodes the caller had pinned stay pinned (none)
  const auto pinned = phasemesh::pinned_map(mesh);
  std::size_t still_pinned = 0;
  for (auto v : mesh.vertices()) still_pinned += get(pinned, v) ? 1 : 0;
  CHECK(still_pinned == 0);
  // The report's index is the final skeleton's, with a visitor (its last step's) and without.
  CHECK(report.homogeneity_index == s.homogeneity_index);
  Mesh quiet;
  const auto plain = phasemesh::auto_skeleton(quiet, runs, params::maxscale(150).minscale(10));
  CHECK(std::isnan(plain.steps[0].homogeneity_index));
  CHECK(std::abs(plain.homogeneity_index - phasemesh::skeleton_statistics(quiet, runs).homogeneity_index) <= 1e-12);
  CHECK(std::isnan(
      phasemesh::auto_skeleton(quiet, runs, params::maxscale(150).minscale(10).report_homogeneity(false)).homogeneity_index));
}

TEMPLATE_TEST_CASE("CHK6: every node OOF2's Auto pinned is a node of our snap-refined skeleton", "[auto][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  // Auto's steps 1-3 (grid, four bisections, snap refine) are deterministic, in OOF2 as here; only Rationalize
  // and Smooth are random. Step 5 pins the internal boundary nodes (elements of different dominant categories
  // around them) and Smooth leaves them where they are, so in OOF2's realisation of CHK6 those nodes still sit
  // where OOF2's snap refine put them (or where Rationalize moved them). All 114 of them must be nodes of our
  // skeleton after step 3: a different rule choice, bisection point or transition point would miss some.
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const phasemesh::Category_runs runs(image);
  Mesh oof2;
  phasemesh::read_skeleton_json(reference_skeleton("autoskel"), oof2);
  phasemesh::compute_homogeneity(oof2, runs);
  const auto category = phasemesh::category_map(oof2);
  std::vector<std::pair<double, double>> pinned_by_oof2;
  for (auto v : oof2.vertices()) {
    std::set<int> around;
    for (auto f : CGAL::faces_around_target(oof2.halfedge(v), oof2))
      if (f != Mesh::null_face()) around.insert(get(category, f));
    if (around.size() > 1)
      pinned_by_oof2.push_back({CGAL::to_double(oof2.point(v).x()), CGAL::to_double(oof2.point(v).y())});
  }
  CHECK(pinned_by_oof2.size() == 114); // as derived/autoskel_elements.csv's dominant categories give

  phasemesh::Auto_steps steps;
  steps.rationalize = steps.pin_internal_boundary_nodes = steps.smooth = false;
  Mesh ours;
  phasemesh::auto_skeleton(ours, runs, params::maxscale(150).minscale(10).threshold(0.9).auto_steps(steps));
  CHECK(ours.number_of_faces() == 389);
  std::ostringstream missing;
  std::size_t found = 0;
  for (const auto& [x, y] : pinned_by_oof2) {
    bool here = false;
    for (auto v : ours.vertices())
      here = here || (std::abs(CGAL::to_double(ours.point(v).x()) - x) <= 1e-9 &&
                      std::abs(CGAL::to_double(ours.point(v).y()) - y) <= 1e-9);
    if (here) ++found;
    else missing << " (" << x << ", " << y << ")";
  }
  INFO("OOF2's pinned nodes missing from our skeleton:" << missing.str());
  CHECK(found == pinned_by_oof2.size());
}

TEST_CASE("auto reproduces OOF2 2.3.3's Auto on the baseline images", "[auto][oof2][baseline]") {
  using Mesh = phasemesh::Skeleton<Epick>;
  // OOF2 2.3.3 Auto with the paper's parameters scaled to the width W (maxscale 60 W / 484,
  // minscale 20 W / 484, threshold 0.9, pixel units), measured by the author: one
  // realisation of OOF2's random Rationalize and Smooth each. Ours are compared over twelve
  // seeds, since the smallest angle and the index vary from seed to seed (composition's
  // smallest angle from 12.5 to 21.3 degrees): one seed against one OOF2 run says little.
  const Baseline baseline[] = {{"small.ppm", 0.9917, 1054, 4.8},      {"composition.png", 0.9939, 602, 21.1},
                               {"serendipity.png", 0.9980, 573, 11.4}, {"two_circles.png", 0.9952, 662, 5.4},
                               {"triangle.png", 0.9943, 541, 1.1},     {"ellipses5.png", 0.9936, 871, 1.5},
                               {"ellipses484.png", 0.9931, 849, 1.6},  {"small484.ppm", 0.9916, 1061, 6.4},
                               {"K1_2phase.pgm", 0.9812, 1314, 2.8}};
  for (const Baseline& b : baseline) {
    const phasemesh::Label_image image = phasemesh::read_label_image(bundled(b.image));
    const double w = double(image.width());
    const phasemesh::Category_runs runs(image);
    std::vector<double> index, angle;
    for (unsigned seed = 0; seed < 12; ++seed) {
      Mesh mesh;
      phasemesh::auto_skeleton(mesh, runs,
                               params::maxscale(60 * w / 484).minscale(20 * w / 484).threshold(0.9).random_seed(seed));
      const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
      INFO(b.image << ", seed " << seed << ": " << s.elements << " elements, index " << s.homogeneity_index
                   << ", smallest angle " << s.min_angle_deg << " (OOF2: " << b.elements << ", " << b.index << ", "
                   << b.min_angle_deg << ")");
      CHECK(phasemesh::is_valid_skeleton(mesh, runs.domain()));
      CHECK(s.illegal == 0);
      CHECK(std::abs(double(s.elements) - double(b.elements)) <= 0.25 * double(b.elements));
      index.push_back(s.homogeneity_index);
      angle.push_back(s.min_angle_deg);
      if (seed == 0 && (std::round(s.homogeneity_index * 1e4) < std::round(b.index * 1e4) ||
                        std::round(s.min_angle_deg * 10) < std::round(b.min_angle_deg * 10)))
        WARN(b.image << " with the default seed: index " << s.homogeneity_index << ", smallest angle "
                     << s.min_angle_deg << "; OOF2 " << b.index << ", " << b.min_angle_deg);
    }
    INFO(b.image << ": index " << *std::min_element(index.begin(), index.end()) << " to "
                 << *std::max_element(index.begin(), index.end()) << ", median " << median(index)
                 << "; smallest angle " << *std::min_element(angle.begin(), angle.end()) << " to "
                 << *std::max_element(angle.begin(), angle.end()) << ", median " << median(angle) << " (OOF2 "
                 << b.index << ", " << b.min_angle_deg << ")");
    // OOF2's figures, at the precision they are given in, are reached by some seed ...
    CHECK(std::round(*std::max_element(index.begin(), index.end()) * 1e4) >= std::round(b.index * 1e4));
    CHECK(std::round(*std::max_element(angle.begin(), angle.end()) * 10) >= std::round(b.min_angle_deg * 10));
    // ... and the typical run is as good, within the seed-to-seed spread (index 2e-4, angle 10 %)
    CHECK(median(index) >= b.index - 2e-4);
    CHECK(median(angle) >= 0.9 * b.min_angle_deg);
  }
}

TEMPLATE_TEST_CASE("auto is deterministic, leaves the mesh untouched on failure, and checks its parameters",
                   "[auto][errors]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const phasemesh::Category_runs runs(image);
  Mesh a, b;
  phasemesh::auto_skeleton(a, runs, params::random_seed(3u));
  phasemesh::auto_skeleton(b, runs, params::random_seed(3u));
  REQUIRE(a.number_of_faces() == b.number_of_faces());
  CHECK(element_keys(a) == element_keys(b));

  // the caller's mesh survives every refusal and every visitor that throws, exactly
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, runs.domain(), 3, 2);
  const auto before = element_keys(mesh);
  const double nan = std::nan("");
  CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::maxscale(nan)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::maxscale(5).minscale(10)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::threshold(0.0)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::threshold(1.01)), phasemesh::Invalid_parameter);
  phasemesh::Auto_steps steps;
  steps.refine_alpha = 1.5;
  CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::auto_steps(steps)), phasemesh::Invalid_parameter);
  steps = phasemesh::Auto_steps();
  steps.rationalizers.acute_angle_deg = 60;
  CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::auto_steps(steps)), phasemesh::Invalid_parameter);
  steps = phasemesh::Auto_steps();
  steps.snap_minlength = -1;
  CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::auto_steps(steps)), phasemesh::Invalid_parameter);
  // a coarse run (3 x 3 grid, one refinement) keeps this quick under Epeck
  const auto coarse = params::maxscale(50.0).minscale(25.0);
  Throwing_visitor counter;
  counter.throw_at = std::size_t(-1);
  Mesh counted;
  phasemesh::auto_skeleton(counted, runs, coarse.visitor(std::ref(counter)));
  // 7 steps (one refine); progress after the refine, the snap refine, each of rationalize's 2 and smooth's 5 iterations
  CHECK(counter.events == 7 + 1 + 1 + 2 + 5);
  for (std::size_t k = 0; k < counter.events; ++k) {
    Throwing_visitor thrower;
    thrower.throw_at = k;
    CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, coarse.visitor(std::ref(thrower))), std::runtime_error);
  }
  CHECK(element_keys(mesh) == before);
  CHECK(phasemesh::is_valid_skeleton(mesh, runs.domain()));
}

TEMPLATE_TEST_CASE("auto steps can be switched off and changed", "[auto]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const phasemesh::Category_runs runs(image);
  phasemesh::Auto_steps steps;
  steps.snap_refine = false;
  steps.rationalize = false;
  steps.pin_internal_boundary_nodes = false;
  steps.smooth = false;
  Mesh refined;
  Checking_visitor<Mesh> visitor;
  visitor.domain = runs.domain();
  const auto report = phasemesh::auto_skeleton(refined, runs, params::auto_steps(steps).visitor(std::ref(visitor)));
  CHECK(visitor.names == std::vector<std::string>{"grid", "refine", "refine"});
  CHECK(visitor.problems.empty());
  // the element measures are there for the FE writers even without Smooth
  std::ostringstream msh;
  CHECK_NOTHROW(phasemesh::write_gmsh(msh, refined));
  const auto measures = phasemesh::measure_elements(refined, runs);
  const auto category = phasemesh::category_map(refined);
  std::size_t k = 0, same = 0;
  for (auto f : refined.faces()) same += get(category, f) == measures[k++].category ? 1 : 0;
  CHECK(same == refined.number_of_faces());
  // the same by hand: the grid and two refinements of the heterogeneous elements, alpha 0.8
  Mesh by_hand;
  phasemesh::make_grid_skeleton(by_hand, runs.domain(), report.x_elements, report.y_elements);
  for (int k = 0; k < 2; ++k)
    phasemesh::refine(by_hand, runs, params::minlength(0.0).alpha(0.8));
  CHECK(element_keys(by_hand) == element_keys(refined));
  // the physical units of a 20 x 20 image: maxscale 2 physical = 15 pixels of the 150
  Mesh physical, pixel;
  phasemesh::auto_skeleton(physical, runs, params::maxscale(2.0).minscale(1.0).units(Units::physical));
  phasemesh::auto_skeleton(pixel, runs, params::maxscale(15.0).minscale(7.5));
  CHECK(element_keys(physical) == element_keys(pixel));
}

TEST_CASE("the PNG picture decodes to the image's colours with the mesh drawn over them", "[png][io]") {
  using Mesh = phasemesh::Skeleton<Epick>;
  const phasemesh::Label_image image = phasemesh::read_label_image(bundled("composition.png"));
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(image), 4, 2);
  phasemesh::Svg_options options;
  options.width_px = 200;
  std::ostringstream png;
  phasemesh::write_png(png, mesh, image, options);
  const std::string bytes = png.str();
  REQUIRE(bytes.substr(0, 8) == "\x89PNG\r\n\x1a\n");
  const std::string path = "test_auto_picture.png";
  { std::ofstream(path, std::ios::binary) << bytes; }
  const phasemesh::Label_image picture = phasemesh::read_label_image(path);
  std::remove(path.c_str());
  CHECK(picture.width() == 200);
  CHECK(picture.height() == std::size_t(std::lround(200.0 * double(image.height()) / double(image.width()))));
  // its colours: the image's categories plus black edges (no pinned nodes here)
  std::set<std::uint32_t> expected(image.category_colours().begin(), image.category_colours().end());
  expected.insert(0x000000);
  const std::set<std::uint32_t> found(picture.category_colours().begin(), picture.category_colours().end());
  CHECK(found == expected);
  // a picture pixel between the edges has the colour of the image pixel under it
  const std::size_t x = 30, y = 30; // picture row 30 from the top
  const double scale = 200.0 / double(image.width());
  const std::size_t i = std::size_t((double(x) + 0.5) / scale);
  const std::size_t j = image.height() - 1 - std::size_t((double(y) + 0.5) / scale);
  CHECK(picture.category_colours()[picture.category(x, picture.height() - 1 - y)] ==
        image.category_colours()[image.category(i, j)]);
  // element fills need the measures
  options.fill = phasemesh::Svg_fill::homogeneity;
  std::ostringstream unused;
  CHECK_THROWS_AS(phasemesh::write_png(unused, mesh, image, options), phasemesh::Invalid_parameter);
  options.fill = phasemesh::Svg_fill::pixels;
  options.width_px = 0;
  CHECK_THROWS_AS(phasemesh::write_png(unused, mesh, image, options), phasemesh::Invalid_parameter);
}

TEST_CASE("periodic Auto keeps its partners and the homogeneity of the plain run", "[auto][periodic]") {
  // Issue 21: Auto with periodicity xy on ellipses484 and K1_2phase, the
  // index within 0.002 of the run that is not periodic.
  using Mesh = phasemesh::Skeleton<Epick>;
  for (const std::string name : {"ellipses484.png", "K1_2phase.pgm"}) {
    INFO(name);
    const phasemesh::Category_runs runs(phasemesh::read_label_image(bundled(name)));
    Mesh plain, periodic;
    const auto a = phasemesh::auto_skeleton(plain, runs);
    const auto b = phasemesh::auto_skeleton(periodic, runs, params::periodicity(phasemesh::Periodicity::xy));
    const phasemesh::Skeleton_check check = phasemesh::check_skeleton(periodic, runs.domain());
    INFO(check.problem);
    REQUIRE(check.valid()); // the partners matched
    CHECK(phasemesh::periodicity(periodic) == phasemesh::Periodicity::xy);
    CHECK(phasemesh::partner_pairs(periodic, runs.domain()).size() >= 6);
    INFO("index: plain " << a.homogeneity_index << ", periodic " << b.homogeneity_index);
    CHECK(std::abs(a.homogeneity_index - b.homogeneity_index) <= 0.002);
  }
}
