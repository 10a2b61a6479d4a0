// fuzz/fuzz_image.h -- the body of the image-reader fuzz targets: decode the
// bytes with one reader and categorize them; any phasemesh::Error is a clean
// refusal, anything else (a crash, a sanitizer report, another exception) is
// a finding.
#include <phasemesh/io/read_image.h>

#include <cstddef>
#include <cstdint>

template <class Decode>
int fuzz_image(const std::uint8_t* data, std::size_t size, Decode&& decode) {
  try {
    const phasemesh::internal::Raw_image raw = decode(data, size);
    phasemesh::Image_read_options options;
    const phasemesh::Label_image image = phasemesh::internal::categorize(raw, options);
    if (image.width() == 0 || image.height() == 0 || image.number_of_categories() == 0) __builtin_trap();
    options.threshold_grey = 128;
    phasemesh::internal::categorize(raw, options);
  } catch (const phasemesh::Error&) {
  }
  return 0;
}
