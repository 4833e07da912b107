# Tests mirror the components: one test_<component>.cpp each, GoogleTest under ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

# Accuracy figures are printed by the tests and also written here, so the test command can show them at the end.
set(GLINT_REPORT_DIR ${CMAKE_BINARY_DIR}/reports)
file(MAKE_DIRECTORY ${GLINT_REPORT_DIR})

function(glint_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE glint_accuracy glint::core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  glint_warnings(${name})
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "GLINT_REPORT_DIR=${GLINT_REPORT_DIR}")
endfunction()

glint_test(test_fixed)
glint_test(test_ctmath)
glint_test(test_vec3)
glint_test(test_power_table)
glint_test(test_attenuation)
glint_test(test_illumination)
glint_test(test_stability)
glint_test(test_raster)
glint_test(test_images)
glint_test(test_features)
target_link_libraries(test_features PRIVATE glint_render)
target_compile_definitions(test_features PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")
# Baked scenes, generated at build time by the tool under test.
set(baked_dir ${CMAKE_CURRENT_BINARY_DIR}/baked)
file(MAKE_DIRECTORY ${baked_dir})
foreach(pair "standard.toml:baked_standard:4" "standard_specular.toml:baked_specular:3")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 scene_file)
  list(GET parts 1 baked_name)
  list(GET parts 2 baked_frames)
  add_custom_command(OUTPUT ${baked_dir}/${baked_name}.hpp
                     COMMAND glint-sim bake ${PROJECT_SOURCE_DIR}/sim/scenes/${scene_file} -o ${baked_dir}/${baked_name}.hpp
                             --frames ${baked_frames} --name ${baked_name}
                     DEPENDS glint-sim ${PROJECT_SOURCE_DIR}/sim/scenes/${scene_file}
                     COMMENT "Baking ${scene_file}")
  list(APPEND baked_headers ${baked_dir}/${baked_name}.hpp)
endforeach()
glint_test(test_baked ${baked_headers})
target_include_directories(test_baked PRIVATE ${baked_dir})
target_link_libraries(test_baked PRIVATE glint_render)
target_compile_definitions(test_baked PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")

glint_test(test_normals)
target_link_libraries(test_normals PRIVATE glint_scene)

# glint-sim render and bake on every bad scene file: exit code 2, the file named, nothing written.
file(GLOB bad_scenes ${CMAKE_CURRENT_SOURCE_DIR}/data/bad/*.toml)
foreach(scene IN LISTS bad_scenes)
  get_filename_component(name ${scene} NAME_WE)
  add_test(NAME cli.bad_scene.${name}
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:glint-sim> -DSCENE=${scene}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_${name}.png -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scene.cmake)
  add_test(NAME cli.bake_bad_scene.${name}
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:glint-sim> -DSCENE=${scene} -DMODE=bake
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_${name}.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scene.cmake)
endforeach()
add_test(NAME cli.missing_scene_file
         COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:glint-sim> -DSCENE=${CMAKE_CURRENT_SOURCE_DIR}/data/bad/does_not_exist.toml
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_missing.png -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scene.cmake)
target_link_libraries(test_images PRIVATE glint_render)
target_compile_definitions(test_images PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")
glint_test(test_scene_file)
target_link_libraries(test_scene_file PRIVATE glint_scene)
target_compile_definitions(test_scene_file PRIVATE GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# The frame checksum and the pixel formats, and the host's images in them.
foreach(t test_checksum test_pixel_format)
  glint_test(${t})
  target_link_libraries(${t} PRIVATE glint_render)
  target_compile_definitions(${t} PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")
endforeach()

# Every public header compiles on its own (and twice: include guards), with the project's warnings.
file(GLOB_RECURSE GLINT_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/firmware/include
     ${PROJECT_SOURCE_DIR}/firmware/include/glint/*.hpp)
set(header_sources)
foreach(h IN LISTS GLINT_HEADERS)
  string(MAKE_C_IDENTIFIER ${h} id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${h}\"\n#include \"${h}\"\n")
  list(APPEND header_sources ${src})
endforeach()
add_library(glint_headers_standalone OBJECT ${header_sources})
target_link_libraries(glint_headers_standalone PRIVATE glint::core)
glint_warnings(glint_headers_standalone)

if(TARGET glint_render)
  add_subdirectory(bench)
endif()

if(GLINT_CROSS_CHECK)
  add_subdirectory(cross)
  add_subdirectory(firmware)
  if(GLINT_QEMU_TESTS)
    add_subdirectory(qemu)
    add_subdirectory(mcu)
  endif()
endif()

# 1-bit dithering for monochrome panels (glint/panel/dither.hpp).
glint_test(test_dither)

# Panel drivers x emulators: round trips, rotations, partial updates, band streaming (the baked standard scene).
glint_test(test_panels ${baked_dir}/baked_standard.hpp)
target_include_directories(test_panels PRIVATE ${baked_dir})
target_link_libraries(test_panels PRIVATE glint_panel)
target_compile_definitions(test_panels PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")

# Panel emulators: hand-written byte streams per controller family.
glint_test(test_panel_emulator)
target_link_libraries(test_panel_emulator PRIVATE glint_panel_sim)

# glint-sim view, the live panel window, under Xvfb: its screenshot against the emulated glass.
add_subdirectory(view)

# The host transports against emulated devices (umockdev).
add_subdirectory(host)

# Stiff and extreme cases at the scene level (issue 8): one scene file per case in data/stability, both
# renderers, a verdict per case and a Markdown row per case and mode for the README.
glint_test(test_stability_scenes)
target_link_libraries(test_stability_scenes PRIVATE glint_render)
target_compile_definitions(test_stability_scenes PRIVATE GLINT_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/data/stability")

# Fuzzing (issue 8): the fuzz targets replay their corpora and regression inputs; a bounded libFuzzer run (clang).
add_subdirectory(fuzz)

# glint-sim report (issue 8): the Pareto function; the quick report run and its three files checked against each
# other (rows, bands, fronts, the QEMU counts joined from this build's mcu lines, exit code 2 for bad options).
glint_test(test_report)
target_include_directories(test_report PRIVATE ${PROJECT_SOURCE_DIR}/sim/tools)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME report.quick
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report/check_report.py --sim $<TARGET_FILE:glint-sim>
                 --scenes ${PROJECT_SOURCE_DIR}/sim/scenes --out ${CMAKE_CURRENT_BINARY_DIR}/report-quick --mcu-reports ${GLINT_REPORT_DIR})
set_tests_properties(report.quick PROPERTIES TIMEOUT 300)
# The accuracy guard: every example scene x mode no worse than tests/baseline/accuracy.csv.
glint_test(test_regression)
target_link_libraries(test_regression PRIVATE glint_render)
target_compile_definitions(test_regression PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes"
                                                   GLINT_BASELINE="${CMAKE_CURRENT_SOURCE_DIR}/baseline/accuracy.csv")
