# Host side: the double-precision judge, accuracy measurements, and the tools built on them.
add_library(glint_reference STATIC reference/reference.cpp)
target_include_directories(glint_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
glint_warnings(glint_reference)

add_library(glint_accuracy STATIC accuracy/accuracy.cpp)
target_link_libraries(glint_accuracy PUBLIC glint_reference glint::core)
glint_warnings(glint_accuracy)

find_package(CLI11 CONFIG REQUIRED)
add_executable(glint-accuracy tools/glint_accuracy.cpp)
target_link_libraries(glint-accuracy PRIVATE glint_accuracy CLI11::CLI11)
glint_warnings(glint-accuracy)

# Scenes: the TOML scene format, built-in primitives (the teapot's patches read from an Open Inventor file),
# Wavefront OBJ meshes.
find_package(tomlplusplus CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
add_library(glint_scene STATIC scene/scene_loader.cpp scene/primitives.cpp scene/teapot.cpp scene/inventor.cpp
                               scene/obj.cpp)
target_include_directories(glint_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(glint_scene PRIVATE tomlplusplus::tomlplusplus tinyobjloader::tinyobjloader)
glint_warnings(glint_scene)

# Rendering on the host: the fixed-point core and the double reference, comparison, PNG.
find_package(PNG REQUIRED)
add_library(glint_render STATIC render/prepare.cpp render/fixed.cpp render/reference.cpp render/image.cpp render/bake.cpp)
target_include_directories(glint_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(glint_render PUBLIC glint_accuracy glint_scene glint::core PRIVATE PNG::PNG)
glint_warnings(glint_render)

add_executable(glint-sim tools/glint_sim.cpp)
target_link_libraries(glint-sim PRIVATE glint_render CLI11::CLI11 tomlplusplus::tomlplusplus)
glint_warnings(glint-sim)
