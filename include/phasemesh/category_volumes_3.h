// phasemesh/category_volumes_3.h -- the exact volume of each voxel category
// inside a tetrahedron, its homogeneity and dominant category (the 3D
// counterpart of category_areas.h; doc/method_3.md section 4).
//
// Voxel_runs_3(volume) is built once per volume (O(voxels)): every row of
// voxels along x (fixed y index j and z index k) as runs of one category.
// category_volumes_3(runs, p0, p1, p2, p3, out) then sums, for every row the
// tetrahedron's bounding box meets and every run of that row within it, the
// volume of the tetrahedron intersected with the run's box
// [x0, x1] x [j, j + 1] x [k, k + 1] (in voxel units), as a difference of two
// prefix volumes of the row (below). So the work grows with the
// tetrahedron's cross-section in rows (its surface, in voxels) plus the
// category changes it crosses, not with its volume: a homogeneous row costs
// one polyhedron however long it is. Two short cuts make most elements
// cheaper still: if every voxel the tetrahedron's bounding box meets is of
// one category (a binary search per row), that category has all of T's
// volume and nothing is clipped; otherwise the category with the most voxels
// in the box is the background, its runs are not clipped, and its volume is
// T's less the others' (exact under Epeck; under Epick a remainder within
// 1e-12 of T's volume counts as none). So the work follows the minority
// categories' rows in T, and a tetrahedron off the phase boundaries costs
// one pass over its rows. On the 128^3 benchmark volume this made
// auto_skeleton_3 twelve times faster (43 s to 3.6 s) than clipping every run.
// A tetrahedron reaching outside the box gets neither short cut (only the
// voxels count there).
//
// A box inside T counts whole and a box beyond one of T's planes not at all
// (exact tests on its corners). Otherwise the row's polyhedron P = T n
// ([j, j + 1] x [k, k + 1] in y, z) is built once: T's faces clipped to the
// row's four planes, and the row's four side faces (T's sections by those
// planes, each computed once per plane and side) clipped to T. A run [x0, x1]
// holds F(x1) - F(x0), F(x) the volume of P n {x' <= x}: the sum over P's
// faces, each clipped by the plane x' = x, of the cones they make with an
// apex in that plane (so the cut face adds nothing and is never built).
// Tetrahedron_box_clipper::box_volume_6 computes one T n B directly (the
// tests' per-voxel oracle): its boundary is the part of T's four faces
// inside B (each triangle clipped by B's six planes) and the part of B's six
// faces inside T (each rectangle clipped by T's four planes), and its volume
// the sum over those polygons of the signed volumes of the cones they make
// with a corner of B (the divergence theorem). Where a face of T lies in a
// plane of B with the same outward side, the patch is counted once (B's face
// is dropped); with opposite sides the two copies cancel. Every new vertex
// is a rational function of the nodes (planes through the nodes or at
// integer voxel coordinates, crossings by linear interpolation), so under
// Epeck the volumes are exact and sum exactly to the tetrahedron's volume,
// and over a skeleton each category's volumes sum exactly to its voxels'
// volume. Under Epick they do so to round-off: there a distance to a plane
// within 1e-12 of the coordinates' magnitude counts as zero, so that a face
// of T lying in a voxel plane up to round-off is decided alike by both
// halves of the boundary (else a tiny tilt could keep one and drop the
// other: a random sequence of refinements found such a tetrahedron).
//
// Homogeneity (homogeneity_3): H = max_c V_c / sum_c V_c (the sum of the
// clipped volumes, so an element in one category has H = 1 exactly),
// clamped to 1, and the dominant category the lowest c attaining the
// maximum; an illegal tetrahedron has H = 0 and category -1 (OOF3D's rule).
// update_homogeneity_3(skeleton, runs) writes both properties of every
// element.
#ifndef PHASEMESH_CATEGORY_VOLUMES_3_H
#define PHASEMESH_CATEGORY_VOLUMES_3_H

#include <phasemesh/energy_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/label_volume_3.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/Algebraic_structure_traits.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

/// The voxels of a volume as runs along x, row by row (see the file
/// comment). Volume is a model of VolumeSamplingTraits.
class Voxel_runs_3 {
public:
  using Category = std::uint32_t;
  struct Run {
    std::uint32_t begin; ///< first voxel (x index) of the run
    Category category;
  };

  template <class Volume>
  explicit Voxel_runs_3(const Volume& volume)
    : nx_(volume.width()), ny_(volume.height()), nz_(volume.depth()),
      size_{volume.physical_width(), volume.physical_height(), volume.physical_depth()},
      number_of_categories_(volume.number_of_categories()) {
    check_voxel_counts(nx_, ny_, nz_);
    row_begin_.reserve(ny_ * nz_ + 1);
    for (std::size_t k = 0; k < nz_; ++k)
      for (std::size_t j = 0; j < ny_; ++j) {
        row_begin_.push_back(runs_.size());
        for (std::size_t i = 0; i < nx_; ++i) {
          const Category c = Category(volume.category(i, j, k));
          if (i == 0 || c != runs_.back().category) runs_.push_back({std::uint32_t(i), c});
        }
      }
    row_begin_.push_back(runs_.size());
    voxel_counts_.assign(number_of_categories_, 0);
    for (std::size_t r = 0; r + 1 < row_begin_.size(); ++r)
      for (std::size_t q = row_begin_[r]; q < row_begin_[r + 1]; ++q) {
        const std::size_t end = q + 1 < row_begin_[r + 1] ? runs_[q + 1].begin : nx_;
        voxel_counts_[runs_[q].category] += end - runs_[q].begin;
      }
  }

  std::size_t width() const { return nx_; }
  std::size_t height() const { return ny_; }
  std::size_t depth() const { return nz_; }
  /// The box's physical size (X, Y, Z).
  const std::array<double, 3>& physical_size() const { return size_; }
  double physical_width() const { return size_[0]; }
  double physical_height() const { return size_[1]; }
  double physical_depth() const { return size_[2]; }
  std::size_t number_of_categories() const { return number_of_categories_; }
  /// The number of voxels of each category.
  const std::vector<std::size_t>& voxel_counts() const { return voxel_counts_; }
  /// The runs of row (j, k): [first, last), each run ending where the next
  /// begins (the last at width()).
  std::pair<const Run*, const Run*> row(std::size_t j, std::size_t k) const {
    const std::size_t r = j + ny_ * k;
    return {runs_.data() + row_begin_[r], runs_.data() + row_begin_[r + 1]};
  }
  std::size_t number_of_runs() const { return runs_.size(); }
  /// The category of voxel (i, j, k): the run of row (j, k) holding i.
  Category category(std::size_t i, std::size_t j, std::size_t k) const {
    const auto [first, last] = row(j, k);
    return (std::upper_bound(first, last, std::uint32_t(i),
                             [](std::uint32_t x, const Run& run) { return x < run.begin; }) -
            1)
        ->category;
  }

private:
  std::size_t nx_, ny_, nz_;
  std::array<double, 3> size_;
  std::size_t number_of_categories_;
  std::vector<std::size_t> row_begin_;
  std::vector<Run> runs_;
  std::vector<std::size_t> voxel_counts_;
};

namespace internal {

template <class FT>
struct Point_ft {
  FT x[3];
};

/// Clips the convex polygon `in` to { p : distance(p) <= 0 } (Sutherland and
/// Hodgman), writing the result to `out`.
template <class FT, class Distance>
void clip_polygon(const std::vector<Point_ft<FT>>& in, std::vector<Point_ft<FT>>& out, const Distance& distance,
                  std::vector<FT>& d) {
  out.clear();
  const std::size_t n = in.size();
  if (n == 0) return;
  d.resize(n);
  bool any_out = false, any_in = false;
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = distance(in[i]);
    if (d[i] > FT(0)) any_out = true;
    else any_in = true;
  }
  if (!any_out) {
    out = in;
    return;
  }
  if (!any_in) return;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const bool in_i = !(d[i] > FT(0)), in_j = !(d[j] > FT(0));
    if (in_i) out.push_back(in[i]);
    if (in_i != in_j && d[i] != FT(0) && d[j] != FT(0)) {
      const FT t = d[i] / (d[i] - d[j]);
      Point_ft<FT> p;
      for (int a = 0; a < 3; ++a) p.x[a] = in[i].x[a] + (in[j].x[a] - in[i].x[a]) * t;
      out.push_back(p);
    }
  }
  if (out.size() < 3) out.clear();
}

/// Six times the signed volume of the cones of polygon `poly` with apex `o`.
template <class FT>
FT cone_volume_6(const std::vector<Point_ft<FT>>& poly, const Point_ft<FT>& o) {
  FT total(0);
  if (poly.size() < 3) return total;
  FT a[3];
  for (int c = 0; c < 3; ++c) a[c] = poly[0].x[c] - o.x[c];
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
    FT b[3], e[3];
    for (int c = 0; c < 3; ++c) {
      b[c] = poly[i].x[c] - o.x[c];
      e[c] = poly[i + 1].x[c] - o.x[c];
    }
    total += a[0] * (b[1] * e[2] - b[2] * e[1]) - a[1] * (b[0] * e[2] - b[2] * e[0]) +
             a[2] * (b[0] * e[1] - b[1] * e[0]);
  }
  return total;
}

/// The volume of tetrahedron t (voxel units, positively oriented) inside
/// boxes along a row: a reusable worker holding T's planes and scratch space.
template <class FT>
class Tetrahedron_box_clipper {
public:
  using P = Point_ft<FT>;
  explicit Tetrahedron_box_clipper(const std::array<P, 4>& t) : t_(t) {
    for (int f = 0; f < 4; ++f) {
      const P& a = t[tetrahedron_faces[f][0]];
      const P& b = t[tetrahedron_faces[f][1]];
      const P& c = t[tetrahedron_faces[f][2]];
      FT u[3], v[3];
      for (int k = 0; k < 3; ++k) {
        u[k] = b.x[k] - a.x[k];
        v[k] = c.x[k] - a.x[k];
      }
      // Outward normal (VTK's faces are outward for a positive tetrahedron).
      normal_[f][0] = u[1] * v[2] - u[2] * v[1];
      normal_[f][1] = u[2] * v[0] - u[0] * v[2];
      normal_[f][2] = u[0] * v[1] - u[1] * v[0];
      offset_[f] = normal_[f][0] * a.x[0] + normal_[f][1] * a.x[1] + normal_[f][2] * a.x[2];
    }
    // A box one voxel beyond T's extent on every side (plane_section's faces).
    for (int k = 0; k < 3; ++k) {
      around_lo_[k] = around_hi_[k] = t[0].x[k];
      for (const P& v : t) {
        if (v.x[k] < around_lo_[k]) around_lo_[k] = v.x[k];
        if (v.x[k] > around_hi_[k]) around_hi_[k] = v.x[k];
      }
      around_lo_[k] -= FT(1);
      around_hi_[k] += FT(1);
    }
    // In floating point, a distance within round-off of zero counts as zero,
    // so that a face of T that lies in a voxel plane up to round-off is
    // decided the same way by both halves of the boundary (T's faces in the
    // box, the box's faces in T); otherwise a tiny tilt can keep one half and
    // drop the other. Exact number types keep exact zeros.
    if constexpr (!CGAL::Algebraic_structure_traits<FT>::Is_exact::value) {
      double scale = 1;
      for (const P& v : t)
        for (int k = 0; k < 3; ++k) scale = std::max(scale, std::abs(CGAL::to_double(v.x[k])));
      box_tolerance_ = 1e-12 * scale;
      for (int f = 0; f < 4; ++f)
        tolerance_[f] = box_tolerance_ * (std::abs(CGAL::to_double(normal_[f][0])) +
                                          std::abs(CGAL::to_double(normal_[f][1])) +
                                          std::abs(CGAL::to_double(normal_[f][2])));
    }
  }

  /// Six times the volume of T n [lo, hi] (componentwise), every box
  /// clipped in full: the per-voxel oracle of the tests and the benchmark
  /// (category_volumes_3 takes its runs from the row prefixes below).
  FT box_volume_6(const FT lo[3], const FT hi[3]) {
    const P origin{{lo[0], lo[1], lo[2]}};
    FT total(0);
    // T's faces clipped by the box.
    for (int f = 0; f < 4; ++f) {
      poly_ = {t_[tetrahedron_faces[f][0]], t_[tetrahedron_faces[f][1]], t_[tetrahedron_faces[f][2]]};
      for (int axis = 0; axis < 3 && !poly_.empty(); ++axis) {
        clip_polygon(poly_, next_, [&](const P& p) { return snapped(lo[axis] - p.x[axis], box_tolerance_); }, d_);
        clip_polygon(next_, poly_, [&](const P& p) { return snapped(p.x[axis] - hi[axis], box_tolerance_); }, d_);
      }
      total += cone_volume_6(poly_, origin);
    }
    // The box's faces clipped by T.
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        clipped_box_face(axis, side, side ? hi[axis] : lo[axis], lo, hi);
        total += cone_volume_6(poly_, origin);
      }
    return total;
  }

  /// Prepares the rows with y indices [j_lo, j_hi) (their sections of T
  /// are kept, one per plane and side, for every row of the layers).
  void start_rows(long j_lo, long j_hi) {
    j_lo_ = j_lo;
    y_sections_.assign(std::size_t(2 * (j_hi - j_lo + 1)), Section{});
    layer_ = false;
  }

  /// Starts the row [j, j + 1] x [k, k + 1] (in y and z, voxel units; j in
  /// the range of start_rows) for row_prefix_6: the boundary of P = T n row,
  /// that is T's faces clipped to the row's four planes and the row's four
  /// side faces clipped to T's planes (the coplanar rule of box_volume_6).
  /// Each side face is the section of T by its plane, computed once per
  /// plane and side, clipped to the row; T's faces are clipped to the layer
  /// [k, k + 1] once per layer. Returns false if P is empty.
  bool start_row(long j, long k) {
    if (!layer_ || layer_k_ != k) start_layer(k);
    row_j_ = FT(double(j));
    row_k_ = FT(double(k));
    faces_used_ = 0;
    cached_ = false;
    const FT y_lo = row_j_, y_hi = row_j_ + FT(1);
    for (const auto& face : layer_faces_) {
      clip_range(face, 1, y_lo, y_hi);
      if (!poly_.empty()) add_face();
    }
    if (faces_used_ == 0) return false;
    for (const auto& face : z_sections_) {
      clip_range(face, 1, y_lo, y_hi);
      if (!poly_.empty()) add_face();
    }
    for (int side = 0; side < 2; ++side) {
      Section& section = y_sections_[std::size_t(2 * (j + side - j_lo_) + side)];
      if (!section.done) {
        section.poly = plane_section(1, FT(double(j + side)), side);
        section.done = true;
      }
      clip_range(section.poly, 2, row_k_, row_k_ + FT(1));
      if (!poly_.empty()) add_face();
    }
    return true;
  }

  /// Six times the volume of P n {x' <= x}, P the row started last. The
  /// cones are taken from an apex in the plane x' = x, so the cut face
  /// itself adds nothing; a run [a, b] of the row holds
  /// row_prefix_6(b) - row_prefix_6(a). The last value is kept (consecutive
  /// runs share their ends).
  FT row_prefix_6(const FT& x) {
    if (cached_ && cached_x_ == x) return cached_value_;
    const P apex{{x, row_j_, row_k_}};
    FT total(0);
    for (std::size_t i = 0; i < faces_used_; ++i) {
      clip_polygon(faces_[i], poly_, [&](const P& p) { return snapped(p.x[0] - x, box_tolerance_); }, d_);
      total += cone_volume_6(poly_, apex);
    }
    cached_ = true;
    cached_x_ = x;
    cached_value_ = total;
    return total;
  }

  /// Whether the box [lo, hi] is inside T (every corner on the inner side
  /// of every plane: +1), beyond one of T's planes (every corner outside
  /// it: -1), or neither (0). Exact.
  int box_side(const FT lo[3], const FT hi[3]) const {
    bool inside = true;
    for (int f = 0; f < 4; ++f) {
      int out = 0;
      for (int corner = 0; corner < 8; ++corner) {
        const P q{{corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1], corner & 4 ? hi[2] : lo[2]}};
        if (distance(f, q) > FT(0)) ++out;
      }
      if (out == 8) return -1;
      if (out > 0) inside = false;
    }
    return inside ? 1 : 0;
  }

private:
  struct Section {
    bool done = false;
    std::vector<P> poly;
  };

  /// T's faces clipped to the layer [k, k + 1] in z, and T's sections by
  /// its two planes.
  void start_layer(long k) {
    layer_ = true;
    layer_k_ = k;
    const FT z_lo = FT(double(k)), z_hi = FT(double(k + 1));
    layer_faces_.clear();
    for (int f = 0; f < 4; ++f) {
      const std::vector<P> face = {t_[tetrahedron_faces[f][0]], t_[tetrahedron_faces[f][1]],
                                   t_[tetrahedron_faces[f][2]]};
      clip_range(face, 2, z_lo, z_hi);
      if (!poly_.empty()) layer_faces_.push_back(poly_);
    }
    z_sections_.clear();
    for (int side = 0; side < 2; ++side) {
      std::vector<P> section = plane_section(2, side ? z_hi : z_lo, side);
      if (!section.empty()) z_sections_.push_back(std::move(section));
    }
  }

  /// poly_ = `in` clipped to lo <= x_axis <= hi (the box tolerance).
  void clip_range(const std::vector<P>& in, int axis, const FT& lo, const FT& hi) {
    clip_polygon(in, next_, [&](const P& p) { return snapped(lo - p.x[axis], box_tolerance_); }, d_);
    clip_polygon(next_, poly_, [&](const P& p) { return snapped(p.x[axis] - hi, box_tolerance_); }, d_);
  }

  /// T's section by the plane x_axis = at, as the face of a box on that
  /// plane outward on `side` (1: +axis) spanning T's extent, clipped to T.
  std::vector<P> plane_section(int axis, const FT& at, int side) {
    clipped_box_face(axis, side, at, around_lo_, around_hi_);
    return poly_;
  }

  /// poly_ = the face on the plane x_axis = at of the box [lo, hi] (in the
  /// two other axes), outward on `side` (1: +axis), clipped to T.
  void clipped_box_face(int axis, int side, const FT& at, const FT lo[3], const FT hi[3]) {
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    // Outward: +axis on the high side, -axis on the low side; (b, c)
    // counter-clockwise seen from +axis.
    P q[4];
    for (P& p : q) p.x[axis] = at;
    q[0].x[b] = lo[b]; q[0].x[c] = lo[c];
    q[1].x[b] = hi[b]; q[1].x[c] = lo[c];
    q[2].x[b] = hi[b]; q[2].x[c] = hi[c];
    q[3].x[b] = lo[b]; q[3].x[c] = hi[c];
    if (side) poly_ = {q[0], q[1], q[2], q[3]};
    else poly_ = {q[0], q[3], q[2], q[1]};
    clip_to_tetrahedron(axis, side);
  }

  /// Clips poly_ (a face of a box on the plane x_axis = const, outward on
  /// `side`) by T's planes, with box_volume_6's rule for a face of T in the
  /// same plane.
  void clip_to_tetrahedron(int axis, int side) {
    for (int f = 0; f < 4 && !poly_.empty(); ++f) {
      // Coplanar with T's face f: counted on T's side if both face out the
      // same way; the opposite case cancels, so keep it whole.
      bool coplanar = true;
      for (const P& p : poly_)
        if (distance(f, p) != FT(0)) {
          coplanar = false;
          break;
        }
      if (coplanar) {
        if ((normal_[f][axis] > FT(0)) == (side == 1) && normal_[f][axis] != FT(0)) poly_.clear();
        continue;
      }
      clip_polygon(poly_, next_, [&](const P& p) { return distance(f, p); }, d_);
      poly_.swap(next_);
    }
  }
  void add_face() {
    if (faces_.size() == faces_used_) faces_.emplace_back();
    faces_[faces_used_++].swap(poly_);
  }

  FT distance(int f, const P& p) const {
    return snapped(normal_[f][0] * p.x[0] + normal_[f][1] * p.x[1] + normal_[f][2] * p.x[2] - offset_[f], tolerance_[f]);
  }
  static FT snapped(const FT& d, double tolerance) {
    if constexpr (!CGAL::Algebraic_structure_traits<FT>::Is_exact::value)
      if (std::abs(CGAL::to_double(d)) <= tolerance) return FT(0);
    return d;
  }

  std::array<P, 4> t_;
  FT normal_[4][3];
  FT offset_[4];
  double tolerance_[4] = {0, 0, 0, 0};
  double box_tolerance_ = 0;
  std::vector<P> poly_, next_;
  std::vector<FT> d_;
  FT around_lo_[3], around_hi_[3];
  // the rows of start_rows and start_row
  long j_lo_ = 0;
  std::vector<Section> y_sections_; // by plane and side
  bool layer_ = false;
  long layer_k_ = 0;
  std::vector<std::vector<P>> layer_faces_, z_sections_;
  std::vector<std::vector<P>> faces_;
  std::size_t faces_used_ = 0;
  FT row_j_{0}, row_k_{0};
  bool cached_ = false;
  FT cached_x_{0}, cached_value_{0};
};

template <class FT>
long floor_index(const FT& v) {
  const double d = CGAL::to_double(v);
  long i = long(std::floor(d));
  // to_double may round across an integer: correct against the exact value.
  while (FT(double(i)) > v) --i;
  while (FT(double(i + 1)) <= v) ++i;
  return i;
}

/// The one category of the voxels of rows [lo[1], hi[1]) x [lo[2], hi[2])
/// between x indices lo[0] and hi[0], or none if they have more than one
/// (or the range is empty). The cost is a binary search per row.
inline std::optional<std::uint32_t> uniform_category(const Voxel_runs_3& runs, const long lo[3], const long hi[3]) {
  if (lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]) return std::nullopt;
  std::optional<std::uint32_t> category;
  const long n = long(runs.width());
  for (long k = lo[2]; k < hi[2]; ++k)
    for (long j = lo[1]; j < hi[1]; ++j) {
      const auto [first, last] = runs.row(std::size_t(j), std::size_t(k));
      const auto* r = std::upper_bound(first, last, std::uint32_t(lo[0]),
                                       [](std::uint32_t x, const Voxel_runs_3::Run& run) { return x < run.begin; }) -
                      1;
      const long end = r + 1 != last ? long((r + 1)->begin) : n;
      if (end < hi[0] || (category && *category != r->category)) return std::nullopt;
      category = r->category;
    }
  return category;
}

} // namespace internal

/// The volume of every category inside the tetrahedron (p0, p1, p2, p3),
/// in physical units, as (category, volume) pairs in increasing category
/// order, categories with no volume left out (see the file comment).
/// Precondition: the tetrahedron is positively oriented; a node outside the
/// box is clamped to it in the sense that only voxels count.
template <class Point>
void category_volumes_3(const Voxel_runs_3& runs, const Point& p0, const Point& p1, const Point& p2,
                        const Point& p3,
                        std::vector<std::pair<std::uint32_t, typename CGAL::Kernel_traits<Point>::Kernel::FT>>& out) {
  using Kernel_FT = typename CGAL::Kernel_traits<Point>::Kernel::FT;
  // The work is done on the exact values behind lazy numbers (a DAG of lazy
  // operations per clip would cost far more than the exact arithmetic).
  using FT = internal::Exact_value_type<Kernel_FT>;
  using P = internal::Point_ft<FT>;
  out.clear();
  const auto& size = runs.physical_size();
  const FT scale[3] = {FT(double(runs.width())) / FT(size[0]), FT(double(runs.height())) / FT(size[1]),
                       FT(double(runs.depth())) / FT(size[2])};
  const Point* points[4] = {&p0, &p1, &p2, &p3};
  std::array<P, 4> t;
  for (int v = 0; v < 4; ++v) {
    t[v].x[0] = internal::exact_value(points[v]->x()) * scale[0];
    t[v].x[1] = internal::exact_value(points[v]->y()) * scale[1];
    t[v].x[2] = internal::exact_value(points[v]->z()) * scale[2];
  }
  long lo[3], hi[3];
  const long n[3] = {long(runs.width()), long(runs.height()), long(runs.depth())};
  bool inside_box = true; // the short cuts below take T's volume as the voxels'
  for (int a = 0; a < 3; ++a) {
    FT mn = t[0].x[a], mx = t[0].x[a];
    for (int v = 1; v < 4; ++v) {
      if (t[v].x[a] < mn) mn = t[v].x[a];
      if (t[v].x[a] > mx) mx = t[v].x[a];
    }
    inside_box = inside_box && mn >= FT(0) && mx <= FT(double(n[a]));
    lo[a] = std::max(0L, internal::floor_index(mn));
    hi[a] = std::min(n[a], internal::floor_index(mx) + 1); // rows [lo, hi)
    // A tetrahedron that ends exactly on a voxel plane does not enter the next row.
    if (hi[a] > lo[a] && FT(double(hi[a] - 1)) == mx && hi[a] - 1 > lo[a]) --hi[a];
  }
  const FT physical = FT(size[0]) * FT(size[1]) * FT(size[2]) /
                      (FT(double(runs.width())) * FT(double(runs.height())) * FT(double(runs.depth())) * FT(6));
  FT d[3][3];
  for (int v = 0; v < 3; ++v)
    for (int a = 0; a < 3; ++a) d[v][a] = t[v + 1].x[a] - t[0].x[a];
  const FT volume_6 = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
                      d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                      d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
  if (!(volume_6 > FT(0)) || lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]) return;
  if (const auto c = inside_box ? internal::uniform_category(runs, lo, hi) : std::nullopt) {
    // Every voxel the bounding box meets is of category *c: T's volume is
    // all of it, with no clipping.
    out.emplace_back(*c, Kernel_FT(volume_6 * physical));
    return;
  }
  // The background: the category with the most voxels in the bounding box.
  // Its volume is T's less the others', so its runs need no clipping (not
  // for a T that reaches outside the box, where only the voxels count).
  std::vector<std::pair<std::uint32_t, long>> lengths;
  for (long k = lo[2]; k < hi[2] && inside_box; ++k)
    for (long j = lo[1]; j < hi[1]; ++j) {
      const auto [first, last] = runs.row(std::size_t(j), std::size_t(k));
      for (const auto* r = first; r != last; ++r) {
        const long begin = std::max(long(r->begin), lo[0]);
        const long end = std::min(r + 1 != last ? long((r + 1)->begin) : n[0], hi[0]);
        if (end <= begin) continue;
        auto l = std::find_if(lengths.begin(), lengths.end(), [&](const auto& x) { return x.first == r->category; });
        if (l == lengths.end()) lengths.emplace_back(r->category, end - begin);
        else l->second += end - begin;
      }
    }
  std::optional<std::uint32_t> background;
  if (!lengths.empty())
    background = std::max_element(lengths.begin(), lengths.end(),
                                  [](const auto& a, const auto& b) { return a.second < b.second; })
                     ->first;
  internal::Tetrahedron_box_clipper<FT> clipper(t);
  clipper.start_rows(lo[1], hi[1]);
  std::vector<std::pair<std::uint32_t, FT>> sums; // unsorted accumulation
  for (long k = lo[2]; k < hi[2]; ++k)
    for (long j = lo[1]; j < hi[1]; ++j) {
      const auto [first, last] = runs.row(std::size_t(j), std::size_t(k));
      int row = 0; // 0: not started, 1: T meets the row, -1: it does not
      for (const auto* r = first; r != last && row >= 0; ++r) {
        const long begin = long(r->begin);
        const long end = r + 1 != last ? long((r + 1)->begin) : n[0];
        if (end <= lo[0] || begin >= hi[0] || (background && r->category == *background)) continue;
        const FT box_lo[3] = {FT(double(std::max(begin, lo[0]))), FT(double(j)), FT(double(k))};
        const FT box_hi[3] = {FT(double(std::min(end, hi[0]))), FT(double(j + 1)), FT(double(k + 1))};
        const int side = clipper.box_side(box_lo, box_hi);
        if (side < 0) continue;
        FT v(0);
        if (side > 0) {
          v = FT(6) * (box_hi[0] - box_lo[0]);
        } else {
          if (row == 0) row = clipper.start_row(j, k) ? 1 : -1;
          if (row < 0) break;
          const FT before = clipper.row_prefix_6(box_lo[0]); // first: the last run's end is cached
          v = clipper.row_prefix_6(box_hi[0]) - before;
        }
        if (v == FT(0)) continue;
        bool found = false;
        for (auto& s : sums)
          if (s.first == r->category) {
            s.second += v;
            found = true;
            break;
          }
        if (!found) sums.emplace_back(r->category, v);
      }
    }
  if (background) {
    FT rest = volume_6;
    for (const auto& s : sums) rest -= s.second;
    // Exact under an exact number type; under doubles, a remainder within
    // round-off of nothing is nothing (T then misses the background).
    if constexpr (CGAL::Algebraic_structure_traits<FT>::Is_exact::value) {
      if (rest > FT(0)) sums.emplace_back(*background, rest);
    } else {
      if (rest > FT(1e-12) * volume_6) sums.emplace_back(*background, rest);
    }
  }
  std::sort(sums.begin(), sums.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& s : sums) out.emplace_back(s.first, Kernel_FT(s.second * physical));
}

/// The homogeneity and dominant category of an element.
struct Element_homogeneity_3 {
  double homogeneity = 0;
  int category = -1;
};

/// The homogeneity of the tetrahedron (p0, p1, p2, p3) (see the file comment).
template <class Point>
Element_homogeneity_3 homogeneity_3(const Voxel_runs_3& runs, const Point& p0, const Point& p1, const Point& p2,
                                    const Point& p3) {
  using FT = typename CGAL::Kernel_traits<Point>::Kernel::FT;
  if (is_illegal_tetrahedron(p0, p1, p2, p3)) return {0.0, -1};
  std::vector<std::pair<std::uint32_t, FT>> volumes;
  category_volumes_3(runs, p0, p1, p2, p3, volumes);
  if (volumes.empty()) return {0.0, -1};
  FT total(0);
  std::size_t best = 0;
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    total += volumes[i].second;
    if (volumes[i].second > volumes[best].second) best = i;
  }
  if (volumes.size() == 1) return {1.0, int(volumes[0].first)};
  return {std::min(1.0, CGAL::to_double(volumes[best].second / total)), int(volumes[best].first)};
}

namespace internal {

/// The pieces of the segment (a, b) (voxel units) between the voxel planes
/// it crosses: cuts[i].t to cuts[i + 1].t of its parameter, each piece in
/// voxel(i), the voxel holding the piece's midpoint (floor of the
/// coordinates, so a segment lying in a voxel plane runs through the voxels
/// on the plane's high side, clamped to the volume). Evaluated in double.
struct Segment_voxel_path_3 {
  struct Cut {
    double t;   ///< the parameter along the segment
    int axis;   ///< the axis of the plane crossed (-1 for the ends)
    double plane; ///< its coordinate, in voxels
  };
  double a[3], b[3];
  long n[3];
  std::vector<Cut> cuts; // sorted by t, the ends included

  template <class Point>
  Segment_voxel_path_3(const Voxel_runs_3& runs, const Point& p, const Point& q)
    : n{long(runs.width()), long(runs.height()), long(runs.depth())}, cuts{{0.0, -1, 0}, {1.0, -1, 0}} {
    const auto& size = runs.physical_size();
    const double pc[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    const double qc[3] = {CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())};
    for (int axis = 0; axis < 3; ++axis) {
      a[axis] = pc[axis] * double(n[axis]) / size[axis];
      b[axis] = qc[axis] * double(n[axis]) / size[axis];
    }
    for (int axis = 0; axis < 3; ++axis) {
      const double d = b[axis] - a[axis];
      if (d == 0) continue;
      const double lo = std::min(a[axis], b[axis]), hi = std::max(a[axis], b[axis]);
      for (double k = std::floor(lo) + 1; k < hi; k += 1) cuts.push_back({(k - a[axis]) / d, axis, k});
    }
    std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) { return x.t < y.t; });
  }

  /// The voxel of the piece from cuts[i] to cuts[i + 1].
  void voxel(std::size_t i, long v[3]) const {
    const double middle = 0.5 * (cuts[i].t + cuts[i + 1].t);
    for (int axis = 0; axis < 3; ++axis)
      v[axis] = std::min(n[axis] - 1, std::max(0L, long(std::floor(a[axis] + (b[axis] - a[axis]) * middle))));
  }
};

} // namespace internal

/// The homogeneity of the segment (p, q) (OOF3D's edge homogeneity): the
/// segment is cut where it crosses a voxel plane, each piece lies in the voxel
/// that contains its midpoint (floor of the coordinates in voxel units, so a
/// segment lying in a voxel plane counts the voxels on its high side, and
/// clamped to the volume), and H = the longest category's length over the
/// segment's length (1 for a point). Evaluated in double.
template <class Point>
double segment_homogeneity_3(const Voxel_runs_3& runs, const Point& p, const Point& q) {
  const auto& size = runs.physical_size();
  const internal::Segment_voxel_path_3 path(runs, p, q);
  std::vector<std::pair<std::uint32_t, double>> lengths;
  double total = 0;
  for (std::size_t i = 0; i + 1 < path.cuts.size(); ++i) {
    const double t0 = path.cuts[i].t, t1 = path.cuts[i + 1].t;
    if (!(t1 > t0)) continue;
    long v[3];
    path.voxel(i, v);
    double piece = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double d = (path.b[axis] - path.a[axis]) * (t1 - t0) * size[axis] / double(path.n[axis]);
      piece += d * d;
    }
    piece = std::sqrt(piece);
    const std::uint32_t category = runs.category(std::size_t(v[0]), std::size_t(v[1]), std::size_t(v[2]));
    bool found = false;
    for (auto& l : lengths)
      if (l.first == category) {
        l.second += piece;
        found = true;
      }
    if (!found) lengths.emplace_back(category, piece);
    total += piece;
  }
  if (!(total > 0)) return 1.0;
  double best = 0;
  for (const auto& l : lengths) best = std::max(best, l.second);
  return std::min(1.0, best / total);
}

/// The transition point of the segment (p, q) (OOF3D's, used by Snap
/// Refine). The segment's voxel path: the pieces between voxel planes, each
/// in the voxel holding its midpoint (as segment_homogeneity_3); and, where a
/// segment lying in a voxel plane passes exactly through a corner of the
/// voxels in that plane, the voxel OOF3D's path steps through there (of the
/// two voxels beside the corner, the one on the high side of the axis along
/// which the segment moves less; on equal moves the axis after the plane's
/// first in OOF3D's order: y in a z plane, x in a y plane, y in an x plane).
/// Pieces shorter than 1e-12 of the segment (an end on a voxel plane up to
/// round-off) are left out. If the categories along the path change exactly
/// once, the point where they change (on a voxel plane, computed in the
/// kernel's field type: exact under Epeck); otherwise nothing.
template <class Point>
std::optional<Point> segment_transition_point_3(const Voxel_runs_3& runs, const Point& p, const Point& q) {
  using FT = typename CGAL::Kernel_traits<Point>::Kernel::FT;
  const internal::Segment_voxel_path_3 path(runs, p, q);
  const double* a = path.a;
  const double* b = path.b;
  // The plane the segment lies in, if any, and its dependent in-plane axis.
  int plane_axis = -1;
  for (int axis = 0; axis < 3; ++axis)
    if (a[axis] == b[axis] && a[axis] == std::floor(a[axis])) plane_axis = axis;
  int dependent = -1;
  if (plane_axis >= 0) {
    // OOF3D's order of the independent axis i in each plane (k = 2: x then y;
    // k = 1: z then x; k = 0: z then y): i is the first unless the second
    // moves more.
    static constexpr int first_axis[3] = {2, 2, 0}, second_axis[3] = {1, 0, 1};
    const int f = first_axis[plane_axis], g = second_axis[plane_axis];
    const int independent = std::abs(b[f] - a[f]) >= std::abs(b[g] - a[g]) ? f : g;
    dependent = 3 - plane_axis - independent;
  }
  auto category_at = [&](const long v[3]) {
    return runs.category(std::size_t(v[0]), std::size_t(v[1]), std::size_t(v[2]));
  };
  long changes = 0;
  std::size_t at = 0;
  bool have = false;
  std::uint32_t previous = 0;
  long previous_voxel[3] = {0, 0, 0};
  for (std::size_t i = 0; i + 1 < path.cuts.size(); ++i) {
    // A piece within round-off of nothing (an end that lies on a voxel plane
    // up to round-off) is no part of the path.
    if (!(path.cuts[i + 1].t - path.cuts[i].t > 1e-12)) continue;
    long v[3];
    path.voxel(i, v);
    const std::uint32_t category = category_at(v);
    if (have && dependent >= 0 && v[dependent] != previous_voxel[dependent] &&
        v[3 - plane_axis - dependent] != previous_voxel[3 - plane_axis - dependent]) {
      // Through a corner: the voxel beside it on the dependent axis' high side.
      const bool before_low = previous_voxel[dependent] < v[dependent];
      long w[3];
      for (int axis = 0; axis < 3; ++axis) w[axis] = before_low ? previous_voxel[axis] : v[axis];
      w[dependent] = std::max(previous_voxel[dependent], v[dependent]);
      const std::uint32_t middle = category_at(w);
      if (middle != previous) {
        ++changes;
        at = i;
      }
      previous = middle;
    }
    if (have && category != previous) {
      ++changes;
      at = i;
    }
    previous = category;
    for (int axis = 0; axis < 3; ++axis) previous_voxel[axis] = v[axis];
    have = true;
  }
  if (changes != 1) return std::nullopt;
  // The change is at the start of piece `at`: t = (plane * voxel size - p) /
  // (q - p) along the axis of the plane crossed there, in FT.
  const auto& cut = path.cuts[at];
  const auto& size = runs.physical_size();
  const FT pc[3] = {p.x(), p.y(), p.z()}, qc[3] = {q.x(), q.y(), q.z()};
  const FT plane = FT(cut.plane) * FT(size[cut.axis]) / FT(double(path.n[cut.axis]));
  const FT t = (plane - pc[cut.axis]) / (qc[cut.axis] - pc[cut.axis]);
  FT x[3];
  for (int axis = 0; axis < 3; ++axis) x[axis] = axis == cut.axis ? plane : pc[axis] + (qc[axis] - pc[axis]) * t;
  return Point(x[0], x[1], x[2]);
}

namespace internal {

/// Throws Invalid_parameter unless `volume` (Voxel_runs_3 or any
/// VolumeSamplingTraits model) is a volume of the skeleton's box.
template <class K, class Volume>
void check_volume_of_skeleton(const Skeleton_3<K>& skeleton, const Volume& volume, const char* who) {
  if (volume.width() == 0 || volume.height() == 0 || volume.depth() == 0)
    throw Invalid_parameter(std::string(who) + " needs the skeleton's volume");
  const double size[3] = {volume.physical_width(), volume.physical_height(), volume.physical_depth()};
  for (int a = 0; a < 3; ++a) {
    const double s = CGAL::to_double(skeleton.size()[a]), v = size[a];
    if (!(std::abs(s - v) <= 1e-9 * std::max(s, v)))
      throw Invalid_parameter(std::string(who) + ": the volume's physical size differs from the skeleton's box (" +
                              std::to_string(v) + " against " + std::to_string(s) + " along axis " +
                              std::to_string(a) + ")");
  }
}

} // namespace internal

/// Writes the homogeneity and category of every element of `skeleton`.
template <class K>
void update_homogeneity_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs) {
  for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e) {
    const auto& t = skeleton.element(e);
    const auto h = homogeneity_3(runs, skeleton.point(t[0]), skeleton.point(t[1]), skeleton.point(t[2]),
                                 skeleton.point(t[3]));
    skeleton.set_homogeneity(e, h.homogeneity);
    skeleton.set_category(e, h.category);
  }
}

} // namespace phasemesh

#endif // PHASEMESH_CATEGORY_VOLUMES_3_H
