# tests/view — `glint-sim view`, the live panel window, under Xvfb (ctest -R '^view\.').
#
#   view.xvfb_screenshot  the window paused at frame K (--pause-at), screenshot with xwd: equals, pixel for pixel,
#                         the glass `glint-sim render --panel` writes for frame K (each panel pixel a scale x scale
#                         block, nothing around it), for an RGB565 panel and a one-bit one; frames K-1 and K+1
#                         are not on the screen; SIGTERM quits the view cleanly
#   view.errors           unknown panel, bad rotation or dither, bad scene, unreachable display: exit code 2
find_package(Python3 COMPONENTS Interpreter)
find_program(GLINT_XVFB Xvfb)
find_program(GLINT_XWD xwd)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/view_screenshot.py)
set(scene ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml)

if(NOT Python3_Interpreter_FOUND)
  message(STATUS "glint: the view tests need python3; skipped")
  return()
endif()

add_test(NAME view.errors COMMAND Python3::Interpreter ${script} errors --sim $<TARGET_FILE:glint-sim> --scene ${scene})
set_tests_properties(view.errors PROPERTIES TIMEOUT 120)

if(GLINT_XVFB AND GLINT_XWD)
  add_test(NAME view.xvfb_screenshot
           COMMAND Python3::Interpreter ${script} screenshot --sim $<TARGET_FILE:glint-sim> --scene ${scene} --frame 5
                   --panel st7789_240x240:2 --panel ssd1306_128x64:4 --xvfb ${GLINT_XVFB} --xwd ${GLINT_XWD}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(view.xvfb_screenshot PROPERTIES TIMEOUT 300)
else()
  message(STATUS "glint: view.xvfb_screenshot skipped: it needs Xvfb and xwd "
                 "(Debian: apt-get install xvfb x11-apps, or .ci/install-deps)")
endif()
