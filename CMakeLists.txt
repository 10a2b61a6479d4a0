# phasemesh: header-only library for image-based adaptive meshing (OOF2's method).
cmake_minimum_required(VERSION 3.16)
project(phasemesh VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Finite-element meshes that follow the phases of a microstructure image")

# CTest first: find_package(CGAL) switches BUILD_TESTING off otherwise.
include(CTest)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(PHASEMESH_BUILD_EXAMPLES "Build the examples and the command-line tool" ON)
option(PHASEMESH_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" OFF)
option(PHASEMESH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PHASEMESH_WARNINGS_AS_ERRORS "Fail the build of the examples and tests on a compiler warning" OFF)
if(PHASEMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(PHASEMESH_CCACHE ccache)
  if(PHASEMESH_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${PHASEMESH_CCACHE}")
  endif()
endif()

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Boost 1.74 REQUIRED)
# The components' dependencies: required when the tests or the examples are
# built (they use every component); otherwise a component whose dependencies
# are missing is left out, with a message.
if(BUILD_TESTING OR PHASEMESH_BUILD_EXAMPLES OR PHASEMESH_BUILD_BENCHMARKS)
  set(phasemesh_component_dependency REQUIRED)
else()
  set(phasemesh_component_dependency QUIET)
endif()
find_package(PNG ${phasemesh_component_dependency})
find_package(TIFF 4.5 ${phasemesh_component_dependency})
find_package(nlohmann_json 3.10 ${phasemesh_component_dependency})
find_package(Eigen3 3.3 ${phasemesh_component_dependency} NO_MODULE)

# Component core: phasemesh::phasemesh -- the algorithms (CGAL and Boost only).
add_library(phasemesh INTERFACE)
add_library(phasemesh::phasemesh ALIAS phasemesh)
target_include_directories(phasemesh INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(phasemesh INTERFACE cxx_std_17)
target_link_libraries(phasemesh INTERFACE CGAL::CGAL Boost::headers)
install(TARGETS phasemesh EXPORT phasemeshTargets)
install(EXPORT phasemeshTargets NAMESPACE phasemesh::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phasemesh)
set(phasemesh_components core)

# Component io: phasemesh::io -- the file readers and writers (adds libpng,
# libtiff, nlohmann-json).
if(PNG_FOUND AND TIFF_FOUND AND nlohmann_json_FOUND)
  add_library(phasemesh_io INTERFACE)
  add_library(phasemesh::io ALIAS phasemesh_io)
  set_target_properties(phasemesh_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(phasemesh_io INTERFACE phasemesh PNG::PNG TIFF::TIFF nlohmann_json::nlohmann_json)
  install(TARGETS phasemesh_io EXPORT phasemesh_ioTargets)
  install(EXPORT phasemesh_ioTargets NAMESPACE phasemesh::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phasemesh)
  list(APPEND phasemesh_components io)
else()
  message(STATUS "phasemesh: component io left out (it needs libpng, libtiff 4.5 and nlohmann-json 3.10)")
endif()

# Component relax: phasemesh::relax -- Relax (phasemesh/relax.h), whose linear
# solve adds Eigen 3.
if(Eigen3_FOUND)
  add_library(phasemesh_relax INTERFACE)
  add_library(phasemesh::relax ALIAS phasemesh_relax)
  set_target_properties(phasemesh_relax PROPERTIES EXPORT_NAME relax)
  target_link_libraries(phasemesh_relax INTERFACE phasemesh Eigen3::Eigen)
  install(TARGETS phasemesh_relax EXPORT phasemesh_relaxTargets)
  install(EXPORT phasemesh_relaxTargets NAMESPACE phasemesh::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phasemesh)
  list(APPEND phasemesh_components relax)
else()
  message(STATUS "phasemesh: component relax left out (it needs Eigen 3.3)")
endif()

install(DIRECTORY include/phasemesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(cmake/phasemeshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/phasemeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phasemesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/phasemeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/phasemeshConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/phasemeshConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phasemesh)

set(PHASEMESH_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

if(PHASEMESH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BUILD_TESTING)
  add_subdirectory(test)
endif()
if(PHASEMESH_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
