# Firmware images built from baked scenes for Cortex-M0+ and Cortex-M3 (a cross build of this project with
# cmake/toolchain-arm-none-eabi.cmake), then checked: nothing of floating point, allocation, exceptions or
# stdio; nothing of a feature the scene does not use; and the size of glint's part (the size table).
include(ExternalProject)

set(baked_dir ${CMAKE_CURRENT_BINARY_DIR}/baked)
file(MAKE_DIRECTORY ${baked_dir})
set(scenes "")
set(baked_headers "")
foreach(scene firmware_minimal firmware_full)
  add_custom_command(OUTPUT ${baked_dir}/${scene}.hpp
                     COMMAND glint-sim bake ${PROJECT_SOURCE_DIR}/sim/scenes/${scene}.toml -o ${baked_dir}/${scene}.hpp --frames 4 --name ${scene}
                     DEPENDS glint-sim ${PROJECT_SOURCE_DIR}/sim/scenes/${scene}.toml
                     COMMENT "Baking ${scene}.toml for firmware")
  list(APPEND baked_headers ${baked_dir}/${scene}.hpp)
  list(APPEND scenes "${scene}=${baked_dir}/${scene}.hpp")
endforeach()
add_custom_target(firmware_baked ALL DEPENDS ${baked_headers})

find_program(GLINT_ARM_NM arm-none-eabi-nm REQUIRED)
# What the minimal scene (one directional light, flat, diffuse) must not contain.
set(minimal_absent "_data::table_" "PowerTable" "attenuation" "spot_factor" "correct_perspective" "reflect" "half_vector" "rasterize<3"
    "rasterize<0, true")
# ... and what the full scene (Phong, Phong specular with two exponents, point and spot lights, attenuation)
# must contain: the same names, so the check above is not vacuous.
set(full_present "_data::table_0" "_data::table_1" "_data::table_2" "PowerTable" "attenuation" "spot_factor" "reflect" "rasterize<0, true")
foreach(cpu cortex-m0plus cortex-m3)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${cpu})
  string(REPLACE ";" "|" scene_list "${scenes}")
  ExternalProject_Add(firmware_${cpu}
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${dir}
    LIST_SEPARATOR |
    CMAKE_ARGS --toolchain ${PROJECT_SOURCE_DIR}/cmake/toolchain-arm-none-eabi.cmake -DGLINT_CPU=${cpu} -DCMAKE_BUILD_TYPE=MinSizeRel
               -DGLINT_BAKED_SCENES=${scene_list}
    INSTALL_COMMAND ""
    BUILD_ALWAYS TRUE
    DEPENDS firmware_baked)
  foreach(scene firmware_minimal firmware_full)
    set(absent "")
    set(present "")
    if(scene STREQUAL "firmware_minimal")
      set(absent "${minimal_absent}")
    else()
      set(present "${full_present}")
    endif()
    add_test(NAME firmware.${cpu}.${scene}
             COMMAND ${CMAKE_COMMAND} -DELF=${dir}/firmware/image_${scene}.elf -DNM=${GLINT_ARM_NM} -DNAME=${cpu}.${scene}
                     "-DABSENT=${absent}" "-DPRESENT=${present}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_image.cmake)
    set_tests_properties(firmware.${cpu}.${scene} PROPERTIES ENVIRONMENT "GLINT_REPORT_DIR=${GLINT_REPORT_DIR}")
  endforeach()
endforeach()
