// phasemesh/io/fe_mesh.h -- writing a skeleton for finite-element codes:
// Gmsh (.msh, format 4.1 ASCII) and Abaqus (.inp).
//
// Both number nodes and elements from 1 in mesh order and group the elements
// by dominant category (f:category; compute it first with
// compute_homogeneity, or write after a modifier, which fills it; -1 means
// illegal):
// - write_gmsh: one surface entity and one physical group "category_c" per
//   category (tags 1, 2, ... in category order), elements as 3-node
//   triangles (type 2) and 4-node quadrangles (type 3), nodes at z = 0; and
//   the skeleton's boundaries (fe_boundaries) as curve entities with
//   physical groups of 2-node lines (type 1), each line oriented as its
//   element runs; for a periodic skeleton (phasemesh/periodicity.h) a
//   $Periodic section: the right curve's nodes onto the left's (translation
//   W in x), the top's onto the bottom's (H in y);
// - write_abaqus: *Node, *Element blocks of type CPS3 and CPS4 (plane stress),
//   one *Elset "category_c" per category; for each boundary an element-edge
//   *Surface (type=ELEMENT, element and face S1-S4, face k joining the
//   element's nodes k and k + 1) and an *Nset of its nodes, of the same name;
//   for a periodic skeleton, for each partner of a group's first node (its
//   master), the one-node sets partner_k_slave and partner_k_master, and an
//   *Equation block tying both degrees of freedom of each pair, written as
//   comment lines ("** ") that a user switches on by removing the "** ".
// The boundaries (fe_boundaries): "bottom", "right", "top", "left" (the
// border segments on each side; the domain is the mesh's extent) and one
// "interface_A_B" (categories A < B, both legal) per pair of categories that
// share a segment.
// The path overloads write atomically. Throws Invalid_skeleton for a face
// that is neither a triangle nor a quad, Invalid_parameter if f:category is
// missing.
#ifndef PHASEMESH_IO_FE_MESH_H
#define PHASEMESH_IO_FE_MESH_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/internal/property_maps.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <algorithm>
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

/// The boundaries a finite-element user puts conditions on, by name (see
/// the file comment): each a list of halfedges, each in the element it
/// bounds (for an interface, the element of the smaller category), in mesh
/// order; the sides first, then the interfaces in category order.
template <class Mesh>
std::vector<std::pair<std::string, std::vector<typename Mesh::Halfedge_index>>> fe_boundaries(const Mesh& mesh) {
  using Face = typename Mesh::Face_index;
  using Halfedge = typename Mesh::Halfedge_index;
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  const auto category = internal::find_property_map<Face, int>(mesh, "f:category");
  if (!category)
    throw Invalid_parameter("finite-element output needs the element categories (f:category): "
                            "call compute_homogeneity first");
  const Domain d = internal::spanned_domain(mesh);
  const FT zero(0), width(d.width), height(d.height);
  std::vector<Halfedge> side[4]; // bottom, right, top, left
  std::map<std::pair<int, int>, std::vector<Halfedge>> interfaces;
  for (auto e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e), o = mesh.opposite(h);
    if (mesh.is_border(h) || mesh.is_border(o)) {
      const Halfedge inner = mesh.is_border(h) ? o : h;
      const auto &a = mesh.point(mesh.source(inner)), &b = mesh.point(mesh.target(inner));
      if (a.y() == zero && b.y() == zero) side[0].push_back(inner);
      else if (a.x() == width && b.x() == width) side[1].push_back(inner);
      else if (a.y() == height && b.y() == height) side[2].push_back(inner);
      else if (a.x() == zero && b.x() == zero) side[3].push_back(inner);
      continue;
    }
    const int ch = get(*category, mesh.face(h)), co = get(*category, mesh.face(o));
    if (ch == co || ch < 0 || co < 0) continue;
    interfaces[{std::min(ch, co), std::max(ch, co)}].push_back(ch < co ? h : o);
  }
  std::vector<std::pair<std::string, std::vector<Halfedge>>> result;
  const char* names[4] = {"bottom", "right", "top", "left"};
  for (int k = 0; k < 4; ++k)
    if (!side[k].empty()) result.emplace_back(names[k], std::move(side[k]));
  for (auto& [pair, edges] : interfaces)
    result.emplace_back("interface_" + std::to_string(pair.first) + "_" + std::to_string(pair.second), std::move(edges));
  return result;
}

namespace internal {

/// OOF2's partner groups of a periodic mesh (phasemesh/periodicity.h) as
/// (slave, master) pairs: every member of a group tied to its first node.
template <class Mesh>
std::vector<std::pair<typename Mesh::Vertex_index, typename Mesh::Vertex_index>> partner_ties(const Mesh& mesh) {
  using V = typename Mesh::Vertex_index;
  std::map<V, V> master;
  for (const auto& [a, b] : partner_pairs(mesh, spanned_domain(mesh))) { // sorted, a < b
    const V m = master.count(a) ? master[a] : a;
    master.emplace(a, m);
    if (!master.count(b)) master[b] = m;
  }
  std::vector<std::pair<V, V>> ties;
  for (const auto& [v, m] : master)
    if (v != m) ties.emplace_back(v, m);
  return ties;
}

} // namespace internal

template <class Mesh>
void write_gmsh(std::ostream& out, const Mesh& mesh) {
  const auto n = internal::fe_numbering(mesh);
  const auto lines = fe_boundaries(mesh);
  const auto old_precision = out.precision(17);
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n" << n.by_category.size() + lines.size() << '\n';
  int tag = 1;
  std::map<int, int> tag_of;
  for (const auto& [c, faces] : n.by_category) {
    tag_of[c] = tag;
    out << "2 " << tag << " \"" << internal::category_name(c) << "\"\n";
    ++tag;
  }
  // curve k + 1 and physical group tag + k: boundary k
  const int first_line_tag = tag;
  for (std::size_t k = 0; k < lines.size(); ++k) out << "1 " << first_line_tag + int(k) << " \"" << lines[k].first << "\"\n";
  out << "$EndPhysicalNames\n$Entities\n0 " << lines.size() << ' ' << n.by_category.size() << " 0\n";
  for (std::size_t k = 0; k < lines.size(); ++k) {
    double box[4] = {1e300, 1e300, -1e300, -1e300};
    for (auto h : lines[k].second)
      for (auto v : {mesh.source(h), mesh.target(h)}) {
        const double x = CGAL::to_double(mesh.point(v).x()), y = CGAL::to_double(mesh.point(v).y());
        box[0] = std::min(box[0], x), box[1] = std::min(box[1], y), box[2] = std::max(box[2], x), box[3] = std::max(box[3], y);
      }
    out << k + 1 << ' ' << box[0] << ' ' << box[1] << " 0 " << box[2] << ' ' << box[3] << " 0 1 " << first_line_tag + int(k)
        << " 0\n";
  }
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
  std::size_t line_count = 0;
  for (const auto& [name, edges] : lines) line_count += edges.size();
  const std::size_t elements = mesh.number_of_faces() + line_count;
  out << blocks + lines.size() << ' ' << elements << " 1 " << elements << '\n';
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
  for (std::size_t k = 0; k < lines.size(); ++k) {
    out << "1 " << k + 1 << " 1 " << lines[k].second.size() << '\n';
    for (auto h : lines[k].second)
      out << element++ << ' ' << n.node[std::size_t(mesh.source(h))] << ' ' << n.node[std::size_t(mesh.target(h))] << '\n';
  }
  out << "$EndElements\n";
  const Periodicity periodic = periodicity(mesh);
  if (periodic != Periodicity::none) {
    // the right (top) curve's nodes onto the left (bottom) curve's
    auto curve = [&](const char* name) {
      for (std::size_t k = 0; k < lines.size(); ++k)
        if (lines[k].first == name) return int(k + 1);
      return 0;
    };
    const Domain d = internal::spanned_domain(mesh);
    const auto pairs = partner_pairs(mesh, d);
    struct Link {
      int slave, master;
      double dx, dy;
      std::vector<std::pair<std::size_t, std::size_t>> nodes;
    };
    std::vector<Link> links;
    auto link = [&](const char* slave, const char* master, bool vertical) {
      Link l{curve(slave), curve(master), vertical ? d.width : 0.0, vertical ? 0.0 : d.height, {}};
      for (const auto& [a, b] : pairs) {
        const auto &pa = mesh.point(a), &pb = mesh.point(b);
        // a pair across this seam: same y (vertical seam) or same x
        if (vertical ? !(pa.y() == pb.y()) : !(pa.x() == pb.x())) continue;
        const bool a_high = vertical ? CGAL::to_double(pa.x()) > CGAL::to_double(pb.x())
                                     : CGAL::to_double(pa.y()) > CGAL::to_double(pb.y());
        l.nodes.emplace_back(n.node[std::size_t(a_high ? a : b)], n.node[std::size_t(a_high ? b : a)]);
      }
      std::sort(l.nodes.begin(), l.nodes.end());
      links.push_back(std::move(l));
    };
    if (periodic_in_x(periodic)) link("right", "left", true);
    if (periodic_in_y(periodic)) link("top", "bottom", false);
    out << "$Periodic\n" << links.size() << '\n';
    for (const auto& l : links) {
      out << "1 " << l.slave << ' ' << l.master << "\n16 1 0 0 " << l.dx << " 0 1 0 " << l.dy << " 0 0 1 0 0 0 0 1\n"
          << l.nodes.size() << '\n';
      for (const auto& [s, m] : l.nodes) out << s << ' ' << m << '\n';
    }
    out << "$EndPeriodic\n";
  }
  out.precision(old_precision);
}

template <class Mesh>
void write_abaqus(std::ostream& out, const Mesh& mesh, const Domain& domain) {
  const auto n = internal::fe_numbering(mesh);
  const auto old_precision = out.precision(17);
  out << "*Heading\nphasemesh skeleton\n*Node\n";
  for (auto v : mesh.vertices())
    out << n.node[std::size_t(v)] << ", " << CGAL::to_double(mesh.point(v).x()) << ", "
        << CGAL::to_double(mesh.point(v).y()) << '\n';
  std::map<int, std::vector<std::size_t>> sets;
  std::vector<std::size_t> element_of(mesh.num_faces() + mesh.number_of_removed_faces(), 0);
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
        element_of[std::size_t(f)] = element;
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
  (void)domain; // (the boundaries follow from the mesh's extent)
  for (const auto& [name, edges] : fe_boundaries(mesh)) {
    out << "*Surface, type=ELEMENT, name=" << name << '\n';
    std::vector<std::size_t> ids;
    for (auto h : edges) {
      // face S_j joins the element's nodes j - 1 and j (from 1), nodes
      // listed from the target of the face's halfedge
      const auto f = mesh.face(h);
      std::size_t j = 1;
      for (auto g = mesh.next(mesh.halfedge(f)); g != h; g = mesh.next(g)) ++j;
      const std::size_t degree = mesh.degree(f);
      out << element_of[std::size_t(f)] << ", S" << (j > degree ? j - degree : j) << '\n';
      ids.push_back(n.node[std::size_t(mesh.source(h))]);
      ids.push_back(n.node[std::size_t(mesh.target(h))]);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    out << "*Nset, nset=" << name << '\n';
    write_list(ids);
  }
  const auto ties = internal::partner_ties(mesh);
  for (std::size_t k = 0; k < ties.size(); ++k) {
    out << "*Nset, nset=partner_" << k + 1 << "_slave\n" << n.node[std::size_t(ties[k].first)] << '\n';
    out << "*Nset, nset=partner_" << k + 1 << "_master\n" << n.node[std::size_t(ties[k].second)] << '\n';
  }
  if (!ties.empty()) {
    out << "** Periodic constraints: remove the \"** \" of the lines below to tie each partner\n"
           "** pair's displacements (u_slave - u_master = 0, both directions).\n";
    for (std::size_t k = 0; k < ties.size(); ++k)
      for (int dof = 1; dof <= 2; ++dof)
        out << "** *Equation\n** 2\n** partner_" << k + 1 << "_slave, " << dof << ", 1.0, partner_" << k + 1 << "_master, "
            << dof << ", -1.0\n";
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
