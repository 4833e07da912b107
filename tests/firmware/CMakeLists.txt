# Firmware images built from baked scenes for Cortex-M0+ and Cortex-M3 (a cross build of this project with
# cmake/toolchain-arm-none-eabi.cmake), then checked: nothing of floating point, allocation, exceptions or
# stdio; nothing of a feature the scene does not use; and the size of glint's part (the size table).
include(ExternalProject)

set(baked_dir ${CMAKE_CURRENT_BINARY_DIR}/baked)
file(MAKE_DIRECTORY ${baked_dir})
set(scenes "")
set(baked_headers "")
# Variants of the full scene, each with one feature removed: the image loses that feature's code and data.
set(variants firmware_full_no_spot firmware_full_no_specular firmware_full_no_attenuation)
# (The minimal image without face clusters: the smallest, each back face tested on its own.)
set(bake_flags_firmware_minimal --no-clusters)
foreach(scene firmware_minimal firmware_full ${variants})
  add_custom_command(OUTPUT ${baked_dir}/${scene}.hpp
                     COMMAND glint-sim bake ${PROJECT_SOURCE_DIR}/sim/scenes/${scene}.toml -o ${baked_dir}/${scene}.hpp --frames 4 --name ${scene}
                             ${bake_flags_${scene}}
                     DEPENDS glint-sim ${PROJECT_SOURCE_DIR}/sim/scenes/${scene}.toml
                     COMMENT "Baking ${scene}.toml for firmware")
  list(APPEND baked_headers ${baked_dir}/${scene}.hpp)
  list(APPEND scenes "${scene}=${baked_dir}/${scene}.hpp")
endforeach()
add_custom_target(firmware_baked ALL DEPENDS ${baked_headers})

find_program(GLINT_ARM_NM arm-none-eabi-nm REQUIRED)
# What the minimal scene (one directional light, flat, diffuse) must not contain.
# Nor any normalisation (its normals stay unit in every pose, Features::normalize_normals) or the root's table.
set(minimal_absent "_data::table_n" "glint::attenuation\\(" "glint::detail::spot_factor" "correct_perspective" "glint::reflect"
    "glint::clip_triangle" "glint::half_vector" "rasterize_in<3" "glint::detail::blend_geometry" "normalize_raw" "rsqrt")
# ... and what the full scene (Phong, Phong specular with n = 32 and 100, point and spot lights with a cos^12
# falloff, attenuation) must contain: the same names, so the check above is not vacuous.
set(full_present "_data::table_n32" "_data::table_n100" "_data::table_n12" "glint::attenuation\\(" "glint::detail::spot_factor"
    "glint::reflect" "glint::detail::blend_geometry" "normalize_raw" "rsqrt")

# Asserted sizes of glint's code (.text), the issue's targets: the full scene within 12 KB, the minimal one
# within 2 KB (the image's main counted as glint's code, since the renderer may be inlined into it).
set(max_code_firmware_minimal 2048)
set(max_code_firmware_full 12288)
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
                     "-DABSENT=${absent}" "-DPRESENT=${present}" -DMAX_CODE=${max_code_${scene}}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_image.cmake)
    set_tests_properties(firmware.${cpu}.${scene} PROPERTIES ENVIRONMENT "GLINT_REPORT_DIR=${GLINT_REPORT_DIR}")
  endforeach()
  # One feature removed at a time: its symbols go, the others stay.
  set(removed_firmware_full_no_spot "glint::detail::spot_factor" "_data::table_n12")
  set(kept_firmware_full_no_spot "_data::table_n32" "_data::table_n100" "glint::attenuation\\(" "glint::reflect")
  set(removed_firmware_full_no_specular "_data::table_n32" "_data::table_n100" "glint::reflect")
  set(kept_firmware_full_no_specular "_data::table_n12" "glint::attenuation\\(" "glint::detail::spot_factor")
  set(removed_firmware_full_no_attenuation "glint::attenuation\\(")
  set(kept_firmware_full_no_attenuation "glint::detail::spot_factor" "glint::reflect" "_data::table_n32")
  foreach(scene ${variants})
    add_test(NAME firmware.${cpu}.${scene}
             COMMAND ${CMAKE_COMMAND} -DELF=${dir}/firmware/image_${scene}.elf -DNM=${GLINT_ARM_NM} -DNAME=${cpu}.${scene}
                     "-DABSENT=${removed_${scene}}" "-DPRESENT=${kept_${scene}}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_image.cmake)
  endforeach()
endforeach()
