// phasemesh/io/skeleton_json.h -- reading and writing skeletons as JSON, in the
// format of OOF2's reference skeletons (doc/file_formats.md):
//
//   { "microstructure": {"size": [W, H], "isize": [nx, ny]},
//     "nodes": [[x, y], ...],                 // physical coordinates
//     "elements": [[n0, n1, n2(, n3)], ...],  // counter-clockwise node ids
//     "pinned": [ids],
//     "point_boundaries": {"bottomleft": [id], ...},
//     "edge_boundaries": {"bottom": [[a, b], ...], ...},
//     "periodicity": {"left_right": bool, "top_bottom": bool},  // if periodic
//     "partners": [[a, b], ...], "partner_groups": [[a, b], ...],
//     "node_groups": {"name": [ids], ...}, "element_groups": {"name": [ids], ...} }
//
// Reading (read_skeleton_json) replaces the content of the mesh and returns
// the domain; node mobility follows from exact coordinates (x == 0 or W fixes
// x, y == 0 or H fixes y), "pinned" sets v:pinned. The boundaries are the four
// corners and the four sides of the domain, each side a chain of segments
// running counter-clockwise around it (bottom left to right, right upward, top
// right to left, left downward): phasemesh derives them from the geometry, so
// a file's boundaries must be exactly those; any other named boundary is
// refused rather than dropped. An "origin" string is kept in the returned
// information. "periodicity" makes the mesh periodic (phasemesh/periodicity.h);
// its partners are the nodes at matching positions, so "partners" (OOF2's
// relation, pairs a < b) and "partner_groups" (the same relation as sets of
// mutual partners), when present, must say exactly what the positions say;
// a file whose periodic sides do not match is refused. "node_groups" and
// "element_groups" (OOF2's groups, phasemesh/groups.h) become the mesh's
// v:group:NAME and f:group:NAME maps, and are written back. Throws Format_error (the mesh untouched) for invalid JSON, a
// missing or mistyped key, a non-positive or non-finite size, a node outside
// the domain, an element that is not 3 or 4 distinct valid node ids, elements
// that do not form a valid polygon mesh, or boundaries that differ from the
// geometry, a malformed periodicity, or partners that differ from the
// positions' (or a periodic file whose sides do not match); File_error if
// the file cannot be read.
//
// By default (Skeleton_reading::checked) the mesh read must also be a
// skeleton: check_skeleton with illegal_elements_allowed(true) holds (no
// unused node, at least one element, one border along the domain's sides,
// the elements' areas summing to W * H), and the Format_error names the first
// problem. Illegal elements are accepted, since fix_illegal_elements is there
// to repair them. Skeleton_reading::raw skips that check, for callers who
// want to examine a broken file themselves.
//
// Writing (write_skeleton_json) numbers the nodes and elements in the order of
// the mesh, prints coordinates as the nearest doubles in shortest round-trip
// form (exact for coordinates that are doubles), and derives the boundaries
// and, for a periodic mesh, the partners and their groups.
// The path overload writes atomically (a temporary file renamed when
// complete).
#ifndef PHASEMESH_IO_SKELETON_JSON_H
#define PHASEMESH_IO_SKELETON_JSON_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/groups.h>
#include <phasemesh/internal/io/read_file.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>
#include <phasemesh/version.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <istream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

/// Whether read_skeleton_json checks that the mesh it reads is a skeleton.
enum class Skeleton_reading {
  checked, ///< check_skeleton, illegal elements allowed (the default)
  raw      ///< the format only
};

/// What a skeleton file says besides the mesh.
struct Skeleton_file_info {
  Domain domain;      ///< "microstructure": size and isize
  std::string origin; ///< "origin", if present
};

namespace internal {

/// The corners and sides of a skeleton's domain, as node-index lists.
struct Skeleton_boundaries {
  std::map<std::string, std::size_t> corners;
  std::map<std::string, std::vector<std::array<std::size_t, 2>>> sides;
};

template <class Mesh, class IndexOf>
Skeleton_boundaries skeleton_boundaries(const Mesh& mesh, const Domain& domain,
                                        const IndexOf& index_of) {
  using Point = typename Mesh::Point;
  using FT = typename CGAL::Kernel_traits<Point>::Kernel::FT;
  const FT zero(0), width(domain.width), height(domain.height);
  Skeleton_boundaries b;
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    const bool left = p.x() == zero, right = p.x() == width;
    const bool bottom = p.y() == zero, top = p.y() == height;
    if (left && bottom) b.corners["bottomleft"] = index_of(v);
    if (right && bottom) b.corners["bottomright"] = index_of(v);
    if (left && top) b.corners["topleft"] = index_of(v);
    if (right && top) b.corners["topright"] = index_of(v);
  }
  // Border segments in counter-clockwise order around the domain, keyed by
  // the position of their start along the side.
  std::map<std::string, std::vector<std::pair<FT, std::array<std::size_t, 2>>>> keyed;
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_border(h)) continue;
    const auto inner = mesh.opposite(h);
    const Point& a = mesh.point(mesh.source(inner));
    const Point& c = mesh.point(mesh.target(inner));
    const std::array<std::size_t, 2> s{index_of(mesh.source(inner)), index_of(mesh.target(inner))};
    if (a.y() == zero && c.y() == zero) keyed["bottom"].push_back({a.x(), s});
    else if (a.x() == width && c.x() == width) keyed["right"].push_back({a.y(), s});
    else if (a.y() == height && c.y() == height) keyed["top"].push_back({-a.x(), s});
    else if (a.x() == zero && c.x() == zero) keyed["left"].push_back({-a.y(), s});
  }
  for (auto& [name, segments] : keyed) {
    std::sort(segments.begin(), segments.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& s : segments) b.sides[name].push_back(s.second);
  }
  return b;
}

inline const nlohmann::json& json_member(const nlohmann::json& object, const char* key,
                                         const char* where) {
  if (!object.is_object() || !object.contains(key))
    throw Format_error(std::string("skeleton file: ") + where + " has no \"" + key + "\"");
  return object.at(key);
}

inline double json_finite(const nlohmann::json& value, const std::string& what) {
  if (!value.is_number()) throw Format_error("skeleton file: " + what + " is not a number");
  const double d = value.get<double>();
  if (!std::isfinite(d)) throw Format_error("skeleton file: " + what + " is not finite");
  return d;
}

inline std::size_t json_index(const nlohmann::json& value, std::size_t limit,
                              const std::string& what) {
  if (!value.is_number_integer() || value.get<long long>() < 0 ||
      std::size_t(value.get<long long>()) >= limit)
    throw Format_error("skeleton file: " + what + " is not a node index in [0, " +
                       std::to_string(limit) + ")");
  return std::size_t(value.get<long long>());
}

/// The groups of mutual partners of a partner relation given as sorted
/// pairs (a < b): its connected components, each sorted, in the order of
/// their smallest node.
inline std::vector<std::vector<std::size_t>>
partner_groups(const std::vector<std::array<std::size_t, 2>>& pairs) {
  std::map<std::size_t, std::size_t> parent;
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [a, b] : pairs) parent.emplace(a, a), parent.emplace(b, b);
  for (const auto& [a, b] : pairs) {
    const std::size_t ra = find(a), rb = find(b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::map<std::size_t, std::vector<std::size_t>> groups;
  for (const auto& entry : parent) groups[find(entry.first)].push_back(entry.first);
  std::vector<std::vector<std::size_t>> result;
  for (auto& [root, members] : groups) result.push_back(std::move(members));
  return result;
}

/// The pairs of a relation given as groups of mutual partners.
inline std::vector<std::array<std::size_t, 2>>
pairs_of_groups(const std::vector<std::vector<std::size_t>>& groups) {
  std::vector<std::array<std::size_t, 2>> pairs;
  for (const auto& g : groups)
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::size_t k = i + 1; k < g.size(); ++k)
        if (g[i] != g[k]) pairs.push_back({std::min(g[i], g[k]), std::max(g[i], g[k])});
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

} // namespace internal

/// Reads a skeleton from JSON text (see the file comment).
template <class Mesh>
Skeleton_file_info read_skeleton_json(std::istream& in, Mesh& mesh,
                                      Skeleton_reading reading = Skeleton_reading::checked) {
  using Point = typename Mesh::Point;
  using Kernel = typename CGAL::Kernel_traits<Point>::Kernel;
  using FT = typename Kernel::FT;
  using Vertex = typename Mesh::Vertex_index;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Format_error(std::string("skeleton file is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw Format_error("skeleton file: the top level is not a JSON object");

  Skeleton_file_info info;
  if (j.contains("origin") && j["origin"].is_string()) info.origin = j["origin"].get<std::string>();
  const auto& micro = internal::json_member(j, "microstructure", "the file");
  const auto& size = internal::json_member(micro, "size", "\"microstructure\"");
  const auto& isize = internal::json_member(micro, "isize", "\"microstructure\"");
  if (!size.is_array() || size.size() != 2 || !isize.is_array() || isize.size() != 2)
    throw Format_error("skeleton file: \"size\" and \"isize\" must be arrays of two numbers");
  info.domain.width = internal::json_finite(size[0], "the width");
  info.domain.height = internal::json_finite(size[1], "the height");
  for (int k = 0; k < 2; ++k)
    if (!isize[k].is_number_integer() || isize[k].get<long long>() <= 0)
      throw Format_error("skeleton file: \"isize\" must be two positive integers");
  info.domain.pixels_x = std::size_t(isize[0].get<long long>());
  info.domain.pixels_y = std::size_t(isize[1].get<long long>());
  try {
    check_domain(info.domain);
  } catch (const Invalid_parameter& e) {
    throw Format_error(std::string("skeleton file: ") + e.what());
  }

  const auto& nodes = internal::json_member(j, "nodes", "the file");
  const auto& elements = internal::json_member(j, "elements", "the file");
  if (!nodes.is_array() || !elements.is_array())
    throw Format_error("skeleton file: \"nodes\" and \"elements\" must be arrays");
  const FT zero(0), width(info.domain.width), height(info.domain.height);
  Mesh result;
  std::vector<Vertex> vertex;
  vertex.reserve(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const auto& n = nodes[k];
    const std::string what = "node " + std::to_string(k);
    if (!n.is_array() || n.size() != 2)
      throw Format_error("skeleton file: " + what + " is not a pair [x, y]");
    const FT x(internal::json_finite(n[0], what + " x")), y(internal::json_finite(n[1], what + " y"));
    if (x < zero || x > width || y < zero || y > height)
      throw Format_error("skeleton file: " + what + " lies outside the domain");
    vertex.push_back(result.add_vertex(Point(x, y)));
  }
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const auto& e = elements[k];
    const std::string what = "element " + std::to_string(k);
    if (!e.is_array() || (e.size() != 3 && e.size() != 4))
      throw Format_error("skeleton file: " + what + " does not have 3 or 4 nodes");
    std::vector<Vertex> corners;
    for (const auto& id : e) corners.push_back(vertex[internal::json_index(id, vertex.size(), what)]);
    std::vector<Vertex> sorted(corners);
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw Format_error("skeleton file: " + what + " repeats a node");
    if (result.add_face(corners) == Mesh::null_face())
      throw Format_error("skeleton file: " + what +
                         " cannot be added (the elements do not form a manifold mesh with "
                         "consistent counter-clockwise orientation)");
  }
  auto pinned = pinned_map(result);
  if (j.contains("pinned")) {
    if (!j["pinned"].is_array()) throw Format_error("skeleton file: \"pinned\" is not an array");
    for (const auto& id : j["pinned"])
      put(pinned, vertex[internal::json_index(id, vertex.size(), "a pinned node")], true);
  }
  // OOF2's groups (phasemesh/groups.h): a name and its members' indices.
  auto read_groups_of = [&](const char* key, const char* what, std::size_t count, auto make_map, auto member) {
    if (!j.contains(key)) return;
    const auto& groups = j[key];
    if (!groups.is_object()) throw Format_error(std::string("skeleton file: \"") + key + "\" is not an object");
    for (const auto& [name, ids] : groups.items()) {
      if (!ids.is_array())
        throw Format_error(std::string("skeleton file: ") + what + " group \"" + name + "\" is not an array");
      auto map = make_map(name);
      for (const auto& id : ids)
        put(map, member(internal::json_index(id, count, std::string("a member of ") + what + " group " + name)), true);
    }
  };
  read_groups_of("node_groups", "node", vertex.size(), [&](const std::string& name) { return node_group_map(result, name); },
                 [&](std::size_t k) { return vertex[k]; });
  read_groups_of("element_groups", "element", result.number_of_faces(),
                 [&](const std::string& name) { return element_group_map(result, name); },
                 [&](std::size_t k) { return typename Mesh::Face_index(static_cast<typename Mesh::size_type>(k)); });
  assign_boundary_mobility(result, info.domain);

  // The boundaries of the file must be the ones the geometry gives.
  const auto derived = internal::skeleton_boundaries(
      result, info.domain, [](Vertex v) { return std::size_t(v); });
  if (j.contains("point_boundaries")) {
    const auto& pb = j["point_boundaries"];
    if (!pb.is_object()) throw Format_error("skeleton file: \"point_boundaries\" is not an object");
    for (const auto& [name, ids] : pb.items()) {
      const auto found = derived.corners.find(name);
      if (found == derived.corners.end())
        throw Format_error("skeleton file: point boundary \"" + name +
                           "\" is not a corner of the domain; phasemesh supports only the "
                           "corners bottomleft, bottomright, topleft and topright");
      if (!ids.is_array() || ids.size() != 1 ||
          internal::json_index(ids[0], vertex.size(), "point boundary " + name) != found->second)
        throw Format_error("skeleton file: point boundary \"" + name +
                           "\" is not the node at that corner");
    }
  }
  if (j.contains("edge_boundaries")) {
    const auto& eb = j["edge_boundaries"];
    if (!eb.is_object()) throw Format_error("skeleton file: \"edge_boundaries\" is not an object");
    for (const auto& [name, segments] : eb.items()) {
      const auto found = derived.sides.find(name);
      if (name != "top" && name != "bottom" && name != "left" && name != "right")
        throw Format_error("skeleton file: edge boundary \"" + name +
                           "\" is not a side of the domain; phasemesh supports only the sides "
                           "top, bottom, left and right");
      std::vector<std::array<std::size_t, 2>> given;
      if (!segments.is_array())
        throw Format_error("skeleton file: edge boundary \"" + name + "\" is not an array");
      for (const auto& s : segments) {
        if (!s.is_array() || s.size() != 2)
          throw Format_error("skeleton file: edge boundary \"" + name + "\" has a bad segment");
        given.push_back({internal::json_index(s[0], vertex.size(), "edge boundary " + name),
                         internal::json_index(s[1], vertex.size(), "edge boundary " + name)});
      }
      if (found == derived.sides.end() || found->second != given)
        throw Format_error("skeleton file: edge boundary \"" + name +
                           "\" is not the chain of border segments on that side");
    }
  }
  if (j.contains("periodicity")) {
    const auto& per = j["periodicity"];
    auto flag = [&](const char* key) {
      if (!per.is_object() || !per.contains(key) || !per[key].is_boolean())
        throw Format_error(std::string("skeleton file: \"periodicity\" needs a boolean \"") + key + "\"");
      return per[key].get<bool>();
    };
    const bool x = flag("left_right"), y = flag("top_bottom");
    set_periodicity(result, Periodicity((x ? 1 : 0) | (y ? 2 : 0)));
    if (const std::string problem = check_partners(result, info.domain); !problem.empty())
      throw Format_error("skeleton file: " + problem);
  }
  {
    std::vector<std::array<std::size_t, 2>> derived_pairs;
    for (const auto& [a, b] : partner_pairs(result, info.domain))
      derived_pairs.push_back({std::size_t(a), std::size_t(b)});
    auto read_groups = [&](const char* key, std::size_t least) {
      if (!j[key].is_array()) throw Format_error(std::string("skeleton file: \"") + key + "\" is not an array");
      std::vector<std::vector<std::size_t>> groups;
      for (const auto& g : j[key]) {
        if (!g.is_array() || g.size() < least)
          throw Format_error(std::string("skeleton file: \"") + key + "\" has an entry that is not a list of " +
                             std::to_string(least) + " or more node indices");
        std::vector<std::size_t> members;
        for (const auto& id : g) members.push_back(internal::json_index(id, vertex.size(), key));
        groups.push_back(std::move(members));
      }
      return internal::pairs_of_groups(groups);
    };
    if (j.contains("partners") && read_groups("partners", 2) != derived_pairs)
      throw Format_error("skeleton file: \"partners\" is not the relation of the nodes at matching positions "
                         "on the periodic sides");
    if (j.contains("partner_groups") && read_groups("partner_groups", 1) != derived_pairs)
      throw Format_error("skeleton file: \"partner_groups\" is not the relation of the nodes at matching "
                         "positions on the periodic sides");
  }
  if (reading == Skeleton_reading::checked) {
    const Skeleton_check check =
        check_skeleton(result, info.domain, parameters::illegal_elements_allowed(true));
    if (!check) throw Format_error("skeleton file: not a skeleton: " + check.problem);
  }
  mesh = std::move(result);
  return info;
}

/// Reads a skeleton from a JSON file (see the file comment).
template <class Mesh>
Skeleton_file_info read_skeleton_json(const std::string& path, Mesh& mesh,
                                      Skeleton_reading reading = Skeleton_reading::checked) {
  const std::vector<unsigned char> bytes = internal::read_file_bytes(path);
  std::string text(bytes.begin(), bytes.end());
  std::istringstream in(text);
  try {
    return read_skeleton_json(in, mesh, reading);
  } catch (const Format_error& e) {
    throw Format_error(path + ": " + e.what());
  }
}

/// Writes `mesh` over `domain` as JSON text (see the file comment). The
/// nodes and elements are streamed as they are visited (the text is the one
/// nlohmann::json would print, without building it in memory first: the
/// document tree cost more memory than the mesh).
template <class Mesh>
void write_skeleton_json(std::ostream& out, const Mesh& mesh, const Domain& domain,
                         const std::string& origin = "phasemesh " PHASEMESH_VERSION_STRING) {
  using Vertex = typename Mesh::Vertex_index;
  check_domain(domain);
  std::vector<std::size_t> index(mesh.num_vertices() + mesh.number_of_removed_vertices(), 0);
  std::size_t next = 0;
  auto number = [&](double x) { out << nlohmann::json(x).dump(); }; // nlohmann's shortest round trip
  out << "{\"origin\":" << nlohmann::json(origin).dump() << ",\"microstructure\":"
      << nlohmann::ordered_json{{"size", {domain.width, domain.height}}, {"isize", {domain.pixels_x, domain.pixels_y}}}.dump()
      << ",\"nodes\":[";
  for (Vertex v : mesh.vertices()) {
    if (next > 0) out << ',';
    index[std::size_t(v)] = next++;
    const auto& p = mesh.point(v);
    out << '[';
    number(CGAL::to_double(p.x()));
    out << ',';
    number(CGAL::to_double(p.y()));
    out << ']';
  }
  auto index_of = [&](Vertex v) { return index[std::size_t(v)]; };
  out << "],\"elements\":[";
  bool first = true;
  for (auto f : mesh.faces()) {
    out << (first ? "[" : ",[");
    first = false;
    bool first_corner = true;
    for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (!first_corner) out << ',';
      first_corner = false;
      out << index_of(v);
    }
    out << ']';
  }
  out << "],\"pinned\":[";
  first = true;
  if (const auto map = internal::find_property_map<Vertex, bool>(mesh, "v:pinned"))
    for (Vertex v : mesh.vertices())
      if (get(*map, v)) {
        if (!first) out << ',';
        first = false;
        out << index_of(v);
      }
  const auto b = internal::skeleton_boundaries(mesh, domain, index_of);
  nlohmann::ordered_json points = nlohmann::ordered_json::object();
  for (const auto& [name, id] : b.corners) points[name] = {id};
  nlohmann::ordered_json sides = nlohmann::ordered_json::object();
  for (const auto& [name, segments] : b.sides) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& s : segments) list.push_back({s[0], s[1]});
    sides[name] = std::move(list);
  }
  out << "],\"point_boundaries\":" << points.dump() << ",\"edge_boundaries\":" << sides.dump();
  const Periodicity periodic = periodicity(mesh);
  if (periodic != Periodicity::none) {
    std::vector<std::array<std::size_t, 2>> pairs;
    for (const auto& [a, c] : partner_pairs(mesh, domain)) {
      const std::size_t x = index_of(a), y = index_of(c);
      pairs.push_back({std::min(x, y), std::max(x, y)});
    }
    std::sort(pairs.begin(), pairs.end());
    out << ",\"periodicity\":"
        << nlohmann::ordered_json{{"left_right", periodic_in_x(periodic)}, {"top_bottom", periodic_in_y(periodic)}}.dump()
        << ",\"partners\":" << nlohmann::json(pairs).dump()
        << ",\"partner_groups\":" << nlohmann::json(internal::partner_groups(pairs)).dump();
  }
  // OOF2's groups, by name, each its members' indices in ascending order.
  const std::vector<std::string> node_groups = node_group_names(mesh), element_groups = element_group_names(mesh);
  if (!node_groups.empty()) {
    nlohmann::ordered_json groups = nlohmann::ordered_json::object();
    for (const std::string& name : node_groups) {
      std::vector<std::size_t> ids;
      for (Vertex v : node_group(mesh, name)) ids.push_back(index_of(v));
      std::sort(ids.begin(), ids.end());
      groups[name] = ids;
    }
    out << ",\"node_groups\":" << groups.dump();
  }
  if (!element_groups.empty()) {
    std::vector<std::size_t> face_index(mesh.num_faces() + mesh.number_of_removed_faces(), 0);
    std::size_t k = 0;
    for (auto f : mesh.faces()) face_index[std::size_t(f)] = k++;
    nlohmann::ordered_json groups = nlohmann::ordered_json::object();
    for (const std::string& name : element_groups) {
      std::vector<std::size_t> ids;
      for (auto f : element_group(mesh, name)) ids.push_back(face_index[std::size_t(f)]);
      groups[name] = ids;
    }
    out << ",\"element_groups\":" << groups.dump();
  }
  out << "}\n";
}

/// Writes `mesh` over `domain` to a JSON file, atomically.
template <class Mesh>
void write_skeleton_json(const std::string& path, const Mesh& mesh, const Domain& domain) {
  internal::write_file_atomically(
      path, [&](std::ostream& out) { write_skeleton_json(out, mesh, domain); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_SKELETON_JSON_H
