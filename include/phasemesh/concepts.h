// phasemesh/concepts.h -- compile-time checks of the concepts of
// doc/concepts.md: ImageSamplingTraits (an image) and SkeletonMesh (the mesh
// type phasemesh's algorithms fill and modify).
//
//   is_image_sampling_traits<Image>::value
//   is_skeleton_mesh<Mesh>::value
//   check_image_sampling_traits<Image>()  -> bool (constexpr)
//   check_skeleton_mesh<Mesh>()           -> bool (constexpr)
//
// The check_ functions stop the compilation with one static_assert sentence
// per missing requirement, naming it and doc/concepts.md, and return whether
// the type is a model. The entry points (Category_runs' constructor,
// domain_of, make_grid_skeleton, auto_skeleton, mesh_image) call them first
// and compile nothing else for a type that is not a model, so that a wrong
// type gives those sentences and little more.
#ifndef PHASEMESH_CONCEPTS_H
#define PHASEMESH_CONCEPTS_H

#include <CGAL/Kernel_traits.h>
#include <CGAL/Surface_mesh/Surface_mesh_fwd.h>

#include <cstddef>
#include <type_traits>
#include <utility>

namespace phasemesh {
namespace internal {
namespace concepts {

template <class T>
using Unsigned_result = std::integral_constant<bool, std::is_integral<T>::value && std::is_unsigned<T>::value &&
                                                         !std::is_same<T, bool>::value>;

template <class Image, class = void>
struct has_width : std::false_type {};
template <class Image>
struct has_width<Image, std::void_t<decltype(std::declval<const Image&>().width())>>
    : Unsigned_result<std::decay_t<decltype(std::declval<const Image&>().width())>> {};

template <class Image, class = void>
struct has_height : std::false_type {};
template <class Image>
struct has_height<Image, std::void_t<decltype(std::declval<const Image&>().height())>>
    : Unsigned_result<std::decay_t<decltype(std::declval<const Image&>().height())>> {};

template <class Image, class = void>
struct has_category : std::false_type {};
template <class Image>
struct has_category<Image, std::void_t<decltype(std::declval<const Image&>().category(std::size_t(0), std::size_t(0)))>>
    : Unsigned_result<std::decay_t<decltype(std::declval<const Image&>().category(std::size_t(0), std::size_t(0)))>> {};

template <class Image, class = void>
struct has_number_of_categories : std::false_type {};
template <class Image>
struct has_number_of_categories<Image, std::void_t<decltype(std::declval<const Image&>().number_of_categories())>>
    : Unsigned_result<std::decay_t<decltype(std::declval<const Image&>().number_of_categories())>> {};

template <class Image, class = void>
struct has_physical_width : std::false_type {};
template <class Image>
struct has_physical_width<Image, std::void_t<decltype(double(std::declval<const Image&>().physical_width()))>>
    : std::true_type {};

template <class Image, class = void>
struct has_physical_height : std::false_type {};
template <class Image>
struct has_physical_height<Image, std::void_t<decltype(double(std::declval<const Image&>().physical_height()))>>
    : std::true_type {};

template <class Mesh>
struct is_surface_mesh : std::false_type {};
template <class Point>
struct is_surface_mesh<CGAL::Surface_mesh<Point>> : std::true_type {};

template <class Mesh, bool = is_surface_mesh<Mesh>::value>
struct has_planar_kernel_point : std::false_type {};
template <class Mesh>
struct has_planar_kernel_point<Mesh, true>
    : std::is_same<typename Mesh::Point, typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::Point_2> {};

} // namespace concepts
} // namespace internal

/// Whether Image has every expression of ImageSamplingTraits
/// (doc/concepts.md) with the documented types.
template <class Image>
struct is_image_sampling_traits
    : std::integral_constant<bool, internal::concepts::has_width<Image>::value &&
                                       internal::concepts::has_height<Image>::value &&
                                       internal::concepts::has_category<Image>::value &&
                                       internal::concepts::has_number_of_categories<Image>::value &&
                                       internal::concepts::has_physical_width<Image>::value &&
                                       internal::concepts::has_physical_height<Image>::value> {};

/// Whether Mesh is a SkeletonMesh (doc/concepts.md): a CGAL::Surface_mesh
/// whose point type is the Point_2 of a CGAL kernel (phasemesh::Skeleton<K>).
template <class Mesh>
struct is_skeleton_mesh : internal::concepts::has_planar_kernel_point<Mesh> {};

/// Stops the compilation with one sentence per missing requirement of
/// ImageSamplingTraits; returns whether Image is a model.
template <class Image>
constexpr bool check_image_sampling_traits() {
  namespace c = internal::concepts;
  static_assert(c::has_width<Image>::value,
                "phasemesh: the image type needs width() const, returning an unsigned integer: the number of pixel "
                "columns (ImageSamplingTraits, doc/concepts.md)");
  static_assert(c::has_height<Image>::value,
                "phasemesh: the image type needs height() const, returning an unsigned integer: the number of pixel "
                "rows (ImageSamplingTraits, doc/concepts.md)");
  static_assert(c::has_category<Image>::value,
                "phasemesh: the image type needs category(i, j) const, returning an unsigned integer: the category "
                "of pixel (i, j), row j from the bottom (ImageSamplingTraits, doc/concepts.md)");
  static_assert(c::has_number_of_categories<Image>::value,
                "phasemesh: the image type needs number_of_categories() const, returning an unsigned integer "
                "(ImageSamplingTraits, doc/concepts.md)");
  static_assert(c::has_physical_width<Image>::value,
                "phasemesh: the image type needs physical_width() const, convertible to double: the width of the "
                "whole image (ImageSamplingTraits, doc/concepts.md)");
  static_assert(c::has_physical_height<Image>::value,
                "phasemesh: the image type needs physical_height() const, convertible to double: the height of the "
                "whole image (ImageSamplingTraits, doc/concepts.md)");
  return is_image_sampling_traits<Image>::value;
}

/// Stops the compilation with a sentence if Mesh is not a SkeletonMesh;
/// returns whether it is.
template <class Mesh>
constexpr bool check_skeleton_mesh() {
  static_assert(internal::concepts::is_surface_mesh<Mesh>::value,
                "phasemesh: the mesh type must be a CGAL::Surface_mesh of 2D points, phasemesh::Skeleton<Kernel> "
                "(SkeletonMesh, doc/concepts.md)");
  static_assert(!internal::concepts::is_surface_mesh<Mesh>::value || is_skeleton_mesh<Mesh>::value,
                "phasemesh: the mesh's points must be the Point_2 of a CGAL kernel, as in phasemesh::Skeleton<Kernel> "
                "(SkeletonMesh, doc/concepts.md)");
  return is_skeleton_mesh<Mesh>::value;
}

} // namespace phasemesh

#endif // PHASEMESH_CONCEPTS_H
