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

# Panel emulators: what a panel's glass shows, rebuilt from a driver's bytes (the simulator's Bus).
add_library(glint_panel_sim STATIC panel/emulator.cpp panel/dcs.cpp panel/ssd1351.cpp panel/ssd1306.cpp panel/ssd0323.cpp)
target_include_directories(glint_panel_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(glint_panel_sim PUBLIC glint::core)
glint_warnings(glint_panel_sim)

# A scene on a panel: rendered in the panel's format, sent through glint's driver, shown by the emulator.
add_library(glint_panel STATIC panel/glass.cpp panel/bus_record.cpp)
target_link_libraries(glint_panel PUBLIC glint_panel_sim glint_render)
glint_warnings(glint_panel)
target_link_libraries(glint-sim PRIVATE glint_panel)
target_sources(glint-sim PRIVATE tools/panel_gallery.cpp)

# glint-sim view: a live window showing a scene on an emulated panel (SDL2, software renderer).
find_package(SDL2 CONFIG REQUIRED)
target_sources(glint-sim PRIVATE tools/view.cpp)
target_link_libraries(glint-sim PRIVATE SDL2::SDL2)
target_sources(glint-sim PRIVATE tools/report.cpp)
