// phasemesh/internal/property_maps.h -- create-or-get and find for named
// Surface_mesh property maps, the same on CGAL 5.5 and CGAL 6 (which changed
// the return type of Surface_mesh::property_map from std::pair to
// std::optional). Not documented API.
#ifndef PHASEMESH_INTERNAL_PROPERTY_MAPS_H
#define PHASEMESH_INTERNAL_PROPERTY_MAPS_H

#include <optional>
#include <string>
#include <utility>

namespace phasemesh {
namespace internal {

template <class Map>
std::optional<Map> as_optional(const std::pair<Map, bool>& found) {
  return found.second ? std::optional<Map>(found.first) : std::nullopt;
}
template <class Map>
std::optional<Map> as_optional(const std::optional<Map>& found) {
  return found;
}

/// The property map `name` of `mesh`, created with `default_value` if absent.
template <class Key, class T, class Mesh>
typename Mesh::template Property_map<Key, T>
get_or_create_property_map(Mesh& mesh, const std::string& name, const T& default_value) {
  return mesh.template add_property_map<Key, T>(name, default_value).first;
}

/// The property map `name` of `mesh`, if it exists with value type T.
template <class Key, class T, class Mesh>
std::optional<typename Mesh::template Property_map<Key, T>>
find_property_map(const Mesh& mesh, const std::string& name) {
  return as_optional(mesh.template property_map<Key, T>(name));
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_PROPERTY_MAPS_H
