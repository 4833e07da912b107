// Host benchmark of streaming (glint-stream's per-frame work, issue 7): the turning sphere of the standard
// scene on a 240 x 240 ST7789, rendered in advance, sent through the panel driver into the spidev bus with
// its transfer replaced by a no-op (the bus's test seam: everything of glint's runs, the kernel's SPI driver
// does not). Full frames and partial updates.
//
//   build/default/tests/bench/bench_stream [--benchmark_filter=...]
//
// Counters per frame: bytes, SPI_IOC_MESSAGE calls, the bytes' wire time at 62.5 MHz, and bus_share: the
// wire time over wire time plus the tool's own time (what a frame costs outside the transfer), the figure
// the goal (>= 95 % at 62.5 MHz) is about. Rendering is not included: glint-stream renders on another thread.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include "glint_host/lines.hpp"
#include "glint_host/spidev.hpp"
#include "glint_sim/panel.hpp"
#include "glint_sim/scene.hpp"

namespace {

using namespace glint;
constexpr double spi_hz = 62.5e6;

std::vector<sim::PanelFrame> frames() {
    static const std::vector<sim::PanelFrame> cache = [] {
        const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml");
        std::vector<sim::PanelFrame> out;
        for (int f = 0; f < 30; ++f) {
            sim::RenderOptions ro;
            ro.frame = f;
            out.push_back(sim::render_for_panel(scene, panel::st7789_240x240, {}, ro));
        }
        return out;
    }();
    return cache;
}

void stream(benchmark::State& state, bool partial, std::uint32_t window_overhead = 0) {
    std::vector<sim::PanelFrame> fs = frames();
    host::RecordingLines lines;
    host::SpidevOptions options;
    options.clock_hz = static_cast<std::uint32_t>(spi_hz);
    options.max_transfer = 4096;  // spidev's default bufsiz
    std::uint64_t calls = 0;
    host::SpidevBus bus(lines, options, [&](const std::uint8_t*, std::size_t) { ++calls; return 0; });
    sim::init_panel(bus, panel::st7789_240x240, panel::Rotation::r0);
    std::uint64_t bytes = 0, frames_sent = 0;
    calls = 0;
    std::chrono::duration<double> tool{0};
    std::size_t k = 1;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        bus.reset_counters();
        if (partial) sim::send_update(bus, fs[k - 1], fs[k], window_overhead); else sim::send_frame(bus, fs[k]);
        tool += std::chrono::steady_clock::now() - t0;
        bytes += bus.counters().command_bytes + bus.counters().data_bytes;
        ++frames_sent;
        k = k + 1 < fs.size() ? k + 1 : 1;
        lines.changes.clear();
    }
    const double n = static_cast<double>(frames_sent);
    const double wire = 8.0 * static_cast<double>(bytes) / spi_hz / n;  // seconds per frame on the wire
    const double own = tool.count() / n;
    state.counters["bytes"] = static_cast<double>(bytes) / n;
    state.counters["ioctls"] = static_cast<double>(calls) / n;
    state.counters["wire_ms"] = 1e3 * wire;
    state.counters["tool_ms"] = 1e3 * own;
    state.counters["bus_share_pct"] = 100.0 * wire / (wire + own);
}

void BM_spidev_full_frame(benchmark::State& state) { stream(state, false); }
void BM_spidev_partial_update(benchmark::State& state) { stream(state, true, static_cast<std::uint32_t>(state.range(0))); }
BENCHMARK(BM_spidev_full_frame)->Unit(benchmark::kMillisecond);
// The argument: the window overhead given to the partial update (glint/panel/damage.hpp), in bytes.
BENCHMARK(BM_spidev_partial_update)->Arg(0)->Arg(64)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
