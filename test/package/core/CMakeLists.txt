# A project outside phasemesh's tree that uses only the installed component
# core: configured with libpng, libtiff and nlohmann-json hidden
# (CMAKE_DISABLE_FIND_PACKAGE_...), it must still find phasemesh.
cmake_minimum_required(VERSION 3.16)
project(phasemesh_core_consumer LANGUAGES CXX)
find_package(phasemesh 0.1 REQUIRED COMPONENTS core)
add_executable(core_consumer core_consumer.cpp)
target_link_libraries(core_consumer PRIVATE phasemesh::phasemesh)
