// fuzz/fuzz_image.h -- the body of the image-reader fuzz targets: decode the
// bytes with one reader straight into categories, by colour and with a grey
// threshold; any phasemesh::Error is a clean refusal, anything else (a
// crash, a sanitizer report, another exception) is a finding.
#include <phasemesh/io/read_image.h>

#include <cstddef>
#include <cstdint>

template <class Decode>
int fuzz_image(const std::uint8_t* data, std::size_t size, Decode&& decode) {
  try {
    phasemesh::Image_read_options options;
    phasemesh::internal::Categorizer colours(options);
    decode(data, size, colours);
    const phasemesh::Label_image image = colours.finish();
    if (image.width() == 0 || image.height() == 0 || image.number_of_categories() == 0) __builtin_trap();
  } catch (const phasemesh::Error&) {
  }
  try {
    phasemesh::Image_read_options options;
    options.threshold_grey = 128;
    phasemesh::internal::Categorizer grey(options);
    decode(data, size, grey);
    grey.finish();
  } catch (const phasemesh::Error&) {
  }
  return 0;
}
