// phasemesh/grid_skeleton_3.h -- the initial 3D skeleton: a regular grid of
// cubes over the volume's box, each cut into five tetrahedra (OOF3D's
// OOF.Skeleton.New with TetraSkeleton, doc/method_3.md section 2).
//
// make_grid_skeleton_3(skeleton, volume, m, n, l, np) replaces the content
// of `skeleton` with an m x n x l grid (m cubes along x, n along y, l
// along z) over [0, X] x [0, Y] x [0, Z], the volume's physical size:
// - (m + 1)(n + 1)(l + 1) nodes; node i (m + 1)(l + 1) + j (l + 1) + k is
//   the one at y index i, x index j, z index k (y outermost, z innermost),
//   at (j X / m, i Y / n, k Z / l), the last index exactly X, Y or Z;
// - 5 m n l tetrahedra, the cubes visited y outermost, then x, then z; the
//   cube (i, j, k), with corners named l/u (low/high y), l/r (low/high x),
//   b/f (low/high z), is cut
//     unflipped: (llf,urf,lrf,lrb) (llf,ulf,urf,ulb) (lrb,urf,urb,ulb)
//                (llf,lrb,llb,ulb) and the centre (llf,ulb,urf,lrb);
//     flipped:   (llf,ulf,lrf,llb) (ulf,urf,lrf,urb) (ulf,ulb,urb,llb)
//                (lrf,urb,lrb,llb) and the centre (ulf,urb,lrf,llb),
//   flipped = (arrangement is middling) xor (i + j + k is odd), so that
//   neighbouring cubes cut their common square along the same diagonal;
//   every tetrahedron has positive signed volume;
// - OOF3D's named boundaries (Skeleton_3_groups): the 8 corners
//   ("XminYminZmin" ...), the 12 box edges ("XmaxYmin" ..., segments
//   directed along the increasing axis) and the 6 faces ("Xmin" ... "Zmax",
//   the elements' boundary triangles);
// - nothing pinned, mobility from the exact coordinates (skeleton_3.h).
//
// Named parameters:
// - arrangement: Arrangement::moderate (default, OOF3D's) or
//   Arrangement::middling; the 2D-only arrangements are refused.
//
// Throws Invalid_parameter, leaving `skeleton` untouched, if m, n or l is 0
// or the grid would have more than max_grid_nodes nodes.
#ifndef PHASEMESH_GRID_SKELETON_3_H
#define PHASEMESH_GRID_SKELETON_3_H

#include <phasemesh/exceptions.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace phasemesh {

namespace internal {

struct Make_grid_skeleton_3_reads : Reads<internal_np::arrangement_t> {};

/// The oriented boundary triangles of `skeleton` on each of the box's six
/// faces, and its box edges and corners, as OOF3D names them.
template <class K>
void name_box_boundaries(Skeleton_3<K>& skeleton) {
  using FT = typename K::FT;
  using Node = std::uint32_t;
  Skeleton_3_groups& g = skeleton.groups();
  g.point_boundaries.clear();
  g.edge_boundaries.clear();
  g.face_boundaries.clear();
  const auto& size = skeleton.size();
  auto coordinate = [&](Node n, int a) -> FT {
    const auto& p = skeleton.point(n);
    return a == 0 ? p.x() : a == 1 ? p.y() : p.z();
  };
  auto side_name = [](int a, bool high) { return std::string(1, "XYZ"[a]) + (high ? "max" : "min"); };
  // Faces: a boundary face of an element, named by the side all its nodes lie on.
  for (std::size_t e = 0; e < skeleton.number_of_elements(); ++e) {
    const auto c = skeleton.cell(std::uint32_t(e));
    for (int i = 0; i < 4; ++i) {
      if (!skeleton.triangulation().is_infinite(c->neighbor(i))) continue;
      const auto& t = skeleton.element(std::uint32_t(e));
      // OOF3D's faces are listed counter-clockwise seen from outside.
      const auto corners = Skeleton_3<K>::outward_face_corners(i);
      const std::array<Node, 3> f = {t[corners[0]], t[corners[1]], t[corners[2]]};
      for (int a = 0; a < 3; ++a)
        for (int high = 0; high < 2; ++high) {
          const FT v = high ? size[a] : FT(0);
          if (coordinate(f[0], a) == v && coordinate(f[1], a) == v && coordinate(f[2], a) == v)
            g.face_boundaries[side_name(a, high)].push_back(f);
        }
    }
  }
  for (auto& entry : g.face_boundaries) std::sort(entry.second.begin(), entry.second.end());
  // Edges and corners: nodes fixed in two or three axes.
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      const int along = 3 - a - b;
      for (int ha = 0; ha < 2; ++ha)
        for (int hb = 0; hb < 2; ++hb) {
          std::vector<Node> line;
          for (Node n = 0; n < skeleton.number_of_nodes(); ++n)
            if (coordinate(n, a) == (ha ? size[a] : FT(0)) && coordinate(n, b) == (hb ? size[b] : FT(0)))
              line.push_back(n);
          std::sort(line.begin(), line.end(),
                    [&](Node p, Node q) { return coordinate(p, along) < coordinate(q, along); });
          auto& segments = g.edge_boundaries[side_name(a, ha) + side_name(b, hb)];
          for (std::size_t s = 0; s + 1 < line.size(); ++s) segments.push_back({line[s], line[s + 1]});
        }
    }
  for (Node n = 0; n < skeleton.number_of_nodes(); ++n)
    if (skeleton.mobility(n) == 7) {
      std::string name;
      for (int a = 0; a < 3; ++a) name += side_name(a, coordinate(n, a) == size[a]);
      g.point_boundaries[name].push_back(n);
    }
}

} // namespace internal

/// Makes an m x n x l grid of tetrahedral cubes over `volume`'s box (see the
/// file comment). Volume is a model of VolumeSamplingTraits.
template <class K, class Volume, class NamedParameters = parameters::Default_named_parameters>
void make_grid_skeleton_3(Skeleton_3<K>& skeleton, const Volume& volume, std::size_t m, std::size_t n,
                          std::size_t l, const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Make_grid_skeleton_3_reads>(np);
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using FT = typename K::FT;
  const Arrangement arrangement = choose_parameter(get_parameter(np, internal_np::arrangement), Arrangement::moderate);
  if (arrangement != Arrangement::moderate && arrangement != Arrangement::middling)
    throw Invalid_parameter("a 3D grid's arrangement is moderate or middling (OOF3D's TetraSkeleton)");
  if (m == 0 || n == 0 || l == 0)
    throw Invalid_parameter("a 3D grid needs at least one cube along each axis, got " + std::to_string(m) + " x " +
                            std::to_string(n) + " x " + std::to_string(l));
  if (double(m + 1) * double(n + 1) * double(l + 1) > double(max_grid_nodes))
    throw Invalid_parameter("a " + std::to_string(m) + " x " + std::to_string(n) + " x " + std::to_string(l) +
                            " grid has more than " + std::to_string(max_grid_nodes) + " nodes");
  const std::array<FT, 3> size = {FT(volume.physical_width()), FT(volume.physical_height()),
                                  FT(volume.physical_depth())};
  auto position = [](std::size_t index, std::size_t count, const FT& side) {
    if (index == 0) return FT(0);
    if (index == count) return side;
    return FT(double(index)) * side / FT(double(count));
  };
  std::vector<typename K::Point_3> nodes;
  nodes.reserve((m + 1) * (n + 1) * (l + 1));
  for (std::size_t i = 0; i <= n; ++i)
    for (std::size_t j = 0; j <= m; ++j)
      for (std::size_t k = 0; k <= l; ++k)
        nodes.emplace_back(position(j, m, size[0]), position(i, n, size[1]), position(k, l, size[2]));
  using Node = std::uint32_t;
  auto N = [&](std::size_t i, std::size_t j, std::size_t k) { return Node(i * (m + 1) * (l + 1) + j * (l + 1) + k); };
  std::vector<typename Skeleton_3<K>::Element> elements;
  elements.reserve(5 * m * n * l);
  const bool middling = arrangement == Arrangement::middling;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t k = 0; k < l; ++k) {
        const Node llb = N(i, j, k), lrb = N(i, j + 1, k), ulb = N(i + 1, j, k), urb = N(i + 1, j + 1, k);
        const Node llf = N(i, j, k + 1), lrf = N(i, j + 1, k + 1), ulf = N(i + 1, j, k + 1),
                   urf = N(i + 1, j + 1, k + 1);
        const bool flipped = middling != (((i + j + k) & 1) == 1);
        if (!flipped) {
          elements.push_back({llf, urf, lrf, lrb});
          elements.push_back({llf, ulf, urf, ulb});
          elements.push_back({lrb, urf, urb, ulb});
          elements.push_back({llf, lrb, llb, ulb});
          elements.push_back({llf, ulb, urf, lrb});
        } else {
          elements.push_back({llf, ulf, lrf, llb});
          elements.push_back({ulf, urf, lrf, urb});
          elements.push_back({ulf, ulb, urb, llb});
          elements.push_back({lrf, urb, lrb, llb});
          elements.push_back({ulf, urb, lrf, llb});
        }
      }
  Skeleton_3<K> grid(size, std::move(nodes), std::move(elements));
  internal::name_box_boundaries(grid);
  skeleton.swap(grid);
}

} // namespace phasemesh

#endif // PHASEMESH_GRID_SKELETON_3_H
