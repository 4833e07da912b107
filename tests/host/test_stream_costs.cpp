// What streaming the turning sphere costs per frame on the spidev path: bytes and SPI_IOC_MESSAGE calls,
// full frames and partial updates at several window overheads (glint/panel/damage.hpp). The counts are
// exact (the bus's transfer seam counts the calls; no kernel); the README's streaming table is this test's
// report. The time these calls take is the benchmark's business (tests/bench/bench_stream.cpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "glint_host/lines.hpp"
#include "glint_host/spidev.hpp"
#include "glint_sim/panel.hpp"
#include "glint_sim/scene.hpp"
#include "support/report.hpp"

using namespace glint;

namespace {

struct Cost {
    double bytes = 0, calls = 0, dc_changes = 0;
};

// Frames 1..n of the sphere after frame 0, each sent as a full frame (partial = false) or an update.
Cost stream(const panel::PanelSpec& spec, const std::vector<sim::PanelFrame>& frames, bool partial, std::uint32_t overhead) {
    host::RecordingLines lines;
    host::SpidevOptions options;
    options.clock_hz = 62'500'000;
    options.max_transfer = 4096;  // spidev's default bufsiz
    std::uint64_t calls = 0;
    host::SpidevBus bus(lines, options, [&](const std::uint8_t*, std::size_t) { ++calls; return 0; });
    sim::init_panel(bus, spec, panel::Rotation::r0);
    std::vector<sim::PanelFrame> fs = frames;
    sim::send_frame(bus, fs[0]);
    bus.reset_counters();
    calls = 0;
    lines.changes.clear();
    for (std::size_t k = 1; k < fs.size(); ++k) {
        if (partial) sim::send_update(bus, fs[k - 1], fs[k], overhead); else sim::send_frame(bus, fs[k]);
    }
    const double n = static_cast<double>(fs.size() - 1);
    return {static_cast<double>(bus.counters().command_bytes + bus.counters().data_bytes) / n, static_cast<double>(calls) / n,
            static_cast<double>(lines.changes.size()) / n};
}

std::string fixed(double v, int decimals) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return b;
}

}  // namespace

TEST(StreamCosts, TurningSphereOnTheSpidevPath) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml");
    std::string md =
        "| panel | update | bytes per frame | SPI_IOC_MESSAGE calls per frame | D/C changes per frame | wire time at 62.5 MHz |\n"
        "|---|---|---:|---:|---:|---:|\n";
    for (const panel::PanelSpec* spec : {&panel::st7789_240x240, &panel::ssd1306_128x64}) {
        std::vector<sim::PanelFrame> frames;
        for (int f = 0; f <= 10; ++f) {
            sim::RenderOptions ro;
            ro.frame = f;
            frames.push_back(sim::render_for_panel(scene, *spec, {}, ro));
        }
        const Cost full = stream(*spec, frames, false, 0);
        // A full frame: its bytes in transfers of at most 4096, plus one per D/C change.
        EXPECT_GE(full.calls, full.bytes / 4096);
        struct Row {
            const char* label;
            Cost c;
        };
        std::vector<Row> rows = {{"full frame", full}};
        for (std::uint32_t overhead : {0u, 64u, 256u, 1024u}) {
            const Cost c = stream(*spec, frames, true, overhead);
            EXPECT_LT(c.bytes, full.bytes) << spec->name << " overhead " << overhead;
            rows.push_back({nullptr, c});
            rows.back().label = overhead == 0 ? "partial, windows cost their bytes" : overhead == 64 ? "partial, window overhead 64 B"
                                : overhead == 256 ? "partial, window overhead 256 B" : "partial, window overhead 1024 B";
        }
        // A larger window overhead never means more calls.
        for (std::size_t i = 2; i < rows.size(); ++i) EXPECT_LE(rows[i].c.calls, rows[i - 1].c.calls) << spec->name;
        for (const Row& r : rows)
            md += "| " + std::string(spec->name) + " | " + r.label + " | " + fixed(r.c.bytes, 0) + " | " + fixed(r.c.calls, 1) + " | " +
                  fixed(r.c.dc_changes, 1) + " | " + fixed(8e3 * r.c.bytes / 62.5e6, 2) + " ms |\n";
    }
    md.pop_back();
    glint::test::report("stream", md);
}
