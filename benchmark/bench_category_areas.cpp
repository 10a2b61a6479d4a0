// benchmark/bench_category_areas.cpp -- the exact category areas of one
// element: phasemesh's method (perimeter + runs) against brute-force clipping
// of every pixel in the element's bounding box (test/brute_force.h), for
// elements 4, 16, 64 and 256 pixels across, on small484.ppm (484 x 484 px, 8
// phases), with Epick.
//
// Each benchmark measures a fixed set of 64 elements (rotated squares and
// triangles of the given width at reproducible random positions), so the two
// methods see the same elements; the reported time is per element.
#include "brute_force.h"

#include <phasemesh/category_areas.h>
#include <phasemesh/io/read_image.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

const phasemesh::Category_runs& runs() {
  static const phasemesh::Category_runs r(phasemesh::read_label_image(PHASEMESH_DATA_DIR "/small484.ppm"));
  return r;
}

std::vector<std::vector<Point>> elements(double width) {
  std::mt19937 random(484);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<std::vector<Point>> result;
  const double size = 484;
  for (int k = 0; k < 64; ++k) {
    const double r = width / 2, cx = r + unit(random) * (size - 2 * r), cy = r + unit(random) * (size - 2 * r);
    const double phase = unit(random) * 2 * M_PI;
    const int corners = k % 2 == 0 ? 4 : 3;
    std::vector<Point> p;
    for (int c = 0; c < corners; ++c) {
      const double a = phase + 2 * M_PI * c / corners;
      p.emplace_back(cx + r * std::cos(a) * 0.999, cy + r * std::sin(a) * 0.999);
    }
    result.push_back(p);
  }
  return result;
}

void BM_phasemesh(benchmark::State& state) {
  const auto es = elements(double(state.range(0)));
  const Kernel gt;
  for (auto _ : state)
    for (const auto& e : es) benchmark::DoNotOptimize(phasemesh::category_areas(e.data(), e.size(), runs(), gt));
  state.SetItemsProcessed(state.iterations() * std::int64_t(es.size()));
  state.counters["seconds_per_element"] = benchmark::Counter(
      double(state.iterations() * es.size()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_brute_force(benchmark::State& state) {
  const auto es = elements(double(state.range(0)));
  std::vector<std::vector<phasemesh_test::Point_nt<double>>> corners;
  for (const auto& e : es) {
    corners.emplace_back();
    for (const auto& p : e) corners.back().push_back({p.x(), p.y()});
  }
  for (auto _ : state)
    for (const auto& c : corners) benchmark::DoNotOptimize(phasemesh_test::brute_force_category_areas<double>(c, runs()));
  state.SetItemsProcessed(state.iterations() * std::int64_t(es.size()));
  state.counters["seconds_per_element"] = benchmark::Counter(
      double(state.iterations() * es.size()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

} // namespace

BENCHMARK(BM_phasemesh)->Arg(4)->Arg(16)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_brute_force)->Arg(4)->Arg(16)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
