// phasemesh/io/fe_mesh_3.h -- writing a 3D skeleton for finite-element codes
// and viewers: VTK (.vtu), Gmsh (.msh 4.1 ASCII) and Abaqus (.inp).
//
// All three number nodes and elements from the skeleton's order (from 1 in
// .msh and .inp), and write each tetrahedron's corners as the skeleton holds
// them (positive volume: corners 0, 1, 2 counter-clockwise seen from corner
// 3, the order VTK, Gmsh and Abaqus expect). Elements are grouped by their
// dominant category (the category property; refine_3 and
// update_homogeneity_3 fill it, -1 means illegal or unknown).
// - write_vtu_3: VTK_TETRA (10) cells; point data "pinned" (0/1); cell data
//   "category" (Int32), "homogeneity" (Float64, NaN if not computed) and
//   "shape_energy" (Float64, OOF3D's, computed here).
// - write_gmsh_3: one volume entity and one physical group "category_c" per
//   category (dimension 3, 4-node tetrahedra, type 4), and the box's six
//   faces (the named face boundaries "Xmin" ... "Zmax" that have triangles)
//   as surface entities with physical groups of 3-node triangles (type 2),
//   oriented outward.
// - write_abaqus_3: *Node, *Element TYPE=C3D4, one *Elset "category_c" per
//   category, and one *Nset per box face ("Xmin" ... "Zmax", the nodes whose
//   coordinate lies on that side).
// The path overloads write atomically.
#ifndef PHASEMESH_IO_FE_MESH_3_H
#define PHASEMESH_IO_FE_MESH_3_H

#include <phasemesh/energy_3.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace phasemesh {

namespace internal {

inline std::string category_3_name(int c) { return c < 0 ? "illegal" : "category_" + std::to_string(c); }

template <class K>
std::map<int, std::vector<std::uint32_t>> elements_by_category(const Skeleton_3<K>& s) {
  std::map<int, std::vector<std::uint32_t>> out;
  for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) out[s.category(e)].push_back(e);
  return out;
}

template <class K>
std::array<double, 3> point_3_doubles(const Skeleton_3<K>& s, std::uint32_t n) {
  const auto& p = s.point(n);
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

/// The nodes on each of the box's six sides ("Xmin" ... "Zmax").
template <class K>
std::map<std::string, std::vector<std::uint32_t>> box_side_nodes(const Skeleton_3<K>& s) {
  std::map<std::string, std::vector<std::uint32_t>> out;
  for (int a = 0; a < 3; ++a)
    for (int high = 0; high < 2; ++high) {
      auto& nodes = out[std::string(1, "XYZ"[a]) + (high ? "max" : "min")];
      const typename K::FT side = high ? s.size()[a] : typename K::FT(0);
      for (std::uint32_t n = 0; n < s.number_of_nodes(); ++n) {
        const auto& p = s.point(n);
        if ((a == 0 ? p.x() : a == 1 ? p.y() : p.z()) == side) nodes.push_back(n);
      }
    }
  return out;
}

} // namespace internal

template <class K>
void write_vtu_3(std::ostream& out, const Skeleton_3<K>& s) {
  const auto old_precision = out.precision(17);
  const std::size_t n = s.number_of_nodes(), m = s.number_of_elements();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << m << "\">\n"
      << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::uint32_t v = 0; v < n; ++v) {
    const auto p = internal::point_3_doubles(s, v);
    out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& t : s.elements()) out << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < m; ++e) out << 4 * (e + 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < m; ++e) out << "10\n";
  out << "</DataArray>\n</Cells>\n<PointData>\n<DataArray type=\"UInt8\" Name=\"pinned\" format=\"ascii\">\n";
  for (std::uint32_t v = 0; v < n; ++v) out << (s.pinned(v) ? 1 : 0) << '\n';
  out << "</DataArray>\n</PointData>\n<CellData>\n<DataArray type=\"Int32\" Name=\"category\" format=\"ascii\">\n";
  for (std::uint32_t e = 0; e < m; ++e) out << s.category(e) << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"homogeneity\" format=\"ascii\">\n";
  for (std::uint32_t e = 0; e < m; ++e) {
    const double h = s.homogeneity(e);
    if (std::isnan(h)) out << "NaN\n";
    else out << h << '\n';
  }
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"shape_energy\" format=\"ascii\">\n";
  for (std::uint32_t e = 0; e < m; ++e) {
    const auto& t = s.element(e);
    out << Oof3d_shape_energy_3()(s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])) << '\n';
  }
  out << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  out.precision(old_precision);
}

template <class K>
void write_gmsh_3(std::ostream& out, const Skeleton_3<K>& s) {
  const auto old_precision = out.precision(17);
  const auto by_category = internal::elements_by_category(s);
  std::vector<std::pair<std::string, std::vector<Skeleton_3_groups::Face>>> sides;
  for (const char* name : {"Xmin", "Xmax", "Ymin", "Ymax", "Zmin", "Zmax"}) {
    const auto found = s.groups().face_boundaries.find(name);
    if (found != s.groups().face_boundaries.end() && !found->second.empty()) sides.emplace_back(name, found->second);
  }
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n" << by_category.size() + sides.size() << '\n';
  std::map<int, int> tag_of;
  int tag = 1;
  for (const auto& entry : by_category) {
    tag_of[entry.first] = tag;
    out << "3 " << tag << " \"" << internal::category_3_name(entry.first) << "\"\n";
    ++tag;
  }
  const int first_side_tag = tag;
  for (std::size_t k = 0; k < sides.size(); ++k) out << "2 " << first_side_tag + int(k) << " \"" << sides[k].first << "\"\n";
  const double box[3] = {CGAL::to_double(s.size()[0]), CGAL::to_double(s.size()[1]), CGAL::to_double(s.size()[2])};
  out << "$EndPhysicalNames\n$Entities\n0 0 " << sides.size() << ' ' << by_category.size() << '\n';
  for (std::size_t k = 0; k < sides.size(); ++k) {
    const int axis = sides[k].first[0] - 'X';
    const bool high = sides[k].first[2] == 'a';
    double lo[3] = {0, 0, 0}, hi[3] = {box[0], box[1], box[2]};
    lo[axis] = hi[axis] = high ? box[axis] : 0.0;
    out << k + 1 << ' ' << lo[0] << ' ' << lo[1] << ' ' << lo[2] << ' ' << hi[0] << ' ' << hi[1] << ' ' << hi[2]
        << " 1 " << first_side_tag + int(k) << " 0\n";
  }
  for (const auto& entry : by_category)
    out << tag_of[entry.first] << " 0 0 0 " << box[0] << ' ' << box[1] << ' ' << box[2] << " 1 " << tag_of[entry.first]
        << " 0\n";
  const std::size_t n = s.number_of_nodes();
  out << "$EndEntities\n$Nodes\n1 " << n << " 1 " << n << "\n3 " << tag_of.begin()->second << " 0 " << n << '\n';
  for (std::size_t v = 1; v <= n; ++v) out << v << '\n';
  for (std::uint32_t v = 0; v < n; ++v) {
    const auto p = internal::point_3_doubles(s, v);
    out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  std::size_t triangles = 0;
  for (const auto& side : sides) triangles += side.second.size();
  const std::size_t elements = s.number_of_elements() + triangles;
  out << "$EndNodes\n$Elements\n" << by_category.size() + sides.size() << ' ' << elements << " 1 " << elements << '\n';
  std::size_t element = 1;
  for (const auto& [c, members] : by_category) {
    out << "3 " << tag_of[c] << " 4 " << members.size() << '\n';
    for (std::uint32_t e : members) {
      const auto& t = s.element(e);
      out << element++ << ' ' << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << ' ' << t[3] + 1 << '\n';
    }
  }
  for (std::size_t k = 0; k < sides.size(); ++k) {
    out << "2 " << k + 1 << " 2 " << sides[k].second.size() << '\n';
    for (const auto& f : sides[k].second) out << element++ << ' ' << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  }
  out << "$EndElements\n";
  out.precision(old_precision);
}

template <class K>
void write_abaqus_3(std::ostream& out, const Skeleton_3<K>& s) {
  const auto old_precision = out.precision(17);
  out << "*Heading\nphasemesh 3D skeleton: " << s.number_of_nodes() << " nodes, " << s.number_of_elements()
      << " tetrahedra\n*Node\n";
  for (std::uint32_t v = 0; v < s.number_of_nodes(); ++v) {
    const auto p = internal::point_3_doubles(s, v);
    out << v + 1 << ", " << p[0] << ", " << p[1] << ", " << p[2] << '\n';
  }
  out << "*Element, TYPE=C3D4\n";
  for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
    const auto& t = s.element(e);
    out << e + 1 << ", " << t[0] + 1 << ", " << t[1] + 1 << ", " << t[2] + 1 << ", " << t[3] + 1 << '\n';
  }
  auto list = [&](const std::vector<std::uint32_t>& ids) {
    for (std::size_t i = 0; i < ids.size(); ++i) out << ids[i] + 1 << (i + 1 == ids.size() || i % 16 == 15 ? "\n" : ", ");
  };
  for (const auto& [c, members] : internal::elements_by_category(s)) {
    out << "*Elset, ELSET=" << internal::category_3_name(c) << '\n';
    list(members);
  }
  for (const auto& [name, nodes] : internal::box_side_nodes(s)) {
    out << "*Nset, NSET=" << name << '\n';
    list(nodes);
  }
  out.precision(old_precision);
}

template <class K>
void write_vtu_3(const std::string& path, const Skeleton_3<K>& s) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_vtu_3(out, s); });
}
template <class K>
void write_gmsh_3(const std::string& path, const Skeleton_3<K>& s) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_gmsh_3(out, s); });
}
template <class K>
void write_abaqus_3(const std::string& path, const Skeleton_3<K>& s) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_abaqus_3(out, s); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_FE_MESH_3_H
