// fuzz/fuzz_raw_volume.cpp -- libFuzzer target: the raw volume reader. The
// input is a JSON header, a zero byte, then the raw bytes (the header's
// "file" is not opened). A volume it accepts has the header's voxel counts
// and valid categories; any phasemesh::Error is a clean refusal.
#include <phasemesh/io/read_volume_3.h>
#include <phasemesh/label_volume_3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* split = std::find(data, data + size, std::uint8_t(0));
  const std::size_t header_length = std::size_t(split - data);
  std::vector<unsigned char> raw;
  if (split != data + size) raw.assign(split + 1, data + size);
  try {
    phasemesh::Image_read_options options;
    options.max_pixels = std::size_t(1) << 24;
    const auto header = phasemesh::internal::parse_raw_volume_header(data, header_length, "header", options);
    const phasemesh::Label_volume_3 volume = phasemesh::internal::raw_volume(header, raw, "header", "raw");
    if (volume.width() != header.n[0] || volume.height() != header.n[1] || volume.depth() != header.n[2])
      __builtin_trap();
    for (std::size_t k = 0; k < volume.depth(); ++k)
      for (std::size_t j = 0; j < volume.height(); ++j)
        for (std::size_t i = 0; i < volume.width(); ++i)
          if (volume.category(i, j, k) >= volume.number_of_categories()) __builtin_trap();
    if (!(volume.physical_width() > 0 && volume.physical_height() > 0 && volume.physical_depth() > 0)) __builtin_trap();
  } catch (const phasemesh::Error&) {
  }
  return 0;
}
