// benchmark/structure_3.cpp -- what a refinement pass costs to rebuild in
// three tetrahedral structures (doc/skeleton_3.md): OOF3D's Refine makes a
// new skeleton from the list of child tetrahedra, so the cost a structure
// adds to a pass is building it, with face neighbours, from such a list.
// Builds OOF3D's grid of 5 tetrahedra per cube (m^3 cubes) as (i) index
// arrays with face neighbours, (t) CGAL's Triangulation_data_structure_3
// with infinite cells on the boundary, (l) a Linear_cell_complex (3, 3)
// sewn with sew3_same_facets; prints the time and the memory (resident set
// growth) per tetrahedron. A plain program, one structure per run so that
// the memory figures do not mix:
//
//   structure_3 M i|t|l
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Linear_cell_complex_for_combinatorial_map.h>
#include <CGAL/Triangulation_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>
using K = CGAL::Epick;
using P = K::Point_3;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<std::uint32_t, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Tr = CGAL::Triangulation_3<K, Tds>;
using LCC = CGAL::Linear_cell_complex_for_combinatorial_map<3, 3>;
using Tet = std::array<std::uint32_t, 4>;
static long rss() {
  std::ifstream f("/proc/self/status");
  std::string s;
  while (std::getline(f, s))
    if (s.rfind("VmRSS", 0) == 0)
      return std::stol(s.substr(6));
  return 0;
}
static double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
void grid(int m, std::vector<P> &pts, std::vector<Tet> &tets) {
  auto N = [&](int i, int j, int k) { return std::uint32_t(i * (m + 1) * (m + 1) + j * (m + 1) + k); };
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= m; ++j)
      for (int k = 0; k <= m; ++k)
        pts.emplace_back(j, i, k);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        auto llb = N(i, j, k), lrb = N(i, j + 1, k), ulb = N(i + 1, j, k), urb = N(i + 1, j + 1, k),
             llf = N(i, j, k + 1), lrf = N(i, j + 1, k + 1), ulf = N(i + 1, j, k + 1), urf = N(i + 1, j + 1, k + 1);
        if (((i + j + k) & 1) == 0) {
          tets.push_back({llf, urf, lrf, lrb});
          tets.push_back({llf, ulf, urf, ulb});
          tets.push_back({lrb, urf, urb, ulb});
          tets.push_back({llf, lrb, llb, ulb});
          tets.push_back({llf, ulb, urf, lrb});
        } else {
          tets.push_back({llf, ulf, lrf, llb});
          tets.push_back({ulf, urf, lrf, urb});
          tets.push_back({ulf, ulb, urb, llb});
          tets.push_back({lrf, urb, lrb, llb});
          tets.push_back({ulf, urb, lrf, llb});
        }
      }
}
struct F {
  std::array<std::uint32_t, 3> v;
  std::uint32_t c;
  std::uint8_t i;
};
static const int face_of[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
std::vector<F> faces(const std::vector<Tet> &t) {
  std::vector<F> f;
  f.reserve(4 * t.size());
  for (std::uint32_t c = 0; c < t.size(); ++c)
    for (int i = 0; i < 4; ++i) {
      std::array<std::uint32_t, 3> a = {t[c][face_of[i][0]], t[c][face_of[i][1]], t[c][face_of[i][2]]};
      std::sort(a.begin(), a.end());
      f.push_back({a, c, std::uint8_t(i)});
    }
  std::sort(f.begin(), f.end(), [](const F &a, const F &b) { return a.v < b.v; });
  return f;
}
int main(int argc, char **argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: structure_3 M i|t|l\n");
    return 2;
  }
  int m = std::atoi(argv[1]);
  char which = argv[2][0];
  if (m < 1 || m > 200) {
    std::fprintf(stderr, "M must be in [1, 200]\n");
    return 2;
  }
  std::vector<P> pts;
  std::vector<Tet> tets;
  grid(m, pts, tets);
  long r0 = rss();
  double t0 = now();
  if (which == 'i') {
    std::vector<P> P2 = pts;
    std::vector<Tet> T2 = tets;
    std::vector<std::array<std::uint32_t, 4>> nb(T2.size());
    auto f = faces(T2);
    for (auto &x : nb)
      x = {~0u, ~0u, ~0u, ~0u};
    for (std::size_t a = 0; a < f.size();) {
      std::size_t b = a + 1;
      if (b < f.size() && f[b].v == f[a].v) {
        nb[f[a].c][f[a].i] = f[b].c;
        nb[f[b].c][f[b].i] = f[a].c;
        a += 2;
      } else
        a += 1;
    }
    double t1 = now();
    std::printf("indexed m=%d tets=%zu build %.3f s, +%ld KiB (%.0f B/tet)\n", m, T2.size(), t1 - t0, rss() - r0,
                (rss() - r0) * 1024.0 / T2.size());
  } else if (which == 't') {
    Tr tr;
    auto &tds = tr.tds();
    tds.clear();
    std::vector<Tr::Vertex_handle> vh(pts.size());
    auto inf = tds.create_vertex();
    tr.set_infinite_vertex(inf);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      vh[i] = tds.create_vertex();
      vh[i]->set_point(pts[i]);
      vh[i]->info() = i;
    }
    std::vector<Tr::Cell_handle> ch(tets.size());
    for (std::size_t c = 0; c < tets.size(); ++c) {
      auto &t = tets[c];
      ch[c] = tds.create_cell(vh[t[0]], vh[t[1]], vh[t[2]], vh[t[3]]);
      ch[c]->info() = c;
      for (int i = 0; i < 4; ++i)
        vh[t[i]]->set_cell(ch[c]);
    }
    auto f = faces(tets);
    // boundary faces get an infinite cell each; their mutual adjacency by edges
    std::vector<std::pair<std::array<std::uint32_t, 2>, std::pair<Tr::Cell_handle, int>>> be;
    for (std::size_t a = 0; a < f.size();) {
      std::size_t b = a + 1;
      if (b < f.size() && f[b].v == f[a].v) {
        tds.set_adjacency(ch[f[a].c], f[a].i, ch[f[b].c], f[b].i);
        a += 2;
      } else {
        auto c = ch[f[a].c];
        int i = f[a].i; // infinite cell opposite: vertices of the face with reversed orientation + inf
        auto v0 = c->vertex((i + 1) & 3), v1 = c->vertex((i + 2) & 3), v2 = c->vertex((i + 3) & 3);
        Tr::Cell_handle ic = (i & 1) ? tds.create_cell(v0, v2, v1, inf) : tds.create_cell(v0, v1, v2, inf);
        tds.set_adjacency(c, i, ic, 3);
        inf->set_cell(ic);
        for (int e = 0; e < 3; ++e) {
          auto x = ic->vertex((e + 1) % 3)->info(), y = ic->vertex((e + 2) % 3)->info();
          std::array<std::uint32_t, 2> k = {std::min(x, y), std::max(x, y)};
          be.push_back({k, {ic, e}});
        }
        a += 1;
      }
    }
    std::sort(be.begin(), be.end(), [](auto &a, auto &b) { return a.first < b.first; });
    for (std::size_t a = 0; a + 1 < be.size(); a += 2)
      tds.set_adjacency(be[a].second.first, be[a].second.second, be[a + 1].second.first, be[a + 1].second.second);
    tds.set_dimension(3);
    double t1 = now();
    bool ok = tr.is_valid();
    std::printf("TDS_3 m=%d tets=%zu build %.3f s, +%ld KiB (%.0f B/tet) valid=%d\n", m, tets.size(), t1 - t0,
                rss() - r0, (rss() - r0) * 1024.0 / tets.size(), ok);
  } else {
    LCC lcc;
    std::vector<LCC::Vertex_attribute_handle> va(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      va[i] = lcc.create_vertex_attribute(pts[i]);
    for (auto &t : tets)
      lcc.make_tetrahedron(va[t[0]], va[t[1]], va[t[2]], va[t[3]]);
    unsigned s = lcc.sew3_same_facets();
    double t1 = now();
    std::printf("LCC m=%d tets=%zu build %.3f s sewn %u, +%ld KiB (%.0f B/tet) darts=%zu\n", m, tets.size(), t1 - t0, s,
                rss() - r0, (rss() - r0) * 1024.0 / tets.size(), lcc.number_of_darts());
  }
}
