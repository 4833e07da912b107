# tests/cross/expect_rejection.cmake — proves check_object.cmake can fail (cross.checker_catches_float).
#
#   cmake -DCONFIG=<file> -DCHECKER=<check_object.cmake> -DEXPECT="<sym> <sym> ..." -P expect_rejection.cmake
#
# Runs the checker on an object that uses float arithmetic. Passes only if the checker fails *and* names each
# expected symbol as a floating-point helper: a checker that fails for another reason (a compile error, a
# missing tool) must not count as having caught the float code.
cmake_minimum_required(VERSION 3.25)

execute_process(COMMAND "${CMAKE_COMMAND}" "-DCONFIG=${CONFIG}" -P "${CHECKER}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
message("${out}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the checker accepted an object that calls floating-point helpers")
endif()
separate_arguments(expected UNIX_COMMAND "${EXPECT}")
foreach(sym IN LISTS expected)
  if(NOT out MATCHES "FAIL: undefined symbol ${sym} \\(floating-point helper\\)")
    message(FATAL_ERROR "the checker failed, but did not report ${sym} as a floating-point helper")
  endif()
endforeach()
message("checker rejected the float object as expected (${EXPECT})")
