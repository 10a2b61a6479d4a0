// phasemesh/groups.h -- OOF2's node groups and element groups: named sets of
// nodes and of elements, kept with the mesh (doc/file_formats.md).
//
//   node_group_map(mesh, name)     -> the v:group:NAME property map (bool)
//   element_group_map(mesh, name)  -> the f:group:NAME property map (bool)
//   node_group_names(mesh), element_group_names(mesh)
//   node_group(mesh, name), element_group(mesh, name) -> the members
//
// A group is a Boolean property map whose name starts with "v:group:" or
// "f:group:"; a map exists for each group of the mesh, so a copy of the mesh
// copies its groups. The JSON skeleton files read and write them as OOF2's
// reference files have them ("node_groups", "element_groups": a name and its
// members' indices). The modifiers keep them by OOF2's rule, that a new
// element or node is in a group when everything it was made from was: the
// node movers move nodes and change no membership; Refine puts each child
// element in its parent's groups, and its new nodes in none; Split Quads,
// Merge Triangles, Swap Edges and Rationalize put the elements they make in
// the groups that held every element they replaced; a node that a change
// removes leaves its groups, and a node it keeps keeps them.
#ifndef PHASEMESH_GROUPS_H
#define PHASEMESH_GROUPS_H

#include <phasemesh/internal/property_maps.h>

#include <CGAL/boost/graph/iterator.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

inline const char* node_group_prefix() { return "v:group:"; }
inline const char* element_group_prefix() { return "f:group:"; }

/// The membership map of the node group `name` (made, empty, if it is new).
template <class Mesh>
auto node_group_map(Mesh& mesh, const std::string& name) {
  return mesh.template add_property_map<typename Mesh::Vertex_index, bool>(node_group_prefix() + name, false).first;
}

/// The membership map of the element group `name` (made, empty, if it is new).
template <class Mesh>
auto element_group_map(Mesh& mesh, const std::string& name) {
  return mesh.template add_property_map<typename Mesh::Face_index, bool>(element_group_prefix() + name, false).first;
}

namespace internal {

template <class Key, class Mesh>
std::vector<std::string> group_names(const Mesh& mesh, const std::string& prefix) {
  std::vector<std::string> names;
  for (const std::string& p : mesh.template properties<Key>())
    if (p.compare(0, prefix.size(), prefix) == 0 && find_property_map<Key, bool>(mesh, p))
      names.push_back(p.substr(prefix.size()));
  return names;
}

/// The keys in `range` that are in the group map `name` (none if there is
/// no such map).
template <class Key, class Mesh, class Range>
std::vector<Key> group_members(const Mesh& mesh, const Range& range, const std::string& name) {
  std::vector<Key> members;
  if (const auto map = find_property_map<Key, bool>(mesh, name))
    for (Key k : range)
      if (get(*map, k)) members.push_back(k);
  return members;
}

} // namespace internal

/// The names of the mesh's node groups.
template <class Mesh>
std::vector<std::string> node_group_names(const Mesh& mesh) {
  return internal::group_names<typename Mesh::Vertex_index>(mesh, node_group_prefix());
}

/// The names of the mesh's element groups.
template <class Mesh>
std::vector<std::string> element_group_names(const Mesh& mesh) {
  return internal::group_names<typename Mesh::Face_index>(mesh, element_group_prefix());
}

/// The nodes of the group `name`, in the mesh's order (none if there is no
/// such group).
template <class Mesh>
std::vector<typename Mesh::Vertex_index> node_group(const Mesh& mesh, const std::string& name) {
  return internal::group_members<typename Mesh::Vertex_index>(mesh, mesh.vertices(), node_group_prefix() + name);
}

/// The elements of the group `name`, in the mesh's order (none if there is no
/// such group).
template <class Mesh>
std::vector<typename Mesh::Face_index> element_group(const Mesh& mesh, const std::string& name) {
  return internal::group_members<typename Mesh::Face_index>(mesh, mesh.faces(), element_group_prefix() + name);
}

namespace internal {

/// The groups of a mesh, found once, for a modifier that replaces elements
/// or remakes nodes: what a set of old elements had in common, given to the
/// new ones; a node's memberships, given to its remade self.
template <class Mesh>
class Group_membership {
public:
  using Vertex = typename Mesh::Vertex_index;
  using Face = typename Mesh::Face_index;
  using Membership = std::vector<char>;

  explicit Group_membership(Mesh& mesh) {
    for (const std::string& name : element_group_names(mesh)) faces_.push_back(element_group_map(mesh, name));
    for (const std::string& name : node_group_names(mesh)) nodes_.push_back(node_group_map(mesh, name));
  }
  bool has_element_groups() const { return !faces_.empty(); }

  /// The element groups that hold every one of `faces`.
  template <class Faces>
  Membership common(const Faces& faces) const {
    Membership m(faces_.size(), faces.empty() ? 0 : 1);
    for (std::size_t g = 0; g < faces_.size(); ++g)
      for (Face f : faces) m[g] = m[g] && get(faces_[g], f);
    return m;
  }
  template <class Faces>
  void give(const Faces& faces, const Membership& m) const {
    for (std::size_t g = 0; g < faces_.size(); ++g)
      for (Face f : faces) put(faces_[g], f, m[g] != 0);
  }
  Membership of(Vertex v) const {
    Membership m(nodes_.size(), 0);
    for (std::size_t g = 0; g < nodes_.size(); ++g) m[g] = get(nodes_[g], v);
    return m;
  }
  void give(Vertex v, const Membership& m) const {
    for (std::size_t g = 0; g < nodes_.size(); ++g) put(nodes_[g], v, m[g] != 0);
  }

private:
  using Face_map = decltype(element_group_map(std::declval<Mesh&>(), std::string()));
  using Node_map = decltype(node_group_map(std::declval<Mesh&>(), std::string()));
  std::vector<Face_map> faces_;
  std::vector<Node_map> nodes_;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_GROUPS_H
