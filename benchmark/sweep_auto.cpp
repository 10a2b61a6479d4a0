// benchmark/sweep_auto.cpp -- the time per element of auto_skeleton over a
// minscale sweep (issue 8: it should stay within +-30 % from 1,000 to
// 100,000 elements), on ellipses968.png and on OOF2's 5000 x 5000 big.png.
//
//   sweep_auto [--quick] [--repeats N] [--levels K] [--mesh] IMAGE...
//
// --mesh: the same for phasemesh's mesh (issue 10) at homogeneity 0.99,
// over a sweep of max_size from W / 16 down by a factor sqrt(2) per level;
// the column `minscale` then holds max_size.
//
// Prints CSV: image,maxscale,minscale,elements,triangles_equivalent,
// homogeneity_index,seconds,min_seconds,microseconds_per_element,relative.
// `seconds` is the median of the runs and `min_seconds` their minimum; the
// time per element and `relative` (the time per element over the image's
// median, in the elements range 1,000-100,000) come from the minimum, the
// run least disturbed by the rest of a shared machine (noise only adds).
// maxscale is the paper's 60 W / 484; minscale halves from 20 W / 484 down
// to where the mesh passes 100,000 elements (--quick: 30,000). The runs time
// the meshing alone, under Epick, the image's Category_runs built
// beforehand, N times per level (default 5) in N rounds over all the levels:
// on this shared machine the speed drifts by 30 % or more for seconds at a
// time, and consecutive repeats of one level would all fall in one such
// spell. --levels K stops after K minscales.
//
// An image with more than 64 colours has its colours grouped first, as an
// OOF2 user would before meshing (big.png is small.ppm scaled up, with 3,158
// colours from resampling at the edges): the colours covering at least 0.5 %
// of the pixels are the phases, and every other colour joins the nearest
// phase colour (RGB distance).
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/mesh_image.h>
#include <phasemesh/skeleton_statistics.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {

using Mesh = phasemesh::Skeleton<CGAL::Exact_predicates_inexact_constructions_kernel>;

/// Groups the colours of `image` (see the file comment); returns the number
/// of phases.
std::size_t group_colours(phasemesh::Label_image& image) {
  const std::size_t n = image.number_of_categories();
  const std::vector<std::uint32_t> colours = image.category_colours();
  std::vector<std::size_t> count(n, 0);
  for (std::size_t j = 0; j < image.height(); ++j)
    for (std::size_t i = 0; i < image.width(); ++i) ++count[image.category(i, j)];
  const std::size_t pixels = image.width() * image.height();
  std::vector<std::size_t> phase_of(n, 0);
  std::vector<std::size_t> phases;
  for (std::size_t c = 0; c < n; ++c)
    if (count[c] * 200 >= pixels) phases.push_back(c);
  auto distance = [&](std::size_t a, std::size_t b) {
    long d = 0;
    for (int shift : {16, 8, 0}) {
      const long x = long((colours[a] >> shift) & 0xff) - long((colours[b] >> shift) & 0xff);
      d += x * x;
    }
    return d;
  };
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < phases.size(); ++k)
      if (distance(c, phases[k]) < distance(c, phases[best])) best = k;
    phase_of[c] = best;
  }
  std::vector<phasemesh::Label_image::Category> labels(pixels);
  for (std::size_t j = 0; j < image.height(); ++j)
    for (std::size_t i = 0; i < image.width(); ++i)
      labels[j * image.width() + i] = phasemesh::Label_image::Category(phase_of[image.category(i, j)]);
  phasemesh::Label_image grouped(image.width(), image.height(), labels);
  grouped.set_physical_size(image.physical_width(), image.physical_height());
  image = std::move(grouped);
  return phases.size();
}

} // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int repeats = 5;
  std::size_t levels = 64;
  bool mesh_sweep = false;
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--levels" && i + 1 < argc) levels = std::size_t(std::max(1, std::atoi(argv[++i])));
    else if (a == "--mesh") mesh_sweep = true;
    else images.push_back(a);
  }
  if (images.empty()) {
    std::cerr << "usage: sweep_auto [--quick] [--repeats N] [--levels K] [--mesh] IMAGE...\n";
    return 2;
  }
  const std::size_t most = quick ? 30000 : 100000;
  std::printf("image,maxscale,minscale,elements,triangles_equivalent,homogeneity_index,seconds,min_seconds,"
              "microseconds_per_element,relative\n");
  for (const std::string& path : images) {
    try {
      phasemesh::Label_image image = phasemesh::read_label_image(path);
      const std::string name = std::filesystem::path(path).filename().string();
      if (image.number_of_categories() > 64) {
        const std::size_t before = image.number_of_categories();
        const std::size_t phases = group_colours(image);
        std::cerr << "sweep_auto: " << name << ": " << before << " colours grouped into " << phases << " phases\n";
      }
      const phasemesh::Category_runs runs(image);
      const double unit = double(image.width()) / 484.0, maxscale = 60 * unit;
      struct Row {
        double minscale;
        std::size_t elements, triangles_equivalent;
        double index, seconds, min_seconds;
      };
      std::vector<Row> rows;
      std::vector<std::vector<double>> times; // per level
      auto run = [&](double minscale, std::vector<double>& t) {
        Mesh out;
        const auto start = std::chrono::steady_clock::now();
        if (mesh_sweep)
          phasemesh::mesh_image(out, runs, phasemesh::parameters::homogeneity(0.99).max_size(minscale));
        else
          phasemesh::auto_skeleton(out, runs, phasemesh::parameters::maxscale(maxscale).minscale(minscale).threshold(0.9));
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        return out;
      };
      // Round 1 finds the levels; the other rounds time every level once
      // more, in turn, so that a slow spell of the machine falls on a few
      // runs of different levels instead of on every run of one level.
      const double first = mesh_sweep ? double(image.width()) / 16 : 20 * unit;
      const double factor = mesh_sweep ? std::sqrt(2.0) : 2.0;
      for (double minscale = first; minscale >= 1.0 / 16; minscale /= factor) {
        times.emplace_back();
        const Mesh mesh = run(minscale, times.back());
        const auto s = phasemesh::skeleton_statistics(mesh, runs);
        rows.push_back({minscale, s.elements, s.triangles + 2 * s.quads, s.homogeneity_index, 0, 0});
        if (s.elements > most || rows.size() >= levels) break;
      }
      for (int round = 1; round < repeats; ++round)
        for (std::size_t k = 0; k < rows.size(); ++k) run(rows[k].minscale, times[k]);
      for (std::size_t k = 0; k < rows.size(); ++k) {
        std::sort(times[k].begin(), times[k].end());
        rows[k].seconds = times[k][times[k].size() / 2];
        rows[k].min_seconds = times[k].front();
      }
      std::vector<double> per;
      for (const Row& r : rows)
        if (r.elements >= 1000 && r.elements <= 100000) per.push_back(r.min_seconds / double(r.elements));
      std::sort(per.begin(), per.end());
      const double median = per.empty() ? 0 : per[per.size() / 2];
      for (const Row& r : rows) {
        const double us = 1e6 * r.min_seconds / double(r.elements);
        const bool in_range = r.elements >= 1000 && r.elements <= 100000;
        std::printf("%s,%.4g,%.4g,%zu,%zu,%.5f,%.4f,%.4f,%.3f,%s\n", name.c_str(), maxscale, r.minscale, r.elements,
                    r.triangles_equivalent, r.index, r.seconds, r.min_seconds, us,
                    in_range && median > 0 ? std::to_string(r.min_seconds / double(r.elements) / median).substr(0, 5).c_str()
                                           : "");
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::cerr << "sweep_auto: " << path << ": " << e.what() << '\n';
      return 1;
    }
  }
  return 0;
}
