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
