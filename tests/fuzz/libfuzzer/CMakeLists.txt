# tests/fuzz/libfuzzer — the fuzz targets as libFuzzer binaries: a project of its own, configured with clang
# (g++ has no libFuzzer) by tests/fuzz/bounded.cmake (ctest's bounded run) or tests/fuzz/run.sh (longer runs):
#
#   cmake -S tests/fuzz/libfuzzer -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build/fuzz
#
# Everything, glint's sources included, is compiled here with clang, libFuzzer's coverage instrumentation and
# AddressSanitizer + UndefinedBehaviorSanitizer (no recovery: the first report is a crash), and the project's
# warnings (glint_warnings()).
cmake_minimum_required(VERSION 3.25)
project(glint_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH GLINT_FUZZ_DIR)  # tests/fuzz
cmake_path(GET GLINT_FUZZ_DIR PARENT_PATH tests_dir)
cmake_path(GET tests_dir PARENT_PATH GLINT_ROOT)
include(${GLINT_ROOT}/cmake/GlintWarnings.cmake)

# The parsers: tinyobjloader is compiled in from its header (the same code as Debian's libtinyobjloader.so,
# float build), so libFuzzer sees its coverage and the sanitizers its memory accesses. toml++ is linked from
# Debian's libtomlplusplus.so, as glint_scene is, by default: compiled in (header-only), it reports two known
# toml++ 3.3.0 bugs at once, which the shipped library survives (README.md, "Found").
option(GLINT_FUZZ_TINYOBJ_SOURCE "Compile tinyobjloader into the targets (OFF: link Debian's libtinyobjloader.so)" ON)
option(GLINT_FUZZ_TOML_HEADER_ONLY "Compile toml++ into the targets, header-only, with its assertions (OFF: link Debian's libtomlplusplus.so)" OFF)

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-gline-tables-only -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link ${sanitizers})
add_link_options(${sanitizers})

find_package(tomlplusplus CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(PNG REQUIRED)

add_library(fuzz_core INTERFACE)
target_include_directories(fuzz_core INTERFACE ${GLINT_ROOT}/firmware/include)

# glint_scene (sim/CMakeLists.txt), from the same sources.
add_library(fuzz_glint_scene STATIC
            ${GLINT_ROOT}/sim/scene/scene_loader.cpp ${GLINT_ROOT}/sim/scene/primitives.cpp ${GLINT_ROOT}/sim/scene/teapot.cpp
            ${GLINT_ROOT}/sim/scene/inventor.cpp ${GLINT_ROOT}/sim/scene/obj.cpp)
target_include_directories(fuzz_glint_scene PUBLIC ${GLINT_ROOT}/sim/include)
glint_warnings(fuzz_glint_scene)
if(GLINT_FUZZ_TOML_HEADER_ONLY)
  get_target_property(toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(fuzz_glint_scene SYSTEM PRIVATE ${toml_include})
  target_compile_definitions(fuzz_glint_scene PRIVATE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(fuzz_glint_scene PRIVATE tomlplusplus::tomlplusplus)
endif()
if(GLINT_FUZZ_TINYOBJ_SOURCE)
  # tinyobjloader's implementation, third-party code: without the project's warnings.
  get_target_property(tinyobj_include tinyobjloader::tinyobjloader INTERFACE_INCLUDE_DIRECTORIES)
  add_library(fuzz_tinyobjloader STATIC tinyobjloader.cpp)
  target_include_directories(fuzz_tinyobjloader SYSTEM PUBLIC ${tinyobj_include})
  target_link_libraries(fuzz_glint_scene PRIVATE fuzz_tinyobjloader)
else()
  target_link_libraries(fuzz_glint_scene PRIVATE tinyobjloader::tinyobjloader)
endif()

# glint_render with what it needs of glint_reference (sim/CMakeLists.txt); bake.cpp is not needed.
add_library(fuzz_glint_render STATIC
            ${GLINT_ROOT}/sim/render/prepare.cpp ${GLINT_ROOT}/sim/render/fixed.cpp ${GLINT_ROOT}/sim/render/reference.cpp
            ${GLINT_ROOT}/sim/render/image.cpp ${GLINT_ROOT}/sim/reference/reference.cpp)
target_link_libraries(fuzz_glint_render PUBLIC fuzz_glint_scene fuzz_core PRIVATE PNG::PNG)
glint_warnings(fuzz_glint_render)

foreach(target scene obj render)
  add_executable(fuzz_${target} ${GLINT_FUZZ_DIR}/fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  glint_warnings(fuzz_${target})
endforeach()
target_link_libraries(fuzz_scene PRIVATE fuzz_glint_render)
target_compile_definitions(fuzz_scene PRIVATE GLINT_FUZZ_OBJ_DIR="${GLINT_ROOT}/tests/data/obj")
target_link_libraries(fuzz_obj PRIVATE fuzz_glint_scene)
target_link_libraries(fuzz_render PRIVATE fuzz_core)
