# The test suite: one Catch2 executable from a few fat translation units (each
# runs its cases over Epick, Epeck and Simple_cartesian<double>), a compile
# check of every header on its own, the command-line tool's behaviour, files
# read back by an independent reader, and find_package from an installed tree.
find_package(Catch2 2.13 REQUIRED)

add_executable(phasemesh_tests
  test_images.cpp
  test_skeleton.cpp
  test_named_parameters.cpp
  test_element_geometry.cpp
  test_refine.cpp
  test_node_movers.cpp
  test_topology.cpp
  test_auto.cpp
  test_reliability.cpp
  test_mesh_image.cpp
  test_skeleton_3.cpp)
target_link_libraries(phasemesh_tests PRIVATE phasemesh::io phasemesh::relax Catch2::Catch2WithMain)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(phasemesh_tests PRIVATE -Wall -Wextra $<$<BOOL:${PHASEMESH_WARNINGS_AS_ERRORS}>:-Werror>)
endif()
target_compile_definitions(phasemesh_tests PRIVATE
  PHASEMESH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PHASEMESH_DATA_DIR="${PHASEMESH_DATA_DIR}")
if(PHASEMESH_SANITIZE)
  # Under the sanitizers (about 10x slower) the Epeck instances are left out:
  # they run the same code as Epick and Simple_cartesian with another number
  # type, and would triple the time; 300 random sequences instead of 1,000.
  add_test(NAME unit_tests COMMAND phasemesh_tests "~*Epeck*")
  set_tests_properties(unit_tests PROPERTIES ENVIRONMENT "PHASEMESH_LONG_TESTS=300")
else()
  add_test(NAME unit_tests COMMAND phasemesh_tests)
endif()

# Every header compiles on its own (and twice: include guards).
file(GLOB_RECURSE PHASEMESH_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/phasemesh/*.h)
# The X-macro list is included only with its macro defined.
list(REMOVE_ITEM PHASEMESH_HEADERS phasemesh/internal/parameters_interface.h)
set(PHASEMESH_HEADER_CHECKS)
foreach(header ${PHASEMESH_HEADERS})
  string(MAKE_C_IDENTIFIER ${header} name)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/header_check/${name}.cpp)
  file(WRITE ${source}.in "#include <${header}>\n#include <${header}>\n")
  configure_file(${source}.in ${source} COPYONLY)
  list(APPEND PHASEMESH_HEADER_CHECKS ${source})
endforeach()
add_library(phasemesh_header_checks OBJECT ${PHASEMESH_HEADER_CHECKS})
target_link_libraries(phasemesh_header_checks PRIVATE phasemesh::io phasemesh::relax)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(phasemesh_header_checks PRIVATE -Wall -Wextra $<$<BOOL:${PHASEMESH_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

if(TARGET phasemesh_tool)
  add_test(NAME command_line_tool
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:phasemesh_tool>
                   ${PHASEMESH_DATA_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
endif()

add_test(NAME find_package_from_install
         COMMAND ${CMAKE_COMMAND}
                 -DPHASEMESH_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DPACKAGE_TEST_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/package
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                 -DDATA_DIR=${PHASEMESH_DATA_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)

# scripts/demo writes files an independent reader opens.
add_test(NAME demo_outputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/demo_test)

# Compile-fail tests: a wrong image type and a wrong mesh type stop with the
# concept's sentence (phasemesh/concepts.h) in under 30 lines of output.
function(phasemesh_compile_fail_test name expected)
  add_test(NAME compile_fail_${name}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${name}.cpp
                   -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include "-DEXPECTED=${expected}" -DMAX_LINES=30
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/run_compile_fail.cmake)
endfunction()
phasemesh_compile_fail_test(wrong_image "the image type needs category(i, j)")
phasemesh_compile_fail_test(wrong_mesh "the mesh's points must be the Point_2")
phasemesh_compile_fail_test(unread_parameter "a named parameter that this function does not read")


# The manual (doc/Doxyfile) builds without a warning: doxygen fails on one.
find_program(PHASEMESH_DOXYGEN doxygen)
if(PHASEMESH_DOXYGEN)
  add_test(NAME manual
           COMMAND sh -c "(cat doc/Doxyfile; echo OUTPUT_DIRECTORY=${CMAKE_CURRENT_BINARY_DIR}/manual) | ${PHASEMESH_DOXYGEN} -"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME manual COMMAND sh -c "echo 'doxygen not found (scripts/install-deps installs it)'; exit 1")
endif()
