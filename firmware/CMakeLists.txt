# The freestanding fixed-point core: header-only, no dependencies.
add_library(glint_core INTERFACE)
add_library(glint::core ALIAS glint_core)
target_include_directories(glint_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(glint_core INTERFACE cxx_std_20)
