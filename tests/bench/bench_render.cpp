// Host benchmark of the renderer on the standard scene (sim/scenes/standard.toml): 240 x 240 RGB565 with a
// 16-bit depth buffer, the 1984-triangle sphere turning 2 degrees per frame, buffers cleared every frame.
// Flat, Gouraud (standard.toml) and Phong with specular n = 32 (standard_specular.toml).
//
//   build/default/tests/bench/bench_render [--benchmark_filter=...]
//
// Each iteration draws the next frame of the turntable. The scene is prepared once per frame in advance
// (the per-frame transforms, as firmware would have them baked or computed); the timed part is exactly what
// firmware does per frame: clear, transform, clip, rasterize, shade, store pixels. Each mode twice: with every
// feature compiled in (the run-time path of the host tools) and specialised to the scene's features.
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "../../sim/render/prepare.hpp"
#include "glint/pixel_format.hpp"
#include "glint/render.hpp"
#include "glint_sim/scene.hpp"

namespace {

using namespace glint;

// The features the standard scenes use, as `glint-sim bake` derives them (but keeping the z-buffer the
// benchmark defines): the same renderer specialised at compile time, as firmware gets it.
constexpr Features standard_features{.point_lights = false, .spot_lights = false, .attenuation = false, .phong_specular = false,
                                     .blinn_specular = false, .flat = true, .gouraud = true, .phong = false, .depth_test = true,
                                     .perspective_correct = false, .clipping = false, .wide_triangles = false};
constexpr Features specular_features{.point_lights = false, .spot_lights = false, .attenuation = false, .phong_specular = true,
                                     .blinn_specular = false, .flat = false, .gouraud = false, .phong = true, .depth_test = true,
                                     .perspective_correct = false, .clipping = false, .wide_triangles = false};

template <Features F = all_features>
void render_standard(benchmark::State& state, const char* file, sim::Shading shading) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + file);
    constexpr int frames = 180;  // one full turn
    std::vector<sim::detail::PreparedScene> prepared;
    for (int f = 0; f < frames; ++f) {
        sim::RenderOptions opt;
        opt.shading = shading;
        opt.frame = f;
        prepared.push_back(sim::detail::prepare(scene, opt));
    }
    const int w = scene.width, h = scene.height;
    std::vector<std::uint8_t> frame(static_cast<std::size_t>(w * h * Rgb565::bytes));
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(w * h));
    std::vector<VertexScratch> scratch(prepared[0].objects[0].positions.size());
    int f = 0;
    std::uint64_t pixels = 0;
    for (auto _ : state) {
        const sim::detail::PreparedScene& ps = prepared[static_cast<std::size_t>(f)];
        f = (f + 1) % frames;
        std::memset(frame.data(), 0, frame.size());
        std::fill(depth.begin(), depth.end(), std::uint16_t{0xFFFF});
        render<F>(ps.objects[0].render_object_for<Rgb565>(), ps.projection, ps.lights, RenderTarget<Rgb565>{{frame.data(), w, h, w * Rgb565::bytes}, depth.data()}, scratch.data());
        benchmark::DoNotOptimize(frame.data());
        benchmark::ClobberMemory();
    }
    for (std::uint16_t z : depth) pixels += z != 0xFFFF;
    state.counters["pixels"] = static_cast<double>(pixels);
}

void render_specialised(benchmark::State& state, const char* file, sim::Shading shading) {
    if (shading == sim::Shading::phong) render_standard<specular_features>(state, file, shading);
    else render_standard<standard_features>(state, file, shading);
}
#if defined(GLINT_SPAN_AVX512)
// The same with the colour ramp's rows in SSE2 even where the CPU has AVX-512 (span_sse2.hpp): the two walks
// compared on one machine. Skipped where the CPU has no AVX-512 (the standard cases are then SSE2 already).
void render_sse2(benchmark::State& state, const char* file, sim::Shading shading) {
    if (!glint::detail::avx512_spans()) {
        state.SkipWithError("no AVX-512 on this CPU: the standard cases take SSE2");
        return;
    }
    glint::detail::avx512_spans_allowed = false;
    render_standard(state, file, shading);
    glint::detail::avx512_spans_allowed = true;
}
#endif

}  // namespace

BENCHMARK_CAPTURE(render_standard, flat, "standard.toml", glint::sim::Shading::flat)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render_standard, gouraud, "standard.toml", glint::sim::Shading::gouraud)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render_standard, phong_specular_n32, "standard_specular.toml", glint::sim::Shading::phong)->Unit(benchmark::kMillisecond);
// Specialised to the scene's features (what a baked scene compiles to).
BENCHMARK_CAPTURE(render_specialised, flat, "standard.toml", glint::sim::Shading::flat)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render_specialised, gouraud, "standard.toml", glint::sim::Shading::gouraud)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render_specialised, phong_specular_n32, "standard_specular.toml", glint::sim::Shading::phong)->Unit(benchmark::kMillisecond);
#if defined(GLINT_SPAN_AVX512)
BENCHMARK_CAPTURE(render_sse2, flat, "standard.toml", glint::sim::Shading::flat)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render_sse2, gouraud, "standard.toml", glint::sim::Shading::gouraud)->Unit(benchmark::kMillisecond);
#endif

BENCHMARK_MAIN();
