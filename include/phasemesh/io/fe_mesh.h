// phasemesh/io/fe_mesh.h -- writing a skeleton for finite-element codes:
// Gmsh (.msh, format 4.1 ASCII) and Abaqus (.inp).
//
// Both number nodes and elements from 1 in mesh order and group the elements
// by dominant category (f:category; compute it first with
// compute_homogeneity, or write after a modifier, which fills it; -1 means
// illegal):
// - write_gmsh: one surface entity and one physical group "category_c" (tag
//   c + 1) per category, elements as 3-node triangles (type 2) and 4-node
//   quadrangles (type 3), nodes at z = 0;
// - write_abaqus: *Node, *Element blocks of type CPS3 and CPS4 (plane stress),
//   one *Elset "category_c" per category and one *Nset per side of the domain
//   (bottom, right, top, left).
// The path overloads write atomically. Throws Invalid_skeleton for a face
// that is neither a triangle nor a quad, Invalid_parameter if f:category is
// missing.
#ifndef PHASEMESH_IO_FE_MESH_H
#define PHASEMESH_IO_FE_MESH_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/internal/property_maps.h>
#include <phasemesh/skeleton.h>

#include <CGAL/number_utils.h>

#include <cstddef>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace phasemesh {

namespace internal {

template <class Mesh>
struct Fe_numbering {
  std::vector<std::size_t> node;                        // vertex index -> 1-based node number
  std::map<int, std::vector<typename Mesh::Face_index>> by_category;
};

template <class Mesh>
Fe_numbering<Mesh> fe_numbering(const Mesh& mesh) {
  using Face = typename Mesh::Face_index;
  const auto category = find_property_map<Face, int>(mesh, "f:category");
  if (!category)
    throw Invalid_parameter("finite-element output needs the element categories (f:category): "
                            "call compute_homogeneity first");
  Fe_numbering<Mesh> n;
  n.node.assign(mesh.num_vertices() + mesh.number_of_removed_vertices(), 0);
  std::size_t next = 1;
  for (auto v : mesh.vertices()) n.node[std::size_t(v)] = next++;
  for (Face f : mesh.faces()) {
    if (mesh.degree(f) != 3 && mesh.degree(f) != 4)
      throw Invalid_skeleton("finite-element output: element " + std::to_string(std::size_t(f)) +
                             " is neither a triangle nor a quadrilateral");
    n.by_category[get(*category, f)].push_back(f);
  }
  return n;
}

inline std::string category_name(int c) { return c < 0 ? "illegal" : "category_" + std::to_string(c); }

} // namespace internal

template <class Mesh>
void write_gmsh(std::ostream& out, const Mesh& mesh) {
  const auto n = internal::fe_numbering(mesh);
  const auto old_precision = out.precision(17);
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n" << n.by_category.size() << '\n';
  int tag = 1;
  std::map<int, int> tag_of;
  for (const auto& [c, faces] : n.by_category) {
    tag_of[c] = tag;
    out << "2 " << tag << " \"" << internal::category_name(c) << "\"\n";
    ++tag;
  }
  out << "$EndPhysicalNames\n$Entities\n0 0 " << n.by_category.size() << " 0\n";
  for (const auto& [c, faces] : n.by_category) out << tag_of[c] << " 0 0 0 0 0 0 1 " << tag_of[c] << " 0\n";
  out << "$EndEntities\n$Nodes\n1 " << mesh.number_of_vertices() << " 1 " << mesh.number_of_vertices()
      << "\n2 " << tag_of.begin()->second << " 0 " << mesh.number_of_vertices() << '\n';
  for (auto v : mesh.vertices()) out << n.node[std::size_t(v)] << '\n';
  for (auto v : mesh.vertices())
    out << CGAL::to_double(mesh.point(v).x()) << ' ' << CGAL::to_double(mesh.point(v).y()) << " 0\n";
  out << "$EndNodes\n$Elements\n";
  std::size_t blocks = 0;
  for (const auto& [c, faces] : n.by_category) {
    bool tri = false, quad = false;
    for (auto f : faces) (mesh.degree(f) == 3 ? tri : quad) = true;
    blocks += std::size_t(tri) + std::size_t(quad);
  }
  out << blocks << ' ' << mesh.number_of_faces() << " 1 " << mesh.number_of_faces() << '\n';
  std::size_t element = 1;
  for (const auto& [c, faces] : n.by_category)
    for (std::size_t degree : {std::size_t(3), std::size_t(4)}) {
      std::size_t count = 0;
      for (auto f : faces) count += mesh.degree(f) == degree;
      if (count == 0) continue;
      out << "2 " << tag_of[c] << ' ' << (degree == 3 ? 2 : 3) << ' ' << count << '\n';
      for (auto f : faces) {
        if (mesh.degree(f) != degree) continue;
        out << element++;
        for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) out << ' ' << n.node[std::size_t(v)];
        out << '\n';
      }
    }
  out << "$EndElements\n";
  out.precision(old_precision);
}

template <class Mesh>
void write_abaqus(std::ostream& out, const Mesh& mesh, const Domain& domain) {
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  const auto n = internal::fe_numbering(mesh);
  const auto old_precision = out.precision(17);
  out << "*Heading\nphasemesh skeleton\n*Node\n";
  for (auto v : mesh.vertices())
    out << n.node[std::size_t(v)] << ", " << CGAL::to_double(mesh.point(v).x()) << ", "
        << CGAL::to_double(mesh.point(v).y()) << '\n';
  std::map<int, std::vector<std::size_t>> sets;
  std::size_t element = 1;
  for (std::size_t degree : {std::size_t(3), std::size_t(4)}) {
    bool any = false;
    for (const auto& [c, faces] : n.by_category)
      for (auto f : faces) {
        if (mesh.degree(f) != degree) continue;
        if (!any) out << "*Element, type=" << (degree == 3 ? "CPS3" : "CPS4") << '\n';
        any = true;
        out << element;
        for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) out << ", " << n.node[std::size_t(v)];
        out << '\n';
        sets[c].push_back(element++);
      }
  }
  auto write_list = [&](const std::vector<std::size_t>& ids) {
    for (std::size_t k = 0; k < ids.size(); ++k) out << ids[k] << (k + 1 == ids.size() || k % 16 == 15 ? "\n" : ", ");
  };
  for (const auto& [c, ids] : sets) {
    out << "*Elset, elset=" << internal::category_name(c) << '\n';
    write_list(ids);
  }
  const FT zero(0), width(domain.width), height(domain.height);
  const std::pair<const char*, int> sides[4] = {{"bottom", 0}, {"right", 1}, {"top", 2}, {"left", 3}};
  for (const auto& [name, side] : sides) {
    std::vector<std::size_t> ids;
    for (auto v : mesh.vertices()) {
      const auto& p = mesh.point(v);
      const bool on = side == 0 ? p.y() == zero : side == 1 ? p.x() == width : side == 2 ? p.y() == height : p.x() == zero;
      if (on) ids.push_back(n.node[std::size_t(v)]);
    }
    if (ids.empty()) continue;
    out << "*Nset, nset=" << name << '\n';
    write_list(ids);
  }
  out.precision(old_precision);
}

template <class Mesh>
void write_gmsh(const std::string& path, const Mesh& mesh) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_gmsh(out, mesh); });
}

template <class Mesh>
void write_abaqus(const std::string& path, const Mesh& mesh, const Domain& domain) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_abaqus(out, mesh, domain); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_FE_MESH_H
