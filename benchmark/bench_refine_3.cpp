// benchmark/bench_refine_3.cpp -- refine_3 of every element (unconditional,
// the 8-child rule everywhere) of OOF3D's grid on 20^3, 64^3 and 128^3-voxel
// volumes of spherical inclusions: seconds and memory (resident set growth)
// per new tetrahedron, Epick. A plain program: prints a Markdown table; one
// volume per run of the program so that the memory figures do not mix.
//
//   bench_refine_3 N M     (N voxels per side, M cubes per side)
#include <phasemesh/grid_skeleton_3.h>
#include <phasemesh/refine_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

long resident_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_refine_3 N M\n");
    return 2;
  }
  const long n = std::atol(argv[1]), m = std::atol(argv[2]);
  if (n < 2 || n > 512 || m < 1 || m > 64) {
    std::fprintf(stderr, "N must be in [2, 512] and M in [1, 64]\n");
    return 2;
  }
  // Spheres of radius n/6 on a 3 x 3 x 3 lattice, in two categories, in a matrix.
  std::vector<std::uint32_t> categories(std::size_t(n * n * n), 0);
  for (long k = 0; k < n; ++k)
    for (long j = 0; j < n; ++j)
      for (long i = 0; i < n; ++i) {
        const double cell = double(n) / 3;
        const double x = std::fmod(i + 0.5, cell) - cell / 2, y = std::fmod(j + 0.5, cell) - cell / 2,
                     z = std::fmod(k + 0.5, cell) - cell / 2;
        if (x * x + y * y + z * z < (cell / 3) * (cell / 3))
          categories[std::size_t(i + n * (j + n * k))] = 1 + std::uint32_t((i / long(cell) + j / long(cell)) % 2);
      }
  const std::size_t side = static_cast<std::size_t>(n);
  const phasemesh::Label_volume_3 volume(side, side, side, categories);
  const phasemesh::Voxel_runs_3 runs(volume);
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  phasemesh::Skeleton_3<K> s;
  phasemesh::make_grid_skeleton_3(s, volume, std::size_t(m), std::size_t(m), std::size_t(m));
  const long before = resident_kib();
  const auto start = std::chrono::steady_clock::now();
  phasemesh::refine_3(s, runs, phasemesh::parameters::refinement_targets(phasemesh::Refinement_targets_3::all_elements()));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const long after = resident_kib();
  const double tets = double(s.number_of_elements());
  std::printf("| %ld^3 | %ld^3 | %zu | %.3f | %.2f | %.0f |\n", n, m, s.number_of_elements(), seconds,
              seconds / tets * 1e6, double(after - before) * 1024.0 / tets);
  return 0;
}
