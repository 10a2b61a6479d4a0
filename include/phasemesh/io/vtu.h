// phasemesh/io/vtu.h -- writing a skeleton as a VTK XML unstructured grid
// (.vtu, ASCII), which ParaView, VisIt and meshio read.
//
// Points are (x, y, 0) with 17 significant digits; cells are VTK_TRIANGLE (5)
// and VTK_QUAD (9) in the mesh's order, nodes counter-clockwise. Point data:
// "pinned" (0/1) when v:pinned exists. Cell data: "category" (Int32) when
// f:category exists, "homogeneity" and "shape_energy" (Float64) when
// f:homogeneity and f:shape_energy exist (phasemesh/skeleton_statistics.h,
// assign_element_measures, fills all three).
// The path overload writes atomically (a temporary file renamed when complete).
// Throws Invalid_skeleton if a face is neither a triangle nor a quad.
#ifndef PHASEMESH_IO_VTU_H
#define PHASEMESH_IO_VTU_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/internal/property_maps.h>
#include <phasemesh/skeleton.h>

#include <CGAL/number_utils.h>

#include <cmath>
#include <cstddef>
#include <ios>
#include <ostream>
#include <string>
#include <vector>

namespace phasemesh {

template <class Mesh>
void write_vtu(std::ostream& out, const Mesh& mesh) {
  using Vertex = typename Mesh::Vertex_index;
  using Face = typename Mesh::Face_index;
  for (Face f : mesh.faces())
    if (mesh.degree(f) != 3 && mesh.degree(f) != 4)
      throw Invalid_skeleton("VTU output: element " + std::to_string(std::size_t(f)) +
                             " is neither a triangle nor a quadrilateral");
  std::vector<std::size_t> index(mesh.num_vertices() + mesh.number_of_removed_vertices(), 0);
  std::size_t next = 0;
  for (Vertex v : mesh.vertices()) index[std::size_t(v)] = next++;

  const auto old_precision = out.precision(17);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid>\n"
      << "<Piece NumberOfPoints=\"" << mesh.num_vertices() << "\" NumberOfCells=\""
      << mesh.num_faces() << "\">\n";
  if (const auto pinned = internal::find_property_map<Vertex, bool>(mesh, "v:pinned")) {
    out << "<PointData>\n<DataArray type=\"UInt8\" Name=\"pinned\" format=\"ascii\">\n";
    for (Vertex v : mesh.vertices()) out << (get(*pinned, v) ? 1 : 0) << '\n';
    out << "</DataArray>\n</PointData>\n";
  }
  const auto category = internal::find_property_map<Face, int>(mesh, "f:category");
  const auto homogeneity = internal::find_property_map<Face, double>(mesh, "f:homogeneity");
  const auto shape = internal::find_property_map<Face, double>(mesh, "f:shape_energy");
  if (category || homogeneity || shape) {
    out << "<CellData>\n";
    if (category) {
      out << "<DataArray type=\"Int32\" Name=\"category\" format=\"ascii\">\n";
      for (Face f : mesh.faces()) out << get(*category, f) << '\n';
      out << "</DataArray>\n";
    }
    if (homogeneity) {
      out << "<DataArray type=\"Float64\" Name=\"homogeneity\" format=\"ascii\">\n";
      for (Face f : mesh.faces()) out << get(*homogeneity, f) << '\n';
      out << "</DataArray>\n";
    }
    if (shape) {
      // NaN (illegal elements) is written as the string VTK readers accept.
      out << "<DataArray type=\"Float64\" Name=\"shape_energy\" format=\"ascii\">\n";
      for (Face f : mesh.faces()) {
        const double e = get(*shape, f);
        if (std::isnan(e)) out << "nan\n";
        else out << e << '\n';
      }
      out << "</DataArray>\n";
    }
    out << "</CellData>\n";
  }
  out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Vertex v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out << CGAL::to_double(p.x()) << ' ' << CGAL::to_double(p.y()) << " 0\n";
  }
  out << "</DataArray>\n</Points>\n<Cells>\n"
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Face f : mesh.faces()) {
    const char* separator = "";
    for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      out << separator << index[std::size_t(v)];
      separator = " ";
    }
    out << '\n';
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t offset = 0;
  for (Face f : mesh.faces()) out << (offset += mesh.degree(f)) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (Face f : mesh.faces()) out << (mesh.degree(f) == 3 ? 5 : 9) << '\n';
  out << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  out.precision(old_precision);
}

/// Writes `mesh` to a .vtu file, atomically.
template <class Mesh>
void write_vtu(const std::string& path, const Mesh& mesh) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_vtu(out, mesh); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_VTU_H
