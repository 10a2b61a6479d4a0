// phasemesh/is_valid_skeleton_3.h -- check_skeleton_3: every invariant of a
// 3D skeleton (doc/skeleton_3.md).
//
// check_skeleton_3(skeleton) returns an empty problem when
// - the skeleton has an element, and its triangulation is valid
//   (Triangulation_data_structure_3::is_valid: neighbours are mutual, every
//   face is shared by exactly two cells, the boundary closed by the infinite
//   vertex), every node in some element and vertex(n)->info() == n,
//   cell(e)->info() == e, cell(e)'s vertices element(e)'s nodes;
// - every node lies in the box [0, X] x [0, Y] x [0, Z], and its mobility is
//   the one its position gives (a coordinate on a side is fixed, none other);
// - every boundary face lies in one side of the box;
// - every element has positive volume (the kernel's Orientation_3) and,
//   unless illegal_elements_allowed, is legal (energy_3.h);
// - the volumes sum to X Y Z: exactly under an exact kernel, to a relative
//   1e-10 otherwise.
// Otherwise `problem` says what is wrong, naming the node or element.
#ifndef PHASEMESH_IS_VALID_SKELETON_3_H
#define PHASEMESH_IS_VALID_SKELETON_3_H

#include <phasemesh/energy_3.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/Algebraic_structure_traits.h>
#include <CGAL/exceptions.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace phasemesh {

namespace internal {
struct Check_skeleton_3_reads : Reads<internal_np::illegal_elements_allowed_t> {};
} // namespace internal

template <class K, class NamedParameters = parameters::Default_named_parameters>
Skeleton_check check_skeleton_3(const Skeleton_3<K>& skeleton, const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Check_skeleton_3_reads>(np);
  using FT = typename K::FT;
  auto fail = [](auto&&... parts) {
    std::ostringstream s;
    (s << ... << parts);
    return Skeleton_check{s.str()};
  };
  const auto& tr = skeleton.triangulation();
  if (skeleton.number_of_elements() == 0) return fail("the skeleton has no element");
  {
    // Before TDS_3's own check, which asserts on a vertex without a cell.
    std::vector<char> in_element(skeleton.number_of_nodes(), 0);
    for (const auto& t : skeleton.elements())
      for (auto n : t) in_element[n] = 1;
    for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n)
      if (!in_element[n]) return fail("node ", n, " is in no element");
  }
  // TDS_3's check asserts (CGAL throws Failure_exception) on some broken
  // structures, such as a vertex whose link is not a sphere (the Euler
  // relation fails): that is a refusal here, not an error.
  bool valid = false;
  try {
    valid = tr.tds().is_valid();
  } catch (const CGAL::Failure_exception&) {
    valid = false;
  }
  if (!valid)
    return fail("the tetrahedra do not form a valid triangulation data structure (for example, blocks of elements "
                "that meet only at a node or a segment)");
  if (tr.number_of_vertices() != skeleton.number_of_nodes())
    return fail("the triangulation has ", tr.number_of_vertices(), " vertices for ", skeleton.number_of_nodes(), " nodes");
  if (tr.number_of_finite_cells() != skeleton.number_of_elements())
    return fail("the triangulation has ", tr.number_of_finite_cells(), " cells for ", skeleton.number_of_elements(),
                " elements");
  std::vector<char> used(skeleton.number_of_nodes(), 0);
  for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e) {
    const auto c = skeleton.cell(e);
    if (c->info() != e) return fail("cell ", e, " carries the index ", c->info());
    for (int i = 0; i < 4; ++i) {
      if (c->vertex(i)->info() != skeleton.element(e)[i])
        return fail("element ", e, "'s corner ", i, " is not its cell's vertex ", i);
      used[skeleton.element(e)[i]] = 1;
    }
  }
  const auto& size = skeleton.size();
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n) {
    if (skeleton.vertex(n)->info() != n) return fail("vertex ", n, " carries the index ", skeleton.vertex(n)->info());
    if (!used[n]) return fail("node ", n, " is in no element");
    const auto& p = skeleton.point(n);
    const FT c[3] = {p.x(), p.y(), p.z()};
    for (int a = 0; a < 3; ++a)
      if (c[a] < FT(0) || c[a] > size[a])
        return fail("node ", n, " at (", CGAL::to_double(p.x()), ", ", CGAL::to_double(p.y()), ", ",
                    CGAL::to_double(p.z()), ") is outside the box");
    if (skeleton.mobility(n) != skeleton.mobility_at(p))
      return fail("node ", n, " has a mobility that does not match its position");
  }
  for (auto f = tr.finite_facets_begin(); f != tr.finite_facets_end(); ++f) {
    auto c = f->first;
    int i = f->second;
    if (!tr.is_infinite(c) && !tr.is_infinite(c->neighbor(i))) continue;
    if (tr.is_infinite(c)) {
      const auto d = c->neighbor(i);
      i = d->index(c);
      c = d;
    }
    bool on_side = false;
    for (int a = 0; a < 3 && !on_side; ++a)
      for (const FT& v : {FT(0), size[a]}) {
        bool all = true;
        for (int k = 1; k < 4; ++k) {
          const auto& p = c->vertex((i + k) & 3)->point();
          if ((a == 0 ? p.x() : a == 1 ? p.y() : p.z()) != v) all = false;
        }
        if (all) on_side = true;
      }
    if (!on_side)
      return fail("a boundary face of element ", c->info(), " is not on a side of the box");
  }
  const bool illegal_allowed =
      parameters::choose_parameter(parameters::get_parameter(np, internal_np::illegal_elements_allowed), false);
  using Exact = internal::Exact_value_type<FT>;
  Exact total(0);
  for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e) {
    const auto& t = skeleton.element(e);
    const auto &p0 = skeleton.point(t[0]), &p1 = skeleton.point(t[1]), &p2 = skeleton.point(t[2]),
               &p3 = skeleton.point(t[3]);
    if (K().orientation_3_object()(p0, p1, p2, p3) != CGAL::POSITIVE)
      return fail("element ", e, " does not have a positive volume");
    if (!illegal_allowed && is_illegal_tetrahedron(p0, p1, p2, p3)) return fail("element ", e, " is illegal");
    total += internal::exact_value(signed_volume_3(p0, p1, p2, p3));
  }
  const Exact expected = internal::exact_value(FT(size[0] * size[1] * size[2]));
  const bool tiles = CGAL::Algebraic_structure_traits<FT>::Is_exact::value
                         ? total == expected
                         : std::abs(CGAL::to_double(total) - CGAL::to_double(expected)) <=
                               1e-10 * CGAL::to_double(expected);
  if (!tiles)
    return fail("the elements fill a volume of ", CGAL::to_double(total), ", not X Y Z = ", CGAL::to_double(expected));
  return {};
}

} // namespace phasemesh

#endif // PHASEMESH_IS_VALID_SKELETON_3_H
