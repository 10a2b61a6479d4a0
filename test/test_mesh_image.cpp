// test/test_mesh_image.cpp -- the image mesh (phasemesh/mesh_image.h): on
// random images (test_support.h's generator) and on bundled ones, every mesh
// is a valid skeleton, meets its homogeneity target, keeps every triangle
// angle at or above the floor and every quad angle within [30, 150], and
// every edge within max_size; its stages' parts (tracing, simplification,
// cells) are checked against what they must keep; the strong guarantee
// under a throwing visitor; determinism for a seed; refused parameters.
//
// Angles, lengths and the index are measured here independently of the
// method: angles from the points in doubles, the index by
// skeleton_statistics (the exact category areas over the pixels).
#include "test_support.h"

#include <phasemesh/grid_skeleton.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/mesh_2_baseline.h>
#include <phasemesh/mesh_image.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton_statistics.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;
using phasemesh::Category_runs;

namespace {

/// What is wrong with the angles and edge lengths of `mesh`, or "".
template <class Mesh>
std::string shape_problems(const Mesh& mesh, double min_angle, double max_size) {
  std::ostringstream problems;
  const double pi = 3.14159265358979323846;
  for (auto f : mesh.faces()) {
    std::vector<std::pair<double, double>> p;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      p.emplace_back(CGAL::to_double(mesh.point(v).x()), CGAL::to_double(mesh.point(v).y()));
    const std::size_t n = p.size();
    if (n != 3 && n != 4) {
      problems << "a face of " << n << " sides; ";
      continue;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const auto& a = p[(k + n - 1) % n];
      const auto& b = p[k];
      const auto& c = p[(k + 1) % n];
      const double ux = a.first - b.first, uy = a.second - b.second, vx = c.first - b.first, vy = c.second - b.second;
      const double cross = vx * uy - vy * ux; // > 0 for a convex CCW corner
      const double angle = std::atan2(std::abs(cross), ux * vx + uy * vy) * 180 / pi;
      const double length = std::hypot(vx, vy);
      if (!(cross > 0)) problems << "a reflex or flat corner; ";
      if (n == 3 && !(angle >= min_angle - 1e-9)) problems << "a triangle angle of " << angle << " degrees; ";
      if (n == 4 && !(angle >= 30 - 1e-9 && angle <= 150 + 1e-9)) problems << "a quad angle of " << angle << " degrees; ";
      if (max_size > 0 && !(length <= max_size * (1 + 1e-9))) problems << "an edge of " << length << " > " << max_size << "; ";
    }
  }
  return problems.str();
}

/// Records the stages and throws at the n-th one.
struct Stage_visitor : phasemesh::Mesh_image_visitor {
  std::size_t throw_at = std::size_t(-1), events = 0;
  std::vector<phasemesh::Mesh_image_stage> stages;
  template <class Mesh>
  void stage(const phasemesh::Mesh_image_stage& s, const Mesh& mesh) {
    if (s.name != "boundaries") CHECK(mesh.number_of_faces() == s.elements);
    stages.push_back(s);
    if (events++ == throw_at) throw std::runtime_error("visitor stops here");
  }
};

} // namespace

TEMPLATE_TEST_CASE("mesh_image meets its floor, its target and the skeleton's invariants on random images",
                   "[mesh_image][random]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const char* replay = std::getenv("PHASEMESH_REPLAY");
  const char* long_tests = std::getenv("PHASEMESH_LONG_TESTS");
  const unsigned int count = replay ? 1u : long_tests ? unsigned(std::atoi(long_tests)) / 10 + 1 : 60u;
  std::size_t failures = 0;
  for (unsigned int k = 0; k < count; ++k) {
    const unsigned int seed = replay ? unsigned(std::atoi(replay)) : 7000u + k;
    Rng rng(seed);
    std::string what;
    const phasemesh::Label_image image = random_image(rng, what);
    const Category_runs runs(image);
    const double target = pick(rng, 4) == 0 ? 1.0 : uniform(rng, 0.85, 1.0);
    const double min_angle = pick(rng, 3) == 0 ? uniform(rng, 5, 20.5) : 20.0;
    const bool bounded = pick(rng, 2) == 0;
    const double pixel = std::min(image.pixel_width(), image.pixel_height());
    const double max_size = bounded ? pixel * uniform(rng, 2, 30) : 0;
    const bool quads = pick(rng, 3) != 0;
    // (drawn last, so that the other draws are those of the sequences before periodicity)
    const phasemesh::Periodicity periodicity = phasemesh::Periodicity(pick(rng, 4));
    std::ostringstream log;
    log << "seed " << seed << ": " << what << ", homogeneity " << target << ", min_angle " << min_angle
        << ", max_size " << max_size << " (physical), quads " << quads << ", periodicity "
        << phasemesh::to_string(periodicity);
    Mesh mesh;
    try {
      auto np = params::homogeneity(target).min_angle(min_angle).quads(quads).random_seed(seed).periodicity(periodicity);
      const phasemesh::Mesh_image_report report =
          bounded ? phasemesh::mesh_image(mesh, runs, np.max_size(max_size).units(phasemesh::Units::physical))
                  : phasemesh::mesh_image(mesh, runs, np);
      const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, runs.domain());
      const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
      std::string problems = shape_problems(mesh, min_angle, max_size);
      if (!check.valid()) problems += "invalid: " + check.problem + "; "; // (the partners among the invariants)
      if (phasemesh::periodicity(mesh) != periodicity) problems += "another periodicity; ";
      if (!(s.homogeneity_index >= target - phasemesh::homogeneity_tolerance)) problems += "index " + std::to_string(s.homogeneity_index) + " below the target; ";
      if (!(std::abs(s.homogeneity_index - report.homogeneity_index) <= 1e-12)) problems += "the report's index is not the mesh's; ";
      if (s.illegal != 0) problems += "illegal elements; ";
      if (!quads && s.quads != 0) problems += "quads without quads; ";
      if (!problems.empty()) {
        ++failures;
        UNSCOPED_INFO(log.str() << ": " << problems);
      }
    } catch (const std::exception& e) {
      ++failures;
      UNSCOPED_INFO(log.str() << ": threw " << e.what());
    }
  }
  CHECK(failures == 0);
}

TEMPLATE_TEST_CASE("mesh_image on the bundled images: target, floor, validity", "[mesh_image]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  for (const char* name : {"composition.png", "two_circles.png", "K1_2phase.pgm", "small.ppm"}) {
    const phasemesh::Label_image image = phasemesh::read_label_image(bundled(name));
    const Category_runs runs(image);
    for (double target : {0.98, 0.995, 1.0}) {
      for (double max_size : {0.0, 60.0 * double(image.width()) / 484}) {
        INFO(name << " at " << target << ", max_size " << max_size);
        Mesh mesh;
        if (max_size > 0) phasemesh::mesh_image(mesh, runs, params::homogeneity(target).max_size(max_size));
        else phasemesh::mesh_image(mesh, runs, params::homogeneity(target));
        CHECK(phasemesh::is_valid_skeleton(mesh, runs.domain()));
        CHECK(shape_problems(mesh, 20, max_size) == "");
        const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
        CHECK(s.homogeneity_index >= target - phasemesh::homogeneity_tolerance);
        CHECK(s.illegal == 0);
      }
    }
  }
}

TEST_CASE("mesh_image follows straight boundaries with whole cells, and exactly at homogeneity 1", "[mesh_image]") {
  using Mesh = phasemesh::Skeleton<Epick>;
  // Two categories split at x = 30 of a 64 x 40 image: at homogeneity 1 and
  // max_size 10 every element is one category, and a grid line runs along
  // the boundary, so every element is a quad whose sides are at most 10.
  std::vector<phasemesh::Label_image::Category> c(64 * 40, 0);
  for (std::size_t j = 0; j < 40; ++j)
    for (std::size_t i = 30; i < 64; ++i) c[j * 64 + i] = 1;
  const phasemesh::Label_image image(64, 40, c);
  const Category_runs runs(image);
  Mesh mesh;
  phasemesh::mesh_image(mesh, runs, params::homogeneity(1.0).max_size(10.0));
  const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
  CHECK(s.homogeneity_index >= 1.0 - phasemesh::homogeneity_tolerance);
  for (auto f : mesh.faces()) CHECK(get(phasemesh::homogeneity_map(mesh), f) == 1.0);
  CHECK(s.triangles == 0);
  // columns: 30 px in ceil(30 / 9.7) = 4 cells and 34 px in 4; rows: 40 px in 5
  CHECK(s.quads == (4 + 4) * 5);
  CHECK(shape_problems(mesh, 20, 10) == "");
}

TEST_CASE("mesh_image's boundary stages: tracing, cleaning and simplification keep what they must",
          "[mesh_image]") {
  namespace mi = phasemesh::internal::mesh_image;
  const phasemesh::Label_image image = phasemesh::read_label_image(bundled("ellipses484.png"));
  const Category_runs runs(image);
  const mi::Run_grid grid = mi::run_grid(runs);
  for (std::size_t j = 0; j < grid.height; j += 37)
    for (std::size_t i = 0; i < grid.width; i += 13) REQUIRE(grid(i, j) == runs.category(i, j));
  // Tracing: the boundary length of the chains equals the number of unit
  // pixel edges between different categories, plus the border.
  const mi::Boundary_chains chains = mi::trace_boundaries(grid);
  double traced = 0;
  for (const auto& ch : chains.chains)
    for (std::size_t k = 0; k + 1 < ch.size(); ++k) {
      const mi::Corner &a = chains.nodes[ch[k]], &b = chains.nodes[ch[k + 1]];
      CHECK((a.x == b.x || a.y == b.y)); // pixel boundaries are axis-parallel
      traced += double(std::abs(a.x - b.x) + std::abs(a.y - b.y));
    }
  double edges = 2.0 * double(grid.width + grid.height);
  for (std::size_t j = 0; j < grid.height; ++j)
    for (std::size_t i = 0; i < grid.width; ++i) {
      if (i + 1 < grid.width && grid(i, j) != grid(i + 1, j)) edges += 1;
      if (j + 1 < grid.height && grid(i, j) != grid(i, j + 1)) edges += 1;
    }
  CHECK(traced == edges);
  // Its nodes are the pixel corners where the boundary turns or branches,
  // and the image's corners, counted here pixel by pixel.
  const long w = long(grid.width), h = long(grid.height);
  auto label = [&](long i, long j) {
    return i < 0 || j < 0 || i >= w || j >= h ? std::uint32_t(-1) : grid(std::size_t(i), std::size_t(j));
  };
  std::size_t turns = 0;
  for (long y = 0; y <= h; ++y)
    for (long x = 0; x <= w; ++x) {
      const bool east = x < w && (y == 0 || y == h || label(x, y - 1) != label(x, y));
      const bool north = y < h && (x == 0 || x == w || label(x - 1, y) != label(x, y));
      const bool west = x > 0 && (y == 0 || y == h || label(x - 1, y - 1) != label(x - 1, y));
      const bool south = y > 0 && (x == 0 || x == w || label(x - 1, y - 1) != label(x, y - 1));
      const int degree = east + north + west + south;
      turns += degree > 0 && !(degree == 2 && ((east && west) || (north && south)));
    }
  CHECK(chains.nodes.size() == turns);
  // Cleaning: exactly the pixels reported change, and no more than the budget.
  std::size_t changed = 0;
  const mi::Run_grid clean = mi::Small_components(grid, 500).clean(500, changed);
  std::size_t differ = 0;
  for (std::size_t j = 0; j < grid.height; ++j)
    for (std::size_t i = 0; i < grid.width; ++i) differ += grid(i, j) != clean(i, j);
  CHECK(differ == changed);
  CHECK(changed <= 500);
  CHECK(changed > 0); // ellipses484 has specks to clean
  // Simplification: within budget, and the index of the mesh of the
  // simplified boundaries is at least 1 - (cleaned + bound) / pixels.
  const mi::Boundary_chains clean_chains = mi::trace_boundaries(clean);
  mi::Boundary_simplifier simplifier(clean_chains, 60);
  const mi::Boundary_segments b = simplifier.simplify(1500, 5);
  CHECK(b.area_error <= 1500);
  CHECK(b.nodes.size() < clean_chains.nodes.size() / 4);
  mi::Triangulation_options options;
  mi::Working_mesh work = mi::build_working_mesh(b, double(grid.width), double(grid.height), options);
  mi::Settings settings;
  settings.width = double(grid.width);
  settings.height = double(grid.height);
  const auto mesh = mi::to_skeleton<phasemesh::Skeleton<Epick>>(work.mesh, settings, runs.domain());
  const double pixels = double(grid.width * grid.height);
  CHECK(phasemesh::skeleton_statistics(mesh, runs).homogeneity_index >= 1 - (double(changed) + b.area_error) / pixels - 1e-12);
}

TEMPLATE_TEST_CASE("mesh_image gives the strong guarantee when its visitor throws, and reports its stages",
                   "[mesh_image][exceptions]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const Category_runs runs(image);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, runs.domain(), 3, 3);
  const std::string before = fingerprint(mesh);
  Stage_visitor counter;
  Mesh counted;
  const auto report = phasemesh::mesh_image(counted, runs, params::max_size(4.0).visitor(std::ref(counter)));
  REQUIRE(counter.events >= 4);
  CHECK(counter.stages.size() == counter.events);
  CHECK(counter.stages[0].name == "boundaries");
  CHECK(counter.stages[1].name == "triangulate");
  CHECK(counter.stages[2].name == "optimize");
  CHECK(counter.stages[3].name == "quads");
  CHECK(report.stages.size() <= counter.events);
  CHECK(report.stages.back().elements == counted.number_of_faces());
  for (const auto& s : counter.stages)
    if (s.elements > 0) CHECK((s.homogeneity_index > 0 && s.homogeneity_index <= 1));
  for (std::size_t k = 0; k < counter.events; ++k) {
    Stage_visitor thrower;
    thrower.throw_at = k;
    CHECK_THROWS_AS(phasemesh::mesh_image(mesh, runs, params::max_size(4.0).visitor(std::ref(thrower))),
                    std::runtime_error);
    CHECK(fingerprint(mesh) == before);
  }
}

TEMPLATE_TEST_CASE("periodic mesh_image matches its sides and keeps the homogeneity of the plain run",
                   "[mesh_image][periodic]", PHASEMESH_TEST_KERNELS) {
  // Issue 21: mesh with periodicity xy on ellipses484 and K1_2phase, the index
  // within 0.002 of the plain run, every side node partnered; x and y alone
  // with a size bound, which puts refinement's points on the sides.
  using Mesh = phasemesh::Skeleton<TestType>;
  for (const std::string name : {"ellipses484.png", "K1_2phase.pgm"}) {
    const phasemesh::Label_image image = phasemesh::read_label_image(bundled(name));
    const Category_runs runs(image);
    const phasemesh::Domain& domain = runs.domain();
    Mesh plain;
    const auto a = phasemesh::mesh_image(plain, runs);
    for (const phasemesh::Periodicity p : {phasemesh::Periodicity::xy, phasemesh::Periodicity::x, phasemesh::Periodicity::y}) {
      for (const double max_size : {0.0, 60.0 * double(image.width()) / 484}) {
        INFO(name << ", periodicity " << phasemesh::to_string(p) << ", max_size " << max_size);
        Mesh periodic;
        const auto b = max_size > 0 ? phasemesh::mesh_image(periodic, runs, params::periodicity(p).max_size(max_size))
                                    : phasemesh::mesh_image(periodic, runs, params::periodicity(p));
        const phasemesh::Skeleton_check check = phasemesh::check_skeleton(periodic, domain);
        INFO(check.problem);
        REQUIRE(check.valid()); // the partners matched
        CHECK(phasemesh::periodicity(periodic) == p);
        CHECK(shape_problems(periodic, 20, max_size) == "");
        // every node on a periodic side has a partner (the corners three with xy)
        std::size_t side_nodes = 0, partnered = 0;
        for (auto v : periodic.vertices()) {
          if (!phasemesh::internal::on_periodic_side(periodic.point(v), domain, p)) continue;
          ++side_nodes;
          partnered += !phasemesh::partners(periodic, domain, v).empty();
        }
        CHECK(side_nodes >= 4);
        CHECK(partnered == side_nodes);
        CHECK(b.homogeneity_index >= 0.99 - phasemesh::homogeneity_tolerance);
        if (max_size == 0) {
          INFO("index: plain " << a.homogeneity_index << ", periodic " << b.homogeneity_index);
          CHECK(std::abs(a.homogeneity_index - b.homogeneity_index) <= 0.002);
        }
      }
    }
  }
}

TEMPLATE_TEST_CASE("mesh_image is deterministic for a seed", "[mesh_image]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = phasemesh::read_label_image(bundled("two_circles.png"));
  const Category_runs runs(image);
  Mesh a, b, c;
  phasemesh::mesh_image(a, runs, params::max_size(12.0).random_seed(5));
  phasemesh::mesh_image(b, runs, params::max_size(12.0).random_seed(5));
  phasemesh::mesh_image(c, runs, params::max_size(12.0).random_seed(6));
  CHECK(fingerprint(a) == fingerprint(b));
  CHECK(phasemesh::is_valid_skeleton(c, runs.domain()));
}

TEST_CASE("mesh_image keeps its floor in physical space when pixels are not square", "[mesh_image]") {
  using Mesh = phasemesh::Skeleton<Epeck>;
  phasemesh::Label_image image = small_label_image(20);
  image.set_physical_size(60, 20); // pixels three times as wide as high
  const Category_runs runs(image);
  Mesh mesh;
  phasemesh::mesh_image(mesh, runs, params::homogeneity(0.97).max_size(5.0).units(phasemesh::Units::physical));
  CHECK(phasemesh::is_valid_skeleton(mesh, runs.domain()));
  CHECK(shape_problems(mesh, 20, 5.0) == "");
  CHECK(phasemesh::skeleton_statistics(mesh, runs).homogeneity_index >= 0.97);
}

TEST_CASE("mesh_image's max_size in pixel, physical and fractional units agree", "[mesh_image]") {
  using Mesh = phasemesh::Skeleton<Epick>;
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("two_circles.png")); // 100 x 100
  image.set_physical_size(50, 50);
  const Category_runs runs(image);
  Mesh a, b, c;
  phasemesh::mesh_image(a, runs, params::max_size(12.0));
  phasemesh::mesh_image(b, runs, params::max_size(6.0).units(phasemesh::Units::physical));
  phasemesh::mesh_image(c, runs, params::max_size(0.12).units(phasemesh::Units::fractional));
  CHECK(fingerprint(a) == fingerprint(b));
  CHECK(fingerprint(a) == fingerprint(c));
  CHECK(shape_problems(a, 20, 6.0) == "");
}

TEMPLATE_TEST_CASE("mesh_image refuses bad parameters and leaves the mesh as it was", "[mesh_image][errors]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = small_label_image(20);
  const Category_runs runs(image);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, runs.domain(), 2, 2);
  const std::string before = fingerprint(mesh);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double h : {0.0, -0.5, 1.0000001, nan})
    CHECK_THROWS_AS(phasemesh::mesh_image(mesh, runs, params::homogeneity(h)), phasemesh::Invalid_parameter);
  for (double a : {0.0, -1.0, 20.6, 30.0, nan})
    CHECK_THROWS_AS(phasemesh::mesh_image(mesh, runs, params::min_angle(a)), phasemesh::Invalid_parameter);
  for (double s : {0.0, -3.0, nan, 1e-4})
    CHECK_THROWS_AS(phasemesh::mesh_image(mesh, runs, params::max_size(s)), phasemesh::Invalid_parameter);
  CHECK(fingerprint(mesh) == before);
}

namespace {

/// An independent count for mesh_2_baseline: CGAL Mesh_2 on the maximal
/// axis-parallel runs of boundary pixel edges, found row by row and column by
/// column (square pixels), refined with the same criteria.
std::size_t merged_runs_mesh_2_triangles(const Category_runs& runs, double shape, double size) {
  using K = Epick;
  using Tds = CGAL::Triangulation_data_structure_2<CGAL::Delaunay_mesh_vertex_base_2<K>, CGAL::Delaunay_mesh_face_base_2<K>>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
  const long w = long(runs.width()), h = long(runs.height());
  auto label = [&](long i, long j) {
    return i < 0 || j < 0 || i >= w || j >= h ? std::size_t(-1) : std::size_t(runs.category(std::size_t(i), std::size_t(j)));
  };
  Cdt cdt;
  for (long y = 0; y <= h; ++y) // horizontal edges on line y
    for (long x = 0; x < w;) {
      if (label(x, y - 1) == label(x, y)) { ++x; continue; }
      long end = x + 1;
      while (end < w && label(end, y - 1) != label(end, y)) ++end;
      cdt.insert_constraint(K::Point_2(double(x), double(y)), K::Point_2(double(end), double(y)));
      x = end;
    }
  for (long x = 0; x <= w; ++x) // vertical edges on line x
    for (long y = 0; y < h;) {
      if (label(x - 1, y) == label(x, y)) { ++y; continue; }
      long end = y + 1;
      while (end < h && label(x - 1, end) != label(x, end)) ++end;
      cdt.insert_constraint(K::Point_2(double(x), double(y)), K::Point_2(double(x), double(end)));
      y = end;
    }
  CGAL::refine_Delaunay_mesh_2(cdt, CGAL::Delaunay_mesh_size_criteria_2<Cdt>(shape, size));
  return cdt.number_of_faces();
}

} // namespace

TEMPLATE_TEST_CASE("mesh_2_baseline: CGAL Mesh_2 on merged pixel runs, as a valid skeleton in every kernel",
                   "[mesh_image][mesh_2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Label_image image = phasemesh::read_label_image(bundled("ellipses484.png"));
  const Category_runs runs(image);
  // Exact boundaries: every triangle inside one phase, Mesh_2's angle bound,
  // and the count of an independent CDT of the merged runs within 5 %.
  Mesh exact;
  const auto report = phasemesh::mesh_2_baseline(exact, runs, params::max_size(60.0));
  REQUIRE(phasemesh::is_valid_skeleton(exact, runs.domain()));
  CHECK(shape_problems(exact, 20.7, 60 * runs.domain().pixel_width()) == "");
  const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(exact, runs);
  CHECK(s.homogeneity_index >= 1 - 1e-12);
  CHECK(s.quads == 0);
  const std::size_t independent = merged_runs_mesh_2_triangles(runs, 0.125, 60);
  INFO("mesh_2_baseline " << exact.number_of_faces() << " triangles, independent CDT " << independent);
  CHECK(std::abs(double(exact.number_of_faces()) - double(independent)) <= 0.05 * double(independent));
  CHECK(report.constraint_nodes > 1000);
  // Simplified at 2 px: fewer triangles, still valid, the index a little below 1.
  Mesh simplified;
  phasemesh::mesh_2_baseline(simplified, image, params::max_size(60.0).simplification_tolerance(2.0));
  REQUIRE(phasemesh::is_valid_skeleton(simplified, runs.domain()));
  CHECK(simplified.number_of_faces() < exact.number_of_faces());
  const double index = phasemesh::skeleton_statistics(simplified, runs).homogeneity_index;
  CHECK((index > 0.99 && index < 1));
  // Bad parameters: refused, the mesh untouched.
  const std::string before = fingerprint(exact);
  CHECK_THROWS_AS(phasemesh::mesh_2_baseline(exact, runs, params::shape_bound(0.3)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::mesh_2_baseline(exact, runs, params::max_size(-1.0)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::mesh_2_baseline(exact, runs, params::simplification_tolerance(-1.0)),
                  phasemesh::Invalid_parameter);
  CHECK(fingerprint(exact) == before);
}
