// phasemesh/io/read_volume_3.h -- reading label volumes: a multi-page TIFF,
// a stack of 2D slice images, or a raw 8-bit volume with a JSON header.
//
// read_label_volume_3(paths, options):
// - one path ending in ".json": a raw volume. The header is an object with
//   "file" (the raw file, relative to the header's folder), "dtype"
//   ("uint8"), "isize" [nx, ny, nz] and optionally "size" [X, Y, Z] (the
//   physical size) and "groups_of_category" {"0": ["#5959f3"], ...} (the
//   category names). Byte i + nx (j + ny k) is the category of voxel
//   (i, j, k), j counted from the bottom. This is the format of the category
//   maps OOF3D saves (doc/method_3.md).
// - one TIFF file: every page is a slice, page k is z = k.
// - one folder: its PNG, PNM and TIFF files, in numeric order
//   (numeric_order), are the slices.
// - several paths: the slices in the order given (sort them with
//   numeric_order if their names are numbered).
// In a slice, image column c is x = c and file row r (r = 0 at the top) is
// y = ny - 1 - r: y points up, as in 2D and in OOF3D.
//
// Categories as read_label_image makes them (phasemesh/io/read_image.h), over
// the whole volume at once: by default one per distinct colour numbered in
// increasing colour value, options.labels (grey value = category) or
// options.threshold_grey; a raw volume's bytes are its categories (labels;
// a threshold is refused). options.max_pixels bounds the voxels.
// The physical size is one unit per voxel unless the raw header gives it;
// change it with Label_volume_3::set_physical_size.
//
// Errors: File_error if a file cannot be read; Format_error for a broken
// file, slices of different sizes or sample layouts, a raw file whose size
// is not nx ny nz bytes, a header that is not as above, or a volume larger
// than the limits; Invalid_parameter for contradictory options.
#ifndef PHASEMESH_IO_READ_VOLUME_3_H
#define PHASEMESH_IO_READ_VOLUME_3_H

#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/categorizer.h>
#include <phasemesh/internal/io/read_file.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/label_volume_3.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace phasemesh {

/// Sorts file names as numbered names sort: "slice2" before "slice10"
/// (runs of digits compare by value, the rest character by character).
inline std::vector<std::string> numeric_order(std::vector<std::string> names) {
  auto less = [](const std::string& a, const std::string& b) {
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
      if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
        std::size_t i2 = i, j2 = j;
        while (i2 < a.size() && a[i2] == '0') ++i2;
        while (j2 < b.size() && b[j2] == '0') ++j2;
        std::size_t i3 = i2, j3 = j2;
        while (i3 < a.size() && std::isdigit(static_cast<unsigned char>(a[i3]))) ++i3;
        while (j3 < b.size() && std::isdigit(static_cast<unsigned char>(b[j3]))) ++j3;
        if (i3 - i2 != j3 - j2) return i3 - i2 < j3 - j2;
        const int c = a.compare(i2, i3 - i2, b, j2, j3 - j2);
        if (c != 0) return c < 0;
        i = i3;
        j = j3;
      } else {
        if (a[i] != b[j]) return a[i] < b[j];
        ++i;
        ++j;
      }
    }
    return a.size() - i < b.size() - j;
  };
  std::stable_sort(names.begin(), names.end(), less);
  return names;
}

namespace internal {

inline bool ends_with(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  for (std::size_t i = 0; i < tail.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + i])) != tail[i]) return false;
  return true;
}

inline bool is_slice_image_name(const std::string& name) {
  for (const char* e : {".png", ".pgm", ".ppm", ".pbm", ".pnm", ".tif", ".tiff"})
    if (ends_with(name, e)) return true;
  return false;
}

/// A raw volume's header, parsed (see the file comment). `where` names the
/// header in errors.
struct Raw_volume_header {
  std::string file;          ///< the raw file, as the header names it
  std::size_t n[3] = {0, 0, 0};
  bool has_size = false;
  double size[3] = {0, 0, 0};
  nlohmann::json groups_of_category;
};

inline Raw_volume_header parse_raw_volume_header(const unsigned char* text, std::size_t length,
                                                 const std::string& where, const Image_read_options& options) {
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(text, text + length);
  } catch (const nlohmann::json::exception& e) {
    throw Format_error(where + ": not JSON (" + e.what() + ")");
  }
  auto bad = [&](const std::string& what) { return Format_error(where + ": " + what); };
  if (!header.is_object()) throw bad("the header must be a JSON object");
  if (!header.contains("file") || !header["file"].is_string()) throw bad("no \"file\" (the raw file's name)");
  if (header.contains("dtype") && header["dtype"] != "uint8")
    throw bad("dtype " + header["dtype"].dump() + " is not supported (only uint8)");
  if (!header.contains("isize") || !header["isize"].is_array() || header["isize"].size() != 3)
    throw bad("\"isize\" must be [nx, ny, nz]");
  Raw_volume_header h;
  h.file = header["file"].get<std::string>();
  for (int a = 0; a < 3; ++a) {
    const auto& v = header["isize"][a];
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > (long long)max_image_side)
      throw bad("\"isize\" must hold three positive integers of at most " + std::to_string(max_image_side));
    h.n[a] = std::size_t(v.get<long long>());
  }
  if (double(h.n[0]) * double(h.n[1]) * double(h.n[2]) > double(options.max_pixels))
    throw bad("the volume has " + std::to_string(h.n[0] * h.n[1] * h.n[2]) + " voxels, above the limit of " +
              std::to_string(options.max_pixels) + "; raise the limit if the machine has the memory");
  if (header.contains("size")) {
    const auto& s = header["size"];
    if (!s.is_array() || s.size() != 3 || !s[0].is_number() || !s[1].is_number() || !s[2].is_number())
      throw bad("\"size\" must be [X, Y, Z]");
    h.has_size = true;
    for (int a = 0; a < 3; ++a) h.size[a] = s[a].get<double>();
  }
  if (header.contains("groups_of_category")) {
    if (!header["groups_of_category"].is_object()) throw bad("\"groups_of_category\" must be an object");
    h.groups_of_category = header["groups_of_category"];
  }
  return h;
}

/// The volume of a parsed header over the raw bytes; `where` names the
/// header in errors, `raw_name` the raw file.
inline Label_volume_3 raw_volume(const Raw_volume_header& h, const std::vector<unsigned char>& bytes,
                                 const std::string& where, const std::string& raw_name) {
  auto bad = [&](const std::string& what) { return Format_error(where + ": " + what); };
  const std::size_t count = h.n[0] * h.n[1] * h.n[2];
  if (bytes.size() != count)
    throw Format_error(raw_name + ": a " + std::to_string(h.n[0]) + " x " + std::to_string(h.n[1]) + " x " +
                       std::to_string(h.n[2]) + " uint8 volume has " + std::to_string(count) + " bytes, the file " +
                       std::to_string(bytes.size()));
  Label_volume_3 volume(h.n[0], h.n[1], h.n[2], std::vector<Label_volume_3::Category>(bytes.begin(), bytes.end()));
  if (h.has_size) {
    try {
      volume.set_physical_size(h.size[0], h.size[1], h.size[2]);
    } catch (const Invalid_parameter& e) {
      throw bad(e.what());
    }
  }
  if (h.groups_of_category.is_object()) {
    std::vector<std::string> names(volume.number_of_categories());
    for (auto it = h.groups_of_category.begin(); it != h.groups_of_category.end(); ++it) {
      const std::string& key = it.key();
      if (key.empty() || key.size() > 9 || !std::all_of(key.begin(), key.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
        throw bad("\"groups_of_category\" keys must be category numbers");
      const std::size_t c = std::stoul(key);
      if (c < names.size() && it.value().is_array() && !it.value().empty() && it.value()[0].is_string())
        names[c] = it.value()[0].get<std::string>();
    }
    volume.set_category_names(std::move(names));
  }
  return volume;
}

inline Label_volume_3 read_raw_volume(const std::string& header_path, const Image_read_options& options) {
  if (options.threshold_grey)
    throw Invalid_parameter("a raw category volume holds categories already: a grey threshold does not apply");
  const std::vector<unsigned char> text = read_file_bytes(header_path);
  const Raw_volume_header h = parse_raw_volume_header(text.data(), text.size(), header_path, options);
  std::filesystem::path raw = std::filesystem::path(h.file);
  if (raw.is_relative()) raw = std::filesystem::path(header_path).parent_path() / raw;
  return raw_volume(h, read_file_bytes(raw.string()), header_path, raw.string());
}

inline std::string colour_name(std::uint32_t c) {
  static const char* hex = "0123456789abcdef";
  std::string s = "#";
  for (int shift = 20; shift >= 0; shift -= 4) s += hex[(c >> shift) & 15];
  return s;
}

} // namespace internal

/// Reads a label volume (see the file comment).
inline Label_volume_3 read_label_volume_3(const std::vector<std::string>& paths,
                                          const Image_read_options& options = {}) {
  check_image_read_options(options);
  if (paths.empty()) throw Invalid_parameter("no volume given: name a TIFF, a folder of slices, slices or a .json header");
  if (paths.size() == 1 && internal::ends_with(paths[0], ".json")) return internal::read_raw_volume(paths[0], options);
  std::vector<std::string> slices = paths;
  bool one_file_all_pages = false;
  if (paths.size() == 1) {
    std::error_code ec;
    if (std::filesystem::is_directory(paths[0], ec)) {
      slices.clear();
      for (const auto& entry : std::filesystem::directory_iterator(paths[0], ec))
        if (entry.is_regular_file(ec) && internal::is_slice_image_name(entry.path().filename().string()))
          slices.push_back(entry.path().string());
      if (ec) throw File_error(paths[0], "cannot list the folder");
      if (slices.empty()) throw File_error(paths[0], "holds no PNG, PNM or TIFF slice");
      slices = numeric_order(std::move(slices));
    } else {
      one_file_all_pages = true;
    }
  }
  internal::Categorizer categorizer(options);
  for (const std::string& path : slices) {
    const std::vector<unsigned char> bytes = internal::read_file_bytes(path);
    try {
      const bool tiff = bytes.size() >= 4 && (bytes[0] == 'I' || bytes[0] == 'M') && bytes[1] == bytes[0];
      if (tiff) internal::decode_tiff(bytes.data(), bytes.size(), categorizer, one_file_all_pages);
      else internal::decode_any(bytes.data(), bytes.size(), categorizer);
    } catch (const Format_error& e) {
      throw Format_error(path + ": " + e.what());
    }
  }
  std::vector<std::uint32_t> colours = categorizer.finish_categories();
  Label_volume_3 volume(categorizer.width(), categorizer.height(), categorizer.slices(),
                        std::move(categorizer.categories()));
  if (!options.labels && !options.threshold_grey) {
    std::vector<std::string> names;
    for (std::uint32_t c : colours) names.push_back(internal::colour_name(c));
    volume.set_category_names(std::move(names));
  }
  return volume;
}

/// Reads a label volume from one path (see the file comment).
inline Label_volume_3 read_label_volume_3(const std::string& path, const Image_read_options& options = {}) {
  return read_label_volume_3(std::vector<std::string>{path}, options);
}

} // namespace phasemesh

#endif // PHASEMESH_IO_READ_VOLUME_3_H
