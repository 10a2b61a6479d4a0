# Installs the phasemesh build tree into a scratch prefix, then configures,
# builds and runs test/package against it alone.
# Arguments: PHASEMESH_BINARY_DIR, PACKAGE_TEST_SOURCE, WORK_DIR, DATA_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/install)
macro(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(status)
    message(FATAL_ERROR "failed (${status}): ${ARGN}\n${output}\n${errors}")
  endif()
endmacro()
run(${CMAKE_COMMAND} --install ${PHASEMESH_BINARY_DIR} --prefix ${prefix})
set(launcher)
find_program(CCACHE ccache)
if(CCACHE)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE})
endif()
run(${CMAKE_COMMAND} -S ${PACKAGE_TEST_SOURCE} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer ${DATA_DIR}/small.ppm)
if(NOT output STREQUAL "81 64 valid\n")
  message(FATAL_ERROR "unexpected output of the consumer: '${output}'")
endif()
# The component core alone, with libpng, libtiff and nlohmann-json hidden.
run(${CMAKE_COMMAND} -S ${PACKAGE_TEST_SOURCE}/core -B ${WORK_DIR}/build-core -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON -DCMAKE_DISABLE_FIND_PACKAGE_TIFF=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build-core)
run(${WORK_DIR}/build-core/core_consumer)
if(NOT output MATCHES "^[1-9][0-9]* [1-9][0-9]* valid\n$")
  message(FATAL_ERROR "unexpected output of the core consumer: '${output}'")
endif()
set(core_output "${output}")
# Asking for a component that needs what is hidden fails, saying why.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${PACKAGE_TEST_SOURCE} -B ${WORK_DIR}/build-hidden
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON
                RESULT_VARIABLE status OUTPUT_VARIABLE hidden_output ERROR_VARIABLE hidden_errors)
if(NOT status OR NOT "${hidden_output}${hidden_errors}" MATCHES "component io needs libpng")
  message(FATAL_ERROR "component io was found without libpng, or not said why:\n${hidden_output}${hidden_errors}")
endif()
file(GLOB_RECURSE installed_config ${prefix}/*/phasemeshConfig.cmake)
if(NOT installed_config)
  message(FATAL_ERROR "no phasemeshConfig.cmake under ${prefix}")
endif()
message(STATUS "the installed package builds and runs: ${output}; core alone: ${core_output}")
