// test/test_element_geometry.cpp -- exact category areas, homogeneity, energies
// and skeleton statistics (OOF2 CHK2 and the derived per-element tables), over
// Epick, Epeck and Simple_cartesian<double>.
#include "brute_force.h"
#include "test_support.h"

#include <phasemesh/category_areas.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/energy.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/homogeneity.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/skeleton_statistics.h>
#include <phasemesh/transition_points.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;
using phasemesh::Category_runs;
using phasemesh::Label_image;

namespace {

template <class K>
constexpr bool is_exact() {
  return CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value;
}

template <class FT>
void check_close(const FT& value, double expected, double tolerance) {
  CHECK(std::abs(CGAL::to_double(value) - expected) <= tolerance * (std::max)(1.0, std::abs(expected)));
}

struct Csv_row {
  double area;
  bool illegal;
  double homogeneity;
  int category;
  double shape_energy; // NaN when empty
};

std::vector<Csv_row> read_derived(const std::string& name) {
  std::ifstream in(test_data("oof2-reference/derived/" + name + "_elements.csv"));
  std::string line;
  std::getline(in, line); // header
  std::vector<Csv_row> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (cells.size() == 6) cells.push_back("");
    Csv_row r;
    r.area = std::stod(cells[2]);
    r.illegal = cells[3] == "1";
    r.homogeneity = std::stod(cells[4]);
    r.category = std::stoi(cells[5]);
    r.shape_energy = cells[6].empty() ? NAN : std::stod(cells[6]);
    rows.push_back(r);
  }
  return rows;
}

} // namespace

TEMPLATE_TEST_CASE("CHK2: every checkerboard triangle is exactly half and half", "[homogeneity][oof2][chk2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  using FT = typename TestType::FT;
  Label_image image = phasemesh::read_label_image(bundled("checkerboard.pgm"));
  image.set_physical_size(10, 20);
  const Category_runs runs(image);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(image), 3, 3,
                                params::element_shape(phasemesh::Element_shape::triangle)
                                    .arrangement(phasemesh::Arrangement::moderate));
  REQUIRE(mesh.number_of_faces() == 18);
  for (auto f : mesh.faces()) {
    const auto h = phasemesh::element_homogeneity(f, mesh, runs);
    const auto areas = phasemesh::element_category_areas(f, mesh, runs);
    if constexpr (is_exact<TestType>()) {
      CHECK(h.homogeneity == FT(1) / FT(2));
      CHECK(areas.area_of(0) == areas.area_of(1));
    } else {
      check_close(h.homogeneity, 0.5, 1e-12);
    }
    CHECK(h.category == 0); // a tie goes to the lowest category
  }
}

TEMPLATE_TEST_CASE("CHK2: homogeneity index 0.95 (GUI test 060001)", "[homogeneity][oof2][chk2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  using FT = typename TestType::FT;
  std::vector<Label_image::Category> categories(100, 0);
  for (std::size_t j = 0; j <= 3; ++j)
    for (std::size_t i = 0; i <= 4; ++i) categories[j * 10 + i] = 1;
  Label_image two(10, 10, categories), one(10, 10);
  two.set_physical_size(1, 1);
  one.set_physical_size(1, 1);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(two), 4, 4);
  const Category_runs runs(two);
  CHECK(std::abs(phasemesh::skeleton_statistics(mesh, runs).homogeneity_index - 0.95) < 1e-12);
  CHECK(phasemesh::skeleton_statistics(mesh, Category_runs(one)).homogeneity_index == 1.0);
  FT exact_index(0);
  for (auto f : mesh.faces())
    exact_index += phasemesh::element_category_areas(f, mesh, runs).total *
                   phasemesh::element_homogeneity(f, mesh, runs).homogeneity;
  if constexpr (is_exact<TestType>()) CHECK(exact_index == FT(95) / FT(100));
  else check_close(exact_index, 0.95, 1e-12);
}

TEMPLATE_TEST_CASE("CHK2: the derived per-element tables of OOF2's skeletons", "[homogeneity][oof2][chk2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const nlohmann::json summary = read_json(test_data("oof2-reference/derived/summary.json"));
  for (const std::string name : {"modbase", "modtriangle", "refine_2", "splitquads", "autoskel",
                                 "illegal_skeleton"}) {
    INFO(name);
    Mesh mesh;
    const auto info = phasemesh::read_skeleton_json(reference_skeleton(name), mesh);
    const Label_image image = name == "illegal_skeleton"
                                  ? [&] {
                                      Label_image one(10, 10);
                                      one.set_physical_size(1, 1);
                                      return one;
                                    }()
                                  : small_label_image(info.domain.width);
    const Category_runs runs(image);
    const std::vector<Csv_row> expected = read_derived(name);
    const std::vector<phasemesh::Element_measure> measured = phasemesh::measure_elements(mesh, runs);
    REQUIRE(measured.size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      INFO("element " << k);
      const auto& e = expected[k];
      const auto& m = measured[k];
      CHECK(std::abs(m.area - e.area) <= 1e-9 * (std::max)(1.0, std::abs(e.area)));
      CHECK(m.illegal == e.illegal);
      CHECK(std::abs(m.homogeneity - e.homogeneity) <= 1e-9);
      CHECK(m.category == e.category);
      if (!e.illegal) CHECK(std::abs(m.shape_energy - e.shape_energy) <= 1e-9);
    }
    const auto s = phasemesh::statistics_of(mesh, measured, info.domain);
    const auto& r = summary[name];
    CHECK(std::abs(s.homogeneity_index - r["homogeneity_index"].get<double>()) <= 1e-9);
    CHECK(s.below_0_9 == r["n_h_lt_0p9"].get<std::size_t>());
    CHECK(std::abs(s.mean_shape_energy - r["mean_shape_energy"].get<double>()) <= 1e-9);
    CHECK(std::abs(s.max_shape_energy - r["max_shape_energy"].get<double>()) <= 1e-9);
    CHECK(s.illegal == r["nillegal"].get<std::size_t>());
    // The mean effective energy at alpha 0.5, through Element_view.
    const phasemesh::Effective_energy energy(0.5);
    double total = 0;
    std::size_t legal = 0;
    for (auto f : mesh.faces()) {
      const auto corners = phasemesh::internal::element_points(f, mesh, get(CGAL::vertex_point, mesh));
      const phasemesh::Element_view<TestType> view(corners.point.data(), corners.size, &runs);
      if (view.illegal()) continue;
      total += energy(view);
      ++legal;
    }
    CHECK(std::abs(total / double(legal) - r["mean_E_alpha0p5"].get<double>()) <= 1e-9);
  }
  // OOF2's CHK2 figures for modbase.
  Mesh modbase;
  phasemesh::read_skeleton_json(reference_skeleton("modbase"), modbase);
  const Category_runs runs(small_label_image(20));
  const auto s = phasemesh::skeleton_statistics(modbase, runs);
  CHECK(std::abs(s.homogeneity_index - 0.8171805556) < 1e-9);
  CHECK(s.below_0_9 == 28);
  std::size_t below_1 = 0;
  for (const auto& m : phasemesh::measure_elements(modbase, runs)) below_1 += m.homogeneity < 1;
  CHECK(below_1 == 40);
}

TEMPLATE_TEST_CASE("category areas equal brute-force clipping on random elements", "[areas][property]",
                   PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  using FT = typename TestType::FT;
  using NT = phasemesh::internal::Exact_value_type<FT>;
  const TestType gt;
  std::mt19937 random(20261213u);
  std::size_t tested = 0, on_lines = 0;
  // Several images: random categories, non-square pixels, 1 to 5 categories.
  for (int image_number = 0; image_number < 20; ++image_number) {
    const std::size_t nx = 3 + random() % 10, ny = 3 + random() % 10, k = 1 + random() % 5;
    std::vector<Label_image::Category> categories(nx * ny);
    for (auto& c : categories) c = Label_image::Category(random() % k);
    // Every other image repeats rows, as upscaled images do (bands of
    // identical rows are measured as one tall row).
    if (image_number % 2 == 1)
      for (std::size_t j = 1; j < ny; ++j)
        if (random() % 3 != 0) std::copy_n(&categories[(j - 1) * nx], nx, &categories[j * nx]);
    Label_image image(nx, ny, categories);
    const double width = double(nx) * (0.5 + double(random() % 4) * 0.25);
    const double height = double(ny) * (0.5 + double(random() % 4) * 0.25);
    image.set_physical_size(width, height);
    const Category_runs runs(image);
    const double dx = width / double(nx), dy = height / double(ny);
    int made = 0;
    while (made < 500) {
      // Corners on a lattice of quarter pixels, so that many lie on pixel
      // lines and pixel corners; with doubles these coordinates are exact.
      auto corner = [&] {
        return Point(double(random() % (4 * nx + 1)) * dx / 4, double(random() % (4 * ny + 1)) * dy / 4);
      };
      std::vector<Point> p;
      const std::size_t n = 3 + random() % 2;
      for (std::size_t c = 0; c < n; ++c) p.push_back(corner());
      if (n == 3 && gt.orientation_2_object()(p[0], p[1], p[2]) == CGAL::RIGHT_TURN) std::swap(p[1], p[2]);
      if (n == 4) {
        const double cx = (CGAL::to_double(p[0].x()) + CGAL::to_double(p[1].x()) + CGAL::to_double(p[2].x()) + CGAL::to_double(p[3].x())) / 4;
        const double cy = (CGAL::to_double(p[0].y()) + CGAL::to_double(p[1].y()) + CGAL::to_double(p[2].y()) + CGAL::to_double(p[3].y())) / 4;
        std::sort(p.begin(), p.end(), [&](const Point& a, const Point& b) {
          return std::atan2(CGAL::to_double(a.y()) - cy, CGAL::to_double(a.x()) - cx) <
                 std::atan2(CGAL::to_double(b.y()) - cy, CGAL::to_double(b.x()) - cx);
        });
      }
      if (phasemesh::is_illegal_polygon(p.data(), p.size(), gt)) continue;
      ++made;
      ++tested;
      for (const Point& q : p) {
        const double u = CGAL::to_double(q.x()) / dx, v = CGAL::to_double(q.y()) / dy;
        on_lines += u == std::floor(u) || v == std::floor(v);
      }
      const auto ours = phasemesh::category_areas(p.data(), p.size(), runs, gt);
      std::vector<Point_nt<NT>> corners;
      for (const Point& q : p)
        corners.push_back({NT(phasemesh::internal::exact_value(q.x())), NT(phasemesh::internal::exact_value(q.y()))});
      const auto reference = brute_force_category_areas<NT>(corners, runs);
      NT sum(0);
      bool same = true;
      for (const auto& [c, a] : reference) {
        const NT mine = phasemesh::internal::exact_value(ours.area_of(c));
        if constexpr (is_exact<TestType>()) same = same && mine == a;
        else same = same && std::abs(mine - a) <= 1e-12 * (std::max)(1.0, double(a));
      }
      for (const auto& [c, a] : ours.areas) {
        same = same && reference.count(c) == 1;
        sum += phasemesh::internal::exact_value(a);
      }
      const NT element_area = shoelace(corners);
      if constexpr (is_exact<TestType>()) same = same && sum == element_area;
      else same = same && std::abs(sum - element_area) <= 1e-12 * (std::max)(1.0, double(element_area));
      if (!same) {
        std::ostringstream s;
        for (const Point& q : p) s << " (" << q << ")";
        FAIL_CHECK("areas differ for the element" << s.str() << " on image " << image_number);
      }
    }
  }
  CHECK(tested == 10000);
  CHECK(on_lines > 5000); // the lattice puts many corners on pixel lines
}

TEMPLATE_TEST_CASE("the modifiers' measured homogeneity answers as the exact one does", "[areas][homogeneity]",
                   PHASEMESH_TEST_KERNELS) {
  // measured_homogeneity filters with doubles under an exact kernel; its
  // category, its H = 1 and its threshold answers must be the exact ones,
  // also on ties (half-and-half elements, H exactly at the threshold).
  using Point = typename TestType::Point_2;
  const TestType gt;
  std::mt19937 random(484u);
  std::size_t tested = 0, ties = 0, at_threshold = 0, homogeneous = 0;
  for (int image_number = 0; image_number < 10; ++image_number) {
    const std::size_t nx = 2 + random() % 6, ny = 2 + random() % 6, k = 2 + random() % 3;
    std::vector<Label_image::Category> categories(nx * ny);
    for (auto& c : categories) c = Label_image::Category(random() % k);
    Label_image image(nx, ny, categories);
    const Category_runs runs(image);
    for (int made = 0; made < 400;) {
      auto corner = [&] { return Point(double(random() % (2 * nx + 1)) / 2, double(random() % (2 * ny + 1)) / 2); };
      std::vector<Point> p{corner(), corner(), corner()};
      if (gt.orientation_2_object()(p[0], p[1], p[2]) == CGAL::RIGHT_TURN) std::swap(p[1], p[2]);
      if (phasemesh::is_illegal_polygon(p.data(), p.size(), gt)) continue;
      ++made;
      ++tested;
      const auto exact = phasemesh::homogeneity(p.data(), p.size(), runs, gt);
      const auto areas = phasemesh::category_areas(p.data(), p.size(), runs, gt);
      const double h = CGAL::to_double(exact.homogeneity);
      const bool one = exact.homogeneity == 1;
      homogeneous += one;
      std::size_t largest = 0;
      for (const auto& [c, a] : areas.areas) largest += a == areas.area_of(std::size_t(exact.category));
      ties += largest > 1;
      for (const double threshold : {-1.0, h, 0.5, 0.75, 0.9}) {
        at_threshold += threshold == h && exact.homogeneity == threshold;
        const auto m = phasemesh::internal::measured_homogeneity(p.data(), p.size(), runs, gt, threshold, true);
        CHECK(m.category == exact.category);
        CHECK(std::abs(m.homogeneity - h) <= 1e-12);
        CHECK(m.homogeneous == one);
        if (threshold >= 0) CHECK(m.below == (exact.homogeneity < threshold));
      }
    }
  }
  CHECK(tested == 4000);
  CHECK(ties > 50);          // half-pixel lattices make many exact ties
  CHECK(at_threshold > 100); // and many H exactly at a double threshold
  CHECK(homogeneous > 100);
}

TEST_CASE("Category_runs::uniform_box, the row bands and for_each_change agree with the pixels", "[areas][runs]") {
  // Images of random rectangles (large uniform areas, so that the 16 x 16
  // block tables answer often) and random boxes, against a pixel-by-pixel check.
  // The last image is 128 wide: two columns per strip of for_each_change, and
  // boxes that reach its 64th strip.
  std::mt19937 random(16u);
  std::size_t uniform = 0, by_blocks = 0, tested = 0, changes = 0, merged = 0;
  for (int image_number = 0; image_number < 13; ++image_number) {
    const std::size_t nx = image_number == 12 ? 128 : 20 + random() % 90, ny = 20 + random() % 90;
    std::vector<Label_image::Category> categories(nx * ny, 0);
    for (int r = 0; r < 6; ++r) {
      const std::size_t x0 = random() % nx, y0 = random() % ny;
      const std::size_t x1 = (std::min)(nx, x0 + 1 + random() % 60), y1 = (std::min)(ny, y0 + 1 + random() % 60);
      const auto c = Label_image::Category(random() % 4);
      for (std::size_t y = y0; y < y1; ++y)
        for (std::size_t x = x0; x < x1; ++x) categories[y * nx + x] = c;
    }
    const Label_image image(nx, ny, categories);
    const Category_runs runs(image);
    for (std::size_t j = 0; j < ny; ++j) {
      const std::size_t first = runs.group_first(j), end = runs.group_end(j);
      REQUIRE(first <= j);
      REQUIRE(j < end);
      for (std::size_t i = 0; i < nx; ++i) {
        REQUIRE(image.category(i, first) == image.category(i, j));
        REQUIRE(image.category(i, end - 1) == image.category(i, j));
      }
      if (end < ny) {
        bool differs = false;
        for (std::size_t i = 0; i < nx; ++i) differs = differs || image.category(i, end) != image.category(i, j);
        REQUIRE(differs);
      }
    }
    for (int b = 0; b < 500; ++b) {
      const std::size_t i0 = random() % nx, j0 = random() % ny;
      const std::size_t i1 = (std::min)(nx - 1, i0 + random() % 40), j1 = (std::min)(ny - 1, j0 + random() % 40);
      bool one = true;
      for (std::size_t j = j0; j <= j1; ++j)
        for (std::size_t i = i0; i <= i1; ++i) one = one && image.category(i, j) == image.category(i0, j0);
      Category_runs::Category c = 99;
      const bool answer = runs.uniform_box(i0, i1, j0, j1, c);
      ++tested;
      CHECK(answer == one);
      if (answer) CHECK(c == image.category(i0, j0));
      uniform += one;
      // The block tables alone answer for boxes inside uniform blocks.
      bool blocks_one = true;
      const std::size_t B = Category_runs::block_size;
      for (std::size_t j = (j0 / B) * B; j < (std::min)(ny, (j1 / B + 1) * B); ++j)
        for (std::size_t i = (i0 / B) * B; i < (std::min)(nx, (i1 / B + 1) * B); ++i)
          blocks_one = blocks_one && image.category(i, j) == image.category(i0, j0);
      by_blocks += blocks_one;
      // for_each_change lists the rows in (j0, j1] that differ from the row
      // below within [i0, i1], in order; and stops when told to.
      std::vector<std::size_t> expected, listed;
      for (std::size_t j = j0 + 1; j <= j1; ++j) {
        bool differs = false;
        for (std::size_t i = i0; i <= i1; ++i) differs = differs || image.category(i, j) != image.category(i, j - 1);
        if (differs) expected.push_back(j);
      }
      runs.for_each_change(j0, j1 + 1, i0, i1, [&](std::size_t j) {
        listed.push_back(j);
        return true;
      });
      CHECK(listed == expected);
      changes += expected.size();
      std::size_t band_starts = 0;
      for (std::size_t j = j0 + 1; j <= j1; ++j) band_starts += runs.group_first(j) == j;
      merged += expected.size() < band_starts;
      if (!expected.empty()) {
        std::size_t calls = 0;
        runs.for_each_change(j0, j1 + 1, i0, i1, [&](std::size_t) { return ++calls < 1; });
        CHECK(calls == 1);
      }
    }
  }
  CHECK(tested == 6500);
  CHECK(uniform > 1000);
  CHECK(by_blocks > 300);
  CHECK(changes > 1000);
  CHECK(merged > 300); // bands that differ only outside the columns count as one
}

TEMPLATE_TEST_CASE("Category_runs from the archetype equals Category_runs from a Label_image",
                   "[areas][archetype]", PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  Label_image image = small_label_image(20);
  const Image_sampling_archetype archetype(image);
  const Category_runs a(archetype), b(image);
  REQUIRE(a.number_of_runs() == b.number_of_runs());
  for (std::size_t j = 0; j < 150; j += 7)
    for (std::size_t i = 0; i < 150; i += 3) CHECK(a.category(i, j) == image.category(i, j));
  const Point p[3] = {Point(1, 1), Point(19, 2), Point(7, 18)};
  const auto x = phasemesh::category_areas(p, 3, a, TestType()), y = phasemesh::category_areas(p, 3, b, TestType());
  CHECK(x.areas == y.areas);
  CHECK_THROWS_AS(phasemesh::category_areas(p, 2, a, TestType()), phasemesh::Invalid_parameter);
  const Point reversed[3] = {p[0], p[2], p[1]};
  CHECK_THROWS_AS(phasemesh::category_areas(reversed, 3, a, TestType()), phasemesh::Invalid_parameter);
  CHECK(phasemesh::homogeneity(reversed, 3, a, TestType()).category == -1);
}

TEMPLATE_TEST_CASE("shape and effective energies follow OOF2", "[energy]", PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  const TestType gt;
  const Point equilateral[3] = {Point(0, 0), Point(2, 0), Point(1, std::sqrt(3.0))};
  const Point right[3] = {Point(0, 0), Point(1, 0), Point(0, 1)};
  const Point square[4] = {Point(0, 0), Point(1, 0), Point(1, 1), Point(0, 1)};
  const Point rectangle[4] = {Point(0, 0), Point(2, 0), Point(2, 1), Point(0, 1)};
  const Point kite[4] = {Point(0, 0), Point(2, 0), Point(3, 3), Point(0, 2)};
  CHECK(std::abs(phasemesh::shape_energy(equilateral, 3, gt)) < 1e-12);
  CHECK(std::abs(phasemesh::shape_energy(right, 3, gt) - (1 - std::sqrt(3.0) / 2)) < 1e-15);
  CHECK(phasemesh::shape_energy(square, 4, gt) == 0.0);
  CHECK(std::abs(phasemesh::shape_energy(rectangle, 4, gt) - 0.2) < 1e-15);
  // kite: q = 1 at corners 0 and 2 (area 2, |.|^2 4 + 4 ... ), by the formula:
  auto q = [](double ax, double ay, double bx, double by, double cx, double cy) {
    const double area = 0.5 * ((bx - ax) * (cy - ay) - (cx - ax) * (by - ay));
    return 4 * area / ((bx - ax) * (bx - ax) + (by - ay) * (by - ay) + (cx - bx) * (cx - bx) + (cy - by) * (cy - by));
  };
  const double qs[4] = {q(0, 2, 0, 0, 2, 0), q(0, 0, 2, 0, 3, 3), q(2, 0, 3, 3, 0, 2), q(3, 3, 0, 2, 0, 0)};
  const std::size_t m = std::min_element(qs, qs + 4) - qs;
  CHECK(std::abs(phasemesh::shape_energy(kite, 4, gt) -
                 (1 - ((1 - 1e-5) * qs[m] + 1e-5 * qs[(m + 2) % 4]))) < 1e-12);

  Label_image image(4, 4);
  image.set_physical_size(1, 1);
  const Category_runs runs(image);
  const phasemesh::Element_view<TestType> with_image(right, 3, &runs, gt);
  const phasemesh::Element_view<TestType> without_image(right, 3, nullptr, gt);
  CHECK(phasemesh::Effective_energy(0.0)(without_image) == phasemesh::Shape_energy()(without_image));
  CHECK_THROWS_AS(phasemesh::Effective_energy(0.5)(without_image), phasemesh::Invalid_parameter);
  CHECK(phasemesh::Homogeneity_energy()(with_image) == 0.0);
  CHECK(std::abs(phasemesh::Effective_energy(0.25)(with_image) - 0.75 * (1 - std::sqrt(3.0) / 2)) < 1e-15);
  CHECK(phasemesh::Effective_energy(1.0)(with_image) == 0.0);
  CHECK(phasemesh::Effective_energy().alpha() == 0.3);
  for (double bad : {-0.1, 1.5, double(NAN)}) CHECK_THROWS_AS(phasemesh::Effective_energy(bad), phasemesh::Invalid_parameter);
}

namespace {

// Epeck points with the histories a skeleton gives them: leaves from doubles
// and from exact thirds and sevenths, midpoints (lazy expressions whose
// intervals are not points), and coordinates that equal another point's
// exactly while their intervals differ. The same seed gives the same points.
std::vector<Epeck::Point_2> lazy_points(unsigned seed) {
  using FT = Epeck::FT;
  using Point = Epeck::Point_2;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> small(1, 20);
  std::vector<Point> p;
  for (int k = 0; k < 12; ++k) {
    p.emplace_back(FT(small(rng)) / FT(3), FT(small(rng)) / FT(7));
    p.emplace_back(0.25 * small(rng), 0.1 * small(rng));
  }
  for (int k = 0; k < 24; ++k) {
    const Point a = p[std::size_t(small(rng)) % p.size()];
    const Point b = p[std::size_t(small(rng)) % p.size()];
    p.emplace_back((a.x() + b.x()) / FT(2), (a.y() + b.y()) / FT(2));
    // x equals b.x() exactly (a third of it plus two thirds), as another expression
    p.emplace_back(FT(1) / FT(3) * b.x() + FT(2) / FT(3) * b.x(), a.y());
  }
  return p;
}

// The elements of lazy_points(seed): axis-parallel rectangles and right
// triangles (equal corner qualities whose intervals overlap) and general
// convex quadrilaterals and triangles, all counter-clockwise.
std::vector<std::vector<std::size_t>> lazy_elements(std::size_t points) {
  std::vector<std::vector<std::size_t>> e;
  for (std::size_t a = 0; a + 3 < points; a += 3) e.push_back({a, a + 1, a + 2});
  for (std::size_t a = 0; a + 4 < points; a += 4) e.push_back({a, a + 1, a + 2, a + 3});
  return e;
}

} // namespace

TEST_CASE("under Epeck, doubles read from the interval approximations are CGAL::to_double's", "[energy][epeck]") {
  using FT = Epeck::FT;
  using Point = Epeck::Point_2;
  const Epeck gt;
  for (unsigned seed = 0; seed < 20; ++seed) {
    // The same points twice: copy a is read through phasemesh's interval
    // paths, copy b through CGAL's lazy expressions, in the same order, so
    // that both see the same exact evaluations (which narrow the intervals).
    const std::vector<Point> a0 = lazy_points(seed), b0 = lazy_points(seed);
    // rectangles and right triangles built from the points' coordinates
    std::vector<Point> a, b;
    for (const auto* src : {&a0, &b0}) {
      auto& out = src == &a0 ? a : b;
      for (std::size_t k = 0; k + 1 < src->size(); k += 2) {
        const Point& p = (*src)[k];
        const Point& q = (*src)[k + 1];
        const FT x0 = (CGAL::min)(p.x(), q.x()), x1 = (CGAL::max)(p.x(), q.x()) + FT(1) / FT(3);
        const FT y0 = (CGAL::min)(p.y(), q.y()), y1 = (CGAL::max)(p.y(), q.y()) + FT(1) / FT(7);
        out.insert(out.end(), {Point(x0, y0), Point(x1, y0), Point(x1, y1), Point(x0, y1)}); // a rectangle
        out.insert(out.end(), {Point(x0, y0), Point(x1, y0 + FT(1) / FT(9)), Point(x1, y1), Point(x0 + FT(1) / FT(11), y1)});
      }
    }
    std::size_t exact_ties = 0, compared = 0;
    for (std::size_t r = 0; r + 3 < a.size(); r += 4) {
      // rectangle r..r+3, its lower-right triangle, and the general quads
      const Point* pa = &a[r];
      const Point* pb = &b[r];
      CHECK(phasemesh::shape_energy(pa, 4, gt) == phasemesh::internal::traits_shape_energy(pb, 4, gt));
      CHECK(phasemesh::shape_energy(pa, 3, gt) == phasemesh::internal::traits_shape_energy(pb, 3, gt));
      for (std::size_t k = 0; k < 4; ++k) {
        const Point &p = pa[k], &q = pa[(k + 1) % 4];
        const Point &u = pb[k], &v = pb[(k + 1) % 4];
        const CGAL::Interval_nt<false> dx = CGAL::approx(u.x() - v.x()); // no exact evaluation
        if (dx.inf() < 0 && dx.sup() > 0) ++exact_ties;
        CHECK(phasemesh::internal::difference_to_double<Epeck, 0>(p, q) == CGAL::to_double(u.x() - v.x()));
        CHECK(phasemesh::internal::difference_to_double<Epeck, 1>(p, q) == CGAL::to_double(u.y() - v.y()));
        CHECK(phasemesh::internal::squared_distance_to_double(p, q, gt) ==
              CGAL::to_double(gt.compute_squared_distance_2_object()(u, v)));
        CHECK(phasemesh::internal::x_to_double<Epeck>(p) == CGAL::to_double(u.x()));
        CHECK(phasemesh::internal::y_to_double<Epeck>(p) == CGAL::to_double(u.y()));
        const auto c = phasemesh::internal::corner_coordinates<double>(p, gt);
        CHECK(c.first == CGAL::to_double(u.x()));
        CHECK(c.second == CGAL::to_double(u.y()));
        const auto e = phasemesh::internal::corner_coordinates<Epeck::Exact_kernel::FT>(p, gt);
        CHECK(e.first == CGAL::exact(u.x()));
        CHECK(e.second == CGAL::exact(u.y()));
        ++compared;
      }
    }
    for (const auto& n : lazy_elements(a0.size())) {
      std::vector<Point> pa, pb;
      for (std::size_t k : n) pa.push_back(a0[k]), pb.push_back(b0[k]);
      // (the same predicates on both copies, which may evaluate them exactly)
      const bool left = CGAL::orientation(pa[0], pa[1], pa[2]) == CGAL::LEFT_TURN;
      CHECK(left == (CGAL::orientation(pb[0], pb[1], pb[2]) == CGAL::LEFT_TURN));
      if (!left) continue;
      const bool illegal = phasemesh::is_illegal_polygon(pa.data(), n.size(), gt);
      CHECK(illegal == phasemesh::is_illegal_polygon(pb.data(), n.size(), gt));
      if (illegal) continue;
      CHECK(phasemesh::shape_energy(pa.data(), n.size(), gt) ==
            phasemesh::internal::traits_shape_energy(pb.data(), n.size(), gt));
    }
    // the exact fallback was exercised: equal coordinates whose intervals are not one point
    CHECK(compared > 0);
    CHECK(exact_ties > 0);
  }
}

namespace {

Label_image image_of(std::size_t nx, std::size_t ny, std::vector<Label_image::Category> bottom_up) {
  return Label_image(nx, ny, std::move(bottom_up));
}

} // namespace

TEMPLATE_TEST_CASE("transition points are exact crossings with pixel edges", "[transition_points]",
                   PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  using FT = typename TestType::FT;
  const TestType gt;
  {
    const Category_runs runs(image_of(4, 1, {0, 0, 1, 1}));
    const auto points = phasemesh::transition_points(Point(0.5, 0.5), Point(3.5, 0.5), runs, 0.0, gt);
    REQUIRE(points.size() == 1);
    CHECK(points[0] == Point(2, 0.5));
    const auto sections = phasemesh::segment_sections(Point(3.5, 0.5), Point(0.5, 0.5), runs, 0.0, gt);
    REQUIRE(sections.size() == 2);
    CHECK(sections[0].category == 1);
    CHECK(sections[0].start == Point(3.5, 0.5));
    CHECK(sections[1].category == 0);
    CHECK(sections[1].end == Point(0.5, 0.5));
    const auto h = phasemesh::segment_homogeneity(Point(0.5, 0.5), Point(3.5, 0.5), runs, gt);
    CHECK(std::abs(h.homogeneity - 0.5) < 1e-15);
    CHECK(h.category == 0);
  }
  {
    // A segment through a pixel corner goes straight to the diagonal pixel.
    Label_image image = image_of(2, 2, {0, 1, 1, 1});
    image.set_physical_size(3, 5); // non-square pixels 1.5 x 2.5
    const Category_runs runs(image);
    const auto points = phasemesh::transition_points(Point(0.375, 0.3125), Point(2.625, 4.6875), runs, 0.0, gt);
    REQUIRE(points.size() == 1);
    CHECK(points[0] == Point(1.5, 2.5));
  }
  {
    // A non-representable crossing is exact under Epeck: x = 1 on the line
    // from (0.1, 0.1) to (1.9, 0.8) crosses at y = 0.1 + 0.7 * 0.9 / 1.8.
    const Category_runs runs(image_of(2, 1, {0, 1}));
    const auto points = phasemesh::transition_points(Point(0.1, 0.1), Point(1.9, 0.8), runs, 0.0, gt);
    REQUIRE(points.size() == 1);
    const FT expected_y = FT(0.1) + (FT(1) - FT(0.1)) * (FT(0.8) - FT(0.1)) / (FT(1.9) - FT(0.1));
    if constexpr (is_exact<TestType>()) CHECK(points[0].y() == expected_y);
    else check_close(points[0].y(), CGAL::to_double(expected_y), 1e-14);
    CHECK(points[0].x() == FT(1));
  }
}

TEMPLATE_TEST_CASE("a segment on a pixel line reads the pixels on its left", "[transition_points]",
                   PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  const TestType gt;
  // Left column: 0 below, 2 above; right column: 1.
  const Category_runs runs(image_of(2, 2, {0, 1, 2, 1}));
  const auto up = phasemesh::segment_sections(Point(1, 0), Point(1, 2), runs, 0.0, gt);
  REQUIRE(up.size() == 2);
  CHECK(up[0].category == 0);
  CHECK(up[1].category == 2);
  CHECK(up[0].end == Point(1, 1));
  const auto down = phasemesh::segment_sections(Point(1, 2), Point(1, 0), runs, 0.0, gt);
  REQUIRE(down.size() == 1);
  CHECK(down[0].category == 1);
  // Horizontal: going +x reads the row above, going -x the row below; but
  // OOF2's start category (rules 10.4) of a segment heading +x along an
  // interior pixel line is read from the row below, so the first pixel of
  // the row above (category 2) never shows.
  const auto right = phasemesh::segment_sections(Point(0, 1), Point(2, 1), runs, 0.0, gt);
  REQUIRE(right.size() == 2);
  CHECK(right[0].category == 0);
  CHECK(right[0].end == Point(1, 1));
  CHECK(right[1].category == 1);
  const auto left = phasemesh::segment_sections(Point(2, 1), Point(0, 1), runs, 0.0, gt);
  REQUIRE(left.size() == 2);
  CHECK(left[0].category == 1);
  CHECK(left[1].category == 0);
}

TEMPLATE_TEST_CASE("OOF2's worked transition-point examples on modbase", "[transition_points][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  const TestType gt;
  const Category_runs runs(small_label_image(20));
  // doc/method.md section 1.6: directed edge, fractions of its
  // transition points at minlength 0.1 and 2.0 pixels.
  struct Example {
    Point a, b;
    std::vector<double> at_0_1, at_2_0;
  };
  const std::vector<Example> examples{
      {Point(10, 2.5), Point(10, 5), {0.013333333333, 0.866666666667}, {0.866666666667}},
      // The table of 10.11 lists 0.08, 0.88 at 2.0 here too, but its 1.5-px
      // first section is short and joins the next one by 10.7 ("total < m",
      // result empty); the merged list the same section of 10.11 gives for
      // segment 13-22 at m = 2.0, [0.133333, 0.88], needs exactly [0.88] here.
      {Point(10, 5), Point(10, 2.5), {0.08, 0.88}, {0.88}},
      {Point(10, 5), Point(10, 7.5), {0.133333333333, 0.666666666667}, {0.133333333333, 0.666666666667}},
      {Point(10, 7.5), Point(10, 5), {0.28, 0.866666666667}, {0.28, 0.866666666667}},
      {Point(7.5, 2.5), Point(10, 2.5), {0.306666666667, 0.946666666667}, {0.306666666667}},
      {Point(10, 10), Point(12.5, 10), {0.533333333333}, {0.533333333333}},
      {Point(12.5, 10), Point(10, 10), {0.466666666667}, {0.466666666667}}};
  for (const auto& e : examples) {
    INFO("edge (" << e.a << ") -> (" << e.b << ")");
    for (const double minlength : {0.1, 2.0}) {
      INFO("minlength " << minlength);
      const auto points = phasemesh::transition_points(e.a, e.b, runs, minlength, gt);
      const auto& expected = minlength == 0.1 ? e.at_0_1 : e.at_2_0;
      REQUIRE(points.size() == expected.size());
      const double length = std::sqrt(CGAL::to_double(CGAL::squared_distance(e.a, e.b)));
      for (std::size_t k = 0; k < points.size(); ++k)
        CHECK(std::abs(std::sqrt(CGAL::to_double(CGAL::squared_distance(e.a, points[k]))) / length -
                       expected[k]) < 1e-9);
    }
  }
}

TEMPLATE_TEST_CASE("short sections and stair steps are merged", "[transition_points]",
                   PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  const TestType gt;
  {
    const Category_runs runs(image_of(10, 1, {0, 0, 0, 0, 1, 0, 0, 0, 0, 0}));
    CHECK(phasemesh::transition_points(Point(0.5, 0.5), Point(9.5, 0.5), runs, 0.0, gt).size() == 2);
    CHECK(phasemesh::transition_points(Point(0.5, 0.5), Point(9.5, 0.5), runs, 0.5, gt).size() == 2);
    // 1 pixel of category 1 is shorter than 2: it goes to its neighbours.
    const auto merged = phasemesh::segment_sections(Point(0.5, 0.5), Point(9.5, 0.5), runs, 2.0, gt);
    REQUIRE(merged.size() == 1);
    CHECK(merged[0].category == 0);
  }
  {
    // Two short sections of different categories between long ones of a third:
    // they are shorter than minlength in all, so they are split at their middle.
    const Category_runs runs(image_of(10, 1, {0, 0, 0, 0, 1, 2, 3, 3, 3, 3}));
    const auto split = phasemesh::segment_sections(Point(0.5, 0.5), Point(9.5, 0.5), runs, 2.5, gt);
    REQUIRE(split.size() == 2);
    CHECK(split[0].end == Point(5, 0.5));
    CHECK(split[1].category == 3);
    // Longer than minlength in all: they stay, as one section of the dominant
    // (here tied, so the lowest) category.
    const auto kept = phasemesh::segment_sections(Point(0.5, 0.5), Point(9.5, 0.5), runs, 1.5, gt);
    REQUIRE(kept.size() == 3);
    CHECK(kept[1].category == 1);
  }
  {
    // A staircase: category 1 above the diagonal (j > i), 0 on and below it.
    std::vector<Label_image::Category> c(36);
    for (std::size_t j = 0; j < 6; ++j)
      for (std::size_t i = 0; i < 6; ++i) c[j * 6 + i] = j > i ? 1 : 0;
    const Category_runs runs(image_of(6, 6, c));
    // Along the staircase, up and to the right (rules 10.5-10.6, traced by
    // hand): 11 raw sections alternate 0, 1, ...; the first ten form a
    // staircase of step category 1 (the side on the segment's left), the last
    // is left over.
    const auto along_up = phasemesh::segment_sections(Point(0, 0.5), Point(5.5, 6), runs, 0.0, gt);
    REQUIRE(along_up.size() == 2);
    CHECK(along_up[0].category == 1);
    CHECK(along_up[0].end == Point(5, 5.5));
    CHECK(along_up[1].category == 0);
    // Walked down, the first section does not start on a pixel line, so the
    // staircase starts at the second: sections 0, then 1 over one step, then 0.
    const auto along_down = phasemesh::segment_sections(Point(5.5, 6), Point(0, 0.5), runs, 0.0, gt);
    REQUIRE(along_down.size() == 3);
    CHECK(along_down[0].category == 0);
    CHECK(along_down[0].end == Point(1, 1.5));
    CHECK(along_down[1].category == 1);
    CHECK(along_down[1].end == Point(0.5, 1));
    CHECK(along_down[2].category == 0);
    // Crossing the staircase is a real transition.
    const auto across = phasemesh::segment_sections(Point(0.5, 5.5), Point(5.5, 0.5), runs, 0.0, gt);
    CHECK(across.size() == 2);
  }
  CHECK_THROWS_AS(phasemesh::transition_points(Point(0, 0), Point(1, 1), Category_runs(Label_image(2, 2)), -1.0, gt),
                  phasemesh::Invalid_parameter);
}
