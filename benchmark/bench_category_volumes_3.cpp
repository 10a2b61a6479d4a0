// benchmark/bench_category_volumes_3.cpp -- exact category volumes of one
// tetrahedron (phasemesh/category_volumes_3.h) against per-voxel clipping
// (every voxel of the tetrahedron's bounding box clipped on its own, with no
// inside / outside short cut: the brute-force oracle of the tests), for tetrahedra spanning 2 to 64 voxels,
// in a volume of one category and in one of small grains. A plain program:
// prints a Markdown table (medians of several repetitions, Epick).
//
//   bench_category_volumes_3 [--repeats N]
#include <phasemesh/category_volumes_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Six times the volume of T in every voxel of its bounding box, summed.
double per_voxel(const std::array<Point, 4>& p, std::size_t n) {
  std::array<phasemesh::internal::Point_ft<double>, 4> t;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int v = 0; v < 4; ++v) {
    t[v].x[0] = p[v].x();
    t[v].x[1] = p[v].y();
    t[v].x[2] = p[v].z();
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], t[v].x[a]);
      hi[a] = std::max(hi[a], t[v].x[a]);
    }
  }
  phasemesh::internal::Tetrahedron_box_clipper<double> clipper(t);
  double total = 0;
  for (long k = std::max(0L, long(lo[2])); k < std::min(long(n), long(hi[2]) + 1); ++k)
    for (long j = std::max(0L, long(lo[1])); j < std::min(long(n), long(hi[1]) + 1); ++j)
      for (long i = std::max(0L, long(lo[0])); i < std::min(long(n), long(hi[0]) + 1); ++i) {
        const double a[3] = {double(i), double(j), double(k)}, b[3] = {double(i + 1), double(j + 1), double(k + 1)};
        total += clipper.box_volume_6(a, b);
      }
  return total;
}

} // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
  const std::size_t n = 80;
  std::vector<std::uint32_t> one(n * n * n, 0), grains(n * n * n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        grains[i + n * (j + n * k)] = std::uint32_t(((i / 5) * 7 + (j / 6) * 3 + (k / 4) * 5) % 4); // 4-6 voxel grains
  const phasemesh::Label_volume_3 uniform(n, n, n, one), grainy(n, n, n, grains);
  const phasemesh::Voxel_runs_3 uniform_runs(uniform), grainy_runs(grainy);
  std::printf("| span (voxels) | volume | categories inside | per-voxel clipping (us) | category_volumes_3 (us) | speed-up |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int span : {2, 4, 8, 16, 32, 64}) {
    // The regular tetrahedron on alternate corners of a cube of side `span`,
    // offset off the voxel planes.
    const double o = 3.37, s = span;
    const std::array<Point, 4> tet = {Point(o, o, o), Point(o + s, o, o + s), Point(o + s, o + s, o),
                                      Point(o, o + s, o + s)};
    for (int which = 0; which < 2; ++which) {
      const phasemesh::Voxel_runs_3& runs = which ? grainy_runs : uniform_runs;
      std::vector<std::pair<std::uint32_t, K::FT>> out;
      std::vector<double> fast, slow;
      double check_fast = 0, check_slow = 0;
      for (int r = 0; r < repeats; ++r) {
        const int inner = std::max(1, 20000 / (span * span * span));
        auto a = std::chrono::steady_clock::now();
        for (int q = 0; q < inner; ++q) phasemesh::category_volumes_3(runs, tet[0], tet[1], tet[2], tet[3], out);
        auto b = std::chrono::steady_clock::now();
        for (int q = 0; q < inner; ++q) check_slow = per_voxel(tet, n) / 6;
        auto c = std::chrono::steady_clock::now();
        fast.push_back(seconds(a, b) / inner);
        slow.push_back(seconds(b, c) / inner);
      }
      for (const auto& [category, v] : out) check_fast += v;
      if (std::abs(check_fast - check_slow) > 1e-9 * check_slow) {
        std::fprintf(stderr, "volumes differ: %.17g %.17g\n", check_fast, check_slow);
        return 1;
      }
      std::sort(fast.begin(), fast.end());
      std::sort(slow.begin(), slow.end());
      const double f = fast[fast.size() / 2], sl = slow[slow.size() / 2];
      std::printf("| %d | %s | %zu | %.1f | %.1f | %.1fx |\n", span, which ? "grains of 4-6 voxels" : "one category",
                  out.size(), sl * 1e6, f * 1e6, sl / f);
    }
  }
  return 0;
}
