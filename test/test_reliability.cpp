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
#include <phasemesh/relax.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/skeleton_statistics.h>
#include <phasemesh/smooth.h>
#include <phasemesh/snap_anneal.h>
#include <phasemesh/snap_nodes.h>
#include <phasemesh/split_quads.h>
#include <phasemesh/swap_edges.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <png.h>
#include <tiffio.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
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
  switch (pick(rng, small ? 16 : 13)) {
  case 12: {
    const double alpha = uniform(rng, 0, 1), gamma = uniform(rng, 0, 1);
    const std::size_t iterations = 1 + pick(rng, 2);
    d << "relax alpha " << alpha << " gamma " << gamma << " iterations " << iterations;
    phasemesh::relax(mesh, runs, params::alpha(alpha).gamma(gamma).number_of_iterations(iterations));
    break;
  }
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
    phasemesh::split_quads(mesh, runs, params::split_method(method).acceptance_criterion(random_criterion(rng)));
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
  Mesh mesh;
  std::ostringstream log;
  log << "seed " << seed << ": ";
  // One sequence in eight starts from one of OOF2's reference skeletons of
  // small.ppm (read from its file), the others from a grid on a random image.
  static const char* references[] = {"anneal", "autoskel", "mergetriangles", "modbase", "modsecond", "modtriangle",
                                     "rationalize", "refine_1", "refine_2", "refine_7", "smooth", "snaprefine_1",
                                     "splitquads", "swapedges"};
  phasemesh::Label_image image(1, 1);
  if (pick(rng, 8) == 0) {
    const char* name = references[pick(rng, std::size(references))];
    const phasemesh::Skeleton_file_info info = phasemesh::read_skeleton_json(reference_skeleton(name), mesh);
    image = small_label_image(info.domain.width);
    log << "OOF2 reference skeleton " << name;
  } else {
    image = random_image(rng, what);
    log << "image " << what;
  }
  const Category_runs runs(image);
  const phasemesh::Domain domain = runs.domain();
  if (mesh.number_of_faces() == 0) {
    const std::size_t nx = 1 + pick(rng, 8), ny = 1 + pick(rng, 8);
    const bool triangles = pick(rng, 2);
    const auto arrangement = phasemesh::Arrangement(pick(rng, 5));
    phasemesh::make_grid_skeleton(mesh, domain, nx, ny,
                                  params::element_shape(triangles ? phasemesh::Element_shape::triangle
                                                                  : phasemesh::Element_shape::quadrilateral)
                                      .arrangement(arrangement)
                                      .random_seed(seed)
                                      .periodicity(phasemesh::Periodicity(seed % 4)));
    log << "; grid " << nx << "x" << ny << (triangles ? " triangles " : " quads ") << int(arrangement)
        << " periodic " << phasemesh::to_string(phasemesh::Periodicity(seed % 4));
  }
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
      {"relax", [&](Mesh& m, Throwing_visitor& v) {
         phasemesh::relax(m, runs, params::number_of_iterations(2).visitor(std::ref(v)));
       }},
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
    CHECK_THROWS_AS(phasemesh::relax(mesh, runs, params::alpha(alpha)), phasemesh::Invalid_parameter);
  }
  for (const double gamma : {nan, inf, -inf})
    CHECK_THROWS_AS(phasemesh::relax(mesh, runs, params::gamma(gamma)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::relax(mesh, runs, params::number_of_iterations(100001)), phasemesh::Invalid_parameter);
  // a step wider than anneal_max_delta only leaves the image
  CHECK_THROWS_AS(phasemesh::anneal(mesh, runs, params::delta(1001.0)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::anneal(mesh, runs, params::delta(1e19)), phasemesh::Invalid_parameter);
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

// ---------------------------------------------------------------------------
// Inputs and outputs a user can trust.

namespace {

/// modbase.json's text with `change` applied to its JSON.
std::string modified_reference(const std::function<void(nlohmann::json&)>& change) {
  const auto bytes = phasemesh::internal::read_file_bytes(reference_skeleton("modbase"));
  nlohmann::json j = nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
  j.erase("point_boundaries"); // (optional; they would no longer match)
  j.erase("edge_boundaries");
  change(j);
  return j.dump();
}

} // namespace

TEMPLATE_TEST_CASE("the skeleton reader refuses meshes that are not skeletons, and reads illegal ones",
                   "[reliability][io]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  // modbase: 8 x 8 quads on 20 x 20.
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> broken = {
      {"isolated", [](nlohmann::json& j) { j["nodes"].push_back({10.5, 10.5}); }},
      {"no element", [](nlohmann::json& j) {
         j["elements"] = nlohmann::json::array();
         j["nodes"] = nlohmann::json::array();
         j["pinned"] = nlohmann::json::array();
       }},
      {"is not on a side", [](nlohmann::json& j) { j["elements"].erase(j["elements"].begin() + 27); }}, // a hole
      {"cycles", [](nlohmann::json& j) { // a second copy of the whole mesh over the first
         const std::size_t n = j["nodes"].size(), m = j["elements"].size();
         for (std::size_t k = 0; k < n; ++k) j["nodes"].push_back(j["nodes"][k]);
         for (std::size_t k = 0; k < m; ++k) {
           nlohmann::json e = nlohmann::json::array();
           for (const auto& id : j["elements"][k]) e.push_back(id.get<std::size_t>() + n);
           j["elements"].push_back(e);
         }
       }},
      {"is not on a side", [](nlohmann::json& j) { // a separate element over four others
         const std::size_t n = j["nodes"].size();
         j["nodes"].push_back({7.5, 7.5});
         j["nodes"].push_back({12.5, 7.5});
         j["nodes"].push_back({12.5, 12.5});
         j["nodes"].push_back({7.5, 12.5});
         j["elements"].push_back({n, n + 1, n + 2, n + 3});
       }},
  };
  for (const auto& [problem, change] : broken) {
    INFO(problem);
    Mesh mesh;
    phasemesh::make_grid_skeleton(mesh, phasemesh::Domain{20, 20, 150, 150}, 2, 2);
    const std::string before = fingerprint(mesh);
    std::istringstream in(modified_reference(change));
    try {
      phasemesh::read_skeleton_json(in, mesh);
      FAIL("read");
    } catch (const phasemesh::Format_error& e) {
      CHECK_THAT(e.what(), Catch::Contains("not a skeleton") && Catch::Contains(problem));
    }
    CHECK(fingerprint(mesh) == before);
    // a raw read takes it, for a caller who examines it
    std::istringstream again(modified_reference(change));
    CHECK_NOTHROW(phasemesh::read_skeleton_json(again, mesh, phasemesh::Skeleton_reading::raw));
    CHECK_FALSE(phasemesh::check_skeleton(mesh, phasemesh::Domain{20, 20, 150, 150}).valid());
  }
  // An illegal skeleton is a skeleton (fix_illegal_elements repairs it).
  Mesh illegal;
  const auto info = phasemesh::read_skeleton_json(reference_skeleton("illegal_skeleton"), illegal);
  CHECK_FALSE(phasemesh::is_valid_skeleton(illegal, info.domain));
  CHECK(phasemesh::is_valid_skeleton(illegal, info.domain, params::illegal_elements_allowed(true)));
  phasemesh::Label_image one(10, 10);
  one.set_physical_size(1, 1);
  const Category_runs runs(one);
  const auto report = phasemesh::relax(illegal, runs); // refuses to relax an illegal skeleton, cleanly
  CHECK(report.stopped_by_illegal);
  phasemesh::fix_illegal_elements(illegal, runs);
  CHECK(phasemesh::is_valid_skeleton(illegal, info.domain));
}

TEST_CASE("work is bounded: long thin images, huge images, wide anneal steps", "[reliability][errors]") {
  // The default scales follow the mean side: a 1 x 20,000 image gets a few
  // thousand elements, not 1.45 million.
  std::vector<phasemesh::Label_image::Category> stripes(20000);
  for (std::size_t k = 0; k < stripes.size(); ++k) stripes[k] = (k / 700) % 2;
  const Category_runs thin(phasemesh::Label_image(1, 20000, stripes));
  const auto scales = phasemesh::default_auto_scales(thin.domain(), phasemesh::Units::pixel);
  CHECK(scales.first == Approx(60.0 * std::sqrt(20000.0) / 484));
  phasemesh::Skeleton<Epick> mesh;
  phasemesh::auto_skeleton(mesh, thin);
  CHECK(mesh.number_of_faces() < 20000);
  CHECK(phasemesh::is_valid_skeleton(mesh, thin.domain()));
  // On a square image the defaults are the paper's, scaled to the width.
  const auto square = phasemesh::default_auto_scales(phasemesh::Domain{484, 484, 484, 484}, phasemesh::Units::pixel);
  CHECK(square.first == 60.0);
  CHECK(square.second == 20.0);
  // A reading limit, checked from the header before any pixel is decoded.
  phasemesh::Image_read_options limited;
  limited.max_pixels = 484 * 484 - 1;
  try {
    phasemesh::read_label_image(bundled("ellipses484.png"), limited);
    FAIL("read");
  } catch (const phasemesh::Format_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("234256 pixels") && Catch::Contains("--max-pixels"));
  }
  limited.max_pixels = 484 * 484;
  CHECK(phasemesh::read_label_image(bundled("ellipses484.png"), limited).width() == 484);
  limited.max_pixels = 0;
  CHECK_THROWS_AS(phasemesh::read_label_image(bundled("ellipses484.png"), limited), phasemesh::Invalid_parameter);
}

TEST_CASE("physical sizes: refused outside [1e-30, 1e30], the same mesh inside", "[reliability][errors]") {
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("two_circles.png"));
  for (const double bad : {1e31, 1e155, 1e-31, 1e-170}) {
    INFO(bad);
    CHECK_THROWS_AS(image.set_physical_size(bad, 1), phasemesh::Invalid_parameter);
    CHECK_THROWS_AS(image.set_physical_size(1, bad), phasemesh::Invalid_parameter);
  }
  CHECK_THROWS_AS(image.set_physical_size(1e-29, 1), phasemesh::Invalid_parameter); // pixels of 1e-31
  CHECK(image.physical_width() == 100);
  // Within the range, scaled by powers of two (so that every coordinate
  // scales exactly), Auto makes the same mesh and the same index. (Other
  // factors round differently, and Auto's choices may follow: 100 x 100
  // gives 651 elements, 128 x 128 gives 673.)
  auto run = [&](double size) {
    phasemesh::Label_image scaled = image;
    scaled.set_physical_size(size, size);
    const Category_runs runs(scaled);
    phasemesh::Skeleton<Epick> mesh;
    phasemesh::auto_skeleton(mesh, runs);
    return std::make_pair(mesh.number_of_faces(), phasemesh::skeleton_statistics(mesh, runs).homogeneity_index);
  };
  const auto unit = run(128);
  for (const double size : {std::ldexp(1.0, -90), std::ldexp(1.0, 90), std::ldexp(1.0, -20), std::ldexp(1.0, 20)}) {
    INFO(size);
    const auto r = run(size);
    CHECK(r.first == unit.first);
    CHECK(r.second == Approx(unit.second).epsilon(1e-12));
  }
}

TEST_CASE("the readers read what the file says", "[reliability][io]") {
  const std::string folder = std::filesystem::temp_directory_path() / ("phasemesh-tiff-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  // A 3 x 2 grey TIFF of `T` samples with SampleFormat `format`, orientation `orientation`.
  auto write_tiff = [&](const std::string& name, auto sample, int format, int orientation,
                        const std::vector<double>& values) {
    using T = decltype(sample);
    const std::string path = folder + "/" + name;
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    REQUIRE(tif);
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 3);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 2);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, int(8 * sizeof(T)));
    TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, format);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_ORIENTATION, orientation);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 2);
    for (std::uint32_t r = 0; r < 2; ++r) {
      T row[3];
      for (int c = 0; c < 3; ++c) row[c] = T(values[r * 3 + c]);
      REQUIRE(TIFFWriteScanline(tif, row, r, 0) == 1);
    }
    TIFFClose(tif);
    return path;
  };
  using Category = phasemesh::Label_image::Category;
  auto categories = [](const phasemesh::Label_image& image) { // top row first, as in the file
    std::vector<Category> c;
    for (std::size_t j = image.height(); j-- > 0;)
      for (std::size_t i = 0; i < image.width(); ++i) c.push_back(image.category(i, j));
    return c;
  };
  phasemesh::Image_read_options labels;
  labels.labels = true;
  // Signed samples: -5 is not a label; as colours they sort by signed value.
  const std::string signed_path = write_tiff("signed.tif", std::int16_t(), SAMPLEFORMAT_INT, 1, {-5, 0, 7, 7, 0, -5});
  try {
    phasemesh::read_label_image(signed_path, labels);
    FAIL("read");
  } catch (const phasemesh::Format_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("-5") && Catch::Contains("pixel (0, 0)"));
  }
  CHECK(categories(phasemesh::read_label_image(signed_path)) == std::vector<Category>{0, 1, 2, 2, 1, 0});
  // Float samples: a threshold of 0.5 splits them where the values say.
  const std::string float_path = write_tiff("float.tif", float(), SAMPLEFORMAT_IEEEFP, 1, {0.25, 0.75, 0.5, 0.0, 1.0, 0.49});
  phasemesh::Image_read_options half;
  half.threshold_grey = 0.5;
  CHECK(categories(phasemesh::read_label_image(float_path, half)) == std::vector<Category>{0, 1, 1, 0, 1, 0});
  CHECK(phasemesh::read_label_image(float_path).number_of_categories() == 6);
  const std::string whole = write_tiff("whole.tif", double(), SAMPLEFORMAT_IEEEFP, 1, {2, 0, 1, 1, 0, 2});
  CHECK(categories(phasemesh::read_label_image(whole, labels)) == std::vector<Category>{2, 0, 1, 1, 0, 2});
  // Orientation, 8-bit grey: 4 (rows from the bottom), 2 (columns from the right), 5 (transposed).
  const std::vector<double> v{0, 1, 2, 3, 4, 5};
  CHECK(categories(phasemesh::read_label_image(write_tiff("o1.tif", std::uint8_t(), SAMPLEFORMAT_UINT, 1, v), labels)) ==
        std::vector<Category>{0, 1, 2, 3, 4, 5});
  CHECK(categories(phasemesh::read_label_image(write_tiff("o4.tif", std::uint8_t(), SAMPLEFORMAT_UINT, 4, v), labels)) ==
        std::vector<Category>{3, 4, 5, 0, 1, 2});
  CHECK(categories(phasemesh::read_label_image(write_tiff("o2.tif", std::uint8_t(), SAMPLEFORMAT_UINT, 2, v), labels)) ==
        std::vector<Category>{2, 1, 0, 5, 4, 3});
  const phasemesh::Label_image transposed =
      phasemesh::read_label_image(write_tiff("o5.tif", std::uint16_t(), SAMPLEFORMAT_UINT, 5, v), labels);
  CHECK(transposed.width() == 2);
  CHECK(transposed.height() == 3);
  CHECK(categories(transposed) == std::vector<Category>{0, 3, 1, 4, 2, 5});
  // A threshold that puts every pixel in one phase says so, in grey values.
  phasemesh::Image_read_options above;
  above.threshold_grey = 255;
  try {
    phasemesh::read_label_image(write_tiff("low.tif", std::uint8_t(), SAMPLEFORMAT_UINT, 1, v), above);
    FAIL("read");
  } catch (const phasemesh::Invalid_parameter& e) {
    CHECK_THAT(e.what(), Catch::Contains("one phase") && Catch::Contains("from 0 to 5"));
  }
  // A PNG pixel whose palette index lies outside the palette is refused.
  {
    const std::string path = folder + "/palette.png";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    REQUIRE(f);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_check_for_invalid_index(png, 0); // let the writer write what the reader must refuse
    png_set_IHDR(png, info, 4, 1, 8, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_color palette[2] = {{0, 0, 0}, {255, 255, 255}};
    png_set_PLTE(png, info, palette, 2);
    png_write_info(png, info);
    png_byte row[4] = {0, 1, 3, 1};
    png_write_row(png, row);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    try {
      phasemesh::read_label_image(path);
      FAIL("read");
    } catch (const phasemesh::Format_error& e) {
      CHECK_THAT(e.what(), Catch::Contains("palette index"));
    }
  }
  // Files whose size the system does not know ahead are read to their end.
  CHECK(phasemesh::internal::read_file_bytes("/proc/self/status").size() > 0);
  std::filesystem::remove_all(folder);
}

TEST_CASE("a set of files is written all or nothing, links followed, modes kept", "[reliability][io]") {
  namespace fs = std::filesystem;
  const fs::path folder = fs::temp_directory_path() / ("phasemesh-write-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  auto write = [](const fs::path& p, const std::string& text) { std::ofstream(p) << text; };
  auto read = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  write(folder / "a.txt", "old a");
  write(folder / "b.txt", "old b");
  fs::permissions(folder / "a.txt", fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  {
    // The third rename fails (its target became a non-empty folder after the
    // check): the first two are put back as they were, nothing is left.
    phasemesh::internal::File_transaction t;
    t.add((folder / "a.txt").string(), [](std::ostream& out) { out << "new a"; });
    t.add((folder / "b.txt").string(), [](std::ostream& out) { out << "new b"; });
    t.add((folder / "c.txt").string(), [](std::ostream& out) { out << "new c"; });
    t.add((folder / "d.txt").string(), [](std::ostream& out) { out << "new d"; });
    fs::create_directories(folder / "c.txt" / "inside");
    CHECK_THROWS_AS(t.commit(), phasemesh::File_error);
  }
  CHECK(read(folder / "a.txt") == "old a");
  CHECK(read(folder / "b.txt") == "old b");
  CHECK(fs::is_directory(folder / "c.txt"));
  CHECK_FALSE(fs::exists(folder / "d.txt"));
  fs::remove_all(folder / "c.txt");
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) files += entry.is_regular_file() ? 1 : 0;
  CHECK(files == 2); // no temporary, no backup left
  {
    phasemesh::internal::File_transaction t;
    fs::create_symlink("a.txt", folder / "link.txt");
    t.add((folder / "link.txt").string(), [](std::ostream& out) { out << "new a"; });
    t.add((folder / "b.txt").string(), [](std::ostream& out) { out << "new b"; });
    t.commit();
  }
  CHECK(fs::is_symlink(folder / "link.txt")); // written through the link
  CHECK(read(folder / "a.txt") == "new a");
  CHECK(read(folder / "b.txt") == "new b");
  CHECK((fs::status(folder / "a.txt").permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write));
  fs::remove_all(folder);
}
