# tests/cli/bad_scene.cmake — glint-sim render (or bake) on a bad scene file: exit code 2, a message naming
# the file, and no output file left behind.
#
#   cmake -DSIM=<glint-sim> -DSCENE=<bad.toml> -DOUT=<output path> [-DMODE=render|bake] -P bad_scene.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE "${OUT}" "${OUT}.tmp")
if(MODE STREQUAL "bake")
  set(args bake "${SCENE}" -o "${OUT}")
else()
  set(args render "${SCENE}" -o "${OUT}" --compare)
endif()
execute_process(COMMAND "${SIM}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
get_filename_component(name "${SCENE}" NAME)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "${name}: expected exit code 2, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "${name}")
  message(FATAL_ERROR "${name}: the message does not name the file: ${err}")
endif()
if(EXISTS "${OUT}" OR EXISTS "${OUT}.tmp")
  message(FATAL_ERROR "${name}: an output file was written despite the error")
endif()
message("${name}: exit 2: ${err}")
