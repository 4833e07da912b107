# Host benchmarks (Google Benchmark). Not timed tests: the ctest entry only proves the benchmark runs.
# The renderer they time and count is compiled into them (the core is headers) for speed, at -O3 whatever
# the build type (the MCU benchmark images likewise, firmware/apps).
find_package(benchmark REQUIRED)
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE glint_render benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")
glint_warnings(bench_render)
target_compile_options(bench_render PRIVATE -O3)
add_test(NAME bench.render_runs COMMAND bench_render --benchmark_min_time=0.001)

add_executable(count_render count_render.cpp)
target_link_libraries(count_render PRIVATE glint_render)
glint_warnings(count_render)
target_compile_options(count_render PRIVATE -O3)
add_test(NAME bench.count_render_runs COMMAND count_render ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml gouraud 2)

# Streaming: the per-frame work of glint-stream on the spidev path (the kernel's part replaced by a no-op).
add_executable(bench_stream bench_stream.cpp)
target_link_libraries(bench_stream PRIVATE glint_host_linux glint_panel benchmark::benchmark)
target_compile_definitions(bench_stream PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")
glint_warnings(bench_stream)
add_test(NAME bench.stream_runs COMMAND bench_stream --benchmark_min_time=0.001)

# The peer comparison (.ci/bench-peers, docs/peers.md): tgx drawing the standard scene, built only where a tgx
# source tree is given (it is not a Debian package: CI has none, and builds nothing of this).
set(GLINT_TGX_SOURCE "" CACHE PATH "tgx's src folder (github.com/vindar/tgx): builds bench_peer_tgx")
if(GLINT_TGX_SOURCE)
  if(NOT EXISTS ${GLINT_TGX_SOURCE}/tgx.h)
    message(FATAL_ERROR "GLINT_TGX_SOURCE=${GLINT_TGX_SOURCE}: no tgx.h there (give tgx's src folder)")
  endif()
  file(GLOB tgx_sources ${GLINT_TGX_SOURCE}/*.cpp)
  add_executable(bench_peer_tgx peers/bench_peer_tgx.cpp peers/tgx_scene.cpp ${tgx_sources})
  target_link_libraries(bench_peer_tgx PRIVATE glint_render benchmark::benchmark)
  target_compile_definitions(bench_peer_tgx PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")
  target_compile_options(bench_peer_tgx PRIVATE -O3)
  # tgx's headers only where tgx is compiled, and without glint's warnings (its code is not ours to fix).
  set_source_files_properties(peers/tgx_scene.cpp ${tgx_sources} PROPERTIES INCLUDE_DIRECTORIES ${GLINT_TGX_SOURCE} COMPILE_OPTIONS -w)
endif()
