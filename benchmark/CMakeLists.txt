# Benchmarks (Google Benchmark). Built with -DPHASEMESH_BUILD_BENCHMARKS=ON;
# scripts/benchmark builds and runs them and prints the tables.
find_package(benchmark REQUIRED)

add_executable(bench_category_areas bench_category_areas.cpp)
target_link_libraries(bench_category_areas PRIVATE phasemesh::io benchmark::benchmark)
target_include_directories(bench_category_areas PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(bench_category_areas PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

add_executable(bench_refine bench_refine.cpp)
target_link_libraries(bench_refine PRIVATE phasemesh::io benchmark::benchmark)
target_compile_definitions(bench_refine PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

add_executable(bench_anneal bench_anneal.cpp)
target_link_libraries(bench_anneal PRIVATE phasemesh::io benchmark::benchmark)
target_compile_definitions(bench_anneal PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

add_executable(bench_auto bench_auto.cpp)
target_link_libraries(bench_auto PRIVATE phasemesh::io benchmark::benchmark)
target_compile_definitions(bench_auto PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

# phasemesh's Auto against CGAL Mesh_2 (a plain program: one CSV row per run)
add_executable(compare_mesh2 compare_mesh2.cpp)
target_link_libraries(compare_mesh2 PRIVATE phasemesh::io)

# The time per element of Auto over a minscale sweep (a plain program: CSV)
add_executable(sweep_auto sweep_auto.cpp)
target_link_libraries(sweep_auto PRIVATE phasemesh::io)

# The image readers against Boost.GIL's, and the memory per element (a plain program: Markdown)
find_package(PNG REQUIRED)
add_executable(bench_read bench_read.cpp)
target_link_libraries(bench_read PRIVATE phasemesh::io PNG::PNG)

# 3D: category volumes against per-voxel clipping, and the cost of rebuilding
# a tetrahedral structure (plain programs: Markdown / one line per run)
add_executable(bench_category_volumes_3 bench_category_volumes_3.cpp)
target_link_libraries(bench_category_volumes_3 PRIVATE phasemesh::phasemesh)
add_executable(bench_refine_3 bench_refine_3.cpp)
target_link_libraries(bench_refine_3 PRIVATE phasemesh::phasemesh)
add_executable(structure_3 structure_3.cpp)
target_link_libraries(structure_3 PRIVATE phasemesh::phasemesh)

# 3D: auto3d against CGAL Mesh_3 of the same labelled volume (a plain program:
# one JSON line per run, each run its own process for its peak memory)
find_package(CGAL REQUIRED COMPONENTS ImageIO)
add_executable(compare_mesh3 compare_mesh3.cpp)
target_link_libraries(compare_mesh3 PRIVATE phasemesh::io CGAL::CGAL_ImageIO)
