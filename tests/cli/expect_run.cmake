# tests/cli/expect_run.cmake — run a command, require its exit code and a pattern in its output.
#
#   cmake -DCOMMAND="prog|arg|..." -DCODE=<exit code> -DPATTERN=<regex on stdout + stderr> -P expect_run.cmake
#
# PATTERN may be several regexes joined by "&&": each must match.
#
# The command's words are separated by "|": a ";" list does not survive add_test's argument passing.
cmake_minimum_required(VERSION 3.25)
string(REPLACE "|" ";" COMMAND "${COMMAND}")
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
string(REPLACE ";" " " shown "${COMMAND}")
if(NOT rc STREQUAL "${CODE}")
  message(FATAL_ERROR "${shown}: expected exit code ${CODE}, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
string(REPLACE "&&" ";" patterns "${PATTERN}")
foreach(p IN LISTS patterns)
  if(NOT "${out}${err}" MATCHES "${p}")
    message(FATAL_ERROR "${shown}: output does not match \"${p}\"\nstdout: ${out}\nstderr: ${err}")
  endif()
endforeach()
message("${shown}: exit ${rc}: ${out}${err}")
