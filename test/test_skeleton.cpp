// test/test_skeleton.cpp -- the skeleton: grid construction (OOF2 CHK1),
// legality, validity, and the JSON / VTU / SVG files, over Epick, Epeck and
// Simple_cartesian<double>.
#include "test_support.h"

#include <phasemesh/grid_skeleton.h>
#include <phasemesh/groups.h>
#include <phasemesh/io/fe_mesh.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/io/svg.h>
#include <phasemesh/io/vtu.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/legality.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

using namespace phasemesh_test;
namespace params = phasemesh::parameters;
using phasemesh::Arrangement;
using phasemesh::Domain;
using phasemesh::Element_shape;
using phasemesh::Mobility;

namespace {

Domain small_domain(double size = 20) { return Domain{size, size, 150, 150}; }

template <class Mesh>
void require_valid(const Mesh& mesh, const Domain& domain) {
  const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, domain);
  INFO(check.problem);
  REQUIRE(check.valid());
}

template <class Mesh>
std::vector<std::vector<std::size_t>> face_lists(const Mesh& mesh) {
  std::vector<std::vector<std::size_t>> faces;
  for (auto f : mesh.faces()) {
    std::vector<std::size_t> ids;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) ids.push_back(std::size_t(v));
    faces.push_back(ids);
  }
  return faces;
}

} // namespace

TEMPLATE_TEST_CASE("CHK1: grid counts on small.ppm", "[grid][oof2][chk1]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const Domain domain = small_domain();
  Mesh quads, triangles, simple_quads, simple_triangles;
  phasemesh::make_grid_skeleton(quads, domain, 8, 8);
  CHECK(quads.number_of_vertices() == 81);
  CHECK(quads.number_of_faces() == 64);
  CHECK(phasemesh::number_of_faces_of_degree(quads, 4) == 64);
  require_valid(quads, domain);

  phasemesh::make_grid_skeleton(triangles, domain, 8, 8,
                                params::element_shape(Element_shape::triangle)
                                    .arrangement(Arrangement::conservative));
  CHECK(triangles.number_of_vertices() == 81);
  CHECK(triangles.number_of_faces() == 128);
  require_valid(triangles, domain);

  phasemesh::make_grid_skeleton(simple_quads, domain, 150, 150);
  CHECK(simple_quads.number_of_vertices() == 22801);
  CHECK(simple_quads.number_of_faces() == 22500);
  require_valid(simple_quads, domain);

  phasemesh::make_grid_skeleton(simple_triangles, domain, 150, 150,
                                params::element_shape(Element_shape::triangle));
  CHECK(simple_triangles.number_of_faces() == 45000);
  require_valid(simple_triangles, domain);
}

TEMPLATE_TEST_CASE("CHK1: round-off, the last row and column are exactly W and H",
                   "[grid][oof2][chk1]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  using FT = typename TestType::FT;
  const Domain domain{0.00674, 0.00674, 10, 10};
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, domain, 22, 22);
  auto mobility = phasemesh::mobility_map(mesh);
  const typename Mesh::Vertex_index top_row_column_6(512), row_15_right_column(367);
  CHECK(get(mobility, top_row_column_6) == Mobility::x_only);
  CHECK(get(mobility, row_15_right_column) == Mobility::y_only);
  CHECK(mesh.point(top_row_column_6).y() == FT(0.00674));
  CHECK(mesh.point(row_15_right_column).x() == FT(0.00674));
  // Without OOF2's rule the naive product is off: 22 * (W / 22) != W here.
  CHECK(22.0 * (0.00674 / 22.0) != 0.00674);
  std::size_t fixed = 0, x_only = 0, y_only = 0;
  for (auto v : mesh.vertices()) {
    const Mobility m = get(mobility, v);
    fixed += m == Mobility::fixed;
    x_only += m == Mobility::x_only;
    y_only += m == Mobility::y_only;
  }
  CHECK(fixed == 4);
  CHECK(x_only == 2 * 21);
  CHECK(y_only == 2 * 21);
  require_valid(mesh, domain);
}

TEMPLATE_TEST_CASE("CHK1: the 8x8 quad grid on small.ppm at 20x20 is OOF2's modbase",
                   "[grid][oof2][chk1]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, small_domain(), 8, 8);
  const nlohmann::json modbase = read_json(reference_skeleton("modbase"));
  REQUIRE(mesh.number_of_vertices() == modbase["nodes"].size());
  for (auto v : mesh.vertices()) {
    CHECK(CGAL::to_double(mesh.point(v).x()) == modbase["nodes"][std::size_t(v)][0].get<double>());
    CHECK(CGAL::to_double(mesh.point(v).y()) == modbase["nodes"][std::size_t(v)][1].get<double>());
  }
  CHECK(face_lists(mesh) == modbase["elements"].get<std::vector<std::vector<std::size_t>>>());
  CHECK(element_keys(mesh) == element_keys(modbase));
}

TEMPLATE_TEST_CASE("the 6x6 moderate triangle grid on small.ppm at 5x5 is OOF2's modtriangle",
                   "[grid][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, small_domain(5), 6, 6,
                                params::element_shape(Element_shape::triangle));
  const nlohmann::json modtriangle = read_json(reference_skeleton("modtriangle"));
  CHECK(element_keys(mesh) == element_keys(modtriangle));
  require_valid(mesh, small_domain(5));
}

TEMPLATE_TEST_CASE("triangle arrangements cut each cell as OOF2 does", "[grid]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  // A 2 x 2 grid: nodes 0 1 2 / 3 4 5 / 6 7 8 from the bottom.
  // Cell (i, j) has ll = 3i + j, lr = ll + 1, ul = ll + 3, ur = ll + 4.
  auto cell = [](std::size_t i, std::size_t j, bool lean_right) {
    const std::size_t ll = 3 * i + j, lr = ll + 1, ul = ll + 3, ur = ll + 4;
    return lean_right ? std::vector<std::vector<std::size_t>>{{ll, ur, ul}, {ur, ll, lr}}
                      : std::vector<std::vector<std::size_t>>{{lr, ul, ll}, {ul, lr, ur}};
  };
  auto expected = [&](auto lean_right) {
    std::vector<std::vector<std::size_t>> faces;
    for (std::size_t i = 0; i < 2; ++i)
      for (std::size_t j = 0; j < 2; ++j)
        for (auto& f : cell(i, j, lean_right(i, j))) faces.push_back(f);
    return faces;
  };
  const Domain domain{2, 2, 2, 2};
  auto grid = [&](Arrangement a) {
    Mesh mesh;
    phasemesh::make_grid_skeleton(mesh, domain, 2, 2,
                                  params::element_shape(Element_shape::triangle).arrangement(a));
    require_valid(mesh, domain);
    return face_lists(mesh);
  };
  CHECK(grid(Arrangement::conservative) == expected([](std::size_t, std::size_t) { return true; }));
  CHECK(grid(Arrangement::liberal) == expected([](std::size_t, std::size_t) { return false; }));
  CHECK(grid(Arrangement::moderate) ==
        expected([](std::size_t i, std::size_t j) { return (i + j) % 2 == 1; }));
  CHECK(grid(Arrangement::middling) ==
        expected([](std::size_t i, std::size_t j) { return (i + j) % 2 == 0; }));
}

TEMPLATE_TEST_CASE("the anarchic arrangement is seeded", "[grid]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const Domain domain{1, 1, 10, 10};
  auto grid = [&](unsigned seed) {
    Mesh mesh;
    phasemesh::make_grid_skeleton(mesh, domain, 10, 10,
                                  params::element_shape(Element_shape::triangle)
                                      .arrangement(Arrangement::anarchic)
                                      .random_seed(seed));
    require_valid(mesh, domain);
    return face_lists(mesh);
  };
  CHECK(grid(7) == grid(7));
  CHECK(grid(7) != grid(8));
  const auto faces = grid(7);
  std::size_t right = 0; // [ll, ur, ul] for cells cut ll -> ur, [lr, ul, ll] otherwise
  for (std::size_t k = 0; k < faces.size(); k += 2) right += faces[k][0] < faces[k][2];
  CHECK(right > 20);
  CHECK(right < 80);
}

TEMPLATE_TEST_CASE("grids tile non-square domains exactly", "[grid]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  for (const Domain domain : {Domain{0.1, 0.7, 13, 3}, Domain{10, 20, 6, 6}, Domain{1e-3, 5e3, 7, 9}}) {
    for (const std::size_t n : {std::size_t(1), std::size_t(3), std::size_t(7)}) {
      Mesh quads, triangles;
      phasemesh::make_grid_skeleton(quads, domain, n, n + 2);
      phasemesh::make_grid_skeleton(triangles, domain, n + 1, n,
                                    params::element_shape(Element_shape::triangle));
      require_valid(quads, domain);
      require_valid(triangles, domain);
    }
  }
}

TEMPLATE_TEST_CASE("make_grid_skeleton refuses bad parameters and keeps the mesh",
                   "[grid][errors]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, small_domain(), 2, 3);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, small_domain(), 0, 3), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, small_domain(), 3, 0), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, small_domain(), 1u << 14, 1u << 14),
                  phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, Domain{-1, 1, 1, 1}, 2, 2),
                  phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, Domain{1, NAN, 1, 1}, 2, 2),
                  phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, Domain{1, 1, 0, 1}, 2, 2),
                  phasemesh::Invalid_parameter);
  CHECK(mesh.number_of_faces() == 6);
  require_valid(mesh, small_domain());
}

TEMPLATE_TEST_CASE("legality follows OOF2", "[legality]", PHASEMESH_TEST_KERNELS) {
  using Point = typename TestType::Point_2;
  const TestType gt;
  auto illegal = [&](std::vector<Point> p) { return phasemesh::is_illegal_polygon(p.data(), p.size(), gt); };
  CHECK_FALSE(illegal({{0, 0}, {1, 0}, {0, 1}}));
  CHECK(illegal({{0, 0}, {0, 1}, {1, 0}}));         // clockwise
  CHECK(illegal({{0, 0}, {1, 0}, {2, 0}}));         // degenerate
  CHECK(illegal({{0, 0}, {1, 0}, {1, 0}}));         // repeated node
  CHECK_FALSE(illegal({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  CHECK_FALSE(illegal({{0, 0}, {3, 0}, {2, 1}, {0.5, 1}}));
  CHECK(illegal({{0, 0}, {2, 0}, {0.5, 0.5}, {0, 2}})); // reflex corner
  CHECK(illegal({{0, 0}, {1, 0}, {2, 0}, {1, 1}}));     // straight corner
  CHECK(illegal({{0, 0}, {0, 1}, {1, 1}, {1, 0}}));     // clockwise
  CHECK(illegal({{0, 0}, {1, 0}, {0, 1}, {1, 1}}));     // self-intersecting
  CHECK(illegal({{0, 0}, {1, 0}}));
  CHECK(illegal({{0, 0}, {1, 0}, {2, 1}, {1, 2}, {0, 1}})); // a pentagon is no element
}

TEMPLATE_TEST_CASE("every OOF2 reference skeleton loads, with OOF2's counts", "[json][oof2]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const nlohmann::json summary = read_json(test_data("oof2-reference/derived/summary.json"));
  for (const auto& name : reference_names()) {
    INFO(name);
    Mesh mesh;
    const phasemesh::Skeleton_file_info info = phasemesh::read_skeleton_json(reference_skeleton(name), mesh);
    const nlohmann::json file = read_json(reference_skeleton(name));
    CHECK(info.domain.width == file["microstructure"]["size"][0].get<double>());
    CHECK(info.domain.pixels_y == file["microstructure"]["isize"][1].get<std::size_t>());
    CHECK(info.origin == file["origin"].get<std::string>());
    CHECK(mesh.number_of_vertices() == file["nodes"].size());
    CHECK(mesh.number_of_faces() == file["elements"].size());
    CHECK(element_keys(mesh) == element_keys(file));
    if (summary.contains(name)) {
      const auto& s = summary[name];
      CHECK(mesh.number_of_faces() == s["nelements"].get<std::size_t>());
      CHECK(phasemesh::number_of_faces_of_degree(mesh, 3) == s["ntri"].get<std::size_t>());
      CHECK(phasemesh::number_of_faces_of_degree(mesh, 4) == s["nquad"].get<std::size_t>());
      CHECK(phasemesh::number_of_illegal_elements(mesh) == s["nillegal"].get<std::size_t>());
    }
    const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, info.domain);
    if (name == "illegal_skeleton") {
      CHECK(check.problem == "element 8 is illegal");
      std::vector<std::size_t> bad;
      for (auto f : mesh.faces())
        if (phasemesh::is_illegal_element(f, mesh)) bad.push_back(std::size_t(f));
      CHECK(bad == std::vector<std::size_t>{8, 9, 13});
    } else {
      INFO(check.problem);
      CHECK(check.valid());
    }
  }
}

TEMPLATE_TEST_CASE("every OOF2 reference skeleton writes back with the same geometry",
                   "[json][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  for (const auto& name : reference_names()) {
    INFO(name);
    Mesh mesh;
    const auto info = phasemesh::read_skeleton_json(reference_skeleton(name), mesh);
    std::ostringstream out;
    phasemesh::write_skeleton_json(out, mesh, info.domain);
    const nlohmann::json original = read_json(reference_skeleton(name));
    const nlohmann::json written = nlohmann::json::parse(out.str());
    CHECK(written["microstructure"] == original["microstructure"]);
    CHECK(written["nodes"] == original["nodes"]);
    CHECK(written["elements"] == original["elements"]);
    std::vector<std::size_t> pinned_in = original["pinned"].get<std::vector<std::size_t>>();
    std::sort(pinned_in.begin(), pinned_in.end());
    CHECK(written["pinned"].get<std::vector<std::size_t>>() == pinned_in);
    CHECK(written["point_boundaries"] == original["point_boundaries"]);
    CHECK(written["edge_boundaries"] == original["edge_boundaries"]);
    // ... and what was written reads again into the same mesh.
    Mesh again;
    std::istringstream in(out.str());
    phasemesh::read_skeleton_json(in, again);
    CHECK(element_keys(again) == element_keys(mesh));
  }
}

TEMPLATE_TEST_CASE("pinned nodes and mobility survive a JSON round trip", "[json]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  Mesh mesh;
  const Domain domain{3, 2, 30, 20};
  phasemesh::make_grid_skeleton(mesh, domain, 3, 2);
  auto pinned = phasemesh::pinned_map(mesh);
  put(pinned, typename Mesh::Vertex_index(5), true);
  put(pinned, typename Mesh::Vertex_index(1), true);
  std::stringstream file;
  phasemesh::write_skeleton_json(file, mesh, domain);
  Mesh back;
  const auto info = phasemesh::read_skeleton_json(file, back);
  CHECK(info.domain == domain);
  auto back_pinned = phasemesh::pinned_map(back);
  auto back_mobility = phasemesh::mobility_map(back);
  auto mobility = phasemesh::mobility_map(mesh);
  for (auto v : back.vertices()) {
    CHECK(get(back_pinned, v) == get(pinned, v));
    CHECK(get(back_mobility, v) == get(mobility, v));
  }
  require_valid(back, domain);
}

TEMPLATE_TEST_CASE("bad skeleton files throw Format_error and keep the mesh", "[json][errors]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const nlohmann::json good = read_json(reference_skeleton("modbase"));
  auto variant = [&](auto change) {
    nlohmann::json j = good;
    change(j);
    return j.dump();
  };
  const std::vector<std::pair<std::string, std::string>> cases{
      {"empty", ""},
      {"not JSON", "{\"nodes\": [1, 2"},
      {"an array", "[1, 2, 3]"},
      {"NaN", variant([](nlohmann::json&) {}).replace(variant([](nlohmann::json&) {}).find("[2.5,0.0]"), 9, "[NaN,0.0]")},
      {"no microstructure", variant([](nlohmann::json& j) { j.erase("microstructure"); })},
      {"no nodes", variant([](nlohmann::json& j) { j.erase("nodes"); })},
      {"no elements", variant([](nlohmann::json& j) { j.erase("elements"); })},
      {"negative size", variant([](nlohmann::json& j) { j["microstructure"]["size"][0] = -20; })},
      {"zero size", variant([](nlohmann::json& j) { j["microstructure"]["size"][1] = 0; })},
      {"string size", variant([](nlohmann::json& j) { j["microstructure"]["size"][1] = "20"; })},
      {"fractional isize", variant([](nlohmann::json& j) { j["microstructure"]["isize"][0] = 1.5; })},
      {"huge isize", variant([](nlohmann::json& j) { j["microstructure"]["isize"][0] = 1LL << 40; })},
      {"node outside", variant([](nlohmann::json& j) { j["nodes"][10] = {25.0, 2.5}; })},
      {"node not a pair", variant([](nlohmann::json& j) { j["nodes"][10] = {2.5}; })},
      {"huge coordinate", variant([](nlohmann::json& j) { j["nodes"][10] = {1e300, 2.5}; })},
      {"index out of range", variant([](nlohmann::json& j) { j["elements"][3][1] = 81; })},
      {"negative index", variant([](nlohmann::json& j) { j["elements"][3][1] = -1; })},
      {"repeated node", variant([](nlohmann::json& j) { j["elements"][3] = {3, 4, 4, 12}; })},
      {"pentagon", variant([](nlohmann::json& j) { j["elements"][3] = {3, 4, 13, 12, 11}; })},
      {"two nodes", variant([](nlohmann::json& j) { j["elements"][3] = {3, 4}; })},
      {"duplicate element", variant([](nlohmann::json& j) { j["elements"].push_back(j["elements"][0]); })},
      {"bad pinned", variant([](nlohmann::json& j) { j["pinned"] = {100}; })},
      {"unknown boundary", variant([](nlohmann::json& j) { j["edge_boundaries"]["crack"] = nlohmann::json::array(); })},
      {"unknown corner", variant([](nlohmann::json& j) { j["point_boundaries"]["middle"] = {40}; })},
      {"wrong corner", variant([](nlohmann::json& j) { j["point_boundaries"]["topleft"] = {0}; })},
      {"wrong side", variant([](nlohmann::json& j) { j["edge_boundaries"]["top"].erase(0); })},
  };
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, small_domain(), 2, 2);
  for (const auto& [what, text] : cases) {
    INFO(what);
    std::istringstream in(text);
    CHECK_THROWS_AS(phasemesh::read_skeleton_json(in, mesh), phasemesh::Format_error);
    CHECK(mesh.number_of_faces() == 4);
  }
  CHECK_THROWS_AS(phasemesh::read_skeleton_json(std::string("/nonexistent/skeleton.json"), mesh),
                  phasemesh::File_error);
}

TEMPLATE_TEST_CASE("check_skeleton finds each broken invariant", "[validity]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  using Point = typename TestType::Point_2;
  using Vertex = typename Mesh::Vertex_index;
  const Domain domain{4, 4, 4, 4};
  auto grid = [&] {
    Mesh mesh;
    phasemesh::make_grid_skeleton(mesh, domain, 4, 4);
    return mesh;
  };
  auto problem = [&](const Mesh& mesh) { return phasemesh::check_skeleton(mesh, domain).problem; };
  CHECK(problem(grid()).empty());
  {
    Mesh m = grid(); // an interior node outside the domain is caught first by position
    m.point(Vertex(0)) = Point(-1, 0);
    CHECK(problem(m).find("outside the domain") != std::string::npos);
  }
  {
    Mesh m = grid(); // an interior node moved onto the wrong side of its neighbours
    m.point(Vertex(6)) = Point(2.5, 2.5);
    CHECK(problem(m).find("illegal") != std::string::npos);
  }
  {
    Mesh m = grid(); // an edge node moved off its side
    m.point(Vertex(2)) = Point(2, 0.25);
    CHECK(problem(m).find("border segment") != std::string::npos);
  }
  {
    Mesh m = grid(); // an edge node slid along its side keeps a valid skeleton
    m.point(Vertex(2)) = Point(2.25, 0);
    CHECK(problem(m).empty());
  }
  {
    Mesh m = grid(); // a node whose stored mobility does not match its position
    auto mobility = phasemesh::mobility_map(m);
    put(mobility, Vertex(6), Mobility::x_only);
    CHECK(problem(m).find("mobility") != std::string::npos);
  }
  {
    Mesh m = grid(); // a hole: its border is inside the domain
    CGAL::Euler::remove_face(m.halfedge(typename Mesh::Face_index(5)), m);
    CHECK(problem(m).find("border segment") != std::string::npos);
  }
  {
    Mesh m = grid(); // a bite out of a corner: the border leaves the sides
    CGAL::Euler::remove_face(m.halfedge(typename Mesh::Face_index(0)), m);
    m.collect_garbage();
    CHECK(problem(m).find("border segment") != std::string::npos);
  }
  {
    Mesh m = grid(); // an isolated node
    m.add_vertex(Point(1, 1));
    INFO(problem(m));
    CHECK(problem(m).find("isolated") != std::string::npos);
  }
  {
    Mesh m; // a pentagon
    std::vector<Vertex> v{m.add_vertex(Point(0, 0)), m.add_vertex(Point(4, 0)), m.add_vertex(Point(4, 4)),
                          m.add_vertex(Point(2, 4)), m.add_vertex(Point(0, 4))};
    m.add_face(v);
    CHECK(problem(m).find("5 sides") != std::string::npos);
  }
  {
    Mesh m; // one quad: valid on its own domain, not on a larger one
    std::vector<Vertex> v{m.add_vertex(Point(0, 0)), m.add_vertex(Point(4, 0)),
                          m.add_vertex(Point(4, 4)), m.add_vertex(Point(0, 4))};
    m.add_face(v[0], v[1], v[2], v[3]);
    CHECK(problem(m).empty());
    const Domain larger{8, 4, 8, 4};
    CHECK(phasemesh::check_skeleton(m, larger).problem.find("border segment") != std::string::npos);
  }
  CHECK(problem(Mesh()).find("no element") != std::string::npos);
}

TEMPLATE_TEST_CASE("VTU and SVG output", "[io]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  phasemesh::Label_image image = phasemesh::read_label_image(bundled("small.ppm"));
  image.set_physical_size(20, 20);
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(image), 3, 2,
                                params::element_shape(Element_shape::triangle));
  std::ostringstream vtu;
  phasemesh::write_vtu(vtu, mesh);
  const std::string text = vtu.str();
  CHECK(text.find("NumberOfPoints=\"12\" NumberOfCells=\"12\"") != std::string::npos);
  CHECK(text.find("Name=\"pinned\"") != std::string::npos);
  CHECK(text.find("Name=\"category\"") == std::string::npos);
  std::ostringstream no_categories;
  CHECK_THROWS_AS(phasemesh::write_gmsh(no_categories, mesh), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(phasemesh::write_abaqus(no_categories, mesh, phasemesh::domain_of(image)), phasemesh::Invalid_parameter);
  phasemesh::category_map(mesh);
  std::ostringstream gmsh, abaqus;
  phasemesh::write_gmsh(gmsh, mesh);
  phasemesh::write_abaqus(abaqus, mesh, phasemesh::domain_of(image));
  CHECK(gmsh.str().rfind("$MeshFormat\n4.1 0 8\n", 0) == 0);
  CHECK(abaqus.str().find("*Element, type=CPS3") != std::string::npos);
  CHECK(abaqus.str().find("*Nset, nset=left") != std::string::npos);
  std::ostringstream with_categories;
  phasemesh::write_vtu(with_categories, mesh);
  CHECK(with_categories.str().find("Name=\"category\"") != std::string::npos);
  // ... and then the boundary lines: every border segment (no interface, all one category here)
  std::size_t border = 0;
  for (auto h : mesh.halfedges()) border += mesh.is_border(h);
  CHECK(with_categories.str().find("NumberOfCells=\"" + std::to_string(mesh.number_of_faces() + border) + "\"") !=
        std::string::npos);
  CHECK(with_categories.str().find("Name=\"boundary\"") != std::string::npos);

  // Element fills need the element maps; with them both fills draw every element.
  phasemesh::Svg_options by_homogeneity;
  by_homogeneity.fill = phasemesh::Svg_fill::homogeneity;
  std::ostringstream refused;
  CHECK_THROWS_AS(phasemesh::write_svg(refused, mesh, image, by_homogeneity), phasemesh::Invalid_parameter);
  phasemesh::homogeneity_map(mesh);
  for (const auto fill : {phasemesh::Svg_fill::homogeneity, phasemesh::Svg_fill::categories}) {
    phasemesh::Svg_options options;
    options.fill = fill;
    std::ostringstream filled;
    phasemesh::write_svg(filled, mesh, image, options);
    std::size_t paths = 0;
    for (std::size_t at = filled.str().find("<path fill="); at != std::string::npos;
         at = filled.str().find("<path fill=", at + 1))
      ++paths;
    CHECK(paths == mesh.number_of_faces());
  }
  CHECK(phasemesh::internal::homogeneity_colour(1.0) == 0x1a9641);
  CHECK(phasemesh::internal::homogeneity_colour(0.0) == 0xd7191c);
  CHECK(phasemesh::internal::homogeneity_colour(0.9) == 0xffffbf);

  std::ostringstream svg;
  phasemesh::write_svg(svg, mesh, image);
  const std::string picture = svg.str();
  CHECK(picture.rfind("<?xml", 0) == 0);
  CHECK(picture.find("</svg>") != std::string::npos);
  CHECK(picture.find("#f8fcf8") != std::string::npos); // the image's own grain-boundary colour
  std::size_t lines = 0;
  for (char c : picture) lines += c == 'L';
  CHECK(lines == mesh.number_of_edges());

  const Image_sampling_archetype archetype(image);
  std::ostringstream generic;
  phasemesh::write_svg(generic, mesh, archetype);
  CHECK(generic.str().find(phasemesh::internal::svg_colour(phasemesh::internal::palette_colour(0))) !=
        std::string::npos);
  std::ostringstream bare;
  phasemesh::write_svg(bare, mesh, phasemesh::domain_of(image));
  CHECK(bare.str().find("</svg>") != std::string::npos);
}

TEMPLATE_TEST_CASE("path writers are atomic", "[io][errors]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  Mesh mesh;
  const Domain domain{1, 1, 4, 4};
  phasemesh::make_grid_skeleton(mesh, domain, 2, 2);
  const auto dir = std::filesystem::temp_directory_path() / ("phasemesh_atomic_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "skeleton.json").string();
  phasemesh::write_skeleton_json(path, mesh, domain);
  phasemesh::write_vtu((dir / "skeleton.vtu").string(), mesh);
  CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 2);
  Mesh back;
  phasemesh::read_skeleton_json(path, back);
  CHECK(back.number_of_faces() == 4);
  CHECK_THROWS_AS(phasemesh::write_skeleton_json((dir / "missing" / "x.json").string(), mesh, domain),
                  phasemesh::File_error);
  CHECK_THROWS_AS(phasemesh::write_skeleton_json((dir / "bad.json").string(), mesh, Domain{0, 1, 1, 1}),
                  phasemesh::Invalid_parameter);
  CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 2);
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------
// Periodic skeletons (phasemesh/periodicity.h), against OOF2's periodic
// reference data (test/data/oof2-reference/periodic, its README).

namespace {

std::string periodic_reference(const std::string& name) {
  return test_data("oof2-reference/periodic/" + name + ".json");
}

const std::vector<std::string>& periodic_reference_names() {
  static const std::vector<std::string> names{
      "anneal",   "anneal_2",         "anneal_3",          "anneal_4",          "mergetriangles",
      "modbase",  "modgroups",        "periodic_savetest", "rationalize",       "rationalizetest",
      "rationalizetest2", "rationalizetest2Q", "rationalizetestQ", "refine_1", "refine_2",
      "refine_3", "relax",            "smooth",            "snapnodes",         "snaprefine_1",
      "swapedges"};
  return names;
}

using Point_pair = std::pair<std::pair<double, double>, std::pair<double, double>>;

/// A partner relation as coordinate pairs (each pair ordered), sorted.
std::vector<Point_pair> coordinate_pairs(const std::vector<std::pair<double, double>>& nodes,
                                         const std::vector<std::array<std::size_t, 2>>& pairs) {
  std::vector<Point_pair> result;
  for (const auto& [a, b] : pairs) result.push_back(std::minmax(nodes[a], nodes[b]));
  std::sort(result.begin(), result.end());
  return result;
}

std::vector<std::pair<double, double>> file_nodes(const nlohmann::json& file) {
  std::vector<std::pair<double, double>> nodes;
  for (const auto& n : file["nodes"]) nodes.push_back({n[0].get<double>(), n[1].get<double>()});
  return nodes;
}

template <class Mesh>
std::vector<Point_pair> coordinate_pairs(const Mesh& mesh, const Domain& domain) {
  std::vector<std::pair<double, double>> nodes(mesh.number_of_vertices());
  for (auto v : mesh.vertices())
    nodes[std::size_t(v)] = {CGAL::to_double(mesh.point(v).x()), CGAL::to_double(mesh.point(v).y())};
  std::vector<std::array<std::size_t, 2>> pairs;
  for (const auto& [a, b] : phasemesh::partner_pairs(mesh, domain)) pairs.push_back({std::size_t(a), std::size_t(b)});
  return coordinate_pairs(nodes, pairs);
}

template <class Mesh>
std::size_t partnered_nodes(const Mesh& mesh, const Domain& domain) {
  std::set<std::size_t> nodes;
  for (const auto& [a, b] : phasemesh::partner_pairs(mesh, domain)) nodes.insert(std::size_t(a)), nodes.insert(std::size_t(b));
  return nodes.size();
}

} // namespace

TEMPLATE_TEST_CASE("OOF2's periodic grid facts", "[grid][periodic][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  using phasemesh::Periodicity;
  const Domain domain = small_domain();
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, domain, 8, 8, params::periodicity(Periodicity::xy));
  CHECK(phasemesh::periodicity(mesh) == Periodicity::xy);
  CHECK(mesh.number_of_vertices() == 81);
  CHECK(mesh.number_of_faces() == 64);
  CHECK(partnered_nodes(mesh, domain) == 32);
  const auto pairs = phasemesh::partner_pairs(mesh, domain);
  CHECK(pairs.size() == 20); // 9 left-right, 9 top-bottom, 2 corner diagonals
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    const bool x_side = p.x() == 0 || p.x() == 20, y_side = p.y() == 0 || p.y() == 20;
    CHECK(phasemesh::partners(mesh, domain, v).size() == (x_side && y_side ? 3u : x_side || y_side ? 1u : 0u));
  }
  require_valid(mesh, domain);
  const Mesh copy = mesh; // copying keeps the periodicity
  CHECK(phasemesh::periodicity(copy) == Periodicity::xy);

  // OOF2's Skeleton.Simple: one quad per pixel, 22,500 elements, 22,801 nodes, 600 partnered.
  Mesh simple;
  phasemesh::make_grid_skeleton(simple, domain, 150, 150, params::periodicity(Periodicity::xy));
  CHECK(simple.number_of_faces() == 22500);
  CHECK(simple.number_of_vertices() == 22801);
  CHECK(partnered_nodes(simple, domain) == 600);
  require_valid(simple, domain);

  // One periodicity: only that pair of sides, no diagonals.
  Mesh x_only, y_only;
  phasemesh::make_grid_skeleton(x_only, domain, 8, 8, params::periodicity(Periodicity::x).element_shape(Element_shape::triangle));
  phasemesh::make_grid_skeleton(y_only, domain, 8, 8, params::periodicity(Periodicity::y));
  CHECK(phasemesh::partner_pairs(x_only, domain).size() == 9);
  CHECK(partnered_nodes(y_only, domain) == 18);
  for (const auto& [a, b] : phasemesh::partner_pairs(x_only, domain)) CHECK(x_only.point(a).y() == x_only.point(b).y());
  require_valid(x_only, domain);
  CHECK_THROWS_AS(phasemesh::make_grid_skeleton(mesh, domain, 8, 8, params::periodicity(Periodicity(7))),
                  phasemesh::Invalid_parameter);
  CHECK(mesh.number_of_vertices() == 81);
}

TEMPLATE_TEST_CASE("the periodic 8x8 grid is OOF2's periodic modbase, partners and all",
                   "[grid][periodic][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const Domain domain = small_domain();
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, domain, 8, 8, params::periodicity(phasemesh::Periodicity::xy));
  for (const std::string name : {"modbase", "periodic_savetest"}) {
    INFO(name);
    const nlohmann::json file = read_json(periodic_reference(name));
    CHECK(face_lists(mesh) == file["elements"].get<std::vector<std::vector<std::size_t>>>());
    CHECK(element_keys(mesh) == element_keys(file));
    CHECK(coordinate_pairs(mesh, domain) ==
          coordinate_pairs(file_nodes(file), file["partners"].get<std::vector<std::array<std::size_t, 2>>>()));
    // ... and our file says what OOF2's says.
    std::ostringstream out;
    phasemesh::write_skeleton_json(out, mesh, domain);
    const nlohmann::json written = nlohmann::json::parse(out.str());
    CHECK(written["nodes"] == file["nodes"]);
    CHECK(written["periodicity"] == file["periodicity"]);
    CHECK(written["partners"] == file["partners"]);
    CHECK(written["partner_groups"] == file["partner_groups"]);
  }
}

TEMPLATE_TEST_CASE("every periodic OOF2 skeleton loads with its partners and writes them back",
                   "[json][periodic][oof2]", PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  const nlohmann::json summary = read_json(test_data("oof2-reference/periodic/summary.json"));
  for (const auto& name : periodic_reference_names()) {
    INFO(name);
    Mesh mesh;
    const auto info = phasemesh::read_skeleton_json(periodic_reference(name), mesh);
    const nlohmann::json file = read_json(periodic_reference(name));
    const auto& s = summary[name];
    CHECK(mesh.number_of_vertices() == s["nodes"].get<std::size_t>());
    CHECK(mesh.number_of_faces() == s["elements"].get<std::size_t>());
    CHECK(phasemesh::partner_pairs(mesh, info.domain).size() == s["partner_pairs"].get<std::size_t>());
    CHECK(partnered_nodes(mesh, info.domain) == s["partnered_nodes"].get<std::size_t>());
    CHECK(phasemesh::periodicity(mesh) ==
          phasemesh::Periodicity((file["periodicity"]["left_right"].get<bool>() ? 1 : 0) |
                                 (file["periodicity"]["top_bottom"].get<bool>() ? 2 : 0)));
    const phasemesh::Skeleton_check check = phasemesh::check_skeleton(mesh, info.domain);
    INFO(check.problem);
    CHECK(check.valid());
    std::ostringstream out;
    phasemesh::write_skeleton_json(out, mesh, info.domain);
    const nlohmann::json written = nlohmann::json::parse(out.str());
    CHECK(written["periodicity"] == file["periodicity"]);
    CHECK(written["partners"] == file["partners"]);
    CHECK(written["partner_groups"] == file["partner_groups"]);
  }
}

TEMPLATE_TEST_CASE("broken periodic skeletons are found and refused", "[json][periodic][validity][errors]",
                   PHASEMESH_TEST_KERNELS) {
  using Mesh = phasemesh::Skeleton<TestType>;
  using Point = typename Mesh::Point;
  const Domain domain = small_domain();
  Mesh mesh;
  phasemesh::make_grid_skeleton(mesh, domain, 8, 8, params::periodicity(phasemesh::Periodicity::x));
  // a right-side node off its partner's height
  Mesh moved = mesh;
  for (auto v : moved.vertices())
    if (moved.point(v).x() == 20 && moved.point(v).y() == 10) moved.point(v) = Point(20, 11);
  const phasemesh::Skeleton_check check = phasemesh::check_skeleton(moved, domain);
  CHECK(check.problem.find("has no partner on the right side") != std::string::npos);
  phasemesh::set_periodicity(moved, phasemesh::Periodicity::none); // not periodic: a fine skeleton
  CHECK(phasemesh::is_valid_skeleton(moved, domain));

  nlohmann::json file = read_json(periodic_reference("modbase"));
  auto refused = [&](const nlohmann::json& broken, const std::string& part) {
    Mesh target = mesh;
    std::istringstream in(broken.dump());
    try {
      phasemesh::read_skeleton_json(in, target);
      FAIL("no Format_error");
    } catch (const phasemesh::Format_error& e) {
      CHECK(std::string(e.what()).find(part) != std::string::npos);
    }
    CHECK(target.number_of_vertices() == mesh.number_of_vertices()); // untouched
  };
  nlohmann::json wrong_pair = file;
  wrong_pair["partners"][0] = {1, 2};
  refused(wrong_pair, "\"partners\" is not the relation");
  nlohmann::json missing_group = file;
  missing_group["partner_groups"].erase(missing_group["partner_groups"].begin());
  refused(missing_group, "\"partner_groups\" is not the relation");
  nlohmann::json not_periodic = file;
  not_periodic.erase("periodicity");
  refused(not_periodic, "\"partners\" is not the relation");
  nlohmann::json bad_flag = file;
  bad_flag["periodicity"]["top_bottom"] = 1;
  refused(bad_flag, "needs a boolean \"top_bottom\"");
  nlohmann::json unmatched = file;
  unmatched["nodes"][18] = {0.0, 5.5}; // node 18, (0, 5), slides along the left side, off its partner
  refused(unmatched, "has no partner on the right side");
}

TEST_CASE("the JSON reader and writer keep OOF2's node and element groups", "[groups][io]") {
  // modgroups has a node group of 85 nodes and an element group of 92
  // elements (phasemesh/groups.h); they are written back as they were read.
  using Mesh = phasemesh::Skeleton<Epick>;
  const nlohmann::json file = read_json(periodic_reference("modgroups"));
  Mesh mesh;
  const phasemesh::Skeleton_file_info info = phasemesh::read_skeleton_json(periodic_reference("modgroups"), mesh);
  CHECK(phasemesh::node_group_names(mesh) == std::vector<std::string>{"nodegroup"});
  CHECK(phasemesh::element_group_names(mesh) == std::vector<std::string>{"elementgroup"});
  std::vector<std::size_t> nodes, elements;
  for (auto v : phasemesh::node_group(mesh, "nodegroup")) nodes.push_back(std::size_t(v));
  for (auto f : phasemesh::element_group(mesh, "elementgroup")) elements.push_back(std::size_t(f));
  // (the members in ascending order: OOF2's file lists them in its own)
  auto sorted = [](std::vector<std::size_t> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  const auto file_nodes = sorted(file["node_groups"]["nodegroup"].get<std::vector<std::size_t>>());
  const auto file_elements = sorted(file["element_groups"]["elementgroup"].get<std::vector<std::size_t>>());
  CHECK(nodes == file_nodes);
  CHECK(elements == file_elements);
  std::ostringstream out;
  phasemesh::write_skeleton_json(out, mesh, info.domain);
  const nlohmann::json written = nlohmann::json::parse(out.str());
  CHECK(written["node_groups"]["nodegroup"].get<std::vector<std::size_t>>() == file_nodes);
  CHECK(written["element_groups"]["elementgroup"].get<std::vector<std::size_t>>() == file_elements);
  CHECK(written["node_groups"].size() == 1);
  CHECK(written["element_groups"].size() == 1);
  Mesh plain; // a mesh without groups writes none
  phasemesh::make_grid_skeleton(plain, info.domain, 2, 2);
  std::ostringstream none;
  phasemesh::write_skeleton_json(none, plain, info.domain);
  CHECK(!nlohmann::json::parse(none.str()).contains("node_groups"));
  // a member that is not a node, a group that is not a list: refused, the mesh untouched
  for (const char* bad : {R"({"nodegroup": [0, 999]})", R"({"nodegroup": 3})", R"([1, 2])"}) {
    for (const char* key : {"node_groups", "element_groups"}) {
      nlohmann::json broken = file;
      broken[key] = nlohmann::json::parse(bad);
      std::istringstream in(broken.dump());
      Mesh kept = mesh;
      CHECK_THROWS_AS(phasemesh::read_skeleton_json(in, kept), phasemesh::Format_error);
      CHECK(kept.number_of_faces() == mesh.number_of_faces());
      CHECK(phasemesh::element_group(kept, "elementgroup").size() == 92);
    }
  }
}
