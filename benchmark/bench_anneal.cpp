// benchmark/bench_anneal.cpp -- anneal moves per second: one iteration of
// phasemesh::anneal (every node tries one Gaussian move of 1 pixel, Average
// Energy) on a 100 x 100 quad grid over small484.ppm (484 x 484 px), for
// alpha 0 (shape only), 0.3 (OOF2's default) and 1 (homogeneity only), with
// Epick and Epeck.
#include <phasemesh/anneal.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/io/read_image.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>

namespace {

namespace params = phasemesh::parameters;

const phasemesh::Category_runs& runs() {
  static const phasemesh::Category_runs r(phasemesh::read_label_image(PHASEMESH_DATA_DIR "/small484.ppm"));
  return r;
}

template <class Kernel>
void anneal_grid(benchmark::State& state) {
  using Mesh = phasemesh::Skeleton<Kernel>;
  const double alpha = double(state.range(0)) / 10.0;
  Mesh grid;
  phasemesh::make_grid_skeleton(grid, runs().domain(), 100, 100);
  std::size_t moves = 0, accepted = 0;
  unsigned seed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mesh mesh = grid;
    state.ResumeTiming();
    const auto report = phasemesh::anneal(mesh, runs(),
                                          params::acceptance_criterion(phasemesh::Acceptance_criterion::average_energy(alpha))
                                              .iteration_control(phasemesh::Iteration_control::fixed(1))
                                              .random_seed(seed++));
    moves += report.moves_tried;
    accepted += report.accepted;
  }
  state.counters["moves_per_second"] = benchmark::Counter(double(moves), benchmark::Counter::kIsRate);
  state.counters["accepted_fraction"] = double(accepted) / double(moves);
}

void BM_anneal_epick(benchmark::State& s) { anneal_grid<CGAL::Exact_predicates_inexact_constructions_kernel>(s); }
void BM_anneal_epeck(benchmark::State& s) { anneal_grid<CGAL::Exact_predicates_exact_constructions_kernel>(s); }

} // namespace

BENCHMARK(BM_anneal_epick)->Arg(0)->Arg(3)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_anneal_epeck)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
