# tests/cross — the core compiled for Cortex-M, its object code checked (ctest -R '^cross\.').
#
# The host build cannot show what the core costs on the target, or whether it quietly needs a runtime the
# firmware does not have (soft-float, malloc, exceptions, libc). So the tests compile for the target with the
# firmware's flags and read the objects' undefined symbols (check_object.cmake). Nothing is linked and no
# toolchain file is needed: the cross compiler is only ever run by the test scripts, when the tests run.
#
#   cross.m0plus_Os, cross.m0plus_O2   core_instance.cpp for Cortex-M0+, the firmware's target
#   cross.m3_O2                        the same for Cortex-M3, for comparison (hardware divide, SMULL)
#   cross.checker_catches_float        the checker rejects float code, so the checks above can fail
#   cross.headers_standalone           each public header compiles on its own for the M0+
#
# Run `ctest -R '^cross\.' -V` to see each configuration's libgcc helpers and object size.

find_program(GLINT_ARM_CXX arm-none-eabi-g++)
if(NOT GLINT_ARM_CXX)
  message(FATAL_ERROR
    "GLINT_CROSS_CHECK is ON but arm-none-eabi-g++ was not found. Install the bare-metal ARM toolchain "
    "(Debian/Ubuntu: apt-get install gcc-arm-none-eabi) or configure with -DGLINT_CROSS_CHECK=OFF.")
endif()
# The binutils of the same toolchain: look next to the compiler first.
get_filename_component(glint_arm_bin "${GLINT_ARM_CXX}" DIRECTORY)
find_program(GLINT_ARM_NM arm-none-eabi-nm HINTS "${glint_arm_bin}")
find_program(GLINT_ARM_SIZE arm-none-eabi-size HINTS "${glint_arm_bin}")
# Optional, for the messages: who calls a forbidden symbol, and its demangled name.
find_program(GLINT_ARM_OBJDUMP arm-none-eabi-objdump HINTS "${glint_arm_bin}")
find_program(GLINT_ARM_CXXFILT arm-none-eabi-c++filt HINTS "${glint_arm_bin}")
if(NOT GLINT_ARM_NM OR NOT GLINT_ARM_SIZE)
  message(FATAL_ERROR
    "GLINT_CROSS_CHECK is ON but arm-none-eabi-nm or arm-none-eabi-size was not found next to ${GLINT_ARM_CXX}. "
    "Install gcc-arm-none-eabi (it brings binutils-arm-none-eabi) or configure with -DGLINT_CROSS_CHECK=OFF.")
endif()

# The firmware's compile flags, -mcpu and the optimisation level aside.
function(glint_cross_flags out cpu opt)
  set(${out}
      -std=c++20 -mcpu=${cpu} -mthumb -mfloat-abi=soft -ffreestanding -fno-exceptions -fno-rtti
      -fno-threadsafe-statics -ffunction-sections -fdata-sections -Wall -Wextra -Werror ${opt}
      PARENT_SCOPE)
endfunction()

# The extern "C" functions of core_instance.cpp: the checker requires them, so an empty object cannot pass.
set(glint_cross_entry_points
    glint_cross_illuminate_q2_30 glint_cross_illuminate_q2_14 glint_cross_attenuation glint_cross_power
    glint_cross_normalize_q2_30 glint_cross_normalize_q2_14 glint_cross_reflect glint_cross_half_vector
    glint_cross_direction_between)

# Writes the settings of one check to <name>.cmake in the build tree, for the scripts to include. A file (not
# -D arguments) keeps lists and paths intact and resolves glint::core's include directories at generate time.
function(glint_cross_config name cpu opt source required)
  glint_cross_flags(flags ${cpu} ${opt})
  file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/${name}.cmake" CONTENT
"set(NAME \"cross.${name}\")
set(CXX \"${GLINT_ARM_CXX}\")
set(NM \"${GLINT_ARM_NM}\")
set(SIZE \"${GLINT_ARM_SIZE}\")
set(OBJDUMP \"${GLINT_ARM_OBJDUMP}\")
set(CXXFILT \"${GLINT_ARM_CXXFILT}\")
set(FLAGS \"${flags}\")
set(INCLUDES \"$<TARGET_PROPERTY:glint::core,INTERFACE_INCLUDE_DIRECTORIES>\")
set(SOURCE \"${CMAKE_CURRENT_SOURCE_DIR}/${source}\")
set(OBJECT \"${CMAKE_CURRENT_BINARY_DIR}/${name}.o\")
set(REQUIRED \"${required}\")
set(WORKDIR \"${CMAKE_CURRENT_BINARY_DIR}/${name}\")
")
endfunction()

function(glint_cross_check name cpu opt)
  glint_cross_config(${name} ${cpu} ${opt} core_instance.cpp "${glint_cross_entry_points}")
  add_test(NAME cross.${name}
           COMMAND ${CMAKE_COMMAND} -DCONFIG=${CMAKE_CURRENT_BINARY_DIR}/${name}.cmake
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_object.cmake)
endfunction()

glint_cross_check(m0plus_Os cortex-m0plus -Os)
set_tests_properties(cross.m0plus_Os PROPERTIES ENVIRONMENT "GLINT_REPORT_DIR=${GLINT_REPORT_DIR}")
glint_cross_check(m0plus_O2 cortex-m0plus -O2)
set_tests_properties(cross.m0plus_O2 PROPERTIES ENVIRONMENT "GLINT_REPORT_DIR=${GLINT_REPORT_DIR}")
glint_cross_check(m3_O2 cortex-m3 -O2)
set_tests_properties(cross.m3_O2 PROPERTIES ENVIRONMENT "GLINT_REPORT_DIR=${GLINT_REPORT_DIR}")

glint_cross_config(checker_catches_float cortex-m0plus -Os float_use.cpp glint_cross_float_use)
add_test(NAME cross.checker_catches_float
         COMMAND ${CMAKE_COMMAND} -DCONFIG=${CMAKE_CURRENT_BINARY_DIR}/checker_catches_float.cmake
                 -DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/check_object.cmake "-DEXPECT=__aeabi_fmul __aeabi_fdiv"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_rejection.cmake)

glint_cross_config(headers_standalone cortex-m0plus -Os "" "")
add_test(NAME cross.headers_standalone
         COMMAND ${CMAKE_COMMAND} -DCONFIG=${CMAKE_CURRENT_BINARY_DIR}/headers_standalone.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/headers_standalone.cmake)
