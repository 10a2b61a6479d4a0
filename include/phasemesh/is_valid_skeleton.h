// phasemesh/is_valid_skeleton.h -- checks every invariant a skeleton keeps
// (DESIGN.md, "Invariants every modifier keeps").
//
// check_skeleton(mesh, domain, np) returns the first problem found, in this
// order, or an empty report:
//  1. no isolated node, and CGAL::is_valid_polygon_mesh(mesh);
//  2. every face is a triangle or a quadrilateral;
//  3. every node lies in [0, W] x [0, H];
//  4. no illegal element (phasemesh/legality.h): faces are counter-clockwise,
//     triangles have positive area, quads are strictly convex; skipped when
//     illegal_elements_allowed(true) is given (the structural check that
//     read_skeleton_json makes: an illegal skeleton is still a skeleton, one
//     that fix_illegal_elements repairs);
//  5. the border is one cycle and each border segment lies on one side of the
//     domain;
//  6. the elements tile the domain: the sum of element areas is W * H, exactly
//     under a kernel with exact number type, within a relative 1e-9 otherwise
//     (with legal elements, 1-6 together mean that the elements neither
//     overlap nor leave a hole);
//  7. if v:mobility exists, every node's mobility is the one its exact
//     coordinates give (edge nodes slide on their side, corners are fixed);
//  8. if the skeleton is periodic (phasemesh/periodicity.h), the nodes of
//     each periodic pair of sides match one to one at the same coordinate
//     along the side (check_partners), so their border segments pair up.
// "Pinned nodes did not move" and "same seed, same mesh" compare two meshes
// and are checked by the tests around each modifier call.
//
// Named parameters: geom_traits, vertex_point_map, illegal_elements_allowed
// (default false).
#ifndef PHASEMESH_IS_VALID_SKELETON_H
#define PHASEMESH_IS_VALID_SKELETON_H

#include <phasemesh/domain.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/legality.h>
#include <phasemesh/internal/mesh_geometry.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Algebraic_structure_traits.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/number_utils.h>

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

namespace phasemesh {

/// The outcome of check_skeleton: empty `problem` means valid.
struct Skeleton_check {
  std::string problem;
  bool valid() const { return problem.empty(); }
  explicit operator bool() const { return valid(); }
};

namespace internal {
/// The named parameters check_skeleton reads (doc/named_parameters.md).
struct Check_skeleton_reads : Reads<CGAL::internal_np::vertex_point_t, internal_np::illegal_elements_allowed_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Skeleton_check check_skeleton(const Mesh& mesh, const Domain& domain,
                              const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Check_skeleton_reads>(np);
  const auto [vpm, gt] = internal::mesh_geometry(mesh, np);
  using Point = typename boost::property_traits<std::decay_t<decltype(vpm)>>::value_type;
  using FT = typename CGAL::Kernel_traits<Point>::Kernel::FT;
  auto fail = [](auto&&... parts) {
    std::ostringstream s;
    (s << ... << parts);
    return Skeleton_check{s.str()};
  };

  for (auto v : vertices(mesh))
    if (halfedge(v, mesh) == boost::graph_traits<Mesh>::null_halfedge())
      return fail("node ", std::size_t(v), " is isolated");
  if (!CGAL::is_valid_polygon_mesh(mesh)) return fail("the mesh is not a valid polygon mesh");
  if (num_faces(mesh) == 0) return fail("the skeleton has no element");
  for (auto f : faces(mesh)) {
    const auto d = CGAL::degree(f, mesh);
    if (d != 3 && d != 4) return fail("element ", std::size_t(f), " has ", d, " sides");
  }
  const FT width(domain.width), height(domain.height), zero(0);
  for (auto v : vertices(mesh)) {
    const Point& p = get(vpm, v);
    if (p.x() < zero || p.x() > width || p.y() < zero || p.y() > height)
      return fail("node ", std::size_t(v), " at (", CGAL::to_double(p.x()), ", ",
                  CGAL::to_double(p.y()), ") is outside the domain");
  }
  if (!parameters::choose_parameter(parameters::get_parameter(np, internal_np::illegal_elements_allowed), false))
    for (auto f : faces(mesh))
      if (is_illegal_element(f, mesh, parameters::vertex_point_map(vpm).geom_traits(gt)))
        return fail("element ", std::size_t(f), " is illegal");

  std::size_t border_cycles = 0;
  for (auto h : halfedges(mesh)) {
    if (!is_border(h, mesh)) continue;
    const Point& a = get(vpm, source(h, mesh));
    const Point& b = get(vpm, target(h, mesh));
    const bool on_side = (a.x() == zero && b.x() == zero) || (a.x() == width && b.x() == width) ||
                         (a.y() == zero && b.y() == zero) || (a.y() == height && b.y() == height);
    if (!on_side)
      return fail("border segment ", std::size_t(source(h, mesh)), "-",
                  std::size_t(target(h, mesh)), " is not on a side of the domain");
  }
  {
    std::vector<bool> seen(num_halfedges(mesh), false);
    for (auto h : halfedges(mesh)) {
      if (!is_border(h, mesh) || seen[std::size_t(h)]) continue;
      ++border_cycles;
      for (auto g : CGAL::halfedges_around_face(h, mesh)) seen[std::size_t(g)] = true;
    }
  }
  if (border_cycles != 1)
    return fail("the border has ", border_cycles, " cycles; a skeleton has exactly one");

  // Summed in the exact number type (internal::exact_value), not as a chain of lazy
  // sums: under Epeck a chain of many thousand lazy additions would recurse
  // that deep when it is finally evaluated.
  using Exact = internal::Exact_value_type<FT>;
  Exact total(0);
  for (auto f : faces(mesh))
    total += internal::exact_value(internal::element_area(internal::element_points(f, mesh, vpm), gt));
  const Exact expected = internal::exact_value(width * height);
  const bool tiles = CGAL::Algebraic_structure_traits<FT>::Is_exact::value
                         ? total == expected
                         : std::abs(CGAL::to_double(total) - CGAL::to_double(expected)) <=
                               1e-9 * CGAL::to_double(expected);
  if (!tiles)
    return fail("the elements cover an area of ", CGAL::to_double(total), ", not W * H = ",
                CGAL::to_double(expected));

  if (const auto mobility = internal::find_property_map<typename Mesh::Vertex_index, Mobility>(
          mesh, "v:mobility")) {
    for (auto v : vertices(mesh))
      if (get(*mobility, v) != boundary_mobility(get(vpm, v), domain))
        return fail("node ", std::size_t(v), " has a mobility that does not match its position");
  }
  if (periodicity(mesh) != Periodicity::none)
    if (std::string problem = check_partners(mesh, domain); !problem.empty()) return fail(problem);
  return {};
}

namespace internal {
/// The named parameters is_valid_skeleton reads (doc/named_parameters.md).
struct Is_valid_skeleton_reads : Reads<CGAL::internal_np::vertex_point_t, internal_np::illegal_elements_allowed_t> {};
} // namespace internal

/// True iff check_skeleton(mesh, domain, np) finds no problem.
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
bool is_valid_skeleton(const Mesh& mesh, const Domain& domain,
                       const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Is_valid_skeleton_reads>(np);
  return check_skeleton(mesh, domain, np).valid();
}

} // namespace phasemesh

#endif // PHASEMESH_IS_VALID_SKELETON_H
