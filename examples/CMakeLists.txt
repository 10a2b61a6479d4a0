# The examples: small programs that run with no arguments on a bundled image,
# and the command-line tool.
find_package(CLI11 2.1 REQUIRED)

add_executable(phasemesh_tool phasemesh/main.cpp)
set_target_properties(phasemesh_tool PROPERTIES OUTPUT_NAME phasemesh)
target_link_libraries(phasemesh_tool PRIVATE phasemesh::io phasemesh::relax CLI11::CLI11)

add_executable(grid_skeleton_example grid_skeleton_example.cpp)
target_link_libraries(grid_skeleton_example PRIVATE phasemesh::io)
target_compile_definitions(grid_skeleton_example PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

add_executable(auto_skeleton_example auto_skeleton_example.cpp)
target_link_libraries(auto_skeleton_example PRIVATE phasemesh::io)
target_compile_definitions(auto_skeleton_example PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

add_executable(mesh_image_example mesh_image_example.cpp)
target_link_libraries(mesh_image_example PRIVATE phasemesh::io)
target_compile_definitions(mesh_image_example PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

add_executable(mesh_2_comparison_example mesh_2_comparison_example.cpp)
target_link_libraries(mesh_2_comparison_example PRIVATE phasemesh::io)
target_compile_definitions(mesh_2_comparison_example PRIVATE PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")

# The examples build as a consumer's Release build with warnings on would:
# -O3 -Wall -Wextra (the optimizer's own warnings, -Wstringop-overread and
# the like, appear only at -O3), and with PHASEMESH_WARNINGS_AS_ERRORS (on in
# scripts/build, so in scripts/test and CI) a warning fails the build.
foreach(example IN ITEMS phasemesh_tool grid_skeleton_example auto_skeleton_example mesh_image_example
                        mesh_2_comparison_example)
  target_compile_options(${example} PRIVATE $<$<AND:$<CONFIG:Release>,$<NOT:$<BOOL:${PHASEMESH_SANITIZE}>>>:-O3>
                         -Wall -Wextra
                         $<$<BOOL:${PHASEMESH_WARNINGS_AS_ERRORS}>:-Werror>)
endforeach()

if(BUILD_TESTING)
  add_test(NAME example_grid_skeleton COMMAND grid_skeleton_example)
  add_test(NAME example_auto_skeleton COMMAND auto_skeleton_example)
  add_test(NAME example_mesh_image COMMAND mesh_image_example)
  add_test(NAME example_mesh_2_comparison COMMAND mesh_2_comparison_example)
endif()
