// test/test_images.cpp -- label images: the default model, the readers of
// every supported format, the category numbering, and bad input.
#include "test_support.h"

#include <phasemesh/domain.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/label_image.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

using namespace phasemesh_test;
using phasemesh::Label_image;

namespace {

// The picture every fixture holds (test/data/make_fixtures.py), file row 0 on top.
const int fixture_labels[5][7] = {
    {0, 0, 1, 1, 2, 2, 2}, {0, 1, 1, 1, 2, 2, 0}, {1, 1, 2, 2, 2, 0, 0},
    {2, 2, 2, 0, 0, 0, 1}, {2, 0, 0, 0, 1, 1, 1}};

int fixture_label(std::size_t i, std::size_t j) { return fixture_labels[4 - j][i]; }

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}

struct Scratch_dir {
  std::filesystem::path path;
  Scratch_dir() {
    path = std::filesystem::temp_directory_path() /
           ("phasemesh_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::create_directories(path);
  }
  ~Scratch_dir() { std::filesystem::remove_all(path); }
  static int& counter() { static int c = 0; return c; }
  std::string write(const std::string& name, const std::vector<unsigned char>& bytes) const {
    const auto p = (path / name).string();
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return p;
  }
  std::string write(const std::string& name, const std::string& text) const {
    return write(name, std::vector<unsigned char>(text.begin(), text.end()));
  }
};

} // namespace

TEST_CASE("Label_image stores categories from the bottom row up", "[image]") {
  Label_image image(3, 2, {0, 1, 2, 3, 4, 5});
  CHECK(image.width() == 3);
  CHECK(image.height() == 2);
  CHECK(image.category(0, 0) == 0);
  CHECK(image.category(2, 0) == 2);
  CHECK(image.category(0, 1) == 3);
  CHECK(image.number_of_categories() == 6);
  CHECK(image.physical_width() == 3.0);
  CHECK(image.physical_height() == 2.0);
  image.set_physical_size(20, 10);
  CHECK(image.pixel_width() == 20.0 / 3.0);
  CHECK(image.pixel_height() == 5.0);
  const phasemesh::Domain d = phasemesh::domain_of(image);
  CHECK(d.width == 20.0);
  CHECK(d.pixels_x == 3);
}

TEST_CASE("Label_image refuses nonsense sizes and keeps its state", "[image][errors]") {
  CHECK_THROWS_AS(Label_image(0, 0), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(Label_image(0, 5), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(Label_image(3, 2, {0, 1}), phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(Label_image(1, 1, {Label_image::Category(phasemesh::max_categories)}),
                  phasemesh::Invalid_parameter);
  CHECK_THROWS_AS(Label_image(phasemesh::max_image_side + 1, 1), phasemesh::Invalid_parameter);
  Label_image image(2, 2);
  image.set_physical_size(4, 6);
  for (auto bad : {std::pair<double, double>{0, 1}, {-1, 1}, {1, -2}, {NAN, 1}, {1, INFINITY}}) {
    CHECK_THROWS_AS(image.set_physical_size(bad.first, bad.second), phasemesh::Invalid_parameter);
    CHECK(image.physical_width() == 4.0);
    CHECK(image.physical_height() == 6.0);
  }
  CHECK_THROWS_AS(image.set_category_colours({1, 2, 3}), phasemesh::Invalid_parameter);
}

TEST_CASE("every supported format decodes the fixture picture", "[image][formats]") {
  const auto name = GENERATE(as<std::string>{}, "grey8.png", "grey16.png", "grey_alpha8.png",
                             "rgb8.png", "rgb16.png", "rgba8.png", "palette.png",
                             "palette_trns.png", "palette2bit.png", "plain.pgm", "binary8.pgm",
                             "binary16.pgm", "plain.ppm", "binary8.ppm", "binary16.ppm",
                             "grey8.tif", "grey16.tif", "rgb8.tif", "rgb16.tif", "palette.tif",
                             "labels16.pgm");
  INFO(name);
  const Label_image image = phasemesh::read_label_image(test_data("fixtures/" + name));
  REQUIRE(image.width() == 7);
  REQUIRE(image.height() == 5);
  CHECK(image.number_of_categories() == 3);
  for (std::size_t j = 0; j < 5; ++j)
    for (std::size_t i = 0; i < 7; ++i) {
      INFO("pixel " << i << ", " << j);
      CHECK(int(image.category(i, j)) == fixture_label(i, j));
    }
}

TEST_CASE("bitmaps: black is category 0", "[image][formats]") {
  for (const char* name : {"plain.pbm", "binary.pbm"}) {
    INFO(name);
    const Label_image image = phasemesh::read_label_image(test_data(std::string("fixtures/") + name));
    CHECK(image.number_of_categories() == 2);
    for (std::size_t j = 0; j < 5; ++j)
      for (std::size_t i = 0; i < 7; ++i)
        CHECK(int(image.category(i, j)) == (fixture_label(i, j) == 0 ? 0 : 1));
  }
}

TEST_CASE("labels: the grey value is the category", "[image][labels]") {
  phasemesh::Image_read_options labels;
  labels.labels = true;
  const Label_image sparse = phasemesh::read_label_image(test_data("fixtures/labels16.pgm"), labels);
  CHECK(sparse.number_of_categories() == 301);
  const int value[3] = {0, 1, 300};
  for (std::size_t j = 0; j < 5; ++j)
    for (std::size_t i = 0; i < 7; ++i) CHECK(int(sparse.category(i, j)) == value[fixture_label(i, j)]);

  const Label_image grey = phasemesh::read_label_image(test_data("fixtures/grey8.png"), labels);
  CHECK(grey.number_of_categories() == 251);
  CHECK(grey.category(0, 4) == 10);

  // A colour image whose pixels are all grey counts as grey.
  CHECK_NOTHROW(phasemesh::read_label_image(test_data("fixtures/grey8.tif"), labels));
  CHECK_THROWS_AS(phasemesh::read_label_image(test_data("fixtures/rgb8.png"), labels),
                  phasemesh::Invalid_parameter);
}

TEST_CASE("OOF2's images: one category per colour, in increasing colour value", "[image][oof2]") {
  // Pixel counts per colour, in colour order, counted independently of phasemesh when the images were collected.
  const std::map<std::string, std::vector<std::size_t>> expected{
      {"small.ppm", {2585, 2947, 4795, 1001, 370, 2404, 3617, 4781}},
      {"composition.png", {1428, 1698, 3060, 760, 2408, 646}},
      {"serendipity.png", {1650, 2173, 1787, 1713, 750, 1927}},
      {"two_circles.png", {1500, 1193, 749, 6558}},
      {"triangle.png", {2748, 7252}},
      {"cyallow.png", {2160, 1440}}};
  for (const auto& [name, counts] : expected) {
    INFO(name);
    const Label_image image = phasemesh::read_label_image(bundled(name));
    REQUIRE(image.number_of_categories() == counts.size());
    std::vector<std::size_t> seen(counts.size(), 0);
    for (auto c : image.categories()) ++seen[c];
    CHECK(seen == counts);
  }
  CHECK(phasemesh::read_label_image(bundled("K1_small.pgm")).number_of_categories() == 162);
  CHECK(phasemesh::read_label_image(bundled("ellipses5.png")).number_of_categories() == 5);
  CHECK(phasemesh::read_label_image(bundled("ellipses484.png")).width() == 484);
}

TEST_CASE("small_categories.pgm with labels is OOF2's numbering of small.ppm", "[image][oof2]") {
  phasemesh::Image_read_options labels;
  labels.labels = true;
  const Label_image oof2 = phasemesh::read_label_image(bundled("small_categories.pgm"), labels);
  const Label_image colours = phasemesh::read_label_image(bundled("small.ppm"));
  REQUIRE(oof2.width() == 150);
  REQUIRE(oof2.number_of_categories() == 8);
  // OOF2's category -> colour (test/data/oof2-reference/README.md).
  const std::uint32_t oof2_colour[8] = {0xF800F8, 0xF8FCF8, 0x000000, 0x0000F8,
                                        0x00FC00, 0x00FCF8, 0xF8FC00, 0xF80000};
  std::size_t mismatches = 0;
  for (std::size_t j = 0; j < 150; ++j)
    for (std::size_t i = 0; i < 150; ++i)
      if (colours.category_colours()[colours.category(i, j)] != oof2_colour[oof2.category(i, j)])
        ++mismatches;
  CHECK(mismatches == 0);
}

TEST_CASE("a grey threshold splits a micrograph into two phases", "[image][threshold]") {
  phasemesh::Image_read_options threshold;
  threshold.threshold_grey = 128;
  const Label_image split = phasemesh::read_label_image(bundled("K1_small.pgm"), threshold);
  // K1_2phase.pgm is ImageMagick's '-threshold 50%' of the same file.
  const Label_image reference = phasemesh::read_label_image(bundled("K1_2phase.pgm"));
  CHECK(split.number_of_categories() == 2);
  CHECK(split.categories() == reference.categories());
  // The grey PNG of the same micrograph decodes to the same categories.
  CHECK(phasemesh::read_label_image(bundled("K1_small.png")).categories() ==
        phasemesh::read_label_image(bundled("K1_small.pgm")).categories());
  CHECK_THROWS_AS(phasemesh::read_label_image(bundled("small.ppm"), threshold),
                  phasemesh::Invalid_parameter);
  phasemesh::Image_read_options both = threshold;
  both.labels = true;
  CHECK_THROWS_AS(phasemesh::read_label_image(bundled("K1_small.pgm"), both),
                  phasemesh::Invalid_parameter);
  threshold.threshold_grey = NAN;
  CHECK_THROWS_AS(phasemesh::read_label_image(bundled("K1_small.pgm"), threshold),
                  phasemesh::Invalid_parameter);
}

TEST_CASE("checkerboard.pgm is a one-pixel checkerboard", "[image][oof2]") {
  const Label_image image = phasemesh::read_label_image(bundled("checkerboard.pgm"));
  REQUIRE(image.width() == 6);
  for (std::size_t j = 0; j < 6; ++j)
    for (std::size_t i = 0; i < 6; ++i) CHECK(image.category(i, j) != image.category((i + 1) % 6, j));
}

TEST_CASE("bad image files throw documented exceptions", "[image][errors]") {
  Scratch_dir dir;
  const auto png = file_bytes(bundled("composition.png"));
  const auto ppm = file_bytes(bundled("small.ppm"));
  const auto plain = file_bytes(bundled("small_categories.pgm"));
  const auto tif = file_bytes(test_data("fixtures/rgb8.tif"));
  auto half = [](std::vector<unsigned char> v) { v.resize(v.size() / 2); return v; };
  auto corrupt_crc = [](std::vector<unsigned char> v) { v[30] ^= 0xff; return v; };

  CHECK_THROWS_AS(phasemesh::read_label_image((dir.path / "missing.png").string()), phasemesh::File_error);
  CHECK_THROWS_AS(phasemesh::read_label_image(dir.path.string()), phasemesh::File_error);
  const std::vector<std::pair<std::string, std::vector<unsigned char>>> format_errors{
      {"empty.png", {}},
      {"text.png", std::vector<unsigned char>{'h', 'e', 'l', 'l', 'o', '\n'}},
      {"gif.png", std::vector<unsigned char>{'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0}},
      {"truncated.png", half(png)},
      {"signature_only.png", std::vector<unsigned char>(png.begin(), png.begin() + 8)},
      {"bad_crc.png", corrupt_crc(png)},
      {"truncated.ppm", half(ppm)},
      {"truncated_plain.pgm", half(plain)},
      {"truncated.tif", std::vector<unsigned char>(tif.begin(), tif.begin() + 40)},
      {"header_only.tif", std::vector<unsigned char>(tif.begin(), tif.begin() + 8)},
  };
  for (const auto& [name, bytes] : format_errors) {
    INFO(name);
    const std::string path = dir.write(name, bytes);
    CHECK_THROWS_AS(phasemesh::read_label_image(path), phasemesh::Format_error);
  }
  const std::vector<std::pair<std::string, std::string>> bad_pnm{
      {"zero.pgm", "P5\n0 0\n255\n"},
      {"zero_width.pgm", "P2\n0 3\n255\n"},
      {"huge.pgm", "P5\n2000000 2000000\n255\n"},
      {"huge_area.pgm", "P5\n1000000 1000000\n255\n"},
      {"no_size.pgm", "P5\n"},
      {"maxval0.pgm", "P2\n1 1\n0\n0\n"},
      {"maxval_big.pgm", "P2\n1 1\n70000\n0\n"},
      {"sample_above_maxval.pgm", "P2\n2 1\n7\n3 8\n"},
      {"letters.pgm", "P2\n2 1\n255\n3 x\n"},
      {"short.pgm", "P2\n2 2\n255\n1 2 3\n"},
      {"bad_bit.pbm", "P1\n2 1\n0 2\n"},
      {"no_space.pgm", "P5\n1 1\n255"},
      {"declares_25M_pixels.pgm", "P5\n5000 5000\n255\n"}, // a 17-byte file cannot hold them
  };
  for (const auto& [name, text] : bad_pnm) {
    INFO(name);
    CHECK_THROWS_AS(phasemesh::read_label_image(dir.write(name, text)), phasemesh::Format_error);
  }
  // A 208-byte TIFF that declared 6 GB of pixels (found by fuzz/fuzz_tiff.cpp):
  // refused before anything is allocated.
  try {
    phasemesh::read_label_image(test_data("fuzz-regressions/tiff_declares_6GB.tif"));
    FAIL("no exception");
  } catch (const phasemesh::Format_error& e) {
    CHECK(std::string(e.what()).find("more than it can hold") != std::string::npos);
  }
  // The error says which file.
  try {
    phasemesh::read_label_image(dir.write("named.png", std::string("not an image")));
    FAIL("no exception");
  } catch (const phasemesh::Format_error& e) {
    CHECK(std::string(e.what()).find("named.png") != std::string::npos);
  }
}

TEST_CASE("decode_label_image reads from memory", "[image]") {
  const auto bytes = file_bytes(test_data("fixtures/rgb8.png"));
  const Label_image image = phasemesh::decode_label_image(bytes.data(), bytes.size());
  CHECK(image.number_of_categories() == 3);
  CHECK_THROWS_AS(phasemesh::decode_label_image(bytes.data(), 0), phasemesh::Format_error);
}

TEST_CASE("the image archetype models ImageSamplingTraits", "[image][archetype]") {
  Label_image image = phasemesh::read_label_image(bundled("small.ppm"));
  image.set_physical_size(20, 10);
  const Image_sampling_archetype archetype(image);
  const phasemesh::Domain d = phasemesh::domain_of(archetype);
  CHECK(d.width == 20);
  CHECK(d.height == 10);
  CHECK(d.pixels_x == 150);
  CHECK(d.pixels_y == 150);
  CHECK(d.pixel_height() == 10.0 / 150);
}
