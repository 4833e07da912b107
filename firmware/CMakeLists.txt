# The freestanding fixed-point core: header-only, no dependencies.
add_library(glint_core INTERFACE)
add_library(glint::core ALIAS glint_core)
target_include_directories(glint_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(glint_core INTERFACE cxx_std_20)

if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()

# Board images (firmware/boards/: startup, memory maps, peripherals) and the applications built on them.
add_subdirectory(boards)
add_subdirectory(apps)

# Cross builds (cmake/toolchain-arm-none-eabi.cmake): one image per baked scene. GLINT_BAKED_SCENES is a
# list of name=header pairs; each header was written by `glint-sim bake --name <name>`.
set(GLINT_BAKED_SCENES "" CACHE STRING "baked scenes to build images of: name=/path/to/header.hpp;...")
foreach(entry IN LISTS GLINT_BAKED_SCENES)
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 header)
  add_executable(image_${name} images/image.cpp boards/common/support.cpp)
  set_target_properties(image_${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(image_${name} PRIVATE glint::core gcc)
  target_compile_definitions(image_${name} PRIVATE GLINT_SCENE_HEADER="${header}" GLINT_SCENE=${name})
  target_compile_options(image_${name} PRIVATE -Os -Wall -Wextra -Werror)
  set_source_files_properties(boards/common/support.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-loop-distribute-patterns")
  target_link_options(image_${name} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/images/image.ld -Wl,-Map=image_${name}.map)
  set_target_properties(image_${name} PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/images/image.ld)
endforeach()
