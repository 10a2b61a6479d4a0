// benchmark/bench_refine.cpp -- refinement throughput: elements created per
// second by refine() on small484.ppm (484 x 484 px, 8 phases), from an
// n x n quad grid, heterogeneous elements (H < 0.9), alpha 0.8, minlength 0,
// with each divider and rule set, with Epick.
#include <phasemesh/category_runs.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/refine.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = phasemesh::Skeleton<Kernel>;
namespace params = phasemesh::parameters;

const phasemesh::Category_runs& runs() {
  static const phasemesh::Category_runs r(phasemesh::read_label_image(PHASEMESH_DATA_DIR "/small484.ppm"));
  return r;
}

void refine_grid(benchmark::State& state, phasemesh::Refinement_divider divider, phasemesh::Refinement_rule_set rules) {
  const std::size_t n = std::size_t(state.range(0));
  Mesh grid;
  phasemesh::make_grid_skeleton(grid, runs().domain(), n, n);
  std::size_t created = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mesh mesh = grid;
    state.ResumeTiming();
    const auto report = phasemesh::refine(
        mesh, runs(), params::divider(divider).rule_set(rules).minlength(divider == phasemesh::Refinement_divider::transition_points ? 0.1 : 0.0).alpha(0.8));
    created += report.elements_after - report.elements_before;
    benchmark::DoNotOptimize(mesh);
  }
  state.counters["elements_created_per_second"] = benchmark::Counter(double(created), benchmark::Counter::kIsRate);
  state.counters["elements_created"] = double(created) / double(state.iterations());
}

void BM_refine_bisection_quick(benchmark::State& s) {
  refine_grid(s, phasemesh::Refinement_divider::bisection, phasemesh::Refinement_rule_set::quick);
}
void BM_refine_trisection_quick(benchmark::State& s) {
  refine_grid(s, phasemesh::Refinement_divider::trisection, phasemesh::Refinement_rule_set::quick);
}
void BM_refine_transition_points_quick(benchmark::State& s) {
  refine_grid(s, phasemesh::Refinement_divider::transition_points, phasemesh::Refinement_rule_set::quick);
}
void BM_refine_bisection_large(benchmark::State& s) {
  refine_grid(s, phasemesh::Refinement_divider::bisection, phasemesh::Refinement_rule_set::large);
}

} // namespace

BENCHMARK(BM_refine_bisection_quick)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_refine_trisection_quick)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_refine_transition_points_quick)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_refine_bisection_large)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
