# tests/qemu — board images (firmware/boards/, firmware/apps/) run in QEMU's models of the boards
# (ctest -R '^qemu\.'). Each cross build below is this project configured with
# cmake/toolchain-arm-none-eabi.cmake for one core; the tests boot its images headless with a timeout.
#
#   qemu.<board>.runtime_check        the shared startup: .data, .bss, constructors, semihosting text and exit code
#   qemu.lm3s6965evb.oled_frame       firmware renders oled_turntable.toml, sends it over SSI0 to the emulated
#                                     SSD0323; the screendump equals `glint-sim render --frame K` pixel for pixel
#   qemu.lm3s6965evb.oled_other_frame the same dump against host frame K+1 must differ (the check can fail)
#   qemu.lm3s6965evb.oled_bands_frame the same frame drawn in bands of 16 rows, two band buffers, each band
#                                     streamed while the next is drawn: the same screendump
#   qemu.lm3s6965evb.oled_every_frame one whole turn, frame by frame (the firmware waits for a key after each):
#                                     every screendump equals the host's frame
#   qemu.microbit.checksum            firmware renders frame K of microbit_sphere.toml in 16 KiB of RAM on the
#                                     nRF51's Cortex-M0; its checksum equals `glint-sim render --checksum`'s
#   qemu.microbit.checksum_other_frame   ... and differs from the host's for frame K+1
#
# To look at the OLED: `cmake --build <build> --target oled_png` writes tests/qemu/oled.png (frame K) and
# oled_turntable.png, an animated PNG of one turn (36 frames) from QEMU's screendumps.
find_program(GLINT_QEMU_ARM qemu-system-arm)
find_package(Python3 COMPONENTS Interpreter)
if(NOT GLINT_QEMU_ARM OR NOT Python3_Interpreter_FOUND)
  message(FATAL_ERROR
    "The QEMU tests need qemu-system-arm and python3 (Debian: apt-get install qemu-system-arm python3, or .ci/install-deps); "
    "configure with -DGLINT_QEMU_TESTS=OFF to leave them out.")
endif()
include(ExternalProject)

set(harness ${CMAKE_CURRENT_SOURCE_DIR}/qemu_run.py)
set(oled ${CMAKE_CURRENT_SOURCE_DIR}/oled.py)

# The scenes of the board applications, baked by the host's glint-sim for the cross builds.
set(baked_dir ${CMAKE_CURRENT_BINARY_DIR}/baked)
file(MAKE_DIRECTORY ${baked_dir})
set(oled_scene ${PROJECT_SOURCE_DIR}/sim/scenes/oled_turntable.toml)
set(oled_frames 36)  # one turn at 10 degrees per frame
set(capture_frame 3)
add_custom_command(OUTPUT ${baked_dir}/oled_turntable.hpp
                   COMMAND glint-sim bake ${oled_scene} -o ${baked_dir}/oled_turntable.hpp --frames ${oled_frames} --name oled_turntable
                   DEPENDS glint-sim ${oled_scene}
                   COMMENT "Baking oled_turntable.toml for the lm3s6965evb")
set(microbit_scene ${PROJECT_SOURCE_DIR}/sim/scenes/microbit_sphere.toml)
set(checksum_frame 5)
add_custom_command(OUTPUT ${baked_dir}/microbit_sphere.hpp
                   COMMAND glint-sim bake ${microbit_scene} -o ${baked_dir}/microbit_sphere.hpp --frames 8 --name microbit_sphere
                   DEPENDS glint-sim ${microbit_scene}
                   COMMENT "Baking microbit_sphere.toml for the micro:bit")
add_custom_target(qemu_baked ALL DEPENDS ${baked_dir}/oled_turntable.hpp ${baked_dir}/microbit_sphere.hpp)
set(scenes_cortex-m3 "oled_turntable=${baked_dir}/oled_turntable.hpp")
set(scenes_cortex-m0 "microbit_sphere=${baked_dir}/microbit_sphere.hpp")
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
               -DGLINT_APP_SCENES=${scenes_${cpu}} -DGLINT_CAPTURE_FRAME=${capture_frame} -DGLINT_CHECKSUM_FRAME=${checksum_frame}
    INSTALL_COMMAND ""
    BUILD_ALWAYS TRUE
    DEPENDS qemu_baked)
  foreach(board IN LISTS boards_${cpu})
    add_test(NAME qemu.${board}.runtime_check
             COMMAND ${Python3_EXECUTABLE} ${harness} --qemu ${GLINT_QEMU_ARM} --machine ${board}
                     --elf ${dir}/firmware/apps/runtime_check_${board}.elf --expect-exit 40 --timeout 20
                     --expect "ok   .data copied" --expect "ok   .bss zeroed" --expect "ok   static constructor ran"
                     --expect "numbers 0 4294967295 0x0123abcd")
    set_tests_properties(qemu.${board}.runtime_check PROPERTIES TIMEOUT 60)
  endforeach()
endforeach()

set(m3 ${build_cortex-m3}/firmware/apps)
math(EXPR other_frame "${capture_frame} + 1")
add_test(NAME qemu.lm3s6965evb.oled_frame
         COMMAND ${Python3_EXECUTABLE} ${oled} check --qemu ${GLINT_QEMU_ARM} --elf ${m3}/oled_turntable_capture.elf
                 --sim $<TARGET_FILE:glint-sim> --scene ${oled_scene} --frame ${capture_frame} --timeout 30)
add_test(NAME qemu.lm3s6965evb.oled_other_frame
         COMMAND ${Python3_EXECUTABLE} ${oled} check --qemu ${GLINT_QEMU_ARM} --elf ${m3}/oled_turntable_capture.elf
                 --sim $<TARGET_FILE:glint-sim> --scene ${oled_scene} --frame ${other_frame} --expect-differ --timeout 30)
add_test(NAME qemu.lm3s6965evb.oled_every_frame
         COMMAND ${Python3_EXECUTABLE} ${oled} animate --qemu ${GLINT_QEMU_ARM} --elf ${m3}/oled_turntable_step.elf
                 --frames ${oled_frames} --sim $<TARGET_FILE:glint-sim> --scene ${oled_scene} --timeout 60)
add_test(NAME qemu.lm3s6965evb.oled_bands_frame
         COMMAND ${Python3_EXECUTABLE} ${oled} check --qemu ${GLINT_QEMU_ARM} --elf ${m3}/oled_bands_capture.elf
                 --sim $<TARGET_FILE:glint-sim> --scene ${oled_scene} --frame ${capture_frame} --timeout 30)
set_tests_properties(qemu.lm3s6965evb.oled_frame qemu.lm3s6965evb.oled_other_frame qemu.lm3s6965evb.oled_every_frame
                     qemu.lm3s6965evb.oled_bands_frame PROPERTIES TIMEOUT 90)

set(m0 ${build_cortex-m0}/firmware/apps)
math(EXPR other_checksum_frame "${checksum_frame} + 1")
set(checksum_regex "checksum (0x[0-9a-f]{8})")
add_test(NAME qemu.microbit.checksum
         COMMAND ${Python3_EXECUTABLE} ${harness} --qemu ${GLINT_QEMU_ARM} --machine microbit --elf ${m0}/checksum_microbit.elf
                 --expect-exit 0 --timeout 30 --match ${checksum_regex} --same-as-host
                 -- $<TARGET_FILE:glint-sim> render ${microbit_scene} --frame ${checksum_frame} --checksum)
add_test(NAME qemu.microbit.checksum_other_frame
         COMMAND ${Python3_EXECUTABLE} ${harness} --qemu ${GLINT_QEMU_ARM} --machine microbit --elf ${m0}/checksum_microbit.elf
                 --expect-exit 0 --timeout 30 --match ${checksum_regex} --differ-from-host
                 -- $<TARGET_FILE:glint-sim> render ${microbit_scene} --frame ${other_checksum_frame} --checksum)
set_tests_properties(qemu.microbit.checksum qemu.microbit.checksum_other_frame PROPERTIES TIMEOUT 60)

# What the OLED shows, for a person: not part of the default build.
add_custom_target(oled_png
  COMMAND ${Python3_EXECUTABLE} ${oled} shot --qemu ${GLINT_QEMU_ARM} --elf ${m3}/oled_turntable_capture.elf
          --png ${CMAKE_CURRENT_BINARY_DIR}/oled.png
  COMMAND ${Python3_EXECUTABLE} ${oled} animate --qemu ${GLINT_QEMU_ARM} --elf ${m3}/oled_turntable_step.elf
          --frames ${oled_frames} --png ${CMAKE_CURRENT_BINARY_DIR}/oled_turntable.png --timeout 120
  DEPENDS qemu_images_cortex-m3
  COMMENT "Screendumps of the lm3s6965evb's OLED in QEMU"
  VERBATIM)
