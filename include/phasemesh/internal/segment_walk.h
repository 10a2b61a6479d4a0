// phasemesh/internal/segment_walk.h -- the pixels a segment passes through, in
// order, with the exact piece of the segment inside each. Not documented API.
//
// walk_segment(a, b, visit) calls visit(i, j, from, to) for each piece, where
// (i, j) is the pixel (in the coordinates of a and b: pixel (i, j) covers
// [i, i+1] x [j, j+1]) and from -> to the piece, in the direction a -> b.
// Pieces meet at the exact crossings with pixel lines; a segment through a
// pixel corner goes straight to the diagonal pixel. Conventions (OOF2's,
// reference/oof2-method.md section 1.6):
// - an endpoint on a pixel line belongs to the pixel the segment heads into;
// - a segment lying on a pixel line belongs to the pixels on its left, i.e.
//   inside the counter-clockwise element that has it as an edge: going +v the
//   column to the left, going -v the column to the right, going +u the row
//   above, going -u the row below.
#ifndef PHASEMESH_INTERNAL_SEGMENT_WALK_H
#define PHASEMESH_INTERNAL_SEGMENT_WALK_H

#include <phasemesh/internal/pixel_geometry_types.h>

#include <CGAL/number_utils.h>

#include <cmath>

namespace phasemesh {
namespace internal {

template <class NT, class Visitor>
void walk_segment(const Pixel_point<NT>& a, const Pixel_point<NT>& b, Visitor&& visit) {
  const NT zero(0);
  const NT du = b.u - a.u, dv = b.v - a.v;
  if (du == zero && dv == zero) return;
  const long au = floor_to_long(a.u), av = floor_to_long(a.v);
  const bool on_column_line = du == zero && NT(au) == a.u;
  const bool on_row_line = dv == zero && NT(av) == a.v;
  if (on_column_line || on_row_line) {
    // Along a pixel line: one layer of pixels, on the segment's left.
    const bool along_v = on_column_line;
    const NT& start = along_v ? a.v : a.u;
    const NT& end = along_v ? b.v : b.u;
    const bool forward = end > start;
    const long layer = along_v ? (forward ? au - 1 : au) : (forward ? av : av - 1);
    long k = floor_to_long(start);
    if (!forward && NT(k) == start) --k;
    NT from = start;
    for (;;) {
      const NT next = forward ? NT(k + 1) : NT(k);
      const bool last = forward ? next >= end : next <= end;
      const NT to = last ? end : next;
      if (along_v) visit(layer, k, Pixel_point<NT>{a.u, from}, Pixel_point<NT>{a.u, to});
      else visit(k, layer, Pixel_point<NT>{from, a.v}, Pixel_point<NT>{to, a.v});
      if (last) return;
      from = to;
      k += forward ? 1 : -1;
    }
  }
  long i = au;
  if (du < zero && NT(au) == a.u) --i;
  long j = av;
  if (dv < zero && NT(av) == a.v) --j;
  const NT adu = du < zero ? -du : du, adv = dv < zero ? -dv : dv;
  const bool has_u = du != zero, has_v = dv != zero;
  Pixel_point<NT> c = a;
  // Each step crosses one pixel line (two at a corner): the cap only guards
  // against inconsistent floating-point input.
  const long cap = long(std::ceil(CGAL::to_double(adu) + CGAL::to_double(adv))) + 4;
  for (long step = 0; step < cap; ++step) {
    const long L = du > zero ? i + 1 : i;
    const long M = dv > zero ? j + 1 : j;
    // Distances along u and v to the next pixel lines in the direction of travel.
    const NT nu = has_u ? (du > zero ? NT(L) - a.u : a.u - NT(L)) : zero;
    const NT nv = has_v ? (dv > zero ? NT(M) - a.v : a.v - NT(M)) : zero;
    // Does the segment end before (or on) the next line along u, along v?
    const bool u_done = !has_u || nu >= adu;
    const bool v_done = !has_v || nv >= adv;
    // Otherwise tu = nu / adu and tv = nv / adv, compared by cross-multiplying,
    // decide which line comes first.
    const NT su = nu * adv, sv = nv * adu;
    Pixel_point<NT> e;
    bool cross_u = false, cross_v = false;
    if (u_done && v_done) {
      e = b;
    } else if (!u_done && (v_done || su < sv)) {
      e = {NT(L), has_v ? NT(a.v + (NT(L) - a.u) * dv / du) : a.v};
      cross_u = true;
    } else if (!u_done && su == sv) {
      e = {NT(L), NT(M)};
      cross_u = cross_v = true;
    } else {
      e = {has_u ? NT(a.u + (NT(M) - a.v) * du / dv) : a.u, NT(M)};
      cross_v = true;
    }
    visit(i, j, c, e);
    if (!cross_u && !cross_v) return;
    if (cross_u) i += du > zero ? 1 : -1;
    if (cross_v) j += dv > zero ? 1 : -1;
    c = e;
  }
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_SEGMENT_WALK_H
