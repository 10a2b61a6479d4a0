// test/test_topology.cpp -- the topology modifiers: Split Quads (OOF2 CHK5),
// over Epick, Epeck and Simple_cartesian<double>.
#include "test_support.h"

#include <phasemesh/category_runs.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/category_areas.h>
#include <phasemesh/energy.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/groups.h>
#include <phasemesh/internal/element_points.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/legality.h>
#include <phasemesh/skeleton_statistics.h>
#include <phasemesh/merge_triangles.h>
#include <phasemesh/smooth.h>
#include <phasemesh/rationalize.h>
#include <phasemesh/split_quads.h>
#include <phasemesh/swap_edges.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <optional>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;

namespace {

phasemesh::Category_runs small_runs(double size) { return phasemesh::Category_runs(small_label_image(size)); }

} // namespace

TEMPLATE_TEST_CASE("CHK5: geographic split quads is OOF2's splitquads", "[split_quads][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Category_runs runs = small_runs(20);
  Mesh mesh;
  phasemesh::read_skeleton_json(reference_skeleton("modbase"), mesh);
  const auto report = phasemesh::split_quads(
      mesh, runs, params::acceptance_criterion(phasemesh::Acceptance_criterion::average_energy(0.9)));
  const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, runs.domain());
  INFO(check.problem);
  REQUIRE(check.valid());
  CHECK(report.accepted == 5);
  CHECK(mesh.number_of_faces() == 69);
  CHECK(mesh.number_of_vertices() == 81);
  CHECK(element_keys(mesh) == element_keys(read_json(reference_skeleton("splitquads"))));

  // Trial and error tries both diagonals of every quad: at least the same splits.
  Mesh trial;
  phasemesh::read_skeleton_json(reference_skeleton("modbase"), trial);
  const auto r2 = phasemesh::split_quads(trial, runs, params::alpha(0.9).split_method(phasemesh::Split_method::trial_and_error));
  REQUIRE(phasemesh::is_valid_skeleton(trial, runs.domain()));
  CHECK(r2.accepted >= 5);
  CHECK(r2.candidates == 64);
}

namespace {

template <class Mesh>
double mean_energy(const Mesh& mesh, const phasemesh::Category_runs& runs, double alpha) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& m : phasemesh::measure_elements(mesh, runs)) {
    if (m.illegal) continue;
    sum += alpha * (1 - m.homogeneity) + (1 - alpha) * m.shape_energy;
    ++n;
  }
  return sum / double(n);
}

} // namespace

TEMPLATE_TEST_CASE("merge triangles and swap edges on modsecond match or beat OOF2", "[merge_triangles][swap_edges][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Category_runs runs = small_runs(20);
  const auto criterion = params::acceptance_criterion(phasemesh::Acceptance_criterion::average_energy(0.3));
  for (const std::string name : {"mergetriangles", "swapedges"}) {
    INFO(name);
    Mesh mesh;
    phasemesh::read_skeleton_json(reference_skeleton("modsecond"), mesh);
    const double before = mean_energy(mesh, runs, 0.3);
    const auto report = name == "mergetriangles" ? phasemesh::merge_triangles(mesh, runs, criterion.random_seed(5))
                                                 : phasemesh::swap_edges(mesh, runs, criterion.random_seed(5));
    const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, runs.domain());
    INFO(check.problem);
    REQUIRE(check.valid());
    CHECK(report.accepted > 0);
    Mesh oof2;
    phasemesh::read_skeleton_json(reference_skeleton(name), oof2);
    const double ours = mean_energy(mesh, runs, 0.3), theirs = mean_energy(oof2, runs, 0.3);
    INFO("mean E (alpha 0.3): before " << before << ", phasemesh " << ours << ", OOF2 " << theirs);
    CHECK(ours <= theirs);
    CHECK(phasemesh::number_of_illegal_elements(mesh) == 0);
  }
}

TEMPLATE_TEST_CASE("rationalize on modsecond reproduces OOF2's", "[rationalize][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Category_runs runs = small_runs(20);
  const phasemesh::Rationalizers r = oof2_test_rationalizers();
  Mesh oof2;
  phasemesh::read_skeleton_json(reference_skeleton("rationalize"), oof2);
  const double theirs = mean_energy(oof2, runs, 0.3);
  // OOF2's realisation (its own random order): 189 nodes, 224 elements. Ours, over
  // six seeds: the same counts every time, and mean energies around OOF2's.
  std::vector<double> ours;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Mesh mesh;
    phasemesh::read_skeleton_json(reference_skeleton("modsecond"), mesh);
    const auto report = phasemesh::rationalize(
        mesh, runs,
        params::acceptance_criterion(phasemesh::Acceptance_criterion::average_energy(0.3)).rationalizers(r).random_seed(seed));
    const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, runs.domain());
    INFO("seed " << seed << ": " << check.problem);
    REQUIRE(check.valid());
    CHECK(report.accepted > 0);
    CHECK(phasemesh::number_of_illegal_elements(mesh) == 0);
    CHECK(mesh.number_of_vertices() == oof2.number_of_vertices());
    CHECK(mesh.number_of_faces() == oof2.number_of_faces());
    ours.push_back(mean_energy(mesh, runs, 0.3));
    // Corners stay.
    for (const auto& corner : {typename TestType::Point_2(0, 0), typename TestType::Point_2(20, 0),
                               typename TestType::Point_2(0, 20), typename TestType::Point_2(20, 20)}) {
      std::size_t found = 0;
      for (auto v : mesh.vertices()) found += mesh.point(v) == corner;
      CHECK(found == 1);
    }
  }
  std::sort(ours.begin(), ours.end());
  INFO("mean E (alpha 0.3): phasemesh " << ours.front() << " to " << ours.back() << ", OOF2 " << theirs);
  CHECK(ours.front() <= theirs);
  CHECK(ours[ours.size() / 2] <= 1.01 * theirs);
  // The automatic method, and bad parameters.
  Mesh automatic;
  phasemesh::read_skeleton_json(reference_skeleton("modsecond"), automatic);
  phasemesh::Rationalizers a;
  a.automatic = true;
  phasemesh::rationalize(automatic, runs, params::rationalizers(a));
  REQUIRE(phasemesh::is_valid_skeleton(automatic, runs.domain()));
  phasemesh::Rationalizers bad;
  bad.obtuse_angle_deg = 200;
  CHECK_THROWS_AS(phasemesh::rationalize(automatic, runs, params::rationalizers(bad)), phasemesh::Invalid_parameter);
}

// Rationalize keeps the measures of the elements it adds (from the trial of
// the change it chose) and Smooth those of a node left where it is; the
// element maps they leave must be the measures of the elements as they are,
// to the last bit (the same corners in the same order give the same numbers).
TEMPLATE_TEST_CASE("the measures rationalize and smooth keep are the elements' own", "[rationalize][smooth]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Category_runs runs = small_runs(20);
  // What the modifiers' own measurement gives (under an exact kernel it is
  // within a few units in the last place of measure_elements' H, so it is
  // compared with that measurement, not with measure_elements).
  auto require_own_measures = [&](Mesh& mesh) {
    const TestType gt;
    const auto h = phasemesh::homogeneity_map(mesh);
    const auto c = phasemesh::category_map(mesh);
    const auto s = phasemesh::shape_energy_map(mesh);
    std::size_t same = 0;
    for (auto f : mesh.faces()) {
      const auto e = phasemesh::internal::element_points(f, mesh, mesh.points());
      REQUIRE(!phasemesh::is_illegal_polygon(e.point.data(), e.size, gt));
      const auto m = phasemesh::internal::measured_homogeneity(e.point.data(), e.size, runs, gt);
      const double shape = phasemesh::shape_energy(e.point.data(), e.size, gt);
      same += get(h, f) == m.homogeneity && get(c, f) == m.category && get(s, f) == shape ? 1 : 0;
    }
    CHECK(same == mesh.number_of_faces());
  };

  for (unsigned seed = 1; seed <= 4; ++seed) {
    INFO("seed " << seed);
    Mesh mesh;
    phasemesh::read_skeleton_json(reference_skeleton("modsecond"), mesh);
    const auto criterion = params::acceptance_criterion(phasemesh::Acceptance_criterion::average_energy(0.3));
    const auto rationalized = phasemesh::rationalize(mesh, runs, criterion.random_seed(seed));
    REQUIRE(phasemesh::is_valid_skeleton(mesh, runs.domain()));
    CHECK(rationalized.accepted > 0);
    require_own_measures(mesh);
    const auto smoothed =
        phasemesh::smooth(mesh, runs, criterion.iteration_control(phasemesh::Iteration_control::fixed(5)).random_seed(seed));
    REQUIRE(phasemesh::is_valid_skeleton(mesh, runs.domain()));
    CHECK(smoothed.accepted > 0);
    require_own_measures(mesh);
  }
}

// OOF2's rationalshort.py tests two short opposite sides on their own: a
// 10 x 1 sliver, whose shortest side is not 5 times shorter than the next
// (both are 1), is still collapsed through both short sides (L3 = 10 >= 5 x 1).
TEMPLATE_TEST_CASE("remove short sides collapses a quad with two short opposite sides", "[rationalize][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  using Point = typename Mesh::Point;
  const phasemesh::Label_image image(30, 30);
  const phasemesh::Category_runs runs(image);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, runs.domain(), 3, 3);
  // The centre element (10,10)-(20,20) becomes (10,10)-(20,11).
  for (auto v : mesh.vertices()) {
    const Point p = mesh.point(v);
    if ((p.x() == 10 || p.x() == 20) && p.y() == 20) mesh.point(v) = Point(p.x(), 11);
  }
  std::size_t centre = 0;
  for (auto f : mesh.faces()) {
    double y = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) y = std::max(y, CGAL::to_double(mesh.point(v).y()));
    if (y == 11) centre = std::size_t(f);
  }
  phasemesh::Rationalizers only_short;
  only_short.split_wide_quads = false;
  only_short.remove_bad_triangles = false;
  const auto report = phasemesh::rationalize(
      mesh, runs,
      params::element_targets(phasemesh::Element_targets::selected_elements({centre}))
          .acceptance_criterion(phasemesh::Acceptance_criterion::unconditional(0.3))
          .rationalizers(only_short));
  CHECK(report.candidates == 1);
  CHECK(report.accepted == 1);
  CHECK(mesh.number_of_faces() == 8); // the sliver is gone, its left and right neighbours are triangles
  CHECK(phasemesh::check_skeleton(mesh, runs.domain()).valid());
}

TEMPLATE_TEST_CASE("rationalize's bound settles only candidates that cannot be chosen", "[rationalize]",
                   PHASEMESH_TEST_KERNELS) {
  // Rationalize evaluates an element's candidates against `beat` (the best
  // deltaE so far, 0 under Average Energy): a candidate with an illegal
  // polygon stops before any area, and one whose deltaE without the
  // homogeneity parts is above `beat` is returned with that bound. Both must
  // agree with the full evaluation: the same legality, and a bound above
  // `beat` and below the full deltaE.
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Category_runs runs = small_runs(20);
  for (const double alpha : {0.3, 0.8}) {
    Mesh mesh;
    phasemesh::read_skeleton_json(reference_skeleton("modsecond"), mesh);
    phasemesh::internal::Node_mover<Mesh, TestType> mover(mesh, runs, TestType(),
                                                          phasemesh::Acceptance_criterion::average_energy(alpha));
    phasemesh::Rationalizers every;
    every.automatic = true; // every rationalizer proposes its fix
    phasemesh::internal::Rationalizer_worker<Mesh, decltype(mover)> worker(mesh, mover, every);
    std::size_t candidates = 0, settled = 0, illegal = 0;
    for (auto f : mesh.faces()) {
      for (int which = 0; which < 3; ++which) {
        const auto changes = which == 0 ? worker.short_sides(f) : which == 1 ? worker.wide_quads(f) : worker.bad_triangles(f);
        for (const auto& c : changes) {
          std::vector<typename decltype(mover)::Measure> measures;
          const phasemesh::Trial_change full = phasemesh::internal::evaluate_local_change(mover, mesh, c, &measures);
          for (const double beat : {0.0, full.delta_energy - 0.05, full.delta_energy + 0.05, -1.0}) {
            ++candidates;
            const phasemesh::Trial_change quick = phasemesh::internal::evaluate_local_change(mover, mesh, c, &measures, beat);
            CHECK(quick.legal == full.legal);
            if (!full.legal) {
              ++illegal;
              continue;
            }
            if (quick.delta_energy == full.delta_energy) continue;
            ++settled;
            INFO("beat " << beat << ": bound " << quick.delta_energy << ", full " << full.delta_energy);
            CHECK(quick.delta_energy > beat);
            CHECK(quick.delta_energy <= full.delta_energy);
          }
        }
      }
    }
    INFO("alpha " << alpha << ": " << settled << " of " << candidates << " settled by the bound, " << illegal << " illegal");
    CHECK(settled * 10 > candidates);
    CHECK(illegal > 0);
  }
}

TEMPLATE_TEST_CASE("rationalize leaves the elements a change makes to the next pass, as OOF2 2.3", "[rationalize][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  // Two slivers stacked in the middle column, C (y 10 to 10.5) over D (10.5 to 11); the nodes at y = 10 are
  // pinned, so C collapses only by merging its top corners down, which replaces D by D' = (10,10)-(20,11),
  // a sliver too. OOF2 2.3 does not visit D' in the same pass (2.1 appended it, which could loop forever);
  // visited, it collapses.
  using Mesh = phasemesh::Skeleton<TestType>;
  using Point = typename Mesh::Point;
  const phasemesh::Label_image image(30, 30);
  const phasemesh::Category_runs runs(image);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, runs.domain(), 3, 4); // rows at y = 0, 7.5, 15, 22.5, 30
  auto pinned = phasemesh::pinned_map(mesh);
  for (auto v : mesh.vertices()) {
    const Point p = mesh.point(v);
    if (p.y() == 7.5) mesh.point(v) = Point(p.x(), 10);
    if (p.y() == 15) mesh.point(v) = Point(p.x(), 10.5);
    if (p.y() == 22.5) mesh.point(v) = Point(p.x(), 11);
    put(pinned, v, mesh.point(v).y() == 10);
  }
  auto element_with = [&](double x0, double y0, double x1, double y1) {
    for (auto f : mesh.faces()) {
      double lo_x = 1e9, lo_y = 1e9, hi_x = -1e9, hi_y = -1e9;
      for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
        lo_x = std::min(lo_x, CGAL::to_double(mesh.point(v).x()));
        lo_y = std::min(lo_y, CGAL::to_double(mesh.point(v).y()));
        hi_x = std::max(hi_x, CGAL::to_double(mesh.point(v).x()));
        hi_y = std::max(hi_y, CGAL::to_double(mesh.point(v).y()));
      }
      if (mesh.degree(f) == 4 && lo_x == x0 && lo_y == y0 && hi_x == x1 && hi_y == y1) return std::optional<std::size_t>(f);
    }
    return std::optional<std::size_t>();
  };
  phasemesh::Rationalizers only_short;
  only_short.split_wide_quads = false;
  only_short.remove_bad_triangles = false;
  only_short.iterations = 1;
  const auto rationalize_element = [&](std::size_t f) {
    return phasemesh::rationalize(mesh, runs,
                                  params::element_targets(phasemesh::Element_targets::selected_elements({f}))
                                      .acceptance_criterion(phasemesh::Acceptance_criterion::average_energy(0.3))
                                      .rationalizers(only_short));
  };
  const auto c = element_with(10, 10, 20, 10.5);
  REQUIRE(c);
  const auto first = rationalize_element(*c);
  CHECK(first.candidates == 1); // OOF2 2.1's appending: 3 candidates, 3 accepted, 8 elements
  CHECK(first.accepted == 1);
  CHECK(mesh.number_of_faces() == 11);
  CHECK(phasemesh::check_skeleton(mesh, runs.domain()).valid());
  const auto d = element_with(10, 10, 20, 11); // D' waits
  REQUIRE(d);
  const auto second = rationalize_element(*d);
  CHECK(second.accepted == 1);
  CHECK_FALSE(element_with(10, 10, 20, 11));
  CHECK(phasemesh::check_skeleton(mesh, runs.domain()).valid());
}

namespace {
/// A polygon's corners from its smallest one (the same element, whatever
/// corner a mesh starts it at).
std::vector<std::pair<double, double>> element_key_order(std::vector<std::pair<double, double>> p) {
  std::rotate(p.begin(), std::min_element(p.begin(), p.end()), p.end());
  return p;
}
} // namespace

// OOF2's groups through the topology modifiers (phasemesh/groups.h): an
// element they make is in the groups that held every element it replaced.
// Merge Triangles' quads cover two old triangles each, Split Quads' halves
// one old quad: the old elements under a new one are found by points near
// its corners, and its membership must be that of all of them; an element
// left as it was keeps its own. Rationalize and Swap Edges keep the group
// maps and a mesh the reader takes back with them.
TEMPLATE_TEST_CASE("topology modifiers keep OOF2's element groups", "[groups][topology]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const phasemesh::Category_runs runs(small_label_image(20));
  Mesh start;
  phasemesh::read_skeleton_json(test_data("oof2-reference/periodic/modgroups.json"), start);
  REQUIRE(phasemesh::element_group(start, "elementgroup").size() == 92);
  using Polygon = std::vector<std::pair<double, double>>;
  auto polygon = [](const Mesh& m, typename Mesh::Face_index f) {
    Polygon p;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m))
      p.push_back({CGAL::to_double(m.point(v).x()), CGAL::to_double(m.point(v).y())});
    return p;
  };
  auto inside = [](const Polygon& p, double x, double y) { // a convex counter-clockwise polygon
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto& a = p[k];
      const auto& b = p[(k + 1) % p.size()];
      if ((b.first - a.first) * (y - a.second) - (b.second - a.second) * (x - a.first) <= 0) return false;
    }
    return true;
  };
  auto check_rule = [&](const Mesh& before, const Mesh& after) {
    const auto in_before = phasemesh::element_group_map(const_cast<Mesh&>(before), "elementgroup");
    const auto in_after = phasemesh::element_group_map(const_cast<Mesh&>(after), "elementgroup");
    std::map<Polygon, bool> old;
    for (auto f : before.faces()) old[element_key_order(polygon(before, f))] = get(in_before, f);
    std::size_t problems = 0;
    for (auto f : after.faces()) {
      const Polygon p = polygon(after, f);
      const auto same = old.find(element_key_order(p));
      if (same != old.end()) {
        problems += same->second != get(in_after, f);
        continue;
      }
      double cx = 0, cy = 0;
      for (const auto& c : p) cx += c.first / double(p.size()), cy += c.second / double(p.size());
      bool all = true;
      std::size_t parents = 0;
      for (const auto& c : p) {
        const double x = c.first + 0.1 * (cx - c.first), y = c.second + 0.1 * (cy - c.second);
        for (auto g : before.faces())
          if (inside(polygon(before, g), x, y)) {
            all = all && get(in_before, g);
            ++parents;
          }
      }
      problems += parents == 0 || all != get(in_after, f);
    }
    return problems;
  };
  for (unsigned seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    Mesh merged = start;
    phasemesh::merge_triangles(merged, runs, params::random_seed(seed));
    CHECK(merged.number_of_faces() < start.number_of_faces());
    CHECK(check_rule(start, merged) == 0);
    Mesh split = merged;
    phasemesh::split_quads(split, runs);
    CHECK(check_rule(merged, split) == 0);
    for (int k = 0; k < 2; ++k) {
      Mesh m = start;
      if (k == 0) phasemesh::swap_edges(m, runs, params::random_seed(seed));
      else phasemesh::rationalize(m, runs, params::random_seed(seed).rationalizers(oof2_test_rationalizers()));
      const std::size_t members = phasemesh::element_group(m, "elementgroup").size();
      CHECK(members > 0);
      CHECK(members <= m.number_of_faces());
      CHECK(phasemesh::node_group(m, "nodegroup").size() <= 85);
      std::ostringstream out;
      phasemesh::write_skeleton_json(out, m, runs.domain());
      std::istringstream in(out.str());
      Mesh back;
      phasemesh::read_skeleton_json(in, back);
      CHECK(phasemesh::element_group(back, "elementgroup").size() == members);
    }
  }
}
