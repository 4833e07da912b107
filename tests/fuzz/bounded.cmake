# tests/fuzz/bounded.cmake — ctest's bounded libFuzzer run (tests/fuzz/CMakeLists.txt registers it).
#
#   cmake -DMODE=build -DCLANG=clang++-14 [-DGENERATOR=...] -DFUZZ_DIR=tests/fuzz -DBUILD_DIR=dir -P bounded.cmake
#       configures tests/fuzz/libfuzzer with clang in BUILD_DIR (once) and builds the three targets.
#   cmake -DMODE=run -DTARGET=scene|obj|render -DSECONDS=20 -DFUZZ_DIR=tests/fuzz -DBUILD_DIR=dir -P bounded.cmake
#       runs fuzz_TARGET for SECONDS on a fresh scratch corpus seeded by tests/fuzz/corpus/TARGET and
#       tests/fuzz/regressions/TARGET (read only), and fails on anything libFuzzer reports: a crash, a
#       sanitizer report, a broken promise (the target aborts), a timeout (-timeout) or running out of memory
#       (-rss_limit_mb). The input is then left in BUILD_DIR/work/TARGET/artifacts.
cmake_minimum_required(VERSION 3.25)

if(MODE STREQUAL "build")
  if(NOT EXISTS ${BUILD_DIR}/CMakeCache.txt)
    set(generator)
    if(GENERATOR)
      set(generator -G ${GENERATOR})
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -S ${FUZZ_DIR}/libfuzzer -B ${BUILD_DIR} ${generator}
                            -DCMAKE_CXX_COMPILER=${CLANG} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      file(REMOVE ${BUILD_DIR}/CMakeCache.txt)  # configure again next time
      message(FATAL_ERROR "configuring the libFuzzer build in ${BUILD_DIR} failed")
    endif()
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --parallel 2 RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the libFuzzer targets in ${BUILD_DIR} failed")
  endif()
  return()
endif()

if(NOT MODE STREQUAL "run")
  message(FATAL_ERROR "bounded.cmake: MODE must be build or run")
endif()

set(work ${BUILD_DIR}/work/${TARGET})
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
set(dict)
if(EXISTS ${FUZZ_DIR}/${TARGET}.dict)
  set(dict -dict=${FUZZ_DIR}/${TARGET}.dict)
endif()
# A fixed seed: the same mutations in the same order every run, so the bounded run in the test command is
# repeatable (how far it gets still depends on the machine's speed); tests/fuzz/run.sh explores with random
# seeds. One input may take this long before it counts as a hang: generous, as the test command runs the fuzzers
# beside other tests on a loaded machine (under ASan a large input takes seconds), yet a hang still fails.
set(UNIT_TIMEOUT 60)
string(TIMESTAMP start "%s")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env UBSAN_OPTIONS=print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1
          ${BUILD_DIR}/fuzz_${TARGET} -max_total_time=${SECONDS} -seed=1 -rss_limit_mb=2048 -timeout=${UNIT_TIMEOUT} -print_final_stats=1
          -artifact_prefix=${work}/artifacts/ ${dict}
          ${work}/corpus ${FUZZ_DIR}/corpus/${TARGET} ${FUZZ_DIR}/regressions/${TARGET}
  WORKING_DIRECTORY ${work}
  RESULT_VARIABLE rc)
string(TIMESTAMP end "%s")
math(EXPR took "${end} - ${start}")
if(NOT rc EQUAL 0)
  file(GLOB found ${work}/artifacts/*)
  message(FATAL_ERROR
          "fuzz_${TARGET} found a problem (exit ${rc}) after ${took} s: ${found}\n"
          "Reproduce: ${BUILD_DIR}/fuzz_${TARGET} <input>; minimise: ${BUILD_DIR}/fuzz_${TARGET} -minimize_crash=1 "
          "-runs=10000 <input>; keep the result as a regression test under ${FUZZ_DIR}/regressions/${TARGET}/ "
          "(tests/fuzz/README.md).")
endif()
message(STATUS "fuzz_${TARGET}: nothing found in ${took} s")
