// phasemesh/grid_skeleton.h -- the initial skeleton: a regular grid of quads or
// triangles over the domain (OOF2's OOF.Skeleton.New, doc/method.md
// section 2.1).
//
// make_grid_skeleton(mesh, domain, m, n, np) replaces the content of `mesh`
// with an m x n grid of cells:
// - (m + 1)(n + 1) nodes; node i * (m + 1) + j is row i (from the bottom),
//   column j, at x = j * (W / m), y = i * (H / n), except that the last column
//   and row are exactly W and H (OOF2's round-off rule: test RoundOff);
// - quadrilateral cells: cell (i, j) is the quad [ll, lr, ur, ul], cells row
//   by row from the bottom left;
// - triangle cells: each cell is cut along one diagonal into two triangles,
//   chosen by the arrangement:
//   | Arrangement  | diagonal of cell (i, j)               | triangles           |
//   |--------------|---------------------------------------|---------------------|
//   | conservative | ll -> ur                              | [ll,ur,ul] [ur,ll,lr] |
//   | liberal      | lr -> ul                              | [lr,ul,ll] [ul,lr,ur] |
//   | moderate     | ll -> ur if i + j is odd, else lr->ul |                     |
//   | middling     | the opposite parity of moderate       |                     |
//   | anarchic     | random per cell, from random_seed     |                     |
// - v:pinned false everywhere and v:mobility from the exact coordinates
//   (phasemesh/skeleton.h);
// - with a periodicity, the skeleton is periodic (phasemesh/periodicity.h):
//   the grid's nodes on opposite sides already match.
//
// Named parameters:
// - element_shape: Element_shape::quadrilateral (default, OOF2's QuadSkeleton)
//   or Element_shape::triangle;
// - arrangement: the triangle arrangement, default Arrangement::moderate
//   (OOF2's default);
// - random_seed: unsigned int, seed of the anarchic arrangement, default 0;
//   the same seed gives the same grid on every platform;
// - periodicity: Periodicity::none (default), x (left-right), y
//   (top-bottom) or xy (OOF2's left_right_periodicity and
//   top_bottom_periodicity);
// - geom_traits: a model of Kernel, default the kernel of the point type.
//
// Throws Invalid_parameter, leaving `mesh` untouched, if m or n is 0, if the
// grid would have more than max_grid_nodes nodes, or if the domain is invalid.
#ifndef PHASEMESH_GRID_SKELETON_H
#define PHASEMESH_GRID_SKELETON_H

#include <phasemesh/concepts.h>
#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Kernel_traits.h>

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace phasemesh {

/// The largest number of nodes make_grid_skeleton makes (2^27).
constexpr std::size_t max_grid_nodes = std::size_t(1) << 27;

/// The shape of the elements of a grid skeleton.
enum class Element_shape { quadrilateral, triangle };

/// How the cells of a triangle grid are cut (OOF2's TriSkeleton arrangement).
enum class Arrangement { conservative, liberal, moderate, middling, anarchic };

namespace internal {

template <class Mesh, class NamedParameters>
void make_grid_skeleton_worker(Mesh& mesh, const Domain& domain, std::size_t x_elements,
                        std::size_t y_elements,
                        const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Point = typename Mesh::Point;
  using Kernel = typename CGAL::Kernel_traits<Point>::Kernel;
  using FT = typename Kernel::FT;
  using Vertex = typename Mesh::Vertex_index;

  const Element_shape shape = choose_parameter(
      get_parameter(np, internal_np::element_shape), Element_shape::quadrilateral);
  const Arrangement arrangement =
      choose_parameter(get_parameter(np, internal_np::arrangement), Arrangement::moderate);
  const unsigned int seed =
      choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  const Periodicity periodic =
      choose_parameter(get_parameter(np, internal_np::periodicity), Periodicity::none);

  check_domain(domain);
  if (x_elements == 0 || y_elements == 0)
    throw Invalid_parameter("a grid skeleton needs at least 1 x 1 elements, got " +
                            std::to_string(x_elements) + " x " + std::to_string(y_elements));
  if (x_elements > max_grid_nodes || y_elements > max_grid_nodes ||
      (x_elements + 1) * (y_elements + 1) > max_grid_nodes)
    throw Invalid_parameter("a " + std::to_string(x_elements) + " x " +
                            std::to_string(y_elements) + " grid has more than the " +
                            std::to_string(max_grid_nodes) + " nodes phasemesh makes");
  if (shape != Element_shape::quadrilateral && shape != Element_shape::triangle)
    throw Invalid_parameter("unknown element shape");
  if (shape == Element_shape::triangle && int(arrangement) > int(Arrangement::anarchic))
    throw Invalid_parameter("unknown triangle arrangement");
  if (int(periodic) < 0 || int(periodic) > int(Periodicity::xy))
    throw Invalid_parameter("unknown periodicity");

  const std::size_t m = x_elements, n = y_elements;
  Mesh grid;
  grid.reserve(typename Mesh::size_type((m + 1) * (n + 1)),
               typename Mesh::size_type(m * (n + 1) + n * (m + 1) + m * n),
               typename Mesh::size_type(shape == Element_shape::triangle ? 2 * m * n : m * n));
  auto point = gt.construct_point_2_object();
  const FT width(domain.width), height(domain.height);
  const FT dx = width / FT(double(m)), dy = height / FT(double(n));
  std::vector<Vertex> node((m + 1) * (n + 1));
  for (std::size_t i = 0; i <= n; ++i) {
    const FT y = i == n ? height : FT(double(i)) * dy;
    for (std::size_t j = 0; j <= m; ++j) {
      const FT x = j == m ? width : FT(double(j)) * dx;
      node[i * (m + 1) + j] = grid.add_vertex(point(x, y));
    }
  }
  std::mt19937 random(seed);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      const Vertex ll = node[i * (m + 1) + j], lr = node[i * (m + 1) + j + 1];
      const Vertex ul = node[(i + 1) * (m + 1) + j], ur = node[(i + 1) * (m + 1) + j + 1];
      if (shape == Element_shape::quadrilateral) {
        grid.add_face(ll, lr, ur, ul);
        continue;
      }
      bool lean_right = true; // diagonal ll -> ur
      switch (arrangement) {
      case Arrangement::conservative: lean_right = true; break;
      case Arrangement::liberal: lean_right = false; break;
      case Arrangement::moderate: lean_right = (i + j) % 2 == 1; break;
      case Arrangement::middling: lean_right = (i + j) % 2 == 0; break;
      case Arrangement::anarchic: lean_right = (random() >> 31) != 0; break;
      }
      if (lean_right) {
        grid.add_face(ll, ur, ul);
        grid.add_face(ur, ll, lr);
      } else {
        grid.add_face(lr, ul, ll);
        grid.add_face(ul, lr, ur);
      }
    }
  }
  pinned_map(grid);
  assign_boundary_mobility(grid, domain);
  set_periodicity(grid, periodic);
  mesh = std::move(grid);
}

} // namespace internal

namespace internal {
/// The named parameters make_grid_skeleton reads (doc/named_parameters.md).
struct Make_grid_skeleton_reads : Reads<internal_np::element_shape_t, internal_np::arrangement_t, internal_np::periodicity_t,
            CGAL::internal_np::random_seed_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
void make_grid_skeleton(Mesh& mesh, const Domain& domain, std::size_t x_elements,
                        std::size_t y_elements,
                        const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Make_grid_skeleton_reads>(np);
  if constexpr (check_skeleton_mesh<Mesh>())
    internal::make_grid_skeleton_worker(mesh, domain, x_elements, y_elements, np);
}

} // namespace phasemesh

#endif // PHASEMESH_GRID_SKELETON_H
