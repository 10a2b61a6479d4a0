// phasemesh/internal/mesh_geometry.h -- the vertex point map and geometric
// traits an algorithm uses, resolved from its named parameters
// (vertex_point_map, default the mesh's points; geom_traits, default the
// kernel of the point type). Not documented API.
#ifndef PHASEMESH_INTERNAL_MESH_GEOMETRY_H
#define PHASEMESH_INTERNAL_MESH_GEOMETRY_H

#include <phasemesh/named_function_parameters.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/properties.h>

#include <boost/property_map/property_map.hpp>

#include <utility>

namespace phasemesh {
namespace internal {

/// (vertex point map, geometric traits) of `mesh` under `np`, by value.
template <class Mesh, class NamedParameters>
auto mesh_geometry(const Mesh& mesh, const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, mesh));
  using Point = typename boost::property_traits<std::decay_t<decltype(vpm)>>::value_type;
  using Kernel = typename CGAL::Kernel_traits<Point>::Kernel;
  const auto gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  return std::make_pair(vpm, gt);
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_MESH_GEOMETRY_H
