// glint-stream: a scene, turning, streamed to a real panel — over Linux spidev with libgpiod control lines,
// an FT232H USB-to-SPI bridge, or a GUD USB display — or into the simulator's panel emulator.
//
// Each frame is rendered in the panel's format (glint_sim/panel.hpp) on a second thread while the previous
// one is on the bus, then only what changed since the last frame is sent (glint/panel/damage.hpp; --full sends whole frames). Once a second, and at the end, it
// prints frames per second, bytes per frame, and the bus's share of the frame time: the bytes' wire time at
// the SPI clock against the wall time, and the tool's own time outside the transfers.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "glint/panel/damage.hpp"
#include "glint_host/bus.hpp"
#include "glint_host/ft232h.hpp"
#include "glint_host/gpiod_lines.hpp"
#include "glint_host/gud.hpp"
#include "glint_host/spidev.hpp"
#include "glint_sim/panel.hpp"
#include "glint_sim/panel_emulator.hpp"
#include "glint_sim/scene.hpp"

namespace {

using namespace glint;
using Clock = std::chrono::steady_clock;

std::atomic<bool> stop{false};
void on_signal(int) { stop = true; }

// The simulator's emulator as a transport, for trying the tool without hardware. It takes as long as a
// synchronous SPI bus at clock_hz would: the bytes' wire time is slept off (in wait(), or once a millisecond
// is owed), and counted as time inside transfers.
class EmulatorBus : public host::HostBus {
public:
    EmulatorBus(const panel::PanelSpec& spec, std::uint32_t hz) : emu_(sim::PanelEmulator::make(spec)), hz_(hz) {}
    void write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) override {
        const auto t0 = Clock::now();
        emu_->write(dc, bytes, n);
        (dc == panel::Dc::command ? counters_.command_bytes : counters_.data_bytes) += n;
        ++counters_.calls;
        owed_ += std::chrono::duration<double>(8.0 * static_cast<double>(n) / hz_);
        if (owed_ > std::chrono::milliseconds(1)) settle();
        counters_.in_transfer += Clock::now() - t0;
    }
    void wait() override {
        const auto t0 = Clock::now();
        settle();
        counters_.in_transfer += Clock::now() - t0;
    }
    void set_reset(bool asserted) override { emu_->set_reset(asserted); }
    void delay_ms(std::uint32_t ms) override { emu_->delay_ms(ms); }
    std::uint32_t clock_hz() const override { return hz_; }

private:
    void settle() {
        std::this_thread::sleep_until(start_ + std::chrono::duration_cast<Clock::duration>(owed_));
        start_ = Clock::now();
        owed_ = {};
    }
    std::unique_ptr<sim::PanelEmulator> emu_;
    std::uint32_t hz_;
    Clock::time_point start_ = Clock::now();
    std::chrono::duration<double> owed_{0};
};

// A GUD display as the "driver" damage.hpp's partial updates talk to: a window is a SET_BUFFER request
// (25 bytes) and the pixels are RGB565 (little-endian on this wire; the byte count is what matters here).
struct GudSink {
    host::GudDisplay& gud;
    static constexpr panel::Wire wire = panel::Wire::rgb565;
    static constexpr int window_bytes = 25;
    int width() const { return gud.width(); }
    int height() const { return gud.height(); }
    int align_x() const { return gud.format() == host::GudFormat::r1 ? 8 : 1; }
    int align_y() const { return 1; }
    template <typename Bus>
    void write(Bus&, const FrameView<Rgb565>& frame, int, const panel::Rect& r) const { gud.flush(r, frame.pixels); }
};
struct NoBus {};

struct Options {
    std::string scene, transport = "spidev", panel, shading, dither = "diffusion";
    int rotation = 0;
    // spidev + gpiod
    std::string device = "/dev/spidev0.0", gpiochip = "gpiochip0";
    unsigned dc = 25;
    int reset = 27, backlight = -1;
    std::uint32_t spi_hz = 32'000'000;
    int spi_mode = 0;
    std::size_t max_transfer = 0;
    // USB
    std::string usb_at;
    std::string usb_id;
    int dc_pin = 4, reset_pin = 5, backlight_pin = 6;
    // streaming
    int frames = 0;  // 0: until interrupted
    double fps_limit = 0;
    bool full = false;
    int window_overhead = -1;  // bytes; -1: estimated from the bus's own cost per call
    int reconnect_s = 10;
};

struct Totals {
    std::uint64_t frames = 0, bytes = 0, full_bytes = 0, calls = 0;
    Clock::duration wall{}, in_transfer{}, render{};  // render: time spent waiting for the render thread
};

void print(const char* label, const Totals& t, std::uint32_t hz) {
    if (t.frames == 0) return;
    const double wall = std::chrono::duration<double>(t.wall).count();
    const double xfer = std::chrono::duration<double>(t.in_transfer).count();
    const double n = static_cast<double>(t.frames);
    const double bytes = static_cast<double>(t.bytes) / n;
    std::printf("%s %llu frames: %.1f frames/s, %.0f bytes/frame (a full frame: %.0f), %.1f calls/frame", label,
                static_cast<unsigned long long>(t.frames), n / wall, bytes, static_cast<double>(t.full_bytes) / n,
                static_cast<double>(t.calls) / n);
    if (hz > 0) {
        const double wire = 8.0 * static_cast<double>(t.bytes) / hz;  // seconds the bytes need on the wire
        std::printf(", bus limit %.1f frames/s at %.2f MHz, wire time %.0f %% of the wall time, outside transfers %.2f ms/frame",
                    n / wire, hz / 1e6, 100.0 * wire / wall, 1e3 * (wall - xfer) / n);
    }
    std::printf(", waiting for the renderer %.2f ms/frame", 1e3 * std::chrono::duration<double>(t.render).count() / n);
    std::printf("\n");
    std::fflush(stdout);
}

int run(const Options& o) {
    const sim::Scene scene = sim::load_scene(o.scene);
    sim::RenderOptions ro;
    if (o.shading == "flat") ro.shading = sim::Shading::flat;
    if (o.shading == "gouraud") ro.shading = sim::Shading::gouraud;
    if (o.shading == "phong") ro.shading = sim::Shading::phong;
    sim::PanelOptions po;
    po.rotation = static_cast<panel::Rotation>(o.rotation / 90);
    po.dither = o.dither == "threshold" ? panel::Dither::threshold : o.dither == "bayer" ? panel::Dither::bayer : panel::Dither::diffusion;

    std::unique_ptr<host::GpiodLines> lines;
    std::unique_ptr<host::HostBus> bus;
    std::unique_ptr<host::GudDisplay> gud;
    const panel::PanelSpec* spec = nullptr;
    if (o.transport != "gud") {
        spec = sim::find_panel(o.panel);
        if (spec == nullptr) {
            std::string names;
            for (const std::string& n : sim::panel_names()) names += " " + n;
            std::fprintf(stderr, "glint-stream: unknown panel \"%s\" (panels:%s)\n", o.panel.c_str(), names.c_str());
            return 2;
        }
    }
    const auto open = [&] {
        if (o.transport == "spidev") {
            host::GpiodOptions g;
            g.chip = o.gpiochip;
            g.dc = o.dc;
            if (o.reset >= 0) g.reset = static_cast<unsigned>(o.reset); else g.reset.reset();
            if (o.backlight >= 0) g.backlight = static_cast<unsigned>(o.backlight);
            lines = std::make_unique<host::GpiodLines>(g);
            host::SpidevOptions s;
            s.device = o.device;
            s.clock_hz = o.spi_hz;
            s.mode = static_cast<std::uint8_t>(o.spi_mode);
            s.max_transfer = o.max_transfer;
            bus = std::make_unique<host::SpidevBus>(*lines, s);
        } else if (o.transport == "ft232h") {
            host::Ft232hOptions f;
            f.where = o.usb_at;
            f.clock_hz = o.spi_hz;
            f.dc_pin = o.dc_pin;
            f.reset_pin = o.reset_pin;
            f.backlight_pin = o.backlight_pin;
            bus = std::make_unique<host::Ft232hBus>(f);
        } else if (o.transport == "emulator") {
            bus = std::make_unique<EmulatorBus>(*spec, o.spi_hz);
        } else {
            host::GudOptions g;
            g.where = o.usb_at;
            if (spec != nullptr) {
                const panel::Orientation orient = panel::Orientation::of(*spec, po.rotation);
                g.width = orient.width;
                g.height = orient.height;
            }
            gud = std::make_unique<host::GudDisplay>(g);
        }
        if (bus) sim::init_panel(*bus, *spec, po.rotation);
    };
    open();

    // GUD: the device's size, RGB565 frames; the panel spec only chose the size.
    sim::Scene gud_scene = scene;
    if (gud) {
        gud_scene.width = gud->width();
        gud_scene.height = gud->height();
        gud_scene.format = sim::PixelFormat::rgb565;
        std::printf("glint-stream: %s, %dx%d\n", gud->name().c_str(), gud->width(), gud->height());
    }
    const auto render = [&](int f) {
        sim::RenderOptions r = ro;
        r.frame = f;
        if (!gud) return sim::render_for_panel(scene, *spec, po, r);
        sim::Image img = sim::render_fixed(gud_scene, r);
        sim::PanelFrame pf;
        pf.width = gud_scene.width;
        pf.height = gud_scene.height;
        pf.bytes = 2;
        pf.pixels = std::move(img.stored);
        return pf;
    };

    const std::uint32_t hz = bus ? bus->clock_hz() : 0;
    // What a window costs beyond its bytes (glint/panel/damage.hpp): each run of one D/C level is a transfer
    // of its own (six per window where parameters go with D/C high, two where they go low), and a transfer
    // costs what the bus's calls during init cost on average, in bytes of wire time.
    std::uint32_t window_overhead = o.window_overhead >= 0 ? static_cast<std::uint32_t>(o.window_overhead) : 0;
    if (bus && o.window_overhead < 0 && bus->counters().calls > 0 && hz > 0) {
        const double per_call = std::chrono::duration<double>(bus->counters().in_transfer).count() / static_cast<double>(bus->counters().calls);
        const bool params_high = spec->controller == panel::Controller::mipi_dcs || spec->controller == panel::Controller::ssd1351;
        window_overhead = static_cast<std::uint32_t>(per_call * hz / 8.0 * (params_high ? 6 : 2));
        std::printf("glint-stream: %.1f us per bus call: a window costs %u bytes more than its own\n", per_call * 1e6, window_overhead);
    }
    Totals total, second;
    std::optional<sim::PanelFrame> previous;
    auto last_print = Clock::now();
    const auto period = o.fps_limit > 0 ? std::chrono::duration<double>(1.0 / o.fps_limit) : std::chrono::duration<double>(0);
    std::future<sim::PanelFrame> next = std::async(std::launch::async, render, 0);
    for (int f = 0; (o.frames == 0 || f < o.frames) && !stop; ++f) {
        const auto t0 = Clock::now();
        sim::PanelFrame cur = next.get();  // waits only when rendering is slower than the bus
        const auto t1 = Clock::now();
        next = std::async(std::launch::async, render, f + 1);
        if (bus) bus->reset_counters(); else gud->reset_counters();
        std::uint64_t full_bytes = 0, bytes = 0;
        try {
            if (gud) {
                if (previous && !o.full) {
                    NoBus nb;
                    panel::update(GudSink{*gud}, nb, previous->view<Rgb565>(), cur.view<Rgb565>(), window_overhead);
                } else {
                    gud->flush(cur.pixels.data());
                }
                gud->wait();
                full_bytes = static_cast<std::uint64_t>(cur.width * cur.height * 2 + GudSink::window_bytes);
                bytes = gud->counters().data_bytes + gud->counters().command_bytes;
            } else {
                if (previous && !o.full) {
                    full_bytes = sim::send_update(*bus, *previous, cur, window_overhead).full_bytes;
                } else {
                    sim::send_frame(*bus, cur);
                    full_bytes = bus->counters().command_bytes + bus->counters().data_bytes;
                }
                bus->wait();
                bytes = bus->counters().command_bytes + bus->counters().data_bytes;
            }
        } catch (const host::DeviceGone& e) {
            std::fprintf(stderr, "glint-stream: %s: waiting up to %d s for it to come back\n", e.what(), o.reconnect_s);
            bool back = false;
            for (int s = 0; s < o.reconnect_s * 4 && !stop && !back; ++s) {
                std::this_thread::sleep_for(std::chrono::milliseconds(250));
                try {
                    if (gud) gud->reopen(); else { bus.reset(); lines.reset(); open(); }
                    back = true;
                } catch (const host::BusError&) {
                }
            }
            if (!back) throw;
            previous.reset();  // the panel's content is unknown: the next frame is sent whole
            continue;
        }
        const host::BusCounters& c = gud ? gud->counters() : bus->counters();
        for (Totals* t : {&total, &second}) {
            ++t->frames;
            t->bytes += bytes;
            t->full_bytes += full_bytes;
            t->calls += c.calls;
            t->in_transfer += c.in_transfer;
            t->render += t1 - t0;
        }
        previous = std::move(cur);
        if (period.count() > 0) std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(period));
        const auto now = Clock::now();
        total.wall += now - t0;
        second.wall += now - t0;
        if (now - last_print >= std::chrono::seconds(1)) {
            print("last second:", second, hz);
            second = {};
            last_print = now;
        }
    }
    print("total:", total, hz);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"glint-stream: render a scene turning and stream it to a panel over spidev, an FT232H or a GUD display"};
    Options o;
    app.add_option("scene", o.scene, "scene file (TOML, sim/scenes/FORMAT.md); its turntable turns it")->required();
    app.add_option("-t,--transport", o.transport, "spidev (Linux SPI + GPIO), ft232h (USB-SPI bridge), gud (USB display) or emulator (no hardware)")
        ->check(CLI::IsMember({"spidev", "ft232h", "gud", "emulator"}));
    app.add_option("-p,--panel", o.panel, "panel (glint/panel/panels.hpp), e.g. st7789_240x240; with gud: the size to ask for (optional)");
    app.add_option("--rotation", o.rotation, "0, 90, 180 or 270 degrees counter-clockwise")->check(CLI::IsMember({0, 90, 180, 270}));
    app.add_option("--shading", o.shading, "override every object's shading")->check(CLI::IsMember({"flat", "gouraud", "phong"}));
    app.add_option("--dither", o.dither, "one-bit panels: threshold, bayer or diffusion")->check(CLI::IsMember({"threshold", "bayer", "diffusion"}));
    auto* g = app.add_option_group("spidev", "Linux single-board computers (--transport spidev)");
    g->add_option("--device", o.device, "spidev device node");
    g->add_option("--gpiochip", o.gpiochip, "GPIO chip: path, name, number or label (libgpiod)");
    g->add_option("--dc", o.dc, "D/C line offset on the chip (Raspberry Pi: the BCM GPIO number)");
    g->add_option("--reset", o.reset, "RESET line offset, -1: not wired");
    g->add_option("--backlight", o.backlight, "backlight line offset, -1: not switched");
    g->add_option("--spi-mode", o.spi_mode, "SPI mode 0-3")->check(CLI::Range(0, 3));
    g->add_option("--max-transfer", o.max_transfer, "bytes per SPI_IOC_MESSAGE (default: spidev's bufsiz, /sys/module/spidev/parameters/bufsiz)");
    auto* u = app.add_option_group("usb", "USB (--transport ft232h or gud)");
    u->add_option("--usb-at", o.usb_at, "bus:address as lsusb prints them (default: the first device found)");
    u->add_option("--dc-pin", o.dc_pin, "ft232h: D/C on ADBUS4..7")->check(CLI::Range(4, 7));
    u->add_option("--reset-pin", o.reset_pin, "ft232h: RESET on ADBUS4..7, -1: not wired")->check(CLI::Range(-1, 7));
    u->add_option("--backlight-pin", o.backlight_pin, "ft232h: backlight on ADBUS4..7, -1: not switched")->check(CLI::Range(-1, 7));
    app.add_option("--spi-hz", o.spi_hz, "SPI clock (spidev: the driver's maximum; ft232h: at most 30 MHz)")->check(CLI::Range(1u, 200'000'000u));
    app.add_option("-n,--frames", o.frames, "frames to send, 0: until Ctrl-C")->check(CLI::Range(0, 100'000'000));
    app.add_option("--fps-limit", o.fps_limit, "at most this many frames per second, 0: as fast as the bus goes")->check(CLI::Range(0.0, 10'000.0));
    app.add_flag("--full", o.full, "send whole frames (no partial updates)");
    app.add_option("--window-overhead", o.window_overhead,
                   "partial updates: bytes a new window costs beyond its own (default: estimated from the bus's time per call)")
        ->check(CLI::Range(0, 1'000'000));
    app.add_option("--reconnect", o.reconnect_s, "seconds to wait for an unplugged device to come back")->check(CLI::Range(0, 3600));
    CLI11_PARSE(app, argc, argv);
    if (o.transport != "gud" && o.panel.empty()) {
        std::fprintf(stderr, "glint-stream: --panel is required with --transport %s\n", o.transport.c_str());
        return 2;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    try {
        return run(o);
    } catch (const glint::sim::SceneError& e) {
        std::fprintf(stderr, "glint-stream: %s\n", e.what());
        return 2;
    } catch (const glint::host::BusError& e) {
        std::fprintf(stderr, "glint-stream: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "glint-stream: %s\n", e.what());
        return 1;
    }
}
