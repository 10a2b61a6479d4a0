// test/test_reliability.cpp -- random sequences of modifiers with random
// parameters on random images (is_valid_skeleton after every step), the
// strong exception guarantee of every modifier (a visitor that throws at each
// event in turn), parameter checks, and degenerate but legal inputs.
//
// The random-sequence test runs 1,000 seeded sequences of 12 steps; with
// PHASEMESH_LONG_TESTS=N in the environment it runs N sequences. A failure
// prints the seed and the steps so far; PHASEMESH_REPLAY=SEED runs that one
// sequence alone.
#include "test_support.h"

#include <phasemesh/anneal.h>
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/fix_illegal_elements.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/internal/property_maps.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/merge_triangles.h>
#include <phasemesh/pin_nodes.h>
#include <phasemesh/rationalize.h>
#include <phasemesh/refine.h>
#include <phasemesh/skeleton_statistics.h>
#include <phasemesh/smooth.h>
#include <phasemesh/snap_anneal.h>
#include <phasemesh/snap_nodes.h>
#include <phasemesh/split_quads.h>
#include <phasemesh/swap_edges.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;
using phasemesh::Acceptance_criterion;
using phasemesh::Category_runs;

namespace {

Acceptance_criterion random_criterion(Rng& rng) {
  const double alpha = uniform(rng, 0, 1);
  switch (pick(rng, 4)) {
  case 0: return Acceptance_criterion::average_energy(alpha);
  case 1: return Acceptance_criterion::unconditional(alpha);
  case 2: return Acceptance_criterion::limited_average_energy(alpha, uniform(rng, 0.5, 1), uniform(rng, 0.1, 1));
  default: return Acceptance_criterion::limited_unconditional(alpha, uniform(rng, 0.5, 1), uniform(rng, 0.1, 1));
  }
}

/// Applies one random modifier with random parameters; returns its description.
template <class Mesh>
std::string random_step(Mesh& mesh, const Category_runs& runs, Rng& rng) {
  const unsigned int seed = unsigned(rng());
  const bool small = mesh.number_of_faces() < 1500;
  std::ostringstream d;
  switch (pick(rng, small ? 15 : 12)) {
  case 0: {
    const double alpha = uniform(rng, 0, 1), delta = uniform(rng, 0.05, 3), t = pick(rng, 2) ? 0.0 : uniform(rng, 0, 0.1);
    d << "anneal alpha " << alpha << " delta " << delta << " T " << t;
    phasemesh::anneal(mesh, runs, params::alpha(alpha).delta(delta).temperature(t).random_seed(seed)
                                      .iteration_control(phasemesh::Iteration_control::fixed(1 + pick(rng, 3))));
    break;
  }
  case 1: {
    const Acceptance_criterion c = random_criterion(rng);
    d << "smooth criterion " << int(c.kind) << " alpha " << c.alpha;
    phasemesh::smooth(mesh, runs, params::acceptance_criterion(c).random_seed(seed)
                                      .iteration_control(phasemesh::Iteration_control::fixed(1 + pick(rng, 3))));
    break;
  }
  case 2: d << "snap_nodes"; phasemesh::snap_nodes(mesh, runs, params::alpha(uniform(rng, 0, 1)).random_seed(seed)); break;
  case 3:
    d << "snap_anneal";
    phasemesh::snap_anneal(mesh, runs, params::alpha(uniform(rng, 0, 1)).random_seed(seed)
                                           .iteration_control(phasemesh::Iteration_control::fixed(1 + pick(rng, 2))));
    break;
  case 4: d << "fix_illegal_elements"; phasemesh::fix_illegal_elements(mesh, runs, params::random_seed(seed)); break;
  case 5: {
    const auto method = pick(rng, 2) ? phasemesh::Split_method::geographic : phasemesh::Split_method::trial_and_error;
    d << "split_quads method " << int(method);
    phasemesh::split_quads(mesh, runs, params::split_method(method).acceptance_criterion(random_criterion(rng)).random_seed(seed));
    break;
  }
  case 6: d << "merge_triangles"; phasemesh::merge_triangles(mesh, runs, params::acceptance_criterion(random_criterion(rng)).random_seed(seed)); break;
  case 7: d << "swap_edges"; phasemesh::swap_edges(mesh, runs, params::acceptance_criterion(random_criterion(rng)).random_seed(seed)); break;
  case 8: {
    phasemesh::Rationalizers r;
    r.ratio = uniform(rng, 1, 10);
    r.wide_angle_deg = uniform(rng, 90, 180);
    r.acute_angle_deg = uniform(rng, 0, 45);
    r.obtuse_angle_deg = uniform(rng, 90, 180);
    r.automatic = pick(rng, 4) == 0;
    r.iterations = 1 + pick(rng, 2);
    r.remove_short_sides = pick(rng, 4) != 0;
    r.split_wide_quads = pick(rng, 4) != 0;
    r.remove_bad_triangles = pick(rng, 4) != 0;
    d << "rationalize ratio " << r.ratio << " wide " << r.wide_angle_deg << " acute " << r.acute_angle_deg
      << " obtuse " << r.obtuse_angle_deg << " automatic " << r.automatic;
    phasemesh::rationalize(mesh, runs, params::rationalizers(r).acceptance_criterion(random_criterion(rng)).random_seed(seed));
    break;
  }
  case 9: d << "pin_internal_boundary_nodes"; phasemesh::pin_internal_boundary_nodes(mesh, runs); break;
  case 10: d << "unpin_all_nodes"; phasemesh::unpin_all_nodes(mesh); break;
  case 11: {
    std::vector<std::size_t> nodes;
    for (std::size_t k = 0, n = pick(rng, 6); k < n; ++k) nodes.push_back(pick(rng, mesh.number_of_vertices()));
    d << "pin_nodes " << nodes.size();
    phasemesh::pin_nodes(mesh, nodes);
    break;
  }
  default: { // refine (only while the mesh is small)
    const double minlength = pick(rng, 3) ? uniform(rng, 0, 3) : 0.0;
    const auto divider = phasemesh::Refinement_divider(pick(rng, 3));
    const auto rules = pick(rng, 2) ? phasemesh::Refinement_rule_set::quick : phasemesh::Refinement_rule_set::large;
    phasemesh::Refinement_targets targets = phasemesh::Refinement_targets::heterogeneous_elements(uniform(rng, 0.5, 1));
    const std::size_t t = pick(rng, 4);
    if (t == 1 && mesh.number_of_faces() < 300) targets = phasemesh::Refinement_targets::all_elements();
    if (t == 2) targets = phasemesh::Refinement_targets::badly_shaped_elements(uniform(rng, 1, 10), pick(rng, 2));
    if (t == 3) targets = phasemesh::Refinement_targets::heterogeneous_segments(uniform(rng, 0.5, 1));
    d << "refine targets " << t << " divider " << int(divider) << " minlength " << minlength << " rules " << int(rules);
    phasemesh::refine(mesh, runs, params::refinement_targets(targets).divider(divider).minlength(minlength)
                                      .rule_set(rules).alpha(uniform(rng, 0, 1)));
    break;
  }
  }
  return d.str();
}

/// One random sequence; returns "" or the report of the first problem.
std::string run_sequence(unsigned int seed, std::size_t steps) {
  using Mesh = phasemesh::Skeleton<Epick>;
  Rng rng(seed);
  std::string what;
  const phasemesh::Label_image image = random_image(rng, what);
  const Category_runs runs(image);
  const phasemesh::Domain domain = runs.domain();
  Mesh mesh;
  std::ostringstream log;
  log << "seed " << seed << ": image " << what;
  const std::size_t nx = 1 + pick(rng, 8), ny = 1 + pick(rng, 8);
  const bool triangles = pick(rng, 2);
  const auto arrangement = phasemesh::Arrangement(pick(rng, 5));
  phasemesh::make_grid_skeleton(mesh, domain, nx, ny,
                                params::element_shape(triangles ? phasemesh::Element_shape::triangle
                                                                : phasemesh::Element_shape::quadrilateral)
                                    .arrangement(arrangement)
                                    .random_seed(seed));
  log << "; grid " << nx << "x" << ny << (triangles ? " triangles " : " quads ") << int(arrangement);
  for (std::size_t k = 0; k < steps; ++k) {
    std::string step;
    try {
      step = random_step(mesh, runs, rng);
    } catch (const std::exception& e) {
      return log.str() + "; step " + std::to_string(k) + " threw: " + e.what();
    }
    log << "; " << step;
    const auto check = phasemesh::check_skeleton(mesh, domain);
    if (!check.valid()) return log.str() + " -> invalid: " + check.problem;
  }
  return "";
}

/// Throws at the n-th visitor event.
struct Throwing_visitor : phasemesh::Modifier_visitor {
  std::size_t throw_at = std::size_t(-1), events = 0;
  void hit() {
    if (events++ == throw_at) throw std::runtime_error("visitor stops here");
  }
  void started(const char*) { hit(); }
  void progress(const char*, std::size_t, std::size_t) { hit(); }
  void finished(const char*) { hit(); }
};

} // namespace

TEST_CASE("random sequences of modifiers keep the skeleton valid", "[reliability][random]") {
  std::size_t sequences = 1000;
  if (const char* n = std::getenv("PHASEMESH_LONG_TESTS")) sequences = std::size_t(std::atol(n));
  unsigned int first = 1;
  if (const char* replay = std::getenv("PHASEMESH_REPLAY")) {
    first = unsigned(std::atol(replay));
    sequences = 1;
  }
  std::size_t failures = 0;
  for (unsigned int seed = first; seed < first + sequences; ++seed) {
    const std::string problem = run_sequence(seed, 12);
    if (!problem.empty()) {
      ++failures;
      FAIL_CHECK(problem << " (replay: PHASEMESH_REPLAY=" << seed << ")");
    }
  }
  CHECK(failures == 0);
}

TEMPLATE_TEST_CASE("every modifier gives the strong guarantee when its visitor throws", "[reliability][exceptions]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const Category_runs runs(image);
  Mesh start;
  phasemesh::make_grid_skeleton(start, runs.domain(), 4, 4,
                                params::element_shape(phasemesh::Element_shape::triangle));
  phasemesh::refine(start, runs, params::minlength(0.0)); // a mix of shapes
  phasemesh::pin_nodes(start, {3, 7});
  const auto it = params::iteration_control(phasemesh::Iteration_control::fixed(2));
  using Modifier = std::function<void(Mesh&, Throwing_visitor&)>;
  const std::vector<std::pair<std::string, Modifier>> modifiers = {
      {"refine", [&](Mesh& m, Throwing_visitor& v) { phasemesh::refine(m, runs, params::visitor(std::ref(v))); }},
      {"snap_refine", [&](Mesh& m, Throwing_visitor& v) { phasemesh::snap_refine(m, runs, params::visitor(std::ref(v))); }},
      {"anneal", [&](Mesh& m, Throwing_visitor& v) { phasemesh::anneal(m, runs, it.visitor(std::ref(v))); }},
      {"smooth", [&](Mesh& m, Throwing_visitor& v) { phasemesh::smooth(m, runs, it.visitor(std::ref(v))); }},
      {"snap_nodes", [&](Mesh& m, Throwing_visitor& v) { phasemesh::snap_nodes(m, runs, params::visitor(std::ref(v))); }},
      {"snap_anneal", [&](Mesh& m, Throwing_visitor& v) { phasemesh::snap_anneal(m, runs, it.visitor(std::ref(v))); }},
      {"fix_illegal_elements",
       [&](Mesh& m, Throwing_visitor& v) { phasemesh::fix_illegal_elements(m, runs, params::visitor(std::ref(v))); }},
      {"split_quads", [&](Mesh& m, Throwing_visitor& v) { phasemesh::split_quads(m, runs, params::visitor(std::ref(v))); }},
      {"merge_triangles",
       [&](Mesh& m, Throwing_visitor& v) { phasemesh::merge_triangles(m, runs, params::visitor(std::ref(v))); }},
      {"swap_edges", [&](Mesh& m, Throwing_visitor& v) { phasemesh::swap_edges(m, runs, params::visitor(std::ref(v))); }},
      {"rationalize", [&](Mesh& m, Throwing_visitor& v) {
         phasemesh::Rationalizers r;
         r.iterations = 2;
         r.automatic = true; // (the default thresholds find nothing to fix on this mesh)
         phasemesh::rationalize(m, runs, params::rationalizers(r).visitor(std::ref(v)));
       }}};
  const std::string before = fingerprint(start);
  for (const auto& [name, modify] : modifiers) {
    Mesh counted = start;
    Throwing_visitor counter;
    modify(counted, counter);
    INFO(name << ": " << counter.events << " events");
    CHECK(counter.events >= 2); // started, ..., finished
    if (name != "fix_illegal_elements") // (nothing to fix here)
      CHECK(fingerprint(counted) != before); // it does change the mesh when let through
    for (std::size_t k = 0; k < counter.events; ++k) {
      Mesh mesh = start;
      Throwing_visitor thrower;
      thrower.throw_at = k;
      CHECK_THROWS_AS(modify(mesh, thrower), std::runtime_error);
      CHECK(fingerprint(mesh) == before);
      CHECK(phasemesh::is_valid_skeleton(mesh, runs.domain()));
    }
  }
}

TEMPLATE_TEST_CASE("every modifier refuses bad parameters and leaves the mesh as it was", "[reliability][errors]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const Category_runs runs(image);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, runs.domain(), 3, 3);
  const std::string before = fingerprint(mesh);
  const double nan = std::nan(""), inf = HUGE_VAL;
  for (const double alpha : {-0.1, 1.1, nan, inf}) {
    INFO("alpha " << alpha);
    CHECK_THROWS_AS(phasemesh::refine(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::anneal(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::smooth(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::snap_nodes(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::snap_anneal(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::split_quads(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::merge_triangles(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::swap_edges(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::rationalize(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
  }
  for (const double threshold : {0.0, -0.5, 1.5, nan}) {
    INFO("threshold " << threshold);
    CHECK_THROWS_AS(phasemesh::refine(mesh, runs, params::refinement_targets(
                                                       phasemesh::Refinement_targets::heterogeneous_elements(threshold))),
                    phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::threshold(threshold)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::smooth(mesh, runs, params::node_targets(phasemesh::Node_targets::heterogeneous_elements(threshold))),
                    phasemesh::Invalid_parameter);
  }
  for (const double bad : {0.0, -1.0, nan, inf}) {
    INFO("size or scale " << bad);
    CHECK_THROWS_AS(phasemesh::anneal(mesh, runs, params::delta(bad)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::maxscale(bad)), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(phasemesh::auto_skeleton(mesh, runs, params::minscale(bad)), phasemesh::Invalid_parameter);
  }
  CHECK_THROWS_AS(phasemesh::refine(mesh, runs, params::minlength(nan)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::refine(mesh, runs, params::minlength(-1.0)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::anneal(mesh, runs, params::temperature(-1.0)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::pin_nodes(mesh, {0, 999}), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::refine(mesh, runs, params::refinement_targets(
                                                     phasemesh::Refinement_targets::selected_elements({0, 9}))),
                  phasemesh::Invalid_parameter);
  // a mesh made for another image
  const Category_runs other(phasemesh::Label_image(7, 5));
  CHECK_THROWS_AS(phasemesh::refine(mesh, other), phasemesh::Invalid_parameter);
  CHECK(fingerprint(mesh) == before);
}

TEST_CASE("images and settings too large are refused before anything is allocated", "[reliability][errors]") {
  CHECK_THROWS_AS(phasemesh::Label_image(std::size_t(1) << 21, 1), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::Label_image(std::size_t(1) << 20, std::size_t(1) << 20), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::Label_image(0, 5), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::Label_image(2, 1, {0, phasemesh::Label_image::Category(phasemesh::max_categories)}),
                  phasemesh::Invalid_parameter);
  using Mesh = phasemesh::Skeleton<Epick>;
  Mesh mesh;
  phasemesh::Domain d;
  d.pixels_x = d.pixels_y = 100000;
  d.width = d.height = 1;
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, d, 100000, 100000), phasemesh::Invalid_parameter);
  CHECK(mesh.number_of_faces() == 0);
}

TEMPLATE_TEST_CASE("degenerate but legal images mesh automatically", "[reliability][auto]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  std::vector<std::pair<std::string, phasemesh::Label_image>> images;
  images.emplace_back("one category", phasemesh::Label_image(40, 30));
  images.emplace_back("1 x 1", phasemesh::Label_image(1, 1));
  images.emplace_back("1 x 9", phasemesh::Label_image(1, 9, {0, 1, 0, 1, 1, 0, 0, 1, 0}));
  images.emplace_back("9 x 1", phasemesh::Label_image(9, 1, {0, 1, 0, 1, 1, 0, 0, 1, 0}));
  std::vector<phasemesh::Label_image::Category> checks(16 * 16);
  for (std::size_t k = 0; k < checks.size(); ++k) checks[k] = (k % 16 + k / 16) % 2;
  images.emplace_back("single-pixel checkerboard", phasemesh::Label_image(16, 16, checks));
  for (const auto& [name, image] : images) {
    INFO(name);
    const Category_runs runs(image);
    Mesh mesh;
    // a grid finer than the pixels, too: maxscale one pixel, minscale a quarter
    for (const double maxscale : {60.0 * double(image.width()) / 484.0, 1.0}) {
      const double minscale = std::max(maxscale / 4, 0.25);
      REQUIRE_NOTHROW(phasemesh::auto_skeleton(mesh, runs, params::maxscale(maxscale).minscale(std::min(minscale, maxscale))));
      CHECK(phasemesh::is_valid_skeleton(mesh, runs.domain()));
      const auto s = phasemesh::skeleton_statistics(mesh, runs);
      CHECK(s.illegal == 0);
      CHECK(s.homogeneity_index > 0);
      CHECK(s.homogeneity_index <= 1 + 1e-12);
    }
  }
}
