# Compiles SOURCE (syntax only) twice with COMPILER: with
# -DPHASEMESH_RIGHT_TYPE it must compile; without, it must fail with EXPECTED
# in its output, in fewer than MAX_LINES lines.
# Arguments: COMPILER, SOURCE, INCLUDE_DIR, EXPECTED, MAX_LINES.
set(flags -std=c++17 -fsyntax-only -I${INCLUDE_DIR} -I/usr/include/eigen3)
execute_process(COMMAND ${COMPILER} ${flags} -DPHASEMESH_RIGHT_TYPE ${SOURCE}
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
if(status)
  message(FATAL_ERROR "the right type does not compile:\n${output}${errors}")
endif()
execute_process(COMMAND ${COMPILER} ${flags} ${SOURCE}
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
if(NOT status)
  message(FATAL_ERROR "the wrong type compiled")
endif()
set(all "${output}${errors}")
string(FIND "${all}" "${EXPECTED}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "no '${EXPECTED}' in the compiler's output:\n${all}")
endif()
string(REGEX MATCHALL "\n" newlines "${all}")
list(LENGTH newlines lines)
if(NOT lines LESS MAX_LINES)
  message(FATAL_ERROR "${lines} lines of compiler output (at most ${MAX_LINES} wanted):\n${all}")
endif()
message(STATUS "refused in ${lines} lines, naming the requirement")
