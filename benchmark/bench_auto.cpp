// benchmark/bench_auto.cpp -- Google Benchmark timings of each step of the
// automatic skeleton (phasemesh/auto_skeleton.h) and of the whole, on
// ellipses484.png and small484.ppm, with the paper's parameters (maxscale 60,
// minscale 20, threshold 0.9, pixels) and with minscale 2.5, under Epick.
// Each step is timed on the skeleton the steps before it made (made outside
// the timing).
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/io/read_image.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>

#include <string>

namespace {

using Mesh = phasemesh::Skeleton<CGAL::Exact_predicates_inexact_constructions_kernel>;
namespace params = phasemesh::parameters;

enum Step { grid, refine, snap_refine, rationalize, pin, smooth, whole };
const char* const step_names[] = {"grid", "refine", "snap_refine", "rationalize", "pin", "smooth", "auto"};

const phasemesh::Category_runs& runs_of(int image) {
  static const phasemesh::Category_runs ellipses(phasemesh::read_label_image(PHASEMESH_DATA_DIR "/ellipses484.png"));
  static const phasemesh::Category_runs small(phasemesh::read_label_image(PHASEMESH_DATA_DIR "/small484.ppm"));
  return image == 0 ? ellipses : small;
}

/// Runs the steps of auto_skeleton before `step` (as auto_skeleton does,
/// with its defaults), then times `step`.
void run_step(const phasemesh::Category_runs& runs, double minscale, Step step, Mesh& mesh, bool timed_part) {
  const phasemesh::Auto_steps s;
  const phasemesh::Auto_grid g = phasemesh::auto_grid(runs.domain(), 60, minscale, phasemesh::Units::pixel);
  const auto targets = phasemesh::Refinement_targets::heterogeneous_elements(0.9);
  auto wanted = [&](Step k) { return timed_part ? k == step : k < step; };
  if (wanted(grid)) phasemesh::make_grid_skeleton(mesh, runs.domain(), g.x_elements, g.y_elements);
  if (wanted(refine))
    for (std::size_t k = 0; k < g.refinements; ++k)
      phasemesh::refine(mesh, runs, params::refinement_targets(targets).minlength(0.0).alpha(s.refine_alpha));
  if (wanted(snap_refine))
    phasemesh::refine(mesh, runs, params::refinement_targets(targets).divider(phasemesh::Refinement_divider::transition_points)
                                      .minlength(s.snap_minlength).alpha(s.refine_alpha));
  if (wanted(rationalize))
    phasemesh::rationalize(mesh, runs, params::acceptance_criterion(s.rationalize_criterion).rationalizers(s.rationalizers));
  if (wanted(pin)) phasemesh::pin_internal_boundary_nodes(mesh, runs);
  if (wanted(smooth))
    phasemesh::smooth(mesh, runs, params::acceptance_criterion(s.smooth_criterion).iteration_control(s.smooth_iterations));
}

void BM_auto_step(benchmark::State& state) {
  const int image = int(state.range(0));
  const double minscale = state.range(1) == 0 ? 20.0 : 2.5;
  const Step step = Step(state.range(2));
  const phasemesh::Category_runs& runs = runs_of(image);
  std::size_t elements = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mesh mesh;
    if (step != whole) run_step(runs, minscale, step, mesh, false);
    state.ResumeTiming();
    if (step == whole)
      phasemesh::auto_skeleton(mesh, runs, params::maxscale(60.0).minscale(minscale).threshold(0.9));
    else
      run_step(runs, minscale, step, mesh, true);
    elements = mesh.number_of_faces();
    benchmark::DoNotOptimize(elements);
  }
  state.counters["elements"] = double(elements);
  state.SetLabel(std::string(image == 0 ? "ellipses484" : "small484") + " minscale " + (minscale == 20 ? "20" : "2.5") +
                 " " + step_names[step]);
}

} // namespace

BENCHMARK(BM_auto_step)
    ->ArgsProduct({{0, 1}, {0, 1}, {grid, refine, snap_refine, rationalize, pin, smooth, whole}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);

BENCHMARK_MAIN();
