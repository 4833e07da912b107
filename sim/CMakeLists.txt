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
