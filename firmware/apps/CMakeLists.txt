# firmware/apps — applications on the boards of firmware/boards/, each built for every board (or the one
# board) whose core matches this cross build's GLINT_CPU.
#
#   runtime_check_<board>         the shared startup's promises (.data, .bss, constructors, semihosting), any board
#   oled_turntable_lm3s6965evb    a baked 128x64 grey4 scene, frame after frame on the board's SSD0323 OLED;
#   oled_turntable_capture        the same, stopping after frame GLINT_CAPTURE_FRAME with "READY" (the QEMU test);
#   oled_turntable_step           the same, waiting for a key after every frame (the animated capture)
#   oled_bands_capture            the capture, drawn in bands of 16 rows streamed to the panel (glint/panel/stream.hpp)
#   checksum_microbit             frame GLINT_CHECKSUM_FRAME of a baked scene; prints its checksum (glint/checksum.hpp), exits
#
# The scene apps need their baked header in GLINT_APP_SCENES, name=header pairs as `glint-sim bake --name`
# wrote them (tests/qemu bakes and passes them): oled_turntable=<.hpp> and microbit_sphere=<.hpp>.
set(GLINT_APP_SCENES "" CACHE STRING "baked scenes of the board applications: name=/path/to/header.hpp;...")
set(GLINT_CAPTURE_FRAME 3 CACHE STRING "the frame oled_turntable_capture stops at")
set(GLINT_CHECKSUM_FRAME 5 CACHE STRING "the frame checksum_microbit renders")
foreach(entry IN LISTS GLINT_APP_SCENES)
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 header)
  set(scene_${name} ${header})
endforeach()

foreach(board lm3s6965evb microbit)
  glint_board_fits(${board} fits)
  if(fits)
    glint_board_image(TARGET runtime_check_${board} BOARD ${board} SOURCES runtime_check.cpp)
  endif()
endforeach()

glint_board_fits(lm3s6965evb fits)
if(fits AND scene_oled_turntable)
  set(oled SCENE_HEADER ${scene_oled_turntable} SCENE_NAME oled_turntable SOURCES oled_turntable.cpp OPTIONS -O2)
  glint_board_image(TARGET oled_turntable_lm3s6965evb BOARD lm3s6965evb ${oled})
  glint_board_image(TARGET oled_turntable_capture BOARD lm3s6965evb ${oled} DEFINITIONS GLINT_CAPTURE_FRAME=${GLINT_CAPTURE_FRAME})
  glint_board_image(TARGET oled_turntable_step BOARD lm3s6965evb ${oled} DEFINITIONS GLINT_CAPTURE_STEP=1)
  glint_board_image(TARGET oled_bands_capture BOARD lm3s6965evb ${oled}
                    DEFINITIONS GLINT_CAPTURE_FRAME=${GLINT_CAPTURE_FRAME} GLINT_BAND_ROWS=16)
endif()

glint_board_fits(microbit fits)
if(fits AND scene_microbit_sphere)
  glint_board_image(TARGET checksum_microbit BOARD microbit SOURCES microbit_checksum.cpp
                    SCENE_HEADER ${scene_microbit_sphere} SCENE_NAME microbit_sphere DEFINITIONS GLINT_CHECKSUM_FRAME=${GLINT_CHECKSUM_FRAME})
endif()

# bench_<name>   the benchmark on mps2-an385 (Cortex-M3, or ARMv6-M code on it): instructions per frame of the
#                baked scenes in GLINT_BENCH_SCENES (name=header;...), GLINT_BENCH_FRAMES frames each, at -O3
#                (built for speed; glint's size is checked apart, at -Os, tests/firmware);
#                bench_<name>_band16 the same in bands of 16 rows.
set(GLINT_BENCH_SCENES "" CACHE STRING "baked scenes to build benchmark images of: name=/path/to/header.hpp;...")
set(GLINT_BENCH_FRAMES 3 CACHE STRING "frames each benchmark image draws")
glint_board_fits(mps2-an385 fits)
if(fits)
  foreach(entry IN LISTS GLINT_BENCH_SCENES)
    string(REPLACE "=" ";" parts "${entry}")
    list(GET parts 0 name)
    list(GET parts 1 header)
    set(bench SOURCES bench.cpp ../boards/common/systick.cpp SCENE_HEADER ${header} SCENE_NAME ${name} OPTIONS -O3)
    glint_board_image(TARGET bench_${name} BOARD mps2-an385 ${bench} DEFINITIONS GLINT_BENCH_FRAMES=${GLINT_BENCH_FRAMES})
    glint_board_image(TARGET bench_${name}_band16 BOARD mps2-an385 ${bench}
                      DEFINITIONS GLINT_BENCH_FRAMES=${GLINT_BENCH_FRAMES} GLINT_BENCH_BAND=16)
  endforeach()
endif()
