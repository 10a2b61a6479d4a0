// phasemesh/io/vtu.h -- writing a skeleton as a VTK XML unstructured grid
// (.vtu, ASCII), which ParaView, VisIt and meshio read.
//
// Points are (x, y, 0) with 17 significant digits; cells are VTK_TRIANGLE (5)
// and VTK_QUAD (9) in the mesh's order, nodes counter-clockwise. Point data:
// "pinned" (0/1) when v:pinned exists; for a periodic skeleton
// (phasemesh/periodicity.h) "partner" (Int64): the point's partner across
// the left-right seam, else across the top-bottom one, else -1. Cell data:
// "category" (Int32) when f:category exists, "homogeneity" and
// "shape_energy" (Float64) when f:homogeneity and f:shape_energy exist
// (phasemesh/skeleton_statistics.h, assign_element_measures, fills all
// three). With f:category, the skeleton's boundaries (fe_boundaries,
// phasemesh/io/fe_mesh.h) follow the elements as VTK_LINE (3) cells, each
// running as its element does, with cell data "boundary" (Int32: 0 bottom,
// 1 right, 2 top, 3 left, 4 an interface; -1 for an element) and
// "interface" (two Int32 components: the categories A < B of an interface,
// -1 -1 otherwise); a line's category is -1 and its homogeneity and shape
// energy NaN.
// The path overload writes atomically (a temporary file renamed when complete).
// Throws Invalid_skeleton if a face is neither a triangle nor a quad.
#ifndef PHASEMESH_IO_VTU_H
#define PHASEMESH_IO_VTU_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/internal/property_maps.h>
#include <phasemesh/io/fe_mesh.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>

#include <CGAL/number_utils.h>

#include <cmath>
#include <cstdio>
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

  const auto category = internal::find_property_map<Face, int>(mesh, "f:category");
  // the boundary lines: (kind, A, B, halfedge)
  struct Line {
    int kind, a, b;
    typename Mesh::Halfedge_index h;
  };
  std::vector<Line> lines;
  if (category)
    for (const auto& [name, edges] : fe_boundaries(mesh)) {
      int kind = 4, a = -1, b = -1;
      if (name == "bottom") kind = 0;
      else if (name == "right") kind = 1;
      else if (name == "top") kind = 2;
      else if (name == "left") kind = 3;
      else std::sscanf(name.c_str(), "interface_%d_%d", &a, &b);
      for (auto h : edges) lines.push_back({kind, a, b, h});
    }

  const auto old_precision = out.precision(17);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid>\n"
      << "<Piece NumberOfPoints=\"" << mesh.num_vertices() << "\" NumberOfCells=\""
      << mesh.num_faces() + lines.size() << "\">\n";
  const auto pinned = internal::find_property_map<Vertex, bool>(mesh, "v:pinned");
  const bool periodic = periodicity(mesh) != Periodicity::none;
  if (pinned || periodic) {
    out << "<PointData>\n";
    if (pinned) {
      out << "<DataArray type=\"UInt8\" Name=\"pinned\" format=\"ascii\">\n";
      for (Vertex v : mesh.vertices()) out << (get(*pinned, v) ? 1 : 0) << '\n';
      out << "</DataArray>\n";
    }
    if (periodic) {
      std::vector<long long> partner(index.size(), -1);
      for (const auto& [a, b] : partner_pairs(mesh, internal::spanned_domain(mesh))) {
        const auto &pa = mesh.point(a), &pb = mesh.point(b);
        const bool across_x = pa.y() == pb.y(), across_y = pa.x() == pb.x();
        for (const auto& [u, w] : {std::make_pair(a, b), std::make_pair(b, a)}) {
          long long& slot = partner[std::size_t(u)];
          // the left-right partner first
          if (across_x || (across_y && slot < 0)) slot = (long long)index[std::size_t(w)];
        }
      }
      out << "<DataArray type=\"Int64\" Name=\"partner\" format=\"ascii\">\n";
      for (Vertex v : mesh.vertices()) out << partner[std::size_t(v)] << '\n';
      out << "</DataArray>\n";
    }
    out << "</PointData>\n";
  }
  const auto homogeneity = internal::find_property_map<Face, double>(mesh, "f:homogeneity");
  const auto shape = internal::find_property_map<Face, double>(mesh, "f:shape_energy");
  if (category || homogeneity || shape) {
    out << "<CellData>\n";
    if (category) {
      out << "<DataArray type=\"Int32\" Name=\"category\" format=\"ascii\">\n";
      for (Face f : mesh.faces()) out << get(*category, f) << '\n';
      for (std::size_t k = 0; k < lines.size(); ++k) out << "-1\n";
      out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"boundary\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < mesh.num_faces(); ++k) out << "-1\n";
      for (const Line& l : lines) out << l.kind << '\n';
      out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"interface\" NumberOfComponents=\"2\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < mesh.num_faces(); ++k) out << "-1 -1\n";
      for (const Line& l : lines) out << l.a << ' ' << l.b << '\n';
      out << "</DataArray>\n";
    }
    if (homogeneity) {
      out << "<DataArray type=\"Float64\" Name=\"homogeneity\" format=\"ascii\">\n";
      for (Face f : mesh.faces()) out << get(*homogeneity, f) << '\n';
      for (std::size_t k = 0; k < lines.size(); ++k) out << "nan\n";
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
      for (std::size_t k = 0; k < lines.size(); ++k) out << "nan\n";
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
  for (const Line& l : lines)
    out << index[std::size_t(mesh.source(l.h))] << ' ' << index[std::size_t(mesh.target(l.h))] << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t offset = 0;
  for (Face f : mesh.faces()) out << (offset += mesh.degree(f)) << '\n';
  for (std::size_t k = 0; k < lines.size(); ++k) out << (offset += 2) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (Face f : mesh.faces()) out << (mesh.degree(f) == 3 ? 5 : 9) << '\n';
  for (std::size_t k = 0; k < lines.size(); ++k) out << "3\n";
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
