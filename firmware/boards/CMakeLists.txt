# firmware/boards — board images: an application, a board's memory map and peripherals, the startup every
# board shares (common/), and the glint core, linked with nothing but libgcc.
#
#   glint_board_image(TARGET <name> BOARD <board> SOURCES <app.cpp>...
#                     [SCENE_HEADER <baked.hpp> SCENE_NAME <struct>]   # a scene written by `glint-sim bake`
#                     [DEFINITIONS <NAME=VALUE>...] [OPTIONS <compile option>...])
#
# builds <name>.elf and <name>.map (in the caller's binary directory) with firmware/boards/<board>/<board>.ld.
# The sources include "common/semihosting.hpp", "<board>/<peripheral>.hpp" and the core's "glint/...";
# with a scene they also get GLINT_SCENE_HEADER (to #include) and GLINT_SCENE (the struct's name), as the
# size images of firmware/images/ do. The core never includes a board header: boards depend on the core,
# not the other way round.
#
# Only a cross build (cmake/toolchain-arm-none-eabi.cmake) whose GLINT_CPU fits the board can build its
# images: glint_board_fits(<board> <var>) says whether this one does.

# Startup (vectors, reset) and the block routines, compiled once per build for every board image.
add_library(glint_board_common OBJECT common/startup.cpp common/support.cpp)
target_compile_options(glint_board_common PRIVATE -Wall -Wextra -Werror)
set_source_files_properties(common/support.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-loop-distribute-patterns")

# The cores each board carries (a board's only entry here: its memory map and peripherals live in its folder).
function(glint_board_cpus board out)
  if(board STREQUAL "lm3s6965evb")
    set(cpus cortex-m3)
  elseif(board STREQUAL "mps2-an385")
    set(cpus cortex-m3 cortex-m0plus)  # a Cortex-M3; QEMU's M3 runs ARMv6-M code too: the M0 instruction count
  elseif(board STREQUAL "microbit")
    set(cpus cortex-m0 cortex-m0plus)  # an nRF51's Cortex-M0; M0+ code is the same ARMv6-M instruction set
  else()
    message(FATAL_ERROR "glint_board: unknown board '${board}' (add it to firmware/boards/CMakeLists.txt)")
  endif()
  set(${out} ${cpus} PARENT_SCOPE)
endfunction()

function(glint_board_fits board out)
  glint_board_cpus(${board} cpus)
  if(GLINT_CPU IN_LIST cpus)
    set(${out} TRUE PARENT_SCOPE)
  else()
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

function(glint_board_image)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "TARGET;BOARD;SCENE_HEADER;SCENE_NAME" "SOURCES;DEFINITIONS;OPTIONS")
  if(NOT arg_TARGET OR NOT arg_BOARD OR NOT arg_SOURCES)
    message(FATAL_ERROR "glint_board_image: TARGET, BOARD and SOURCES are required")
  endif()
  set(boards ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  set(script ${boards}/${arg_BOARD}/${arg_BOARD}.ld)
  glint_board_cpus(${arg_BOARD} cpus)
  if(NOT GLINT_CPU IN_LIST cpus)
    message(FATAL_ERROR "glint_board_image(${arg_TARGET}): board ${arg_BOARD} needs GLINT_CPU in {${cpus}}, this build is ${GLINT_CPU}")
  endif()

  add_executable(${arg_TARGET} ${arg_SOURCES})
  set_target_properties(${arg_TARGET} PROPERTIES SUFFIX ".elf" LINK_DEPENDS "${script};${boards}/common/sections.ld")
  target_include_directories(${arg_TARGET} PRIVATE ${boards})
  target_link_libraries(${arg_TARGET} PRIVATE glint_board_common glint::core gcc)
  target_compile_options(${arg_TARGET} PRIVATE -ffunction-sections -fdata-sections -Wall -Wextra -Werror ${arg_OPTIONS})
  target_compile_definitions(${arg_TARGET} PRIVATE ${arg_DEFINITIONS})
  if(arg_SCENE_HEADER)
    target_compile_definitions(${arg_TARGET} PRIVATE GLINT_SCENE_HEADER="${arg_SCENE_HEADER}" GLINT_SCENE=${arg_SCENE_NAME})
  endif()
  # The linker finds sections.ld (INCLUDEd by the board's script) on the -L path.
  target_link_options(${arg_TARGET} PRIVATE -T${script} -L${boards}/common -Wl,--gc-sections
                      -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${arg_TARGET}.map)
endfunction()
