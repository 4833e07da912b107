cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 DESCRIPTION "Fixed-point 3D shading for small displays" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GLINT_BUILD_TESTS "Build the test suite" ON)
option(GLINT_CROSS_CHECK "Compile the core for Cortex-M0+ and check its object code (needs arm-none-eabi-g++)" ON)
option(GLINT_QEMU_TESTS "With GLINT_CROSS_CHECK: run the board images in QEMU (needs qemu-system-arm and python3)" ON)

include(cmake/GlintWarnings.cmake)

add_subdirectory(firmware)
if(CMAKE_CROSSCOMPILING)  # a firmware build (cmake/toolchain-arm-none-eabi.cmake): the core and its images only
  return()
endif()
add_subdirectory(sim)
add_subdirectory(host)

if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
