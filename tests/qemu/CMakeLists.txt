# tests/qemu — board images (firmware/boards/, firmware/apps/) run in QEMU's models of the boards
# (ctest -R '^qemu\.'). Each cross build below is this project configured with
# cmake/toolchain-arm-none-eabi.cmake for one core; the tests boot its images headless with a timeout.
#
#   qemu.<board>.runtime_check   the shared startup: .data, .bss, constructors, semihosting text and exit code
find_program(GLINT_QEMU_ARM qemu-system-arm)
find_package(Python3 COMPONENTS Interpreter)
if(NOT GLINT_QEMU_ARM OR NOT Python3_Interpreter_FOUND)
  message(FATAL_ERROR
    "The QEMU tests need qemu-system-arm and python3 (Debian: apt-get install qemu-system-arm python3, or .ci/install-deps); "
    "configure with -DGLINT_QEMU_TESTS=OFF to leave them out.")
endif()
include(ExternalProject)

set(harness ${CMAKE_CURRENT_SOURCE_DIR}/qemu_run.py)
# One cross build per core; the boards each core carries.
set(boards_cortex-m3 lm3s6965evb)
set(boards_cortex-m0 microbit)
foreach(cpu cortex-m3 cortex-m0)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${cpu})
  set(build_${cpu} ${dir})
  ExternalProject_Add(qemu_images_${cpu}
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${dir}
    LIST_SEPARATOR |
    CMAKE_ARGS --toolchain ${PROJECT_SOURCE_DIR}/cmake/toolchain-arm-none-eabi.cmake -DGLINT_CPU=${cpu} -DCMAKE_BUILD_TYPE=MinSizeRel
    INSTALL_COMMAND ""
    BUILD_ALWAYS TRUE)
  foreach(board IN LISTS boards_${cpu})
    add_test(NAME qemu.${board}.runtime_check
             COMMAND ${Python3_EXECUTABLE} ${harness} --qemu ${GLINT_QEMU_ARM} --machine ${board}
                     --elf ${dir}/firmware/apps/runtime_check_${board}.elf --expect-exit 40 --timeout 20
                     --expect "ok   .data copied" --expect "ok   .bss zeroed" --expect "ok   static constructor ran"
                     --expect "numbers 0 4294967295 0x0123abcd")
  endforeach()
endforeach()
