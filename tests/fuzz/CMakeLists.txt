# Fuzzing (issue 8): libFuzzer targets for the scene loader, the OBJ loader and the fixed-point renderer.
# See README.md here for what each target checks and for the commands.
#
# In this build (g++, no libFuzzer) the targets are plain executables whose main() runs every input named:
# ctest replays the seed corpora and the saved regression inputs through them (fuzz.replay.*), under whatever
# sanitizers this build has. The fuzzing itself needs clang's libFuzzer: where clang++ links
# -fsanitize=fuzzer (checked below, once), fuzz.libfuzzer.build configures and builds tests/fuzz/libfuzzer
# with clang into ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer, and fuzz.libfuzzer.<target> runs each target for
# GLINT_FUZZ_SECONDS on a scratch copy of its seed corpus (bounded.cmake).
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_targets scene obj render)

foreach(target IN LISTS fuzz_targets)
  add_executable(fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
  glint_warnings(fuzz_${target})
  add_test(NAME fuzz.replay.${target} COMMAND fuzz_${target} ${fuzz_dir}/corpus/${target} ${fuzz_dir}/regressions/${target})
  set_tests_properties(fuzz.replay.${target} PROPERTIES TIMEOUT 300)  # a hang (an input read forever) fails
endforeach()
target_link_libraries(fuzz_scene PRIVATE glint_render)
target_compile_definitions(fuzz_scene PRIVATE GLINT_FUZZ_OBJ_DIR="${PROJECT_SOURCE_DIR}/tests/data/obj")
target_link_libraries(fuzz_obj PRIVATE glint_scene)
target_link_libraries(fuzz_render PRIVATE glint::core)

# The bounded libFuzzer run. Off by default in sanitizer builds (CMAKE_CXX_FLAGS with -fsanitize): the clang
# build brings its own sanitizers, so running it again there would only cost time.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(bounded_default OFF)
else()
  set(bounded_default ON)
endif()
option(GLINT_FUZZ_BOUNDED "Register the bounded libFuzzer tests (needs clang++ with -fsanitize=fuzzer)" ${bounded_default})
set(GLINT_FUZZ_SECONDS 20 CACHE STRING "Seconds of fuzzing per target in the bounded libFuzzer tests")
if(NOT GLINT_FUZZ_BOUNDED)
  return()
endif()

find_program(GLINT_FUZZ_CLANG NAMES clang++-14 clang++ DOC "clang++ for the libFuzzer build of the fuzz targets")
if(GLINT_FUZZ_CLANG AND NOT DEFINED CACHE{GLINT_FUZZ_LIBFUZZER_WORKS})
  # Does it compile, link and run a fuzz target with the sanitizers? (libclang-rt-14-dev brings libFuzzer.)
  set(check_dir ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer-check)
  file(WRITE ${check_dir}/check.cpp
       "#include <cstddef>\n#include <cstdint>\n"
       "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(COMMAND ${GLINT_FUZZ_CLANG} -std=c++20 -fsanitize=fuzzer,address,undefined check.cpp -o check
                  WORKING_DIRECTORY ${check_dir} RESULT_VARIABLE built OUTPUT_QUIET ERROR_QUIET)
  set(works OFF)
  if(built EQUAL 0)
    execute_process(COMMAND ${check_dir}/check -runs=10 WORKING_DIRECTORY ${check_dir} RESULT_VARIABLE ran
                    OUTPUT_QUIET ERROR_QUIET)
    if(ran EQUAL 0)
      set(works ON)
    endif()
  endif()
  set(GLINT_FUZZ_LIBFUZZER_WORKS ${works} CACHE INTERNAL "${GLINT_FUZZ_CLANG} links and runs -fsanitize=fuzzer")
endif()
if(NOT GLINT_FUZZ_LIBFUZZER_WORKS)
  message(STATUS "Fuzzing: no clang++ that links -fsanitize=fuzzer; the bounded libFuzzer tests are not registered")
  return()
endif()

set(libfuzzer_build ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer)
add_test(NAME fuzz.libfuzzer.build
         COMMAND ${CMAKE_COMMAND} -DMODE=build -DCLANG=${GLINT_FUZZ_CLANG} -DGENERATOR=${CMAKE_GENERATOR}
                 -DFUZZ_DIR=${fuzz_dir} -DBUILD_DIR=${libfuzzer_build} -P ${fuzz_dir}/bounded.cmake)
set_tests_properties(fuzz.libfuzzer.build PROPERTIES FIXTURES_SETUP glint_libfuzzer TIMEOUT 1800)
foreach(target IN LISTS fuzz_targets)
  add_test(NAME fuzz.libfuzzer.${target}
           COMMAND ${CMAKE_COMMAND} -DMODE=run -DTARGET=${target} -DSECONDS=${GLINT_FUZZ_SECONDS}
                   -DFUZZ_DIR=${fuzz_dir} -DBUILD_DIR=${libfuzzer_build} -P ${fuzz_dir}/bounded.cmake)
  math(EXPR timeout "${GLINT_FUZZ_SECONDS} * 2 + 120")
  set_tests_properties(fuzz.libfuzzer.${target} PROPERTIES FIXTURES_REQUIRED glint_libfuzzer TIMEOUT ${timeout})
endforeach()
