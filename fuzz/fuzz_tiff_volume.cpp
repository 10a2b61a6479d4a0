// fuzz/fuzz_tiff_volume.cpp -- libFuzzer target: the multi-page TIFF volume
// reader (every page a slice, as read_label_volume_3 reads one TIFF file).
// A file it accepts must give a volume whose voxel count is its pages' pixels,
// every voxel a valid category; any phasemesh::Error is a clean refusal.
#include <phasemesh/io/read_volume_3.h>
#include <phasemesh/label_volume_3.h>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (int mode = 0; mode < 2; ++mode) {
    try {
      phasemesh::Image_read_options options;
      if (mode == 1) options.threshold_grey = 128;
      options.max_pixels = std::size_t(1) << 24;
      phasemesh::internal::Categorizer categorizer(options);
      phasemesh::internal::decode_tiff(data, size, categorizer, true);
      categorizer.finish_categories();
      const std::size_t nx = categorizer.width(), ny = categorizer.height(), nz = categorizer.slices();
      phasemesh::Label_volume_3 volume(nx, ny, nz, std::move(categorizer.categories()));
      if (volume.width() * volume.height() * volume.depth() != nx * ny * nz || volume.number_of_categories() == 0)
        __builtin_trap();
      for (std::size_t k = 0; k < nz; ++k)
        for (std::size_t j = 0; j < ny; ++j)
          for (std::size_t i = 0; i < nx; ++i)
            if (volume.category(i, j, k) >= volume.number_of_categories()) __builtin_trap();
    } catch (const phasemesh::Error&) {
    }
  }
  return 0;
}
