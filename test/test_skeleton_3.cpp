// 3D skeletons (doc/skeleton_3.md): volumes read from TIFF pages, slices and
// raw category maps; OOF3D's grid (CHK3D-1); check_skeleton_3; exact category
// volumes over every OOF3D reference skeleton (CHK3D-2) and against a
// per-voxel decomposition; energies and legality; the JSON format; Refine
// against OOF3D's refinement results (CHK3D-3).
#include "test_support.h"

#include <phasemesh/anneal_3.h>
#include <phasemesh/auto_skeleton_3.h>
#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/fix_illegal_3.h>
#include <phasemesh/grid_skeleton_3.h>
#include <phasemesh/io/cut_planes_3.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/read_volume_3.h>
#include <phasemesh/io/skeleton_3_json.h>
#include <phasemesh/is_valid_skeleton_3.h>
#include <phasemesh/mesh_volume_3.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/pin_nodes_3.h>
#include <phasemesh/rationalize_3.h>
#include <phasemesh/refine_3.h>
#include <phasemesh/smooth_3.h>
#include <phasemesh/skeleton_statistics_3.h>
#include <phasemesh/snap_nodes_3.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

namespace {

// Built with AddressSanitizer (scripts/test-sanitizers), Epeck's category
// volumes run about 25 times slower than at -O2: there the Epeck cases of the
// node mover tests shrink to what exercises the same code (they are the bulk
// of that build's run otherwise).
#ifdef __SANITIZE_ADDRESS__
constexpr bool sanitized_build = true;
#else
constexpr bool sanitized_build = false;
#endif

using phasemesh::Label_volume_3;
using phasemesh_test::bundled;
using phasemesh_test::read_json;
using phasemesh_test::test_data;
using phasemesh::Skeleton_3;

std::string reference_3(const std::string& name) { return test_data("oof3d-reference/skeletons/" + name + ".json"); }

/// The category map a converted OOF3D skeleton names, at the skeleton's size.
template <class K>
Label_volume_3 category_map_of(const phasemesh::Skeleton_3_file_info& info, const Skeleton_3<K>& s) {
  const std::string id = info.microstructure.at("category_map").get<std::string>();
  std::string header;
  for (const auto& f : std::filesystem::directory_iterator(bundled("oof3d"))) {
    const std::string name = f.path().filename().string();
    if (name.find(id) != std::string::npos && name.size() > 5 && name.substr(name.size() - 5) == ".json")
      header = f.path().string();
  }
  REQUIRE(!header.empty());
  Label_volume_3 v = phasemesh::read_label_volume_3(header);
  v.set_physical_size(CGAL::to_double(s.size()[0]), CGAL::to_double(s.size()[1]), CGAL::to_double(s.size()[2]));
  return v;
}

template <class K>
std::set<std::array<std::uint32_t, 2>> segments_of(const Skeleton_3<K>& s) {
  std::set<std::array<std::uint32_t, 2>> out;
  for (const auto& t : s.elements())
    for (const auto& e : phasemesh::internal::tetrahedron_edges)
      out.insert({std::min(t[e[0]], t[e[1]]), std::max(t[e[0]], t[e[1]])});
  return out;
}

template <class K>
std::set<std::array<std::uint32_t, 3>> faces_of(const Skeleton_3<K>& s) {
  std::set<std::array<std::uint32_t, 3>> out;
  for (const auto& t : s.elements())
    for (const auto& f : phasemesh::internal::tetrahedron_faces) {
      std::array<std::uint32_t, 3> x = {t[f[0]], t[f[1]], t[f[2]]};
      std::sort(x.begin(), x.end());
      out.insert(x);
    }
  return out;
}

std::array<std::uint32_t, 3> rotated_to_smallest(std::array<std::uint32_t, 3> f) {
  while (!(f[0] < f[1] && f[0] < f[2])) std::rotate(f.begin(), f.begin() + 1, f.end());
  return f;
}

/// The mean effective energy of a 3D skeleton's elements at alpha.
template <class K>
double mean_energy_3(const Skeleton_3<K>& s, const phasemesh::Voxel_runs_3& runs, double alpha) {
  double sum = 0;
  for (const auto& t : s.elements()) {
    const auto &a = s.point(t[0]), &b = s.point(t[1]), &c = s.point(t[2]), &d = s.point(t[3]);
    sum += phasemesh::effective_energy_3(alpha, phasemesh::homogeneity_3(runs, a, b, c, d).homogeneity,
                                         phasemesh::Oof3d_shape_energy_3()(a, b, c, d));
  }
  return sum / double(s.number_of_elements());
}

/// The median of `values` (the mean of the middle two for an even count).
double median_of(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return (values[(n - 1) / 2] + values[n / 2]) / 2;
}

/// OOF3D's random modifier references (CHK3D-4): the start, the modifier and
/// its parameters (without the seed), and the alpha the energy is taken at.
struct Mover_3_case {
  const char* result;
  const char* start;
  double alpha;
  int modifier; // 0 anneal_3, 1 smooth_3, 2 surface_smooth_3, 3 snap_nodes_3
  phasemesh::Node_targets_3 targets;
  double delta;
  std::size_t iterations;
};

std::vector<Mover_3_case> mover_3_cases() {
  using T = phasemesh::Node_targets_3;
  return {{"snapnodes", "modbase", 1.0, 3, T::all_nodes(), 0, 1},
          {"anneal", "modbase", 0.6, 0, T::all_nodes(), 1.0, 5},
          {"anneal_2", "modgroups2", 0.7, 0, T::node_group("#5959f3"), 1.0, 50},
          {"anneal_3", "modgroups_bg", 0.7, 0, T::element_group("#a1fc93"), 0.25, 20},
          {"anneal_4", "modgroups", 0.8, 0, T::heterogeneous_elements(0.95), 1.0, 10},
          {"smooth0", "annealed", 0.0, 1, T::all_nodes(), 0, 5},
          {"smooth1", "annealed", 0.7, 1, T::all_nodes(), 0, 5},
          {"surfacesmooth1", "modgroups_bg", 1.0, 2, T::all_nodes(), 0, 20},
          {"surfacesmooth2", "modgroups_bg", 0.6, 2, T::all_nodes(), 0, 20}};
}

template <class K>
phasemesh::Node_move_report run_mover_3(const Mover_3_case& c, Skeleton_3<K>& s, const phasemesh::Voxel_runs_3& runs,
                                        unsigned seed, bool float_positions) {
  namespace np = phasemesh::parameters;
  const auto control = phasemesh::Iteration_control::fixed(c.iterations);
  if (c.modifier == 3) {
    const auto r = phasemesh::snap_nodes_3(s, runs, np::node_targets(c.targets).alpha(c.alpha).random_seed(seed)
                                                      .float_positions(float_positions));
    phasemesh::Node_move_report report;
    report.iterations = 1;
    report.accepted = r.applied;
    report.energy_before = r.energy_before;
    report.energy_after = r.energy_after;
    return report;
  }
  switch (c.modifier) {
  case 0:
    return phasemesh::anneal_3(s, runs, np::node_targets(c.targets).alpha(c.alpha).delta(c.delta).iteration_control(control)
                                            .random_seed(seed).float_positions(float_positions));
  case 1:
    return phasemesh::smooth_3(s, runs, np::node_targets(c.targets).alpha(c.alpha).iteration_control(control)
                                            .random_seed(seed).float_positions(float_positions));
  default:
    return phasemesh::surface_smooth_3(s, runs, np::alpha(c.alpha).gamma(0.1).iteration_control(control)
                                                    .random_seed(seed).float_positions(float_positions));
  }
}

Label_volume_3 five_colour_volume() { return phasemesh::read_label_volume_3(bundled("oof3d/categories_5color_6070737caf.json")); }

} // namespace

TEST_CASE("volumes: a multi-page TIFF, a folder of slices and OOF3D's category map agree", "[volume3][io]") {
  const Label_volume_3 raw = five_colour_volume();
  CHECK(raw.width() == 20);
  CHECK(raw.height() == 20);
  CHECK(raw.depth() == 20);
  CHECK(raw.number_of_categories() == 5);
  CHECK(raw.category_names() == std::vector<std::string>{"#5959f3", "#59f359", "#f35959", "#f3f359", "#fefefe"});
  const Label_volume_3 tiff = phasemesh::read_label_volume_3(bundled("oof3d/5color_stack.tif"));
  CHECK(tiff.categories() == raw.categories());
  CHECK(tiff.category_names() == raw.category_names());
  // The PNG slices (4-bit palettes) give the same voxels, in numeric order
  // (slice2 before slice10).
  const Label_volume_3 slices = phasemesh::read_label_volume_3(bundled("oof3d/5color_slices"));
  CHECK(slices.categories() == raw.categories());
  // The voxel counts OOF3D stored.
  const phasemesh::Voxel_runs_3 runs(raw);
  CHECK(runs.voxel_counts() == std::vector<std::size_t>{1205, 1020, 1077, 2313, 2385});
  CHECK(phasemesh::numeric_order({"s10.png", "s2.png", "s1.png", "s02a.png"}) ==
        std::vector<std::string>{"s1.png", "s2.png", "s02a.png", "s10.png"});
}

TEST_CASE("volumes: bad volumes are refused with a reason", "[volume3][io][errors]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("phasemesh_volume_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  };
  write("v.raw", std::string(7, '\0'));
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(write("short.json", R"({"file": "v.raw", "dtype": "uint8", "isize": [2, 2, 2]})")),
                  phasemesh::Format_error);
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(write("dtype.json", R"({"file": "v.raw", "dtype": "float32", "isize": [7, 1, 1]})")),
                  phasemesh::Format_error);
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(write("isize.json", R"({"file": "v.raw", "isize": [7, 0, 1]})")),
                  phasemesh::Format_error);
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(write("notjson.json", "{")), phasemesh::Format_error);
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(write("nofile.json", R"({"file": "absent.raw", "isize": [7, 1, 1]})")),
                  phasemesh::File_error);
  CHECK_NOTHROW(phasemesh::read_label_volume_3(write("ok.json", R"({"file": "v.raw", "isize": [7, 1, 1]})")));
  phasemesh::Image_read_options threshold;
  threshold.threshold_grey = 1;
  CHECK_THROWS_AS(phasemesh::read_label_volume_3((dir / "ok.json").string(), threshold), phasemesh::Invalid_parameter);
  // Slices of different sizes.
  const std::string a = bundled("oof3d/5color_slices/slice0.png"), b = bundled("small.ppm");
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(std::vector<std::string>{a, b}), phasemesh::Format_error);
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(std::vector<std::string>{}), phasemesh::Invalid_parameter);
  fs::create_directories(dir / "empty");
  CHECK_THROWS_AS(phasemesh::read_label_volume_3((dir / "empty").string()), phasemesh::File_error);
  phasemesh::Image_read_options small;
  small.max_pixels = 7999;
  CHECK_THROWS_AS(phasemesh::read_label_volume_3(bundled("oof3d/5color_stack.tif"), small), phasemesh::Format_error);
  fs::remove_all(dir);
}

TEMPLATE_TEST_CASE("CHK3D-1: OOF3D's 4x4x4 grid on 5color is savetest, index for index", "[grid3][oof3d][chk3d1]",
                   PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  const Label_volume_3 volume = five_colour_volume();
  Skeleton_3<K> grid;
  phasemesh::make_grid_skeleton_3(grid, volume, 4, 4, 4);
  const Skeleton_3<K> save = phasemesh::read_skeleton_3_json<K>(reference_3("savetest"));
  REQUIRE(grid.number_of_nodes() == 125);
  REQUIRE(grid.number_of_elements() == 320);
  CHECK(grid.elements() == save.elements());
  bool same_points = true;
  for (std::uint32_t n = 0; n < 125; ++n) same_points = same_points && grid.point(n) == save.point(n);
  CHECK(same_points);
  CHECK(segments_of(grid).size() == 540);
  CHECK(faces_of(grid).size() == 736);
  CHECK(phasemesh::check_skeleton_3(grid).problem == "");
  // OOF3D's named boundaries: the same corners and box edges; the same
  // oriented boundary triangles (each listed from its smallest node here).
  CHECK(grid.groups().point_boundaries == save.groups().point_boundaries);
  CHECK(grid.groups().edge_boundaries == save.groups().edge_boundaries);
  for (const auto& [name, faces] : save.groups().face_boundaries) {
    std::set<std::array<std::uint32_t, 3>> expected, got;
    for (auto f : faces) expected.insert(rotated_to_smallest(f));
    for (auto f : grid.groups().face_boundaries[name]) got.insert(rotated_to_smallest(f));
    CHECK(got == expected);
  }
  // Mobility: corners fixed in three axes, edge nodes in two, face nodes in one.
  CHECK(grid.mobility(0) == 7);
  CHECK(grid.mobility(1) == 3);  // (0, 0, 5): on the x = 0, y = 0 edge
  CHECK(grid.mobility(31) == 0); // (5, 5, 5)... an interior node
  Skeleton_3<K> middling;
  phasemesh::make_grid_skeleton_3(middling, volume, 4, 4, 4, phasemesh::parameters::arrangement(phasemesh::Arrangement::middling));
  CHECK(middling.number_of_nodes() == 125);
  CHECK(middling.number_of_elements() == 320);
  CHECK(segments_of(middling).size() == 540);
  CHECK(faces_of(middling).size() == 736);
  CHECK(phasemesh::check_skeleton_3(middling).problem == "");
  CHECK(middling.elements() != grid.elements());
  // OOF3D's Skeleton.Simple: one cube per voxel.
  Skeleton_3<K> simple;
  phasemesh::make_grid_skeleton_3(simple, volume, 20, 20, 20);
  CHECK(simple.number_of_nodes() == 9261);
  CHECK(simple.number_of_elements() == 40000);
  CHECK(segments_of(simple).size() == 51660);
  CHECK(faces_of(simple).size() == 82400);
  CHECK(phasemesh::check_skeleton_3(simple).problem == "");
  // Refusals leave the skeleton as it was.
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton_3(grid, volume, 0, 4, 4), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton_3(grid, volume, 4, 4, 4,
                                                  phasemesh::parameters::arrangement(phasemesh::Arrangement::liberal)),
                  phasemesh::Invalid_parameter);
  CHECK(grid.number_of_elements() == 320);
}

TEMPLATE_TEST_CASE("CHK3D-2: category volumes sum to every category's voxel volume on OOF3D's skeletons",
                   "[volume3][oof3d][chk3d2]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  using FT = typename K::FT;
  using Exact = phasemesh::internal::Exact_value_type<FT>;
  constexpr bool exact = CGAL::Algebraic_structure_traits<FT>::Is_exact::value;
  // Under Epeck (exact arithmetic, slower) the skeletons of every kind of
  // microstructure and modifier; under the double kernels every one.
  const std::set<std::string> exact_subset = {"savetest", "refine_5True", "snaprefine_1", "anneal", "smooth1",
                                              "bluegreen444", "smalloctant.skel", "two_walls.skeleton",
                                              "sixedges.skel", "rationalize"};
  std::size_t checked = 0;
  for (const auto& f : std::filesystem::directory_iterator(test_data("oof3d-reference/skeletons"))) {
    const std::string name = f.path().stem().string();
    if (exact && !exact_subset.count(name)) continue;
    phasemesh::Skeleton_3_file_info info;
    const Skeleton_3<K> s = phasemesh::read_skeleton_3_json<K>(f.path().string(), &info);
    INFO(name);
    CHECK(phasemesh::check_skeleton_3(s, phasemesh::parameters::illegal_elements_allowed(true)).problem == "");
    const Label_volume_3 volume = category_map_of(info, s);
    const phasemesh::Voxel_runs_3 runs(volume);
    std::vector<Exact> sum(volume.number_of_categories(), Exact(0));
    std::vector<std::pair<std::uint32_t, FT>> out;
    for (const auto& t : s.elements()) {
      phasemesh::category_volumes_3(runs, s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3]), out);
      Exact total(0);
      for (const auto& [c, v] : out) {
        sum[c] += phasemesh::internal::exact_value(v);
        total += phasemesh::internal::exact_value(v);
      }
      const Exact tet = phasemesh::internal::exact_value(
          phasemesh::signed_volume_3(s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])));
      if constexpr (exact) REQUIRE(total == tet);
      else REQUIRE(std::abs(CGAL::to_double(total) - CGAL::to_double(tet)) <= 1e-12 * CGAL::to_double(tet) + 1e-300);
    }
    const Exact box = phasemesh::internal::exact_value(s.size()[0] * s.size()[1] * s.size()[2]);
    const Exact voxels(double(volume.width() * volume.height() * volume.depth()));
    for (std::size_t c = 0; c < sum.size(); ++c) {
      const Exact expected = Exact(double(runs.voxel_counts()[c])) * box / voxels;
      if constexpr (exact) CHECK(sum[c] == expected);
      else CHECK(std::abs(CGAL::to_double(sum[c]) - CGAL::to_double(expected)) <= 1e-10 * CGAL::to_double(box));
    }
    ++checked;
  }
  CHECK(checked == (exact ? exact_subset.size() : 67));
}

TEMPLATE_TEST_CASE("category volumes equal a voxel-by-voxel decomposition on random tetrahedra",
                   "[volume3][brute]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  using FT = typename K::FT;
  using Exact = phasemesh::internal::Exact_value_type<FT>;
  using Point = typename K::Point_3;
  constexpr bool exact = CGAL::Algebraic_structure_traits<FT>::Is_exact::value;
  std::mt19937 random(7);
  // A 12 x 10 x 9 volume of three categories in blobs, voxels 1.5 x 1 x 0.5.
  std::vector<std::uint32_t> categories(12 * 10 * 9);
  for (std::size_t k = 0; k < 9; ++k)
    for (std::size_t j = 0; j < 10; ++j)
      for (std::size_t i = 0; i < 12; ++i)
        categories[i + 12 * (j + 10 * k)] = (i * i + j * 3 + k * k) % 7 < 3 ? 0 : (i + j + k) % 4 == 0 ? 1 : 2;
  Label_volume_3 volume(12, 10, 9, categories);
  volume.set_physical_size(18, 10, 4.5);
  const phasemesh::Voxel_runs_3 runs(volume);
  std::uniform_int_distribution<int> grid(0, 36); // coordinates on a 1/4-voxel lattice, some on voxel planes
  std::uniform_int_distribution<int> wide(-9, 45); // the same, reaching a quarter beyond the box
  int tested = 0;
  auto coordinate = [&](double size) { return FT(tested % 4 == 3 ? wide(random) : grid(random)) * FT(size) / FT(36); };
  while (tested < (exact ? 12 : 60)) {
    Point p[4];
    for (auto& q : p) q = Point(coordinate(18), coordinate(10), coordinate(4.5));
    if (K().orientation_3_object()(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE) continue;
    ++tested;
    std::vector<std::pair<std::uint32_t, FT>> fast;
    phasemesh::category_volumes_3(runs, p[0], p[1], p[2], p[3], fast);
    // The oracle: one box per voxel, each clipped in full (no short cut);
    // only the voxels count, also for a tetrahedron reaching outside the box.
    std::vector<Exact> slow(3, Exact(0));
    for (std::size_t k = 0; k < 9; ++k)
      for (std::size_t j = 0; j < 10; ++j)
        for (std::size_t i = 0; i < 12; ++i) {
          std::array<phasemesh::internal::Point_ft<Exact>, 4> t;
          const Exact scale[3] = {Exact(12) / Exact(18), Exact(1), Exact(2)};
          for (int v = 0; v < 4; ++v) {
            t[v].x[0] = phasemesh::internal::exact_value(p[v].x()) * scale[0];
            t[v].x[1] = phasemesh::internal::exact_value(p[v].y()) * scale[1];
            t[v].x[2] = phasemesh::internal::exact_value(p[v].z()) * scale[2];
          }
          phasemesh::internal::Tetrahedron_box_clipper<Exact> clipper(t);
          const Exact lo[3] = {Exact(double(i)), Exact(double(j)), Exact(double(k))};
          const Exact hi[3] = {Exact(double(i + 1)), Exact(double(j + 1)), Exact(double(k + 1))};
          slow[volume.category(i, j, k)] += clipper.box_volume_6(lo, hi) * Exact(0.75) / Exact(6);
        }
    std::vector<Exact> got(3, Exact(0));
    for (const auto& [c, v] : fast) got[c] = phasemesh::internal::exact_value(v);
    const double tet = CGAL::to_double(phasemesh::signed_volume_3(p[0], p[1], p[2], p[3]));
    for (int c = 0; c < 3; ++c) {
      if constexpr (exact) CHECK(got[c] == slow[c]);
      else CHECK(std::abs(CGAL::to_double(got[c]) - CGAL::to_double(slow[c])) <= 1e-12 * tet);
    }
  }
  // Tetrahedra within one voxel (and within a block of one category): the
  // short cut without clipping, exactly the tetrahedron's volume.
  std::uniform_int_distribution<int> fine(0, 8);
  for (int tries = 0; tries < 200; ++tries) {
    const std::size_t i = std::size_t(random() % 12), j = std::size_t(random() % 10), k = std::size_t(random() % 9);
    Point p[4];
    for (auto& q : p)
      q = Point((FT(double(i)) + FT(fine(random)) / FT(8)) * FT(1.5), FT(double(j)) + FT(fine(random)) / FT(8),
                (FT(double(k)) + FT(fine(random)) / FT(8)) * FT(0.5));
    if (K().orientation_3_object()(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE) continue;
    std::vector<std::pair<std::uint32_t, FT>> fast;
    phasemesh::category_volumes_3(runs, p[0], p[1], p[2], p[3], fast);
    REQUIRE(fast.size() == 1);
    CHECK(fast[0].first == volume.category(i, j, k));
    const FT tet = phasemesh::signed_volume_3(p[0], p[1], p[2], p[3]);
    if constexpr (exact) CHECK(fast[0].second == tet);
    else CHECK(std::abs(CGAL::to_double(fast[0].second - tet)) <= 1e-12 * CGAL::to_double(tet));
    CHECK(phasemesh::homogeneity_3(runs, p[0], p[1], p[2], p[3]).homogeneity == 1.0);
  }
}

TEMPLATE_TEST_CASE("3D energies and legality", "[energy3]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  using Point = typename K::Point_3;
  // The regular tetrahedron on alternate corners of a cube.
  const Point a(0, 0, 0), b(1, 1, 0), c(1, 0, 1), d(0, 1, 1);
  REQUIRE(CGAL::to_double(phasemesh::signed_volume_3(a, c, b, d)) > 0);
  const phasemesh::Oof3d_shape_energy_3 oof3d;
  const phasemesh::Quality_shape_energy_3 quality;
  CHECK(std::abs(oof3d(a, c, b, d)) < 1e-12);
  CHECK(std::abs(quality(a, c, b, d)) < 1e-12);
  for (double angle : phasemesh::dihedral_angles_3(a, c, b, d)) CHECK(std::abs(angle - 70.528779365509308) < 1e-9);
  // A corner tetrahedron of the cube: faces of unequal areas, so (1 - E)^2 < q.
  const Point o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const double e = oof3d(o, x, y, z), q = 1 - quality(o, x, y, z);
  CHECK(e > 0);
  CHECK((1 - e) * (1 - e) < q);
  // An isosceles tetrahedron (opposite edges equal, so four congruent faces): (1 - E)^2 = q.
  const Point i0(0, 0, 0), i1(2, 1, 0), i2(2, 0, 1.5), i3(0, 1, 1.5);
  const Point* iso[4] = {&i0, &i1, &i2, &i3};
  if (CGAL::to_double(phasemesh::signed_volume_3(i0, i1, i2, i3)) < 0) std::swap(iso[1], iso[2]);
  const double ei = oof3d(*iso[0], *iso[1], *iso[2], *iso[3]), qi = 1 - quality(*iso[0], *iso[1], *iso[2], *iso[3]);
  CHECK(std::abs((1 - ei) * (1 - ei) - qi) < 1e-12);
  // Effective energy, with OOF3D's short cuts.
  CHECK(phasemesh::effective_energy_3(1.0, 0.75, 0.4) == 0.25);
  CHECK(phasemesh::effective_energy_3(0.0, 0.75, 0.4) == 0.4);
  CHECK(std::abs(phasemesh::effective_energy_3(0.3, 0.5, 0.2) - (0.3 * 0.5 + 0.7 * 0.2)) < 1e-15);
  // Legality: positive volume, no flat face, no flat dihedral angle.
  CHECK(!phasemesh::is_illegal_tetrahedron(o, x, y, z));
  CHECK(phasemesh::is_illegal_tetrahedron(o, y, x, z));                     // inverted
  CHECK(phasemesh::is_illegal_tetrahedron(o, x, y, Point(0.5, 0.5, 0)));   // flat
  CHECK(oof3d(o, y, x, z) > 1);
}

TEMPLATE_TEST_CASE("3D skeletons: the reader refuses what is not a skeleton; JSON round trip", "[skeleton3][io]",
                   PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  const nlohmann::json base = read_json(reference_3("oneedge.skel")); // the 1x1x1 cube after one split: 9 nodes, 8 tets
  auto read = [&](const nlohmann::json& j) { return phasemesh::read_skeleton_3_json_text<K>(j.dump()); };
  const Skeleton_3<K> ok = read(base);
  CHECK(ok.number_of_elements() == 8);
  CHECK(phasemesh::check_skeleton_3(ok).problem == "");
  {
    nlohmann::json j = base; // a hole
    j["elements"].erase(j["elements"].begin());
    CHECK_THROWS_AS(read(j), phasemesh::Format_error);
  }
  {
    // Found by fuzz/fuzz_skeleton_3_json.cpp: tetrahedra whose vertex and
    // edge counts break the Euler relation, on which TDS_3's own check
    // asserts; a Format_error naming the structure, not a CGAL exception.
    const std::string path = test_data("fuzz-regressions/skeleton_3_euler.json");
    try {
      phasemesh::read_skeleton_3_json<K>(path);
      FAIL("the file was read");
    } catch (const phasemesh::Format_error& e) {
      CHECK(std::string(e.what()).find("valid triangulation data structure") != std::string::npos);
    }
  }
  {
    nlohmann::json j = base; // one element twice
    j["elements"].push_back(j["elements"][0]);
    CHECK_THROWS_AS(read(j), phasemesh::Format_error);
  }
  {
    nlohmann::json j = base; // an inverted element
    std::swap(j["elements"][0][0], j["elements"][0][1]);
    CHECK_THROWS_AS(read(j), phasemesh::Format_error);
  }
  {
    nlohmann::json j = base; // an unused node
    j["nodes"].push_back({0.5, 0.5, 0.5});
    CHECK_THROWS_AS(read(j), phasemesh::Format_error);
    CHECK_NOTHROW(phasemesh::read_skeleton_3_json_text<K>(j.dump(), nullptr, phasemesh::Skeleton_reading::raw));
  }
  {
    nlohmann::json j = base; // a node outside the box, a bad index, a repeated node, no elements
    nlohmann::json outside = j, index = j, repeated = j, empty = j;
    outside["nodes"][0] = {-1, 0, 0};
    index["elements"][0][0] = 99;
    repeated["elements"][0][1] = repeated["elements"][0][0];
    empty["elements"] = nlohmann::json::array();
    CHECK_THROWS_AS(read(outside), phasemesh::Format_error);
    CHECK_THROWS_AS(read(index), phasemesh::Format_error);
    CHECK_THROWS_AS(read(repeated), phasemesh::Format_error);
    CHECK_THROWS_AS(read(empty), phasemesh::Format_error);
  }
  // Round trip with groups and selections (base_skel_refine holds them all).
  phasemesh::Skeleton_3_file_info info;
  const Skeleton_3<K> s = phasemesh::read_skeleton_3_json<K>(reference_3("base_skel_refine"), &info);
  CHECK(!s.groups().element_groups.empty());
  CHECK(!s.groups().selected_segments.empty());
  std::ostringstream text;
  phasemesh::write_skeleton_3_json(text, s, &info);
  phasemesh::Skeleton_3_file_info again_info;
  const Skeleton_3<K> again = phasemesh::read_skeleton_3_json_text<K>(text.str(), &again_info);
  CHECK(again.elements() == s.elements());
  bool same = again.number_of_nodes() == s.number_of_nodes();
  for (std::uint32_t n = 0; same && n < s.number_of_nodes(); ++n) same = again.point(n) == s.point(n);
  CHECK(same);
  CHECK(again.groups().element_groups == s.groups().element_groups);
  CHECK(again.groups().face_groups == s.groups().face_groups);
  CHECK(again.groups().segment_groups == s.groups().segment_groups);
  CHECK(again.groups().node_groups == s.groups().node_groups);
  CHECK(again.groups().selected_faces == s.groups().selected_faces);
  CHECK(again.groups().face_boundaries == s.groups().face_boundaries);
  CHECK(again_info.microstructure["category_map"] == info.microstructure["category_map"]);
  // A copy is a separate skeleton with the same content and properties.
  Skeleton_3<K> copy = s;
  copy.set_pinned(3, true);
  CHECK(!s.pinned(3));
  CHECK(copy.elements() == s.elements());
  CHECK(phasemesh::check_skeleton_3(copy).problem == "");
}

namespace {

using Key_3 = std::array<std::array<double, 3>, 4>;

/// A point's coordinates rounded to 1e-9, so that a node computed along two
/// routes (OOF3D's and ours, or from either end of a segment) is one key.
template <class Point>
std::array<double, 3> rounded(const Point& p) {
  auto r = [](double x) { return std::round(x * 1e9) / 1e9; };
  return {r(CGAL::to_double(p.x())), r(CGAL::to_double(p.y())), r(CGAL::to_double(p.z()))};
}

template <class K>
Key_3 tetrahedron_key(const Skeleton_3<K>& s, const std::array<std::uint32_t, 4>& t) {
  Key_3 k;
  for (int i = 0; i < 4; ++i) {
    const auto& p = s.point(t[i]);
    k[i] = rounded(p);
  }
  std::sort(k.begin(), k.end());
  return k;
}

/// For element e of `start`, refined into `ours` and (by OOF3D) `theirs`:
/// the alternatives of its signature (the edges whose midpoints are nodes of
/// `ours`), their mean effective energies, and which alternative each result
/// holds (-1 if none, or no marked edge).
using Segment_key_3 = std::array<std::array<double, 3>, 2>;

template <class K>
std::set<Segment_key_3> segments_by_position(const Skeleton_3<K>& s) {
  std::set<Segment_key_3> out;
  for (const auto& t : s.elements())
    for (const auto& k : phasemesh::internal::tetrahedron_edges) {
      const auto &p = s.point(t[k[0]]), &q = s.point(t[k[1]]);
      std::array<double, 3> a = rounded(p), b = rounded(q);
      if (b < a) std::swap(a, b);
      out.insert({a, b});
    }
  return out;
}

/// The fourth value: whether OOF3D's choice cannot be made in `ours` (the
/// other diagonal of one of its faces is a segment of ours: a neighbour
/// refined before forced another alternative).
template <class K>
std::tuple<std::vector<double>, int, int, bool>
refinement_choices(const Skeleton_3<K>& start, std::uint32_t e, const phasemesh::Voxel_runs_3& runs, double alpha,
                   const std::set<std::array<double, 3>>& our_nodes, const std::set<Key_3>& ours,
                   const std::set<Key_3>& theirs, const std::set<Segment_key_3>& our_segments, bool snap = false) {
  using Point = typename K::Point_3;
  auto coordinates = [](const Point& q) {
    return rounded(q);
  };
  const auto& t = start.element(e);
  std::array<Point, 11> p;
  for (int c = 0; c < 4; ++c) p[c] = start.point(t[c]);
  int signature = 0;
  for (int k = 0; k < 6; ++k) {
    const Point &a = p[phasemesh::internal::tetrahedron_edges[k][0]], &b = p[phasemesh::internal::tetrahedron_edges[k][1]];
    p[4 + k] = Point(a.x() + (b.x() - a.x()) / 2, a.y() + (b.y() - a.y()) / 2, a.z() + (b.z() - a.z()) / 2);
    if (snap) {
      // Snap Refine's node on this edge is its transition point, if any.
      const auto transition = phasemesh::segment_transition_point_3(runs, a, b);
      if (!transition) continue;
      p[4 + k] = *transition;
    }
    if (our_nodes.count(coordinates(p[4 + k]))) signature |= 1 << k;
  }
  std::vector<double> energy;
  int our_choice = -1, their_choice = -1;
  if (signature == 0) return {energy, our_choice, their_choice, false};
  const auto& rule = phasemesh::internal::rule_3_signatures[signature];
  {
    // The centre of a deadlocked rule (doc/method_3.md section 6).
    double x = 0, y = 0, z = 0;
    int count = 0;
    auto add = [&](const Point& q) {
      x += CGAL::to_double(q.x()), y += CGAL::to_double(q.y()), z += CGAL::to_double(q.z());
      ++count;
    };
    if (rule.family == 1) {
      for (int c = 0; c < 4; ++c) {
        int at = 0;
        for (int k = 0; k < 6; ++k)
          if ((signature >> k & 1) && (phasemesh::internal::tetrahedron_edges[k][0] == c ||
                                       phasemesh::internal::tetrahedron_edges[k][1] == c))
            ++at;
        if (at != 3) add(p[c]);
      }
      for (int k = 0; k < 6; ++k)
        if (signature >> k & 1) add(p[4 + k]);
    } else {
      for (int c = 0; c < 4; ++c) add(p[c]);
    }
    p[10] = Point(x / count, y / count, z / count);
  }
  for (int a = 0; a < rule.count; ++a) {
    const auto& alt = phasemesh::internal::rule_3_alternatives[rule.first + a];
    double sum = 0;
    bool in_ours = true, in_theirs = true;
    for (int c = 0; c < alt.children; ++c) {
      const auto& l = phasemesh::internal::rule_3_children[alt.first_child + c];
      const auto h = phasemesh::homogeneity_3(runs, p[l[0]], p[l[1]], p[l[2]], p[l[3]]);
      sum += phasemesh::effective_energy_3(alpha, h.homogeneity,
                                           phasemesh::Oof3d_shape_energy_3()(p[l[0]], p[l[1]], p[l[2]], p[l[3]]));
      Key_3 k = {coordinates(p[l[0]]), coordinates(p[l[1]]), coordinates(p[l[2]]), coordinates(p[l[3]])};
      std::sort(k.begin(), k.end());
      in_ours = in_ours && ours.count(k);
      in_theirs = in_theirs && theirs.count(k);
    }
    energy.push_back(sum / alt.children);
    if (in_ours && our_choice < 0) our_choice = a;
    if (in_theirs && their_choice < 0) their_choice = a;
  }
  bool forced = false;
  if (their_choice >= 0) {
    const auto& alt = phasemesh::internal::rule_3_alternatives[rule.first + their_choice];
    for (int d = 0; d < alt.diagonals; ++d) {
      const auto& g = phasemesh::internal::rule_3_diagonals[alt.first_diagonal + d];
      auto a = coordinates(p[g.excludes[0]]), b = coordinates(p[g.excludes[1]]);
      if (b < a) std::swap(a, b);
      forced = forced || our_segments.count({a, b}) > 0;
    }
  }
  return {energy, our_choice, their_choice, forced};
}

/// Checks that `ours` and OOF3D's `expected`, both refined from `start`,
/// differ only where OOF3D's choice was a tie with ours (mean energies within
/// 1e-12) or impossible beside our neighbours (forced), and in fewer than a
/// third of the refined elements; every element is cut by one of its
/// alternatives.
template <class K>
void check_differences_are_ties(const Skeleton_3<K>& start, const Skeleton_3<K>& ours, const Skeleton_3<K>& expected,
                                const phasemesh::Voxel_runs_3& runs, double alpha,
                                const std::set<std::array<double, 3>>& our_nodes, bool snap) {
  std::set<Key_3> our_keys, their_keys;
  for (const auto& t : ours.elements()) our_keys.insert(tetrahedron_key(ours, t));
  for (const auto& t : expected.elements()) their_keys.insert(tetrahedron_key(expected, t));
  const std::set<Segment_key_3> our_segments = segments_by_position(ours);
  std::size_t differing = 0, refined = 0;
  for (std::uint32_t e = 0; e < start.number_of_elements(); ++e) {
    const auto [energy, ours_choice, theirs_choice, forced] =
        refinement_choices(start, e, runs, alpha, our_nodes, our_keys, their_keys, our_segments, snap);
    if (energy.empty()) continue;
    ++refined;
    REQUIRE(ours_choice >= 0);
    REQUIRE(theirs_choice >= 0);
    if (ours_choice != theirs_choice) {
      ++differing;
      CHECK((std::abs(energy[ours_choice] - energy[theirs_choice]) <= 1e-12 || forced));
    }
  }
  CHECK(refined > 0);
  CHECK(differing < refined / 3);
}

struct Refine_3_case {
  const char* result;
  phasemesh::Refinement_targets_3 targets;
  phasemesh::Refinement_criterion_3 criterion;
  double alpha;
};

} // namespace

TEMPLATE_TEST_CASE("CHK3D-3: Refine reproduces OOF3D's 1x1x1 cases index for index", "[refine3][oof3d][chk3d3]",
                   PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  // OOF3D's start: a new 1 x 1 x 1 'moderate' skeleton on a 1 x 1 x 1 box of
  // 10^3 voxels in one category; the segments selected before Refine.
  Label_volume_3 volume(10, 10, 10, std::vector<std::uint32_t>(1000, 0));
  volume.set_physical_size(1, 1, 1);
  const phasemesh::Voxel_runs_3 runs(volume);
  Skeleton_3<K> cube;
  phasemesh::make_grid_skeleton_3(cube, volume, 1, 1, 1);
  const std::vector<std::pair<std::string, std::vector<std::array<std::uint32_t, 2>>>> cases = {
      {"oneedge.skel", {{7, 1}}},
      {"twoedgeadj.skel", {{7, 4}, {7, 1}}},
      {"twoedgeopp.skel", {{7, 4}, {1, 2}}},
      {"threeedgetri.skel", {{1, 2}, {1, 7}, {7, 2}}},
      {"zigzag.skel", {{1, 7}, {7, 2}, {2, 4}}},
      {"threeedgenode.skel", {{7, 4}, {7, 2}, {7, 1}}},
      {"tet4edges1.skel", {{1, 2}, {7, 1}, {7, 2}, {1, 4}}},
      {"tet4edges2.skel", {{1, 4}, {2, 4}, {7, 2}, {1, 7}}},
      {"fiveedges.skel", {{1, 2}, {7, 1}, {2, 4}, {7, 4}, {7, 2}}},
      {"sixedges.skel", {{1, 2}, {7, 1}, {2, 4}, {7, 4}, {7, 2}, {1, 4}}}};
  for (const auto& [name, segments] : cases) {
    INFO(name);
    Skeleton_3<K> s = cube;
    s.groups().selected_segments = segments;
    phasemesh::refine_3(s, runs, phasemesh::parameters::refinement_targets(phasemesh::Refinement_targets_3::selected_segments()));
    const Skeleton_3<K> expected = phasemesh::read_skeleton_3_json<K>(reference_3(name));
    CHECK(s.elements() == expected.elements());
    bool same_points = s.number_of_nodes() == expected.number_of_nodes();
    for (std::uint32_t n = 0; same_points && n < s.number_of_nodes(); ++n) same_points = s.point(n) == expected.point(n);
    CHECK(same_points);
    CHECK(phasemesh::check_skeleton_3(s).problem == "");
    // The selected segments are now the halves of the ones selected before.
    CHECK(s.groups().selected_segments.size() == 2 * segments.size());
  }
}

TEMPLATE_TEST_CASE("CHK3D-3: Refine on OOF3D's 4x4x4 5color skeleton", "[refine3][oof3d][chk3d3]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  using T = phasemesh::Refinement_targets_3;
  using C = phasemesh::Refinement_criterion_3;
  using U = phasemesh::Length_unit_3;
  phasemesh::Skeleton_3_file_info info;
  const Skeleton_3<K> base = phasemesh::read_skeleton_3_json<K>(reference_3("base_skel_refine"), &info);
  const Label_volume_3 volume = category_map_of(info, base);
  const phasemesh::Voxel_runs_3 runs(volume);
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  // Index for index: cases where no two alternatives of an element tie.
  std::vector<Refine_3_case> index_for_index = {
      {"refine_4False", T::all_elements(), C::minimum_volume(50, U::fractional), 0.3},
      {"refine_10False", T::element_group("egroup"), C::minimum_volume(50, U::voxel), 0.3},
      {"refine_18True", T::heterogeneous_segments(1.0, T::Segments::selected_segments), C::unconditionally(), 0.3},
      {"refine_20True", T::selected_segments(), C::unconditionally(), 0.5},
      {"refine_24True", T::segment_group("sgroup"), C::unconditionally(), 0.5},
      {"refine_28True", T::selected_faces(), C::unconditionally(), 0.5},
      {"refine_32True", T::face_group("fgroup"), C::unconditionally(), 0.3}};
  // Under Epeck (exact category volumes, slower) three of them.
  if (exact) index_for_index = {index_for_index[0], index_for_index[3], index_for_index[5]};
  for (const auto& c : index_for_index) {
    INFO(c.result);
    Skeleton_3<K> s = base;
    phasemesh::refine_3(s, runs, phasemesh::parameters::refinement_targets(c.targets).refinement_criterion(c.criterion).alpha(c.alpha));
    const Skeleton_3<K> expected = phasemesh::read_skeleton_3_json<K>(reference_3(c.result));
    CHECK(s.elements() == expected.elements());
    bool same_points = s.number_of_nodes() == expected.number_of_nodes();
    for (std::uint32_t n = 0; same_points && n < s.number_of_nodes(); ++n) same_points = s.point(n) == expected.point(n);
    CHECK(same_points);
    CHECK(phasemesh::check_skeleton_3(s).problem == "");
  }
  // Where an element's alternatives give children of exactly equal energy
  // (the grid's symmetry: the octahedron of the 8-child rule often has three
  // equal diagonals), OOF3D's choice among them follows its round-off, and
  // a different choice there can force a neighbour's. The test: the same
  // nodes index for index (the same marks), and wherever an element is cut
  // otherwise than by OOF3D, the two choices' mean energies agree to 1e-12
  // (a tie) or OOF3D's choice is impossible beside our neighbours (forced);
  // no element is cut in a way that is not one of its alternatives.
  std::vector<Refine_3_case> ties = {{"refine_1True", T::all_elements(), C::unconditionally(), 0.3},
                                     {"refine_2True", T::all_elements(), C::minimum_volume(10, U::voxel), 0.3},
                                     {"refine_5True", T::heterogeneous_elements(1.0), C::unconditionally(), 0.5},
                                     {"refine_6True", T::heterogeneous_elements(1.0), C::minimum_volume(10, U::voxel), 0.3},
                                     {"refine_9True", T::element_group("egroup"), C::unconditionally(), 0.5},
                                     {"refine_13True", T::all_elements(), C::unconditionally(), 0.5},
                                     {"refine_17True", T::heterogeneous_segments(1.0), C::unconditionally(), 0.5},
                                     {"refine_171True", T::heterogeneous_segments(1.0), C::minimum_length(5, U::voxel), 0.5},
                                     {"refine_19True", T::heterogeneous_segments(1.0, T::Segments::selected_elements),
                                      C::unconditionally(), 0.3},
                                     {"refine_191True", T::heterogeneous_segments(1.0, T::Segments::selected_elements),
                                      C::minimum_length(5, U::voxel), 0.3}};
  if (exact) ties.clear();
  for (const auto& c : ties) {
    INFO(c.result);
    Skeleton_3<K> s = base;
    phasemesh::refine_3(s, runs, phasemesh::parameters::refinement_targets(c.targets).refinement_criterion(c.criterion).alpha(c.alpha));
    const Skeleton_3<K> expected = phasemesh::read_skeleton_3_json<K>(reference_3(c.result));
    REQUIRE(s.number_of_nodes() == expected.number_of_nodes());
    // (The element counts may differ where a forced choice has another
    // number of children: 1,356 against 1,357 in refine_17True.)
    CHECK(std::abs(double(s.number_of_elements()) - double(expected.number_of_elements())) <= 2);
    bool same_points = true;
    std::set<std::array<double, 3>> our_nodes;
    for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n) {
      same_points = same_points && s.point(n) == expected.point(n);
      our_nodes.insert(rounded(s.point(n)));
    }
    CHECK(same_points);
    CHECK(phasemesh::check_skeleton_3(s).problem == "");
    check_differences_are_ties(base, s, expected, runs, c.alpha, our_nodes, false);
  }
  // Refusals, and a visitor that throws, leave the skeleton as it was.
  Skeleton_3<K> s = base;
  CHECK_THROWS_AS(phasemesh::refine_3(s, runs, phasemesh::parameters::refinement_targets(T::element_group("absent"))),
                  phasemesh::Invalid_parameter);
  struct Throwing : phasemesh::Modifier_visitor {
    std::vector<std::string>* calls;
    void started(const char* m) { calls->push_back(std::string("started ") + m); }
    void progress(const char*, std::size_t, std::size_t) { throw std::runtime_error("stop"); }
  };
  std::vector<std::string> calls;
  CHECK_THROWS_AS(phasemesh::refine_3(s, runs, phasemesh::parameters::refinement_targets(T::selected_faces()).visitor(Throwing{{}, &calls})),
                  std::runtime_error);
  CHECK(calls == std::vector<std::string>{"started refine_3"});
  CHECK(s.elements() == base.elements());
  CHECK(phasemesh::check_skeleton_3(s).problem == "");
  CHECK_THROWS_AS(phasemesh::refine_3(s, runs, phasemesh::parameters::alpha(1.5)), phasemesh::Invalid_parameter);
  CHECK(s.elements() == base.elements());
}

TEMPLATE_TEST_CASE("CHK3D-3: Snap Refine on OOF3D's bluegreen and 5color skeletons", "[refine3][snap3][oof3d][chk3d3]",
                   PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  using T = phasemesh::Refinement_targets_3;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  struct Case {
    const char *start, *result;
    T targets;
    double min_distance;
    bool index_for_index;
  };
  std::vector<Case> cases = {{"bluegreen111", "snaprefine_bg1", T::heterogeneous_elements(1), 0.01, true},
                             {"bluegreen444", "snaprefine_bg3", T::heterogeneous_elements(1), 1.1, true},
                             {"modbase", "snaprefine_1", T::heterogeneous_elements(0.9), 0.01, false},
                             {"modgroups", "snaprefine_3", T::all_elements(), 0.01, false}};
  if (exact) cases.resize(2);
  for (const auto& c : cases) {
    INFO(c.result);
    phasemesh::Skeleton_3_file_info info;
    Skeleton_3<K> s = phasemesh::read_skeleton_3_json<K>(reference_3(c.start), &info);
    const Skeleton_3<K> start = s;
    const Label_volume_3 volume = category_map_of(info, s);
    const phasemesh::Voxel_runs_3 runs(volume);
    phasemesh::snap_refine_3(s, runs, phasemesh::parameters::refinement_targets(c.targets).min_distance(c.min_distance));
    const Skeleton_3<K> expected = phasemesh::read_skeleton_3_json<K>(reference_3(c.result));
    // Where a tie is decided otherwise, the alternatives may differ in their
    // number of children, and a later element may then find only its
    // deadlock alternatives (a centre node more, numbered last): the counts
    // agree only index for index.
    if (c.index_for_index) {
      REQUIRE(s.number_of_nodes() == expected.number_of_nodes());
      REQUIRE(s.number_of_elements() == expected.number_of_elements());
    } else {
      REQUIRE(s.number_of_nodes() >= expected.number_of_nodes());
      REQUIRE(s.number_of_nodes() <= expected.number_of_nodes() + 2);
    }
    CHECK(phasemesh::check_skeleton_3(s).problem == "");
    // The transition points, index for index (OOF3D computes them in double
    // along its own formula: equal to 1e-12 of the box).
    bool same_points = true;
    std::set<std::array<double, 3>> our_nodes;
    for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n) {
      our_nodes.insert(rounded(s.point(n)));
      if (n >= expected.number_of_nodes()) continue;
      const auto &a = s.point(n), &b = expected.point(n);
      same_points = same_points && std::abs(CGAL::to_double(a.x() - b.x())) + std::abs(CGAL::to_double(a.y() - b.y())) +
                                           std::abs(CGAL::to_double(a.z() - b.z())) <=
                                       1e-12 * CGAL::to_double(s.size()[0]);
    }
    CHECK(same_points);
    if (c.index_for_index) {
      CHECK(s.elements() == expected.elements());
      continue;
    }
    // Elsewhere, as for Refine: every element cut otherwise than by OOF3D is
    // a tie or forced by a neighbour.
    check_differences_are_ties(start, s, expected, runs, 0.3, our_nodes, true);
  }
}

TEMPLATE_TEST_CASE("3D random sequences: Refine, Snap Refine, the node movers and Rationalize keep every invariant on random volumes",
                   "[refine3][mover3][random3]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  using T = phasemesh::Refinement_targets_3;
  using C = phasemesh::Refinement_criterion_3;
  using U = phasemesh::Length_unit_3;
  using Exact = phasemesh::internal::Exact_value_type<typename K::FT>;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  // 490 sequences per double kernel and 20 under Epeck, 1,000 in all (under
  // the sanitizers 40 and 3); PHASEMESH_LONG_TESTS=N runs N / 3 per kernel
  // (the 2D battery's switch: 10,000 on demand gives 10,000 in all).
  std::size_t sequences = sanitized_build ? (exact ? 3 : 40) : (exact ? 20 : 490);
  if (const char* n = std::getenv("PHASEMESH_LONG_TESTS")) sequences = std::max<std::size_t>(1, std::size_t(std::atol(n)) / 3);
  for (std::size_t sequence = 0; sequence < sequences; ++sequence) {
    INFO("sequence " << sequence);
    std::mt19937 random(unsigned(1000 + sequence));
    auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
    // A random volume of 2 to 4 categories in blobs, with non-cubic voxels.
    const std::size_t nx = std::size_t(uniform(3, 9)), ny = std::size_t(uniform(3, 9)), nz = std::size_t(uniform(2, 7));
    const int categories = uniform(2, 4);
    std::vector<std::uint32_t> voxels(nx * ny * nz);
    std::vector<std::array<double, 4>> blobs;
    for (int b = 0; b < 5; ++b)
      blobs.push_back({double(uniform(0, int(nx))), double(uniform(0, int(ny))), double(uniform(0, int(nz))),
                       double(uniform(1, categories - 1))});
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          std::uint32_t c = 0;
          for (const auto& b : blobs)
            if ((i - b[0]) * (i - b[0]) + (j - b[1]) * (j - b[1]) + (k - b[2]) * (k - b[2]) < 4.0) c = std::uint32_t(b[3]);
          voxels[i + nx * (j + ny * k)] = c;
        }
    Label_volume_3 volume(nx, ny, nz, voxels);
    volume.set_physical_size(double(nx) * 0.5, double(ny), double(nz) * 1.5);
    const phasemesh::Voxel_runs_3 runs(volume);
    Skeleton_3<K> s;
    phasemesh::make_grid_skeleton_3(s, volume, std::size_t(uniform(1, 3)), std::size_t(uniform(1, 3)), std::size_t(uniform(1, 2)),
                                    phasemesh::parameters::arrangement(uniform(0, 1) ? phasemesh::Arrangement::moderate
                                                                                     : phasemesh::Arrangement::middling));
    // The category volumes still sum to the voxels' (exactly under Epeck).
    auto conserved = [&] {
      std::vector<Exact> sum(volume.number_of_categories(), Exact(0));
      std::vector<std::pair<std::uint32_t, typename K::FT>> out;
      for (const auto& t : s.elements()) {
        phasemesh::category_volumes_3(runs, s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3]), out);
        for (const auto& [c, v] : out) sum[c] += phasemesh::internal::exact_value(v);
      }
      const Exact voxel = phasemesh::internal::exact_value(s.size()[0] * s.size()[1] * s.size()[2]) /
                          Exact(double(nx * ny * nz));
      for (std::size_t c = 0; c < sum.size(); ++c) {
        const Exact expected = Exact(double(runs.voxel_counts()[c])) * voxel;
        if constexpr (exact) CHECK(sum[c] == expected);
        else CHECK(std::abs(CGAL::to_double(sum[c] - expected)) <= 1e-9 * CGAL::to_double(voxel) * double(nx * ny * nz));
      }
    };
    for (int step = 0; step < (exact ? 2 : 3); ++step) {
      INFO("step " << step);
      namespace np = phasemesh::parameters;
      // One step in three moves nodes (Anneal, Smooth, Surface Smooth or Snap Nodes).
      if (uniform(0, 2) == 0) {
        const int mover = uniform(0, 3);
        const unsigned seed = unsigned(uniform(0, 1000));
        const double alpha = uniform(0, 10) / 10.0, temperature = uniform(0, 1) ? 0.0 : 0.01;
        const auto control = phasemesh::Iteration_control::fixed(std::size_t(uniform(1, 2)));
        const std::vector<typename K::Point_3> before = [&] {
          std::vector<typename K::Point_3> p;
          for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) p.push_back(s.point(v));
          return p;
        }();
        const double delta = uniform(1, 10) / 10.0;
        Skeleton_3<K> again = s;
        auto run = [&](Skeleton_3<K>& x) {
          if (mover == 0)
            phasemesh::anneal_3(x, runs, np::alpha(alpha).temperature(temperature).delta(delta)
                                             .iteration_control(control).random_seed(seed));
          else if (mover == 1)
            phasemesh::smooth_3(x, runs, np::alpha(alpha).temperature(temperature).iteration_control(control).random_seed(seed));
          else if (mover == 3)
            phasemesh::snap_nodes_3(x, runs, np::alpha(alpha).random_seed(seed));
          else
            phasemesh::surface_smooth_3(x, runs, np::alpha(alpha).temperature(temperature).gamma(0.5)
                                                     .iteration_control(control).random_seed(seed));
        };
        run(s);
        run(again);
        REQUIRE(phasemesh::check_skeleton_3(s, np::illegal_elements_allowed(true)).problem == "");
        CHECK(again.elements() == s.elements());
        for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) {
          CHECK(again.point(v) == s.point(v));
          const auto m = s.mobility(v);
          if (m & 1) CHECK(s.point(v).x() == before[v].x());
          if (m & 2) CHECK(s.point(v).y() == before[v].y());
          if (m & 4) CHECK(s.point(v).z() == before[v].z());
        }
        conserved();
        continue;
      }
      const int which = uniform(0, 4);
      const T targets = which == 0 ? T::all_elements()
                        : which == 1 ? T::heterogeneous_elements(0.9)
                        : which == 2 ? T::heterogeneous_segments(1.0)
                        : which == 3 ? T::heterogeneous_elements(1.0)
                                     : T::all_elements();
      const C criterion = uniform(0, 1) ? C::unconditionally() : C::minimum_volume(0.05, U::fractional);
      const double alpha = uniform(0, 10) / 10.0;
      const unsigned seed = unsigned(uniform(0, 1000));
      const bool snap = uniform(0, 1) == 1;
      Skeleton_3<K> again = s;
      if (snap) {
        const double d = uniform(0, 5) / 10.0;
        phasemesh::snap_refine_3(s, runs, np::refinement_targets(targets).refinement_criterion(criterion).alpha(alpha).random_seed(seed).min_distance(d));
        phasemesh::snap_refine_3(again, runs, np::refinement_targets(targets).refinement_criterion(criterion).alpha(alpha).random_seed(seed).min_distance(d));
      } else {
        phasemesh::refine_3(s, runs, np::refinement_targets(targets).refinement_criterion(criterion).alpha(alpha).random_seed(seed));
        phasemesh::refine_3(again, runs, np::refinement_targets(targets).refinement_criterion(criterion).alpha(alpha).random_seed(seed));
      }
      // The invariants, legality aside (Snap Refine may make flat elements,
      // as OOF3D's does; they still have positive volume).
      REQUIRE(phasemesh::check_skeleton_3(s, np::illegal_elements_allowed(true)).problem == "");
      // Determinism: the same seed gives the same skeleton.
      CHECK(again.elements() == s.elements());
      conserved();
    }
    {
      // Last, Rationalize (after the steps, so the sequences above stay as
      // they were): specified or automatic, at a random seed and alpha.
      namespace np = phasemesh::parameters;
      phasemesh::Rationalizers_3 r;
      r.automatic = uniform(0, 1) == 1;
      r.acute_angle_deg = uniform(10, 40);
      r.obtuse_angle_deg = uniform(120, 170);
      const unsigned seed = unsigned(uniform(0, 1000));
      const double alpha = uniform(0, 10) / 10.0;
      Skeleton_3<K> again = s;
      const auto report = phasemesh::rationalize_3(s, runs, np::rationalizers(r).alpha(alpha).random_seed(seed));
      phasemesh::rationalize_3(again, runs, np::rationalizers(r).alpha(alpha).random_seed(seed));
      INFO("rationalize: " << report.accepted << " changes");
      REQUIRE(phasemesh::check_skeleton_3(s, np::illegal_elements_allowed(true)).problem == "");
      CHECK(again.elements() == s.elements());
      CHECK(s.number_of_elements() == report.elements_after);
      conserved();
    }
  }
}

TEMPLATE_TEST_CASE("CHK3D-4: Snap Nodes, Anneal, Smooth and Surface Smooth repeat OOF3D's runs node for node",
                   "[mover3][oof3d][chk3d4]",
                   PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  // With OOF3D's seed (17) and positions rounded to floats as OOF3D's VTK
  // points hold them, every node of the random references comes out
  // where OOF3D put it (nine: Snap Nodes and eight movers). Under Epeck (slow
  // category volumes) the cheapest.
  for (const Mover_3_case& c : mover_3_cases()) {
    if (exact && (sanitized_build || std::string(c.result) != "surfacesmooth2")) continue;
    INFO(c.result);
    phasemesh::Skeleton_3_file_info info;
    Skeleton_3<K> s = phasemesh::read_skeleton_3_json<K>(reference_3(c.start), &info);
    const Label_volume_3 volume = category_map_of(info, s);
    const phasemesh::Voxel_runs_3 runs(volume);
    const Skeleton_3<K> expected = phasemesh::read_skeleton_3_json<K>(reference_3(c.result));
    const Skeleton_3<K> start = s;
    const auto report = run_mover_3(c, s, runs, 17, true);
    REQUIRE(s.number_of_nodes() == expected.number_of_nodes());
    std::size_t same = 0;
    for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n) same += s.point(n) == expected.point(n);
    CHECK(same == s.number_of_nodes());
    CHECK(s.elements() == start.elements());
    CHECK(report.accepted > 0);
    CHECK(report.iterations == c.iterations);
    CHECK(phasemesh::check_skeleton_3(s).problem == "");
    // The properties are the measures of the final positions.
    for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
      const auto& t = s.element(e);
      const auto h = phasemesh::homogeneity_3(runs, s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3]));
      CHECK(s.homogeneity(e) == h.homogeneity);
      CHECK(s.category(e) == h.category);
      CHECK(s.shape_energy(e) == phasemesh::Oof3d_shape_energy_3()(s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])));
    }
    // The energy it reports is the mean effective energy's sum.
    CHECK(report.energy_after / double(s.number_of_elements()) ==
          Approx(mean_energy_3(s, runs, c.alpha)).epsilon(1e-12));
    CHECK(report.energy_before / double(s.number_of_elements()) ==
          Approx(mean_energy_3(start, runs, c.alpha)).epsilon(1e-12));
  }
}

TEST_CASE("CHK3D-4: the 3D movers against OOF3D's realisation, over seeds", "[mover3][oof3d][chk3d4]") {
  using K = phasemesh_test::Epick;
  // The median over seeds 1-4 (1-16 with PHASEMESH_LONG_TESTS) of the mean
  // effective energy, against OOF3D's one realisation (seed 17). At 16 seeds
  // (doc/method_3.md sections 8 and 10) every median is within 1 % of
  // OOF3D's or below it (Snap Nodes: 7 % below) but Surface Smooth at alpha 1
  // (2.5 % above; OOF3D's realisation is our seed 17 exactly, below 15 of the
  // 16 seeds): held to 3 % there.
  const unsigned seeds = std::getenv("PHASEMESH_LONG_TESTS") ? 16 : 4;
  for (const Mover_3_case& c : mover_3_cases()) {
    INFO(c.result);
    phasemesh::Skeleton_3_file_info info;
    const Skeleton_3<K> start = phasemesh::read_skeleton_3_json<K>(reference_3(c.start), &info);
    const Label_volume_3 volume = category_map_of(info, start);
    const phasemesh::Voxel_runs_3 runs(volume);
    const double oof3d = mean_energy_3(phasemesh::read_skeleton_3_json<K>(reference_3(c.result)), runs, c.alpha);
    std::vector<double> energies;
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      Skeleton_3<K> s = start;
      run_mover_3(c, s, runs, seed, false);
      REQUIRE(phasemesh::check_skeleton_3(s).problem == "");
      energies.push_back(mean_energy_3(s, runs, c.alpha));
    }
    const double median = median_of(energies);
    CHECK(median <= oof3d * (std::string(c.result) == "surfacesmooth1" ? 1.03 : 1.01));
    CHECK(*std::min_element(energies.begin(), energies.end()) < mean_energy_3(start, runs, c.alpha));
  }
}

/// OOF3D's Rationalize references (CHK3D-4): bad.skel rationalized with
/// RemoveBadTetrahedra(15, 150) ("rationalize") and with the Automatic method
/// ("rationalize2"), both at AverageEnergy(alpha 0.3).
struct Rationalize_3_case {
  const char* result;
  bool automatic;
};
const Rationalize_3_case rationalize_3_cases[] = {{"rationalize", false}, {"rationalize2", true}};

TEMPLATE_TEST_CASE("CHK3D-4: Rationalize repeats OOF3D's runs node for node and tetrahedron for tetrahedron",
                   "[rationalize3][oof3d][chk3d4]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  namespace np = phasemesh::parameters;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  // With OOF3D's seed and positions kept as floats, both references come out
  // exactly: the same nodes at the same positions in the same order, the same
  // tetrahedra (as sets of nodes; OOF3D numbers the new ones in another
  // order). Under Epeck (slow category volumes) the specified one only, and
  // not under AddressSanitizer.
  for (const Rationalize_3_case& c : rationalize_3_cases) {
    if (exact && (sanitized_build || c.automatic)) continue;
    INFO(c.result);
    phasemesh::Skeleton_3_file_info info;
    Skeleton_3<K> s = phasemesh::read_skeleton_3_json<K>(reference_3("bad.skel"), &info);
    const Label_volume_3 volume = category_map_of(info, s);
    const phasemesh::Voxel_runs_3 runs(volume);
    const Skeleton_3<K> expected = phasemesh::read_skeleton_3_json<K>(reference_3(c.result));
    const double before = mean_energy_3(s, runs, 0.3);
    phasemesh::Rationalizers_3 r;
    r.automatic = c.automatic;
    const auto report = phasemesh::rationalize_3(s, runs, np::rationalizers(r).random_seed(17).float_positions(true));
    REQUIRE(s.number_of_nodes() == expected.number_of_nodes());
    REQUIRE(s.number_of_elements() == expected.number_of_elements());
    std::size_t same = 0;
    for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n) same += s.point(n) == expected.point(n);
    CHECK(same == s.number_of_nodes());
    std::set<std::array<std::uint32_t, 4>> ours, theirs;
    for (auto t : s.elements()) {
      std::sort(t.begin(), t.end());
      ours.insert(t);
    }
    for (auto t : expected.elements()) {
      std::sort(t.begin(), t.end());
      theirs.insert(t);
    }
    CHECK(ours == theirs);
    CHECK(phasemesh::check_skeleton_3(s).problem == "");
    CHECK(report.nodes_before == 485);
    CHECK(report.elements_after == expected.number_of_elements());
    CHECK(report.accepted > 0);
    // The properties are the measures of the result.
    for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
      const auto& t = s.element(e);
      const auto h = phasemesh::homogeneity_3(runs, s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3]));
      CHECK(s.homogeneity(e) == h.homogeneity);
      CHECK(s.category(e) == h.category);
      CHECK(s.shape_energy(e) == phasemesh::Oof3d_shape_energy_3()(s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])));
    }
    const double after = mean_energy_3(s, runs, 0.3);
    CHECK(after < before);
    CHECK(report.energy_after / double(s.number_of_elements()) == Approx(after).epsilon(1e-12));
  }
}

TEST_CASE("CHK3D-4: Rationalize against OOF3D's realisation, over seeds", "[rationalize3][oof3d][chk3d4]") {
  using K = phasemesh_test::Epick;
  namespace np = phasemesh::parameters;
  // The median over seeds 1-4 (1-16 with PHASEMESH_LONG_TESTS) of the mean
  // effective energy at alpha 0.3 against OOF3D's realisation; at 16 seeds
  // (doc/method_3.md section 11) 1.0022 (specified) and 0.9946 (automatic).
  const unsigned seeds = std::getenv("PHASEMESH_LONG_TESTS") ? 16 : 4;
  for (const Rationalize_3_case& c : rationalize_3_cases) {
    INFO(c.result);
    phasemesh::Skeleton_3_file_info info;
    const Skeleton_3<K> start = phasemesh::read_skeleton_3_json<K>(reference_3("bad.skel"), &info);
    const Label_volume_3 volume = category_map_of(info, start);
    const phasemesh::Voxel_runs_3 runs(volume);
    const double oof3d = mean_energy_3(phasemesh::read_skeleton_3_json<K>(reference_3(c.result)), runs, 0.3);
    std::vector<double> energies;
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      Skeleton_3<K> s = start;
      phasemesh::Rationalizers_3 r;
      r.automatic = c.automatic;
      phasemesh::rationalize_3(s, runs, np::rationalizers(r).random_seed(seed));
      REQUIRE(phasemesh::check_skeleton_3(s).problem == ""); // no illegal element either
      energies.push_back(mean_energy_3(s, runs, 0.3));
    }
    const double median = median_of(energies);
    CHECK(median <= oof3d * 1.01);
  }
}

TEST_CASE("3D Rationalize: targets, groups, pins, refusals and the strong guarantee", "[rationalize3][errors]") {
  using K = phasemesh_test::Epick;
  namespace np = phasemesh::parameters;
  phasemesh::Skeleton_3_file_info info;
  const Skeleton_3<K> bad = phasemesh::read_skeleton_3_json<K>(reference_3("bad.skel"), &info);
  const Label_volume_3 volume = category_map_of(info, bad);
  const phasemesh::Voxel_runs_3 runs(volume);
  // No target, no change.
  {
    Skeleton_3<K> s = bad;
    const auto report = phasemesh::rationalize_3(s, runs, np::element_targets(phasemesh::Element_targets::selected_elements({})));
    CHECK(report.accepted == 0);
    CHECK(s.elements() == bad.elements());
  }
  // Groups follow the elements; pinned nodes neither move nor merge away.
  {
    Skeleton_3<K> s = bad;
    std::vector<std::uint32_t> all(s.number_of_elements()), half;
    for (std::uint32_t e = 0; e < all.size(); ++e) {
      all[e] = e;
      if (e % 2 == 0) half.push_back(e);
    }
    s.groups().element_groups["all"] = all;
    s.groups().element_groups["half"] = half;
    std::vector<std::uint32_t> nodes(s.number_of_nodes());
    for (std::uint32_t n = 0; n < nodes.size(); ++n) nodes[n] = n;
    s.groups().node_groups["nodes"] = nodes;
    std::vector<typename K::Point_3> pinned;
    for (std::uint32_t n = 0; n < s.number_of_nodes(); n += 3) {
      s.set_pinned(n, true);
      pinned.push_back(s.point(n));
    }
    const auto report = phasemesh::rationalize_3(s, runs, np::rationalizers(phasemesh::Rationalizers_3{15, 150, true}));
    CHECK(report.accepted > 0);
    REQUIRE(phasemesh::check_skeleton_3(s).problem == "");
    CHECK(s.groups().element_groups["all"].size() == s.number_of_elements());
    CHECK(!s.groups().element_groups["half"].empty());
    CHECK(s.groups().element_groups["half"].size() < s.number_of_elements());
    CHECK(s.groups().node_groups["nodes"].size() <= s.number_of_nodes());
    // Every pinned node is still there, pinned and where it was.
    std::size_t found = 0;
    for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n)
      if (s.pinned(n)) found += std::find(pinned.begin(), pinned.end(), s.point(n)) != pinned.end();
    CHECK(found == pinned.size());
    CHECK(!s.groups().face_boundaries.empty());
  }
  // Refusals and the strong guarantee: the skeleton is left as it was.
  Skeleton_3<K> s = bad;
  CHECK_THROWS_AS(phasemesh::rationalize_3(s, runs, np::rationalizers(phasemesh::Rationalizers_3{50, 150, false})),
                  phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::rationalize_3(s, runs, np::rationalizers(phasemesh::Rationalizers_3{15, 80, false})),
                  phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::rationalize_3(s, runs, np::acceptance_criterion(phasemesh::Acceptance_criterion::limited_average_energy())),
                  phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::rationalize_3(s, runs, np::alpha(1.5)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::rationalize_3(s, runs, np::element_targets(phasemesh::Element_targets::selected_elements({5000}))),
                  phasemesh::Invalid_parameter);
  Label_volume_3 other = volume;
  other.set_physical_size(20, 20, 40);
  const phasemesh::Voxel_runs_3 other_runs(other);
  CHECK_THROWS_AS(phasemesh::rationalize_3(s, other_runs), phasemesh::Invalid_parameter);
  struct Throwing : phasemesh::Modifier_visitor {
    void finished(const char*) { throw std::runtime_error("stop"); }
  };
  CHECK_THROWS_AS(phasemesh::rationalize_3(s, runs, np::visitor(Throwing{})), std::runtime_error);
  CHECK(s.elements() == bad.elements());
  for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) CHECK(s.point(v) == bad.point(v));
  // Unconditional accepts changes that raise the energy; it still keeps
  // every invariant.
  const auto report = phasemesh::rationalize_3(s, runs, np::acceptance_criterion(phasemesh::Acceptance_criterion::unconditional()));
  CHECK(report.accepted > 0);
  CHECK(phasemesh::check_skeleton_3(s).problem == "");
}

TEMPLATE_TEST_CASE("3D movers: fixed coordinates, pins, determinism, refusals and the strong guarantee",
                   "[mover3][errors]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  namespace np = phasemesh::parameters;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  // A 4x4x4 grid on 5color; under Epeck (slow category volumes) a 3x3x3
  // grid on a 6^3 volume holding a ball.
  const Label_volume_3 volume = [&] {
    if (!exact) return five_colour_volume();
    std::vector<std::uint32_t> voxels(216);
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i)
          voxels[i + 6 * (j + 6 * k)] = (i - 2.5) * (i - 2.5) + (j - 3) * (j - 3) + (k - 2) * (k - 2) < 5 ? 1 : 0;
    return Label_volume_3(6, 6, 6, voxels);
  }();
  const phasemesh::Voxel_runs_3 runs(volume);
  Skeleton_3<K> base;
  const std::size_t n = exact ? 3 : 4;
  phasemesh::make_grid_skeleton_3(base, volume, n, n, n);
  for (std::uint32_t v = 0; v < base.number_of_nodes(); v += 7) base.set_pinned(v, true);
  const auto control = phasemesh::Iteration_control::fixed(exact ? 1 : 3);
  const int modifiers = exact && sanitized_build ? 1 : 3; // Anneal only: the movers share their engine
  for (int modifier = 0; modifier < modifiers; ++modifier) {
    INFO("modifier " << modifier);
    // The grid is near a minimum of the energy, and a grid node is at the
    // mean of its neighbours: start from a grid shaken at a temperature.
    Skeleton_3<K> start = base;
    phasemesh::anneal_3(start, runs, np::delta(1.0).temperature(0.05).iteration_control(phasemesh::Iteration_control::fixed(2)).random_seed(3));
    Skeleton_3<K> s = start, again = start;
    auto run = [&](Skeleton_3<K>& x) {
      if (modifier == 0) return phasemesh::anneal_3(x, runs, np::delta(exact ? 0.3 : 2.0).iteration_control(control).random_seed(5));
      if (modifier == 1) return phasemesh::smooth_3(x, runs, np::alpha(0.3).iteration_control(control).random_seed(5));
      return phasemesh::surface_smooth_3(x, runs, np::gamma(0.5).alpha(0.8).iteration_control(control).random_seed(5));
    };
    const auto report = run(s);
    run(again);
    CHECK(report.accepted > 0);
    CHECK(report.energy_after <= report.energy_before + 1e-12 * std::abs(report.energy_before));
    REQUIRE(phasemesh::check_skeleton_3(s).problem == "");
    std::size_t moved = 0;
    for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) {
      const auto &p = s.point(v), &q = start.point(v);
      CHECK(again.point(v) == p); // determinism
      moved += p != q;
      if (start.pinned(v)) CHECK(p == q);
      const auto m = start.mobility(v);
      if (m & 1) CHECK(p.x() == q.x());
      if (m & 2) CHECK(p.y() == q.y());
      if (m & 4) CHECK(p.z() == q.z());
      CHECK(s.mobility(v) == m);
      CHECK(s.pinned(v) == base.pinned(v));
    }
    CHECK(moved > 0);
  }
  // Refusals leave the skeleton as it was.
  Skeleton_3<K> s = base;
  using T = phasemesh::Node_targets_3;
  CHECK_THROWS_AS(phasemesh::anneal_3(s, runs, np::delta(0.0)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::anneal_3(s, runs, np::delta(1e6)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::smooth_3(s, runs, np::alpha(-0.1)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::smooth_3(s, runs, np::temperature(-1.0)), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::smooth_3(s, runs, np::node_targets(T::node_group("absent"))), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::smooth_3(s, runs, np::node_targets(T::heterogeneous_elements(1.5))), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::surface_smooth_3(s, runs, np::gamma(0.0)), phasemesh::Invalid_parameter);
  Label_volume_3 other = volume;
  other.set_physical_size(20, 20, 40);
  const phasemesh::Voxel_runs_3 other_runs(other);
  CHECK_THROWS_AS(phasemesh::smooth_3(s, other_runs), phasemesh::Invalid_parameter);
  struct Throwing : phasemesh::Modifier_visitor {
    void progress(const char*, std::size_t, std::size_t) { throw std::runtime_error("stop"); }
  };
  CHECK_THROWS_AS(phasemesh::anneal_3(s, runs, np::visitor(Throwing{})), std::runtime_error);
  CHECK_THROWS_AS(phasemesh::surface_smooth_3(s, runs, np::visitor(Throwing{})), std::runtime_error);
  CHECK(s.elements() == base.elements());
  for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) CHECK(s.point(v) == base.point(v));
}

TEST_CASE("3D pinning: OOF3D's Pin Nodes tests", "[pin3][oof3d]") {
  using K = phasemesh_test::Epick;
  // OOF3D's TEST3D/skeleton_pinnodes_test.py, BlueGreen444: a 4x4x4
  // moderate grid on bluegreen.
  const Label_volume_3 bluegreen = phasemesh::read_label_volume_3(bundled("oof3d/categories_bluegreen_3a387c3334.json"));
  const phasemesh::Voxel_runs_3 runs(bluegreen);
  Skeleton_3<K> grid;
  phasemesh::make_grid_skeleton_3(grid, bluegreen, 4, 4, 4);
  {
    Skeleton_3<K> s = grid;
    CHECK(phasemesh::pin_internal_boundary_nodes_3(s, runs) == 25);
    CHECK(phasemesh::pinned_nodes_3(s) == std::vector<std::uint32_t>{1, 7, 11, 17, 21, 27, 31, 37, 41, 47, 51, 57, 61,
                                                                      67, 71, 77, 81, 87, 91, 97, 101, 107, 111, 117, 121});
  }
  {
    // The elements of the auto group '#a1fc93' (dominant category #a1fc93):
    // 88 nodes in all, 74 on the group's boundary, 14 inside.
    Skeleton_3<K> s = grid;
    for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
      const auto& t = s.element(e);
      const int c = phasemesh::homogeneity_3(runs, s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])).category;
      if (c >= 0 && bluegreen.category_names()[std::size_t(c)] == "#a1fc93") s.groups().selected_elements.push_back(e);
    }
    const std::pair<phasemesh::Pin_coverage_3, std::size_t> expected[] = {
        {phasemesh::Pin_coverage_3::all, 88}, {phasemesh::Pin_coverage_3::exterior, 74}, {phasemesh::Pin_coverage_3::interior, 14}};
    for (const auto& [coverage, count] : expected) {
      phasemesh::unpin_all_nodes_3(s);
      phasemesh::pin_selected_elements_3(s, coverage);
      CHECK(phasemesh::pinned_nodes_3(s).size() == count);
    }
  }
  // PinTest222: a 2x2x2 moderate grid on a 10^3 microstructure.
  Label_volume_3 one(10, 10, 10, std::vector<std::uint32_t>(1000, 0));
  Skeleton_3<K> small;
  phasemesh::make_grid_skeleton_3(small, one, 2, 2, 2);
  {
    Skeleton_3<K> s = small;
    s.groups().selected_segments = {{11, 23}, {23, 17}};
    phasemesh::pin_selected_segments_3(s);
    CHECK(phasemesh::pinned_nodes_3(s) == std::vector<std::uint32_t>{11, 17, 23});
    phasemesh::invert_pinned_nodes_3(s);
    CHECK(phasemesh::pinned_nodes_3(s).size() == 24);
    phasemesh::unpin_all_nodes_3(s);
    CHECK(phasemesh::pinned_nodes_3(s).empty());
  }
  {
    Skeleton_3<K> s = small;
    s.groups().selected_faces = {{24, 15, 21}, {15, 12, 21}, {12, 15, 3}, {15, 6, 3}, {7, 6, 15},
                                 {16, 7, 15},  {25, 16, 15}, {15, 24, 25}, {21, 12, 9}, {12, 3, 9}};
    const std::pair<phasemesh::Pin_coverage_3, std::vector<std::uint32_t>> expected[] = {
        {phasemesh::Pin_coverage_3::all, {3, 6, 7, 9, 12, 15, 16, 21, 24, 25}},
        {phasemesh::Pin_coverage_3::exterior, {3, 6, 7, 9, 16, 21, 24, 25}},
        {phasemesh::Pin_coverage_3::interior, {12, 15}}};
    for (const auto& [coverage, nodes] : expected) {
      phasemesh::unpin_all_nodes_3(s);
      phasemesh::pin_selected_faces_3(s, coverage);
      CHECK(phasemesh::pinned_nodes_3(s) == nodes);
    }
    s.groups().selected_nodes = {10};
    phasemesh::unpin_all_nodes_3(s);
    phasemesh::pin_selected_nodes_3(s);
    CHECK(phasemesh::pinned_nodes_3(s) == std::vector<std::uint32_t>{10});
    phasemesh::pin_selected_nodes_3(s, false);
    CHECK(phasemesh::pinned_nodes_3(s).empty());
    CHECK_THROWS_AS(phasemesh::pin_nodes_3(s, {3, 27}), phasemesh::Invalid_parameter);
    CHECK(phasemesh::pinned_nodes_3(s).empty()); // nothing pinned when one index is bad
  }
  // Pinned nodes never move; Refine keeps them pinned.
  {
    Skeleton_3<K> s = grid;
    phasemesh::pin_internal_boundary_nodes_3(s, runs);
    const Skeleton_3<K> before = s;
    phasemesh::anneal_3(s, runs, phasemesh::parameters::iteration_control(phasemesh::Iteration_control::fixed(2)));
    for (std::uint32_t n : phasemesh::pinned_nodes_3(before)) CHECK(s.point(n) == before.point(n));
    phasemesh::refine_3(s, runs);
    CHECK(phasemesh::pinned_nodes_3(s) == phasemesh::pinned_nodes_3(before));
  }
}

TEMPLATE_TEST_CASE("3D Fix Illegal: illegal tetrahedra made legal again, pinned nodes kept", "[fix3][errors]",
                   PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  using Point = typename K::Point_3;
  Label_volume_3 one(6, 6, 6, std::vector<std::uint32_t>(216, 0));
  Skeleton_3<K> grid;
  phasemesh::make_grid_skeleton_3(grid, one, 3, 3, 3);
  auto illegal_count = [](const Skeleton_3<K>& s) {
    std::size_t n = 0;
    for (const auto& t : s.elements())
      n += phasemesh::is_illegal_tetrahedron(s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3]));
    return n;
  };
  // Push interior nodes through their neighbours: inverted elements.
  Skeleton_3<K> s = grid;
  std::vector<std::uint32_t> interior;
  for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n)
    if (s.mobility(n) == 0) interior.push_back(n);
  REQUIRE(interior.size() == 8);
  s.move_node(interior[0], Point(s.point(interior[0]).x() + 2.5, s.point(interior[0]).y(), s.point(interior[0]).z()));
  s.move_node(interior[7], Point(s.point(interior[7]).x(), s.point(interior[7]).y() - 2.2, s.point(interior[7]).z()));
  const std::size_t before = illegal_count(s);
  REQUIRE(before > 0);
  CHECK(!phasemesh::check_skeleton_3(s)); // inverted elements: not even a skeleton
  Skeleton_3<K> pinned = s;
  const Skeleton_3<K> broken = s;
  const auto report = phasemesh::fix_illegal_3(s);
  CHECK(report.illegal_before == before);
  CHECK(report.remaining == 0);
  CHECK(report.moves > 0);
  CHECK(illegal_count(s) == 0);
  CHECK(phasemesh::check_skeleton_3(s).problem == "");
  CHECK(s.elements() == broken.elements());
  // The same seed, the same result.
  Skeleton_3<K> again = broken;
  phasemesh::fix_illegal_3(again);
  for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n) CHECK(again.point(n) == s.point(n));
  // Pinned nodes stay; a throwing visitor leaves the skeleton as it was.
  for (std::uint32_t n = 0; n < pinned.number_of_nodes(); ++n)
    if (n != interior[0] && n != interior[7]) pinned.set_pinned(n, true);
  phasemesh::fix_illegal_3(pinned);
  for (std::uint32_t n = 0; n < pinned.number_of_nodes(); ++n)
    if (pinned.pinned(n)) CHECK(pinned.point(n) == broken.point(n));
  struct Throwing : phasemesh::Modifier_visitor {
    void progress(const char*, std::size_t, std::size_t) { throw std::runtime_error("stop"); }
  };
  Skeleton_3<K> t = broken;
  CHECK_THROWS_AS(phasemesh::fix_illegal_3(t, phasemesh::parameters::visitor(Throwing{})), std::runtime_error);
  for (std::uint32_t n = 0; n < t.number_of_nodes(); ++n) CHECK(t.point(n) == broken.point(n));
  // A legal skeleton is left as it is.
  Skeleton_3<K> legal = grid;
  const auto none = phasemesh::fix_illegal_3(legal);
  CHECK(none.illegal_before == 0);
  CHECK(none.passes == 0);
}

TEMPLATE_TEST_CASE("3D Snap Nodes: targets, pins, fixed coordinates, refusals and the strong guarantee", "[snap3][mover3][errors]",
                   phasemesh_test::Epick, phasemesh_test::Cartesian) {
  using K = TestType;
  namespace np = phasemesh::parameters;
  using T = phasemesh::Node_targets_3;
  const Label_volume_3 volume = five_colour_volume();
  const phasemesh::Voxel_runs_3 runs(volume);
  Skeleton_3<K> base;
  phasemesh::make_grid_skeleton_3(base, volume, 4, 4, 4);
  for (std::uint32_t v = 0; v < base.number_of_nodes(); v += 5) base.set_pinned(v, true);
  for (std::uint32_t e = 0; e < base.number_of_elements(); e += 3) base.groups().selected_elements.push_back(e);
  for (const T& targets : {T::all_nodes(), T::heterogeneous_elements(0.8), T::selected_elements()}) {
    Skeleton_3<K> s = base, again = base;
    // At alpha 1, as OOF3D's test (at the default 0.3 no snap pays on a grid).
    const auto report = phasemesh::snap_nodes_3(s, runs, np::node_targets(targets).alpha(1.0).random_seed(3));
    phasemesh::snap_nodes_3(again, runs, np::node_targets(targets).alpha(1.0).random_seed(3));
    CHECK(report.applied > 0);
    CHECK(report.energy_after < report.energy_before);
    REQUIRE(phasemesh::check_skeleton_3(s).problem == "");
    std::size_t moved = 0;
    for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) {
      const auto &p = s.point(v), &q = base.point(v);
      CHECK(again.point(v) == p);
      moved += p != q;
      if (base.pinned(v)) CHECK(p == q);
      const auto m = base.mobility(v);
      if (m & 1) CHECK(p.x() == q.x());
      if (m & 2) CHECK(p.y() == q.y());
      if (m & 4) CHECK(p.z() == q.z());
    }
    CHECK(moved > 0);
    CHECK(moved <= report.nodes_snapped); // a node moves only when it is snapped
  }
  Skeleton_3<K> s = base;
  CHECK_THROWS_AS(phasemesh::snap_nodes_3(s, runs, np::node_targets(T::node_group("x"))), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::snap_nodes_3(s, runs, np::alpha(2.0)), phasemesh::Invalid_parameter);
  struct Throwing : phasemesh::Modifier_visitor {
    void progress(const char*, std::size_t, std::size_t) { throw std::runtime_error("stop"); }
  };
  CHECK_THROWS_AS(phasemesh::snap_nodes_3(s, runs, np::visitor(Throwing{})), std::runtime_error);
  for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) CHECK(s.point(v) == base.point(v));
}

namespace {

namespace np = phasemesh::parameters;

const std::vector<std::string> auto_3_steps = {"grid",        "refine", "refine", "snap refine",
                                               "rationalize", "pin",    "smooth", "unpin"};

struct Counting_auto_visitor : phasemesh::Auto_skeleton_visitor {
  std::vector<std::string>* steps;
  std::size_t* modifiers;
  void started(const char*) { ++*modifiers; }
  template <class Mesh>
  void step(const phasemesh::Auto_step& s, const Mesh& mesh) {
    CHECK(s.elements == mesh.number_of_elements());
    CHECK((s.homogeneity_index > 0 && s.homogeneity_index <= 1));
    steps->push_back(s.name);
  }
};

/// Checks that every element's category, homogeneity (as measured afresh)
/// and shape energy are written.
template <class K>
void check_element_measures(const Skeleton_3<K>& s, const phasemesh::Voxel_runs_3& runs) {
  for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
    const auto& t = s.element(e);
    const auto h = phasemesh::homogeneity_3(runs, s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3]));
    CHECK(s.category(e) == h.category);
    CHECK(std::abs(s.homogeneity(e) - h.homogeneity) <= 1e-12);
    CHECK(!std::isnan(s.shape_energy(e)));
  }
}

/// Throws after the rationalize step.
struct Throwing_auto_visitor : phasemesh::Auto_skeleton_visitor {
  template <class Mesh>
  void step(const phasemesh::Auto_step& s, const Mesh&) {
    if (s.name == "rationalize") throw std::runtime_error("stop");
  }
};

} // namespace

TEMPLATE_TEST_CASE("auto_skeleton_3: 5color and bluegreen to a homogeneity index of 0.95, no illegal tetrahedron",
                   "[auto3]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  struct Case {
    const char* volume;
    double minscale; // 0: the default
    std::array<std::size_t, 3> grid;
    std::size_t refinements;
  };
  // The default scales: 4 and 1 voxels (the floors), two bisections. Under
  // Epeck (exact category volumes, 15 s for bluegreen at the defaults) one
  // bisection, on bluegreen.
  std::vector<Case> cases = {{"oof3d/categories_bluegreen_3a387c3334.json", 0, {3, 3, 3}, 2},
                             {"oof3d/5color_stack.tif", 0, {5, 5, 5}, 2}};
  if (exact) cases = {{"oof3d/categories_bluegreen_3a387c3334.json", 2, {3, 3, 3}, 1}};
  for (const auto& c : cases) {
    INFO(c.volume);
    const Label_volume_3 volume = phasemesh::read_label_volume_3(bundled(c.volume));
    const phasemesh::Voxel_runs_3 runs(volume);
    Skeleton_3<K> s;
    std::vector<std::string> steps;
    std::size_t modifiers = 0;
    const auto visitor = np::visitor(Counting_auto_visitor{{}, &steps, &modifiers});
    const auto report = c.minscale > 0 ? phasemesh::auto_skeleton_3(s, runs, visitor.minscale(c.minscale))
                                       : phasemesh::auto_skeleton_3(s, runs, visitor);
    REQUIRE(phasemesh::check_skeleton_3(s).problem == "");
    CHECK(report.grid == c.grid);
    CHECK(report.refinements == c.refinements);
    std::vector<std::string> expected = auto_3_steps;
    if (c.refinements == 1) expected.erase(expected.begin() + 1);
    CHECK(steps == expected);
    CHECK(modifiers == c.refinements + 1 + 2 + 1); // refine, snap refine, rationalize twice, smooth
    const auto fresh = phasemesh::skeleton_statistics_3(s, runs);
    CHECK(report.statistics.illegal == 0);
    CHECK(fresh.illegal == 0);
    CHECK(report.statistics.homogeneity_index >= 0.95);
    CHECK(std::abs(fresh.homogeneity_index - report.statistics.homogeneity_index) <= 1e-12);
    CHECK(report.statistics.elements == s.number_of_elements());
    // every element's measures written, nothing left pinned
    check_element_measures(s, runs);
    CHECK(phasemesh::pinned_nodes_3(s).empty());
    if (exact) continue;
    // the same seed, the same skeleton (and no visitor: the same result)
    Skeleton_3<K> again;
    phasemesh::auto_skeleton_3(again, volume);
    CHECK(again.elements() == s.elements());
    bool same_points = again.number_of_nodes() == s.number_of_nodes();
    for (std::uint32_t n = 0; same_points && n < s.number_of_nodes(); ++n) same_points = again.point(n) == s.point(n);
    CHECK(same_points);
  }
}

TEST_CASE("auto_skeleton_3: units, step switches, refusals and the strong guarantee", "[auto3][errors]") {
  using K = phasemesh_test::Epick;
  using phasemesh::Length_unit_3;
  Label_volume_3 volume = phasemesh::read_label_volume_3(bundled("oof3d/5color_stack.tif"));
  const phasemesh::Voxel_runs_3 runs(volume);
  Skeleton_3<K> voxel, fractional, physical;
  phasemesh::auto_skeleton_3(voxel, runs, np::maxscale(4.0).minscale(1.0));
  phasemesh::auto_skeleton_3(fractional, runs, np::maxscale(0.2).minscale(0.05).units(Length_unit_3::fractional));
  CHECK(fractional.elements() == voxel.elements());
  volume.set_physical_size(40, 40, 40);
  const phasemesh::Voxel_runs_3 doubled(volume);
  const auto report =
      phasemesh::auto_skeleton_3(physical, doubled, np::maxscale(8.0).minscale(2.0).units(Length_unit_3::physical));
  CHECK(report.grid == std::array<std::size_t, 3>{5, 5, 5});
  CHECK(physical.elements() == voxel.elements());
  // Steps switched off: grid and refinements alone, measures still written.
  phasemesh::Auto_steps_3 none;
  none.snap_refine = false;
  none.rationalize_iterations = 0;
  none.pin_internal_boundary_nodes = false;
  none.smooth = false;
  Skeleton_3<K> bare;
  std::vector<std::string> steps;
  std::size_t modifiers = 0;
  phasemesh::auto_skeleton_3(bare, runs, np::auto_steps(none).visitor(Counting_auto_visitor{{}, &steps, &modifiers}));
  CHECK(steps == std::vector<std::string>{"grid", "refine", "refine"});
  Skeleton_3<K> by_hand;
  phasemesh::make_grid_skeleton_3(by_hand, runs, 5, 5, 5);
  for (int k = 0; k < 2; ++k)
    phasemesh::refine_3(by_hand, runs,
                        np::refinement_targets(phasemesh::Refinement_targets_3::heterogeneous_elements(0.9)).alpha(0.8));
  CHECK(bare.elements() == by_hand.elements());
  for (std::uint32_t e = 0; e < bare.number_of_elements(); ++e) CHECK(!std::isnan(bare.shape_energy(e)));
  // Refusals leave the skeleton as it was.
  const auto before = voxel.elements();
  auto refused = [&](auto&& call) {
    CHECK_THROWS_AS(call(), phasemesh::Invalid_parameter);
    CHECK(voxel.elements() == before);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  refused([&] { phasemesh::auto_skeleton_3(voxel, runs, np::maxscale(nan)); });
  refused([&] { phasemesh::auto_skeleton_3(voxel, runs, np::maxscale(2.0).minscale(3.0)); });
  refused([&] { phasemesh::auto_skeleton_3(voxel, runs, np::maxscale(4.0).minscale(0.05)); }); // below 1/16 voxel
  refused([&] { phasemesh::auto_skeleton_3(voxel, runs, np::threshold(0.0)); });
  refused([&] { phasemesh::auto_skeleton_3(voxel, runs, np::threshold(1.5)); });
  refused([&] { phasemesh::auto_skeleton_3(voxel, runs, np::maxscale(1e-4).minscale(1e-4).units(Length_unit_3::fractional)); });
  for (int bad = 0; bad < 4; ++bad) {
    phasemesh::Auto_steps_3 steps_bad;
    if (bad == 0) steps_bad.refine_alpha = 2;
    if (bad == 1) steps_bad.snap_min_distance = -1;
    if (bad == 2) steps_bad.rationalize_criterion = phasemesh::Acceptance_criterion::limited_average_energy(0.3, 0.5, 0.5);
    if (bad == 3) steps_bad.arrangement = phasemesh::Arrangement::liberal;
    refused([&] { phasemesh::auto_skeleton_3(voxel, runs, np::auto_steps(steps_bad)); });
  }
  // A visitor that throws in the middle leaves it as it was too.
  CHECK_THROWS_AS(phasemesh::auto_skeleton_3(voxel, runs, np::visitor(Throwing_auto_visitor{})), std::runtime_error);
  CHECK(voxel.elements() == before);
}

TEST_CASE("3D cut planes: the voxels' colours with the sections drawn over them", "[png][io][auto3]") {
  using K = phasemesh_test::Epick;
  const Label_volume_3 volume = phasemesh::read_label_volume_3(bundled("oof3d/5color_stack.tif"));
  Skeleton_3<K> s;
  phasemesh::make_grid_skeleton_3(s, volume, 2, 2, 2);
  phasemesh::Cut_planes_options options;
  options.panel_px = 100;
  options.position = {0.5, 0.25, 0.8};
  std::ostringstream png;
  phasemesh::write_cut_planes_png(png, s, volume, options);
  const std::string path = "test_cut_planes.png";
  { std::ofstream(path, std::ios::binary) << png.str(); }
  const phasemesh::Label_image picture = phasemesh::read_label_image(path);
  std::remove(path.c_str());
  REQUIRE(picture.width() == 3 * 100 + 2 * 10);
  REQUIRE(picture.height() == 100);
  std::vector<std::uint32_t> colours;
  for (const auto& name : volume.category_names()) colours.push_back(std::uint32_t(std::stoul(name.substr(1), nullptr, 16)));
  // Every pixel is its voxel's colour or a black line; the gaps are white.
  const int normal[3] = {2, 1, 0}, right[3] = {0, 0, 1}, up[3] = {1, 2, 2};
  std::size_t lines = 0, voxels = 0;
  for (int p = 0; p < 3; ++p)
    for (std::size_t y = 0; y < 100; ++y)
      for (std::size_t x = 0; x < 100; ++x) {
        std::array<std::size_t, 3> index{};
        index[normal[p]] = std::min<std::size_t>(19, std::size_t(options.position[normal[p]] * 20));
        index[right[p]] = std::size_t((double(x) + 0.5) / 5);
        index[up[p]] = std::size_t((100 - (double(y) + 0.5)) / 5);
        const std::uint32_t got =
            picture.category_colours()[picture.category(110 * std::size_t(p) + x, picture.height() - 1 - y)];
        const std::uint32_t want = colours[volume.category(index[0], index[1], index[2])];
        if (got == want) ++voxels;
        else if (got == 0x000000) ++lines;
        else FAIL_CHECK("panel " << p << " pixel " << x << "," << y);
      }
  CHECK(lines > 3 * 4 * 100); // at least the cubes' sides
  CHECK(voxels > 3 * 100 * 100 * 8 / 10);
  for (std::size_t y = 0; y < 100; ++y)
    CHECK(picture.category_colours()[picture.category(105, y)] == 0xffffff);
  options.panel_px = 8;
  CHECK_THROWS_AS(phasemesh::write_cut_planes_png(png, s, volume, options), phasemesh::Invalid_parameter);
  options.panel_px = 100;
  options.position[0] = 1.5;
  CHECK_THROWS_AS(phasemesh::write_cut_planes_png(png, s, volume, options), phasemesh::Invalid_parameter);
}

namespace {

/// A volume of three phases: a matrix, two thin tilted films two voxels
/// thick, and specks of one to three voxels (the mesh3d acceptance's kind).
Label_volume_3 films_and_specks(std::size_t n, unsigned seed) {
  std::vector<std::uint32_t> voxels(n * n * n, 0);
  const double films[2][4] = {{0.1, 0.2, 1.0, 0.35}, {0.3, -0.1, 1.0, 0.75}};
  for (const auto& f : films) {
    const double length = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < n; ++i) {
          const double s = (f[0] * (double(i) + 0.5) + f[1] * (double(j) + 0.5) + f[2] * (double(k) + 0.5)) / length -
                           f[3] * double(n);
          if (std::abs(s) <= 1.0) voxels[i + n * (j + n * k)] = 1;
        }
  }
  std::mt19937 random(seed);
  for (std::size_t s = 0; s < std::max<std::size_t>(1, n * n * n / 2000); ++s) {
    const std::size_t size = 1 + random() % 3;
    const std::size_t i = random() % (n - size + 1), j = random() % (n - size + 1), k = random() % (n - size + 1);
    for (std::size_t dk = 0; dk < size; ++dk)
      for (std::size_t dj = 0; dj < size; ++dj)
        for (std::size_t di = 0; di < size; ++di) voxels[i + di + n * (j + dj + n * (k + dk))] = 2;
  }
  return Label_volume_3(n, n, n, voxels);
}

/// Records a modifier visitor's calls.
struct Recording_visitor : phasemesh::Modifier_visitor {
  std::vector<std::string>* calls;
  explicit Recording_visitor(std::vector<std::string>* c) : calls(c) {}
  void started(const char* m) { calls->push_back(std::string("started ") + m); }
  void finished(const char* m) { calls->push_back(std::string("finished ") + m); }
};

/// Checks a mesh of mesh_volume_3: valid, the target reached, the floor
/// kept, the measures written.
template <class K>
void check_volume_mesh(const Skeleton_3<K>& s, const phasemesh::Voxel_runs_3& runs, double target, double floor) {
  REQUIRE(phasemesh::check_skeleton_3(s).problem == "");
  const auto fresh = phasemesh::skeleton_statistics_3(s, runs);
  CHECK(fresh.illegal == 0);
  CHECK(fresh.homogeneity_index >= target);
  CHECK(fresh.min_dihedral_deg >= floor);
  check_element_measures(s, runs);
  CHECK(s.groups().face_boundaries.size() == 6);
}

} // namespace

TEMPLATE_TEST_CASE("mesh_volume_3: the homogeneity target, dihedral angles 45-120 degrees by bisection, 10-170 with the moves",
                   "[mesh3]", PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  struct Case {
    std::string name;
    Label_volume_3 volume;
  };
  std::vector<Case> cases;
  cases.push_back({"bluegreen", phasemesh::read_label_volume_3(bundled("oof3d/categories_bluegreen_3a387c3334.json"))});
  if (!exact && !sanitized_build) {
    cases.push_back({"5color", phasemesh::read_label_volume_3(bundled("oof3d/5color_stack.tif"))});
    cases.push_back({"films and specks 32^3", films_and_specks(32, 5)});
  }
  for (const auto& c : cases) {
    const phasemesh::Voxel_runs_3 runs(c.volume);
    for (double target : {0.95, 0.98}) {
      INFO(c.name << " at " << target);
      // Bisection alone: the Kuhn shapes, 45-120 degrees.
      Skeleton_3<K> bisected;
      const auto report = phasemesh::mesh_volume_3(bisected, runs, np::homogeneity(target).move_nodes(false));
      check_volume_mesh(bisected, runs, target, 45.0 - 1e-9);
      CHECK(report.statistics.max_dihedral_deg <= 120 + 1e-9);
      CHECK(report.statistics.elements == bisected.number_of_elements());
      CHECK(report.grids_tried >= 1);
      // With the node moves (the default): the floor of 10 degrees, and
      // never more tetrahedra.
      Skeleton_3<K> s;
      const auto moved = phasemesh::mesh_volume_3(s, runs, np::homogeneity(target));
      check_volume_mesh(s, runs, target, 10.0);
      CHECK(moved.statistics.max_dihedral_deg <= 170 + 1e-9);
      CHECK(s.number_of_elements() <= bisected.number_of_elements());
      // the same mesh again (the method has no random step)
      Skeleton_3<K> again;
      phasemesh::mesh_volume_3(again, c.volume, np::homogeneity(target));
      CHECK(again.elements() == s.elements());
    }
  }
}

TEST_CASE("mesh_volume_3: the numbers of doc/mesh_volume_3.md, the size bound, refusals and the strong guarantee",
          "[mesh3][errors]") {
  using K = phasemesh_test::Epick;
  const Label_volume_3 five = phasemesh::read_label_volume_3(bundled("oof3d/5color_stack.tif"));
  const phasemesh::Voxel_runs_3 runs(five);
  Skeleton_3<K> s;
  // 5color at 0.98: the aligned grid of 4-voxel cubes, 14,738 tetrahedra
  // by bisection alone, 12,894 with the moves
  auto report = phasemesh::mesh_volume_3(s, runs, np::move_nodes(false));
  CHECK(report.aligned);
  CHECK(report.grid == std::array<std::size_t, 3>{5, 5, 5});
  CHECK(s.number_of_elements() == 14738);
  check_volume_mesh(s, runs, 0.98, 45.0 - 1e-9);
  report = phasemesh::mesh_volume_3(s, runs);
  CHECK(report.aligned);
  CHECK(s.number_of_elements() == 12894);
  check_volume_mesh(s, runs, 0.98, 10.0);
  // the size bound: no edge longer than 3 voxels, by bisection alone and
  // with the moves
  auto longest_edge = [](const Skeleton_3<K>& m) {
    double longest = 0;
    for (const auto& t : m.elements())
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          longest = std::max(longest, std::sqrt(CGAL::to_double(CGAL::squared_distance(m.point(t[a]), m.point(t[b])))));
    return longest;
  };
  Skeleton_3<K> bounded;
  phasemesh::mesh_volume_3(bounded, runs, np::max_size(3.0));
  CHECK(longest_edge(bounded) <= 3.0 + 1e-12);
  check_volume_mesh(bounded, runs, 0.98, 10.0);
  phasemesh::mesh_volume_3(bounded, runs, np::max_size(3.0).move_nodes(false));
  CHECK(longest_edge(bounded) <= 3.0 + 1e-12);
  check_volume_mesh(bounded, runs, 0.98, 45.0 - 1e-9);
  // fractional units: 0.15 of the 20-voxel side is 3 voxels
  Skeleton_3<K> fractional;
  phasemesh::mesh_volume_3(fractional, runs,
                           np::max_size(0.15).units(phasemesh::Length_unit_3::fractional).move_nodes(false));
  CHECK(fractional.elements() == bounded.elements());
  // a visitor hears every grid tried
  std::vector<std::string> calls;
  phasemesh::mesh_volume_3(fractional, runs, np::visitor(Recording_visitor{&calls}));
  CHECK(std::count(calls.begin(), calls.end(), "started mesh_volume_3") == long(report.grids_tried));
  // refusals leave the skeleton as it was
  const auto before = s.elements();
  auto refused = [&](auto&& call) {
    CHECK_THROWS_AS(call(), phasemesh::Invalid_parameter);
    CHECK(s.elements() == before);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  refused([&] { phasemesh::mesh_volume_3(s, runs, np::homogeneity(0.0)); });
  refused([&] { phasemesh::mesh_volume_3(s, runs, np::homogeneity(1.5)); });
  refused([&] { phasemesh::mesh_volume_3(s, runs, np::homogeneity(nan)); });
  refused([&] { phasemesh::mesh_volume_3(s, runs, np::min_dihedral(50.0)); });
  refused([&] { phasemesh::mesh_volume_3(s, runs, np::max_size(0.0)); });
  refused([&] { phasemesh::mesh_volume_3(s, runs, np::max_size(nan)); });
  refused([&] { phasemesh::mesh_volume_3(s, runs, np::max_size(0.1)); }); // below sqrt(3)/8 voxel
  // Voxels 1 x 1 x 5 in an 8 x 8 x 5 box: the aligned grid's boxes are flat
  // and the coarse one's 4 x 4 x 5; the floor holds at 10 degrees, not at 44.
  Label_volume_3 flat(8, 8, 1, std::vector<std::uint32_t>(64, 0));
  flat.set_physical_size(8, 8, 5);
  Skeleton_3<K> anisotropic;
  const auto flat_report = phasemesh::mesh_volume_3(anisotropic, flat);
  CHECK(!flat_report.aligned);
  CHECK(flat_report.statistics.min_dihedral_deg >= 10);
  CHECK(flat_report.statistics.min_dihedral_deg < 44);
  refused([&] { phasemesh::mesh_volume_3(s, flat, np::min_dihedral(44.0)); });
}

TEMPLATE_TEST_CASE("mesh_volume_3 on random volumes: valid, on target, above the floor", "[mesh3][random3]",
                   PHASEMESH_TEST_KERNELS) {
  using K = TestType;
  constexpr bool exact = CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
  std::size_t cases = sanitized_build ? (exact ? 2 : 10) : exact ? 5 : 100;
  if (const char* n = std::getenv("PHASEMESH_LONG_TESTS")) cases = std::max<std::size_t>(1, std::size_t(std::atol(n)) / 10);
  for (std::size_t c = 0; c < cases; ++c) {
    INFO("case " << c);
    std::mt19937 random(unsigned(5000 + c));
    auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
    const std::size_t nx = std::size_t(uniform(1, 12)), ny = std::size_t(uniform(1, 12)), nz = std::size_t(uniform(1, 12));
    const int categories = uniform(1, 4);
    std::vector<std::uint32_t> voxels(nx * ny * nz);
    for (auto& v : voxels) v = std::uint32_t(uniform(0, 5) < 4 ? 0 : uniform(0, categories - 1));
    Label_volume_3 volume(nx, ny, nz, voxels);
    // near-cubic voxels (the angle floor depends on their aspect)
    volume.set_physical_size(double(nx) * (1 + 0.1 * uniform(0, 3)), double(ny), double(nz) * (1 + 0.1 * uniform(0, 3)));
    const phasemesh::Voxel_runs_3 runs(volume);
    const double target = std::vector<double>{0.8, 0.9, 0.95, 0.98, 1.0}[std::size_t(uniform(0, 4))];
    Skeleton_3<K> s;
    const bool moves = uniform(0, 3) != 0;
    if (uniform(0, 1)) phasemesh::mesh_volume_3(s, runs, np::homogeneity(target).max_size(double(uniform(2, 12))).move_nodes(moves));
    else phasemesh::mesh_volume_3(s, runs, np::homogeneity(target).move_nodes(moves));
    check_volume_mesh(s, runs, target - 1e-12, 10.0);
    CHECK(phasemesh::skeleton_statistics_3(s).homogeneity_index >= target - 1e-12);
  }
}
