// phasemesh/io/skeleton_3_json.h -- reading and writing 3D skeletons as JSON,
// in the format of OOF3D's converted reference skeletons (doc/file_formats.md):
//
//   { "origin": "...",
//     "microstructure": {"name", "size": [X, Y, Z], "isize": [nx, ny, nz],
//                        "category_map", "groups_of_category", "images"},
//     "nodes": [[x, y, z], ...], "elements": [[a, b, c, d], ...],
//     "pinned": [ids],
//     "point_boundaries": {name: [id]}, "edge_boundaries": {name: [[a, b], ...]},
//     "face_boundaries": {name: [[a, b, c], ...]},
//     "selections": {"element"|"face"|"segment"|"node": [...]},
//     "groups": {"element"|"face"|"segment"|"node": {name: [...]}} }
//
// read_skeleton_3_json(text or path) returns the skeleton and the
// microstructure fields (kept as JSON so that writing gives them back).
// Mobility follows from exact coordinates (skeleton_3.h); "pinned" sets the
// pinned nodes; selections, groups and boundaries are carried as read
// (Skeleton_3_groups), their node and element indices checked. Throws
// Format_error (naming what is wrong) for invalid JSON, a missing or
// mistyped key, a non-positive or non-finite size, a node outside the box,
// an element that is not four distinct valid node ids, elements that do not
// form a conforming mesh with a closed boundary, and -- by default
// (Skeleton_reading::checked) -- anything check_skeleton_3 refuses with
// illegal elements allowed (no element, unused nodes, a non-positive volume,
// the box not filled). Skeleton_reading::raw skips that check.
// File_error if the file cannot be read.
//
// write_skeleton_3_json writes the same format: coordinates as the nearest
// doubles in shortest round-trip form; the path overload writes atomically.
#ifndef PHASEMESH_IO_SKELETON_3_JSON_H
#define PHASEMESH_IO_SKELETON_3_JSON_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/read_file.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/is_valid_skeleton_3.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace phasemesh {

/// What read_skeleton_3_json returns besides the skeleton.
struct Skeleton_3_file_info {
  std::string origin;
  /// The "microstructure" object as read (size, isize, category map, ...).
  nlohmann::json microstructure;
  /// Voxel counts (isize), if the file gives them; zeros otherwise.
  std::array<std::size_t, 3> isize{{0, 0, 0}};
};

namespace internal {

inline std::uint32_t json_id(const nlohmann::json& v, std::size_t limit, const std::string& what) {
  if (!v.is_number_integer() || v.get<long long>() < 0 || std::size_t(v.get<long long>()) >= limit)
    throw Format_error("skeleton file: " + what + " is not an index in [0, " + std::to_string(limit) + ")");
  return std::uint32_t(v.get<long long>());
}

template <std::size_t N>
std::array<std::uint32_t, N> json_ids(const nlohmann::json& v, std::size_t limit, const std::string& what) {
  if (!v.is_array() || v.size() != N)
    throw Format_error("skeleton file: " + what + " is not a list of " + std::to_string(N) + " node ids");
  std::array<std::uint32_t, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = json_id(v[i], limit, what);
  return out;
}

} // namespace internal

/// Reads a 3D skeleton from JSON text (see the file comment).
template <class K>
Skeleton_3<K> read_skeleton_3_json_text(const std::string& text, Skeleton_3_file_info* info = nullptr,
                                        Skeleton_reading reading = Skeleton_reading::checked) {
  using FT = typename K::FT;
  using internal::json_finite;
  using internal::json_member;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Format_error(std::string("skeleton file: not JSON (") + e.what() + ")");
  }
  if (!j.is_object()) throw Format_error("skeleton file: the top level is not an object");
  const auto& ms = json_member(j, "microstructure", "the file");
  const auto& size_json = json_member(ms, "size", "\"microstructure\"");
  if (!size_json.is_array() || size_json.size() != 3)
    throw Format_error("skeleton file: \"size\" must be [X, Y, Z] (a 3D skeleton)");
  std::array<FT, 3> size;
  std::array<double, 3> size_d{};
  for (int a = 0; a < 3; ++a) {
    size_d[a] = json_finite(size_json[a], "size");
    if (!(size_d[a] > 0)) throw Format_error("skeleton file: the size must be positive");
    size[a] = FT(size_d[a]);
  }
  const auto& nodes_json = json_member(j, "nodes", "the file");
  const auto& elements_json = json_member(j, "elements", "the file");
  if (!nodes_json.is_array() || !elements_json.is_array())
    throw Format_error("skeleton file: \"nodes\" and \"elements\" must be lists");
  std::vector<typename K::Point_3> nodes;
  nodes.reserve(nodes_json.size());
  for (std::size_t n = 0; n < nodes_json.size(); ++n) {
    const auto& p = nodes_json[n];
    if (!p.is_array() || p.size() != 3)
      throw Format_error("skeleton file: node " + std::to_string(n) + " is not [x, y, z]");
    double c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = json_finite(p[a], "a coordinate of node " + std::to_string(n));
      if (c[a] < 0 || c[a] > size_d[a])
        throw Format_error("skeleton file: node " + std::to_string(n) + " is outside the box");
    }
    nodes.emplace_back(c[0], c[1], c[2]);
  }
  std::vector<typename Skeleton_3<K>::Element> elements;
  elements.reserve(elements_json.size());
  for (std::size_t e = 0; e < elements_json.size(); ++e)
    elements.push_back(internal::json_ids<4>(elements_json[e], nodes.size(), "element " + std::to_string(e)));
  const std::size_t number_of_nodes = nodes.size(), number_of_elements = elements.size();
  Skeleton_3<K> skeleton;
  try {
    skeleton = Skeleton_3<K>(size, std::move(nodes), std::move(elements));
  } catch (const Invalid_skeleton& e) {
    throw Format_error(std::string("skeleton file: ") + e.what());
  }
  if (j.contains("pinned")) {
    if (!j["pinned"].is_array()) throw Format_error("skeleton file: \"pinned\" must be a list");
    for (const auto& v : j["pinned"]) skeleton.set_pinned(internal::json_id(v, number_of_nodes, "a pinned node"), true);
  }
  Skeleton_3_groups& g = skeleton.groups();
  auto ids_list = [&](const nlohmann::json& v, std::size_t limit, const std::string& what) {
    if (!v.is_array()) throw Format_error("skeleton file: " + what + " must be a list");
    std::vector<std::uint32_t> out;
    for (const auto& x : v) out.push_back(internal::json_id(x, limit, what));
    return out;
  };
  auto tuples = [&](const nlohmann::json& v, const std::string& what, auto tag) {
    constexpr std::size_t N = decltype(tag)::value;
    if (!v.is_array()) throw Format_error("skeleton file: " + what + " must be a list");
    std::vector<std::array<std::uint32_t, N>> out;
    for (const auto& x : v) out.push_back(internal::json_ids<N>(x, number_of_nodes, what));
    return out;
  };
  using Two = std::integral_constant<std::size_t, 2>;
  using Three = std::integral_constant<std::size_t, 3>;
  auto each = [&](const char* key, auto&& f) {
    if (!j.contains(key)) return;
    if (!j[key].is_object()) throw Format_error(std::string("skeleton file: \"") + key + "\" must be an object");
    for (auto it = j[key].begin(); it != j[key].end(); ++it) f(it.key(), it.value());
  };
  each("point_boundaries", [&](const std::string& name, const nlohmann::json& v) {
    g.point_boundaries[name] = ids_list(v, number_of_nodes, "point boundary " + name);
  });
  each("edge_boundaries", [&](const std::string& name, const nlohmann::json& v) {
    g.edge_boundaries[name] = tuples(v, "edge boundary " + name, Two());
  });
  each("face_boundaries", [&](const std::string& name, const nlohmann::json& v) {
    g.face_boundaries[name] = tuples(v, "face boundary " + name, Three());
  });
  if (j.contains("selections")) {
    const auto& s = j["selections"];
    if (!s.is_object()) throw Format_error("skeleton file: \"selections\" must be an object");
    if (s.contains("element")) g.selected_elements = ids_list(s["element"], number_of_elements, "a selected element");
    if (s.contains("node")) g.selected_nodes = ids_list(s["node"], number_of_nodes, "a selected node");
    if (s.contains("segment")) g.selected_segments = tuples(s["segment"], "a selected segment", Two());
    if (s.contains("face")) g.selected_faces = tuples(s["face"], "a selected face", Three());
  }
  if (j.contains("groups")) {
    const auto& s = j["groups"];
    if (!s.is_object()) throw Format_error("skeleton file: \"groups\" must be an object");
    auto named = [&](const char* kind, auto&& f) {
      if (!s.contains(kind)) return;
      if (!s[kind].is_object()) throw Format_error(std::string("skeleton file: groups \"") + kind + "\" must be an object");
      for (auto it = s[kind].begin(); it != s[kind].end(); ++it) f(it.key(), it.value());
    };
    named("element", [&](const std::string& n, const nlohmann::json& v) {
      g.element_groups[n] = ids_list(v, number_of_elements, "element group " + n);
    });
    named("node", [&](const std::string& n, const nlohmann::json& v) {
      g.node_groups[n] = ids_list(v, number_of_nodes, "node group " + n);
    });
    named("segment", [&](const std::string& n, const nlohmann::json& v) {
      g.segment_groups[n] = tuples(v, "segment group " + n, Two());
    });
    named("face", [&](const std::string& n, const nlohmann::json& v) {
      g.face_groups[n] = tuples(v, "face group " + n, Three());
    });
  }
  if (reading == Skeleton_reading::checked) {
    const Skeleton_check check = check_skeleton_3(skeleton, parameters::illegal_elements_allowed(true));
    if (!check) throw Format_error("skeleton file: not a skeleton: " + check.problem);
  }
  if (info) {
    info->origin = j.contains("origin") && j["origin"].is_string() ? j["origin"].get<std::string>() : std::string();
    info->microstructure = ms;
    info->isize = {0, 0, 0};
    if (ms.contains("isize") && ms["isize"].is_array() && ms["isize"].size() == 3)
      for (int a = 0; a < 3; ++a)
        if (ms["isize"][a].is_number_integer() && ms["isize"][a].template get<long long>() > 0)
          info->isize[a] = std::size_t(ms["isize"][a].template get<long long>());
  }
  return skeleton;
}

/// Reads a 3D skeleton from a file (see the file comment).
template <class K>
Skeleton_3<K> read_skeleton_3_json(const std::string& path, Skeleton_3_file_info* info = nullptr,
                                   Skeleton_reading reading = Skeleton_reading::checked) {
  const std::vector<unsigned char> bytes = internal::read_file_bytes(path);
  try {
    return read_skeleton_3_json_text<K>(std::string(bytes.begin(), bytes.end()), info, reading);
  } catch (const Format_error& e) {
    throw Format_error(path + ": " + e.what());
  }
}

/// Writes a 3D skeleton as JSON to `out`; `info` (optional) supplies the
/// microstructure fields and origin to keep.
template <class K>
void write_skeleton_3_json(std::ostream& out, const Skeleton_3<K>& skeleton, const Skeleton_3_file_info* info = nullptr) {
  nlohmann::ordered_json j;
  j["origin"] = info && !info->origin.empty() ? info->origin : std::string("phasemesh");
  nlohmann::ordered_json ms = nlohmann::ordered_json::object();
  if (info && info->microstructure.is_object())
    for (auto it = info->microstructure.begin(); it != info->microstructure.end(); ++it) ms[it.key()] = it.value();
  ms["size"] = {CGAL::to_double(skeleton.size()[0]), CGAL::to_double(skeleton.size()[1]),
                CGAL::to_double(skeleton.size()[2])};
  j["microstructure"] = ms;
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n) {
    const auto& p = skeleton.point(n);
    nodes.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
  }
  j["nodes"] = std::move(nodes);
  j["elements"] = skeleton.elements();
  std::vector<std::uint32_t> pinned;
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n)
    if (skeleton.pinned(n)) pinned.push_back(n);
  j["pinned"] = pinned;
  const Skeleton_3_groups& g = skeleton.groups();
  j["point_boundaries"] = g.point_boundaries;
  j["edge_boundaries"] = g.edge_boundaries;
  j["face_boundaries"] = g.face_boundaries;
  j["selections"] = {{"element", g.selected_elements},
                     {"face", g.selected_faces},
                     {"segment", g.selected_segments},
                     {"node", g.selected_nodes}};
  nlohmann::ordered_json groups = nlohmann::ordered_json::object();
  if (!g.element_groups.empty()) groups["element"] = g.element_groups;
  if (!g.face_groups.empty()) groups["face"] = g.face_groups;
  if (!g.segment_groups.empty()) groups["segment"] = g.segment_groups;
  if (!g.node_groups.empty()) groups["node"] = g.node_groups;
  j["groups"] = groups;
  out << j.dump() << '\n';
}

/// Writes a 3D skeleton as JSON to `path`, atomically.
template <class K>
void write_skeleton_3_json(const std::string& path, const Skeleton_3<K>& skeleton,
                           const Skeleton_3_file_info* info = nullptr) {
  internal::write_file_atomically(path, [&](std::ostream& out) { write_skeleton_3_json(out, skeleton, info); });
}

} // namespace phasemesh

#endif // PHASEMESH_IO_SKELETON_3_JSON_H
