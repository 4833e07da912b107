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

if(GLINT_CROSS_CHECK)
  add_subdirectory(cross)
endif()
