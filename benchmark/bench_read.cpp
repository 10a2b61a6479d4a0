// benchmark/bench_read.cpp -- the image readers against Boost.GIL's, and the
// memory a mesh takes beyond its image (scripts/benchmark prints both tables).
//
//   bench_read [--repeats N] IMAGE...
//
// Every measurement runs in a fresh process (fork), so that no reader gets
// the pages another one freed: reading is mostly decoding and first touches
// of memory. Reading: phasemesh::read_label_image (to categories) against
// boost::gil::read_and_convert_image to rgb8 (PNG and PNM; GIL's PNM reader
// takes maxval <= 255 only), best and median of N, in ms per megapixel.
// Memory: peak resident size (getrusage) after reading the image, and after
// auto_skeleton and mesh_image at their defaults; the difference over the
// number of elements is the memory per element beyond the image.
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/mesh_image.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <boost/gil.hpp>
#include <boost/gil/extension/io/png.hpp>
#include <boost/gil/extension/io/pnm.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

/// Runs `f` in a child process and returns the numbers it reports (NaN if it fails).
std::vector<double> in_child(const std::function<std::vector<double>()>& f, std::size_t count) {
  int fd[2];
  if (pipe(fd) != 0) return std::vector<double>(count, NAN);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    std::vector<double> r(count, NAN);
    try {
      r = f();
    } catch (...) {
    }
    if (write(fd[1], r.data(), count * sizeof(double)) < 0) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  std::vector<double> r(count, NAN);
  if (read(fd[0], r.data(), count * sizeof(double)) != ssize_t(count * sizeof(double))) r.assign(count, NAN);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return r;
}

double peak_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss);
}

double seconds_of(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace

int main(int argc, char** argv) {
  std::size_t repeats = 7;
  std::vector<std::string> images;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--repeats") == 0 && k + 1 < argc) repeats = std::size_t(std::atoi(argv[++k]));
    else images.push_back(argv[k]);
  }
  std::printf("### Reading (fresh process per run; best and median of %zu)\n\n", repeats);
  std::printf("| image | megapixels | phasemesh ms/MP (best, median) | Boost.GIL ms/MP (best, median) | GIL / phasemesh (medians) |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const auto& path : images) {
    const std::string name = std::filesystem::path(path).filename().string();
    const phasemesh::Label_image probe = phasemesh::read_label_image(path);
    const double mp = double(probe.width()) * double(probe.height()) / 1e6;
    const bool png = name.size() > 4 && name.substr(name.size() - 4) == ".png";
    std::vector<double> ours, gil;
    for (std::size_t r = 0; r < repeats; ++r) {
      ours.push_back(in_child([&] { return std::vector<double>{seconds_of([&] { phasemesh::read_label_image(path); })}; }, 1)[0]);
      gil.push_back(in_child(
          [&] {
            return std::vector<double>{seconds_of([&] {
              boost::gil::rgb8_image_t g;
              if (png) boost::gil::read_and_convert_image(path, g, boost::gil::png_tag());
              else boost::gil::read_and_convert_image(path, g, boost::gil::pnm_tag());
            })};
          },
          1)[0]);
    }
    auto best = [](std::vector<double> v) { return *std::min_element(v.begin(), v.end()); };
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const bool gil_read = !std::isnan(median(gil));
    std::printf("| %s | %.3f | %.2f, %.2f | ", name.c_str(), mp, 1e3 * best(ours) / mp, 1e3 * median(ours) / mp);
    if (gil_read) std::printf("%.2f, %.2f | %.2f |\n", 1e3 * best(gil) / mp, 1e3 * median(gil) / mp, median(gil) / median(ours));
    else std::printf("(GIL refuses the file) | |\n");
  }
  std::printf("\n### Peak memory beyond the image (resident size, KiB per element)\n\n");
  std::printf("| image | image read (MiB) | auto: elements | auto: KiB per element | mesh: elements | mesh: KiB per element |\n");
  std::printf("|---|---|---|---|---|---|\n");
  using Mesh = phasemesh::Skeleton<CGAL::Exact_predicates_inexact_constructions_kernel>;
  for (const auto& path : images) {
    const std::string name = std::filesystem::path(path).filename().string();
    auto measure = [&](bool automatic) {
      return in_child(
          [&] {
            const phasemesh::Category_runs runs(phasemesh::read_label_image(path));
            const double after_read = peak_kib();
            Mesh mesh;
            if (automatic) phasemesh::auto_skeleton(mesh, runs);
            else phasemesh::mesh_image(mesh, runs);
            return std::vector<double>{after_read, peak_kib(), double(mesh.number_of_faces())};
          },
          3);
    };
    const auto a = measure(true), m = measure(false);
    std::printf("| %s | %.1f | %.0f | %.3f | %.0f | %.3f |\n", name.c_str(), a[0] / 1024, a[2], (a[1] - a[0]) / a[2], m[2],
                (m[1] - m[0]) / m[2]);
  }
  return 0;
}
