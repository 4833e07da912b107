// tests/host/test_ft232h.cpp — Ft232hBus (host/) through the real libusb against umockdev's pcap replay of an
// FT232H, and the capture's stream decoded back onto a panel emulator.
//
// Conventions
//   - Ft232hReplay.* run only under umockdev-run (tests/host/CMakeLists.txt registers each case):
//     GLINT_FT232H_CASE names the case.txt ft232h_gen.py wrote next to the device file and the capture. The
//     generator computed the USB transfers from the panel traffic record with its own MPSSE framing;
//     umockdev completes a transfer only if it matches the capture's next one, so a replay that completes
//     means both implementations produced the same bytes, transfer for transfer.
//   - Faults: the capture ends, fails a transfer with -ENODEV, or differs from what the bus sends. Each must
//     end in BusError / DeviceGone within the bus's transfer timeout (plus slack), never a hang.
//   - Ft232hDecoded.* check the D/C sequencing: ft232h_decode.py turned the capture back into a record
//     (GLINT_FT232H_DECODED); on the panel's emulator it must show exactly glint-sim's glass PNG
//     (GLINT_FT232H_GLASS) of the same frame (GLINT_FT232H_PANEL).
//   - Tests whose environment is missing are skipped (ctest shows them as skipped); main() fails a run that
//     selected no test, so a stale filter in the registration cannot pass silently.
#include <gtest/gtest.h>
#include <png.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "glint_host/ft232h.hpp"
#include "glint_host/usb.hpp"
#include "glint_sim/bus_record.hpp"
#include "glint_sim/panel.hpp"
#include "glint_sim/panel_emulator.hpp"

namespace {

using glint::host::BusError;
using glint::host::DeviceGone;
using glint::host::Ft232hBus;
using glint::host::Ft232hOptions;
using glint::sim::BusEvent;
using Clock = std::chrono::steady_clock;

const char* env(const char* name) {
    const char* v = std::getenv(name);
    return v && *v ? v : nullptr;
}

// case.txt: key=value lines (ft232h_gen.py).
struct Case {
    std::map<std::string, std::string> kv;
    const std::string& at(const std::string& key) const {
        const auto it = kv.find(key);
        if (it == kv.end()) throw std::runtime_error("case.txt has no " + key);
        return it->second;
    }
    long long num(const std::string& key) const { return std::stoll(at(key)); }
};

Case load_case(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    Case c;
    for (std::string line; std::getline(in, line);) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) c.kv[line.substr(0, eq)] = line.substr(eq + 1);
    }
    return c;
}

Ft232hOptions options_of(const Case& c) {
    Ft232hOptions o;
    o.where = c.at("where");
    o.clock_hz = static_cast<std::uint32_t>(c.num("clock_hz"));
    o.dc_pin = static_cast<int>(c.num("dc_pin"));
    o.reset_pin = static_cast<int>(c.num("reset_pin"));
    o.backlight_pin = static_cast<int>(c.num("backlight_pin"));
    o.transfer_bytes = static_cast<std::size_t>(c.num("transfer_bytes"));
    o.timeout_ms = static_cast<unsigned>(c.num("timeout_ms"));
    o.latency_ms = static_cast<std::uint8_t>(c.num("latency_ms"));
    return o;
}

std::vector<BusEvent> read_events(const std::string& path, bool join) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    std::vector<BusEvent> events = glint::sim::read_record(in, path);
    if (!join) return events;
    // Consecutive writes of one kind joined (the record allows it; ft232h_gen.py --join does the same).
    std::vector<BusEvent> joined;
    for (BusEvent& e : events) {
        const bool is_write = e.kind == BusEvent::Kind::command || e.kind == BusEvent::Kind::data;
        if (is_write && !joined.empty() && joined.back().kind == e.kind)
            joined.back().bytes.insert(joined.back().bytes.end(), e.bytes.begin(), e.bytes.end());
        else
            joined.push_back(std::move(e));
    }
    return joined;
}

// ---- without a device

TEST(Ft232hClock, DivisorGivesTheLargestClockNotAboveTheRequest) {
    using glint::host::ft232h_clock_hz;
    using glint::host::ft232h_divisor;
    EXPECT_EQ(ft232h_divisor(30'000'000), 0);
    EXPECT_EQ(ft232h_divisor(60'000'000), 0);  // above the top: the top
    EXPECT_EQ(ft232h_divisor(29'999'999), 1);
    EXPECT_EQ(ft232h_divisor(15'000'000), 1);
    EXPECT_EQ(ft232h_divisor(10'000'000), 2);
    EXPECT_EQ(ft232h_divisor(9'999'999), 3);
    EXPECT_EQ(ft232h_clock_hz(3), 7'500'000u);
    EXPECT_EQ(ft232h_divisor(1'000'000), 29);
    EXPECT_EQ(ft232h_divisor(458), 65502);
    EXPECT_THROW(ft232h_divisor(457), std::invalid_argument);
    EXPECT_THROW(ft232h_divisor(0), std::invalid_argument);
    for (std::uint32_t hz : {30'000'000u, 27'000'000u, 12'345'678u, 4'000'000u, 1'000u}) {
        const auto div = ft232h_divisor(hz);
        EXPECT_LE(ft232h_clock_hz(div), hz) << hz;
        if (div > 0) {
            EXPECT_GT(30'000'000.0 / div, static_cast<double>(hz)) << hz;  // div - 1 would exceed it
        }
    }
}

TEST(Ft232hOptionsCheck, BadOptionsAreRejectedBeforeAnyDeviceIsOpened) {
    // vid FFFF is nobody's: a check that ran after the open would show as "not found" instead.
    const auto bad = [](auto change) {
        Ft232hOptions o;
        o.vid = 0xFFFF;
        change(o);
        Ft232hBus bus(o);
    };
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.dc_pin = 3; }), std::invalid_argument);  // CS's pin
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.dc_pin = -1; }), std::invalid_argument);
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.reset_pin = 4; }), std::invalid_argument);  // D/C's
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.backlight_pin = 8; }), std::invalid_argument);
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.clock_hz = 100; }), std::invalid_argument);
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.in_flight = 0; }), std::invalid_argument);
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.timeout_ms = 0; }), std::invalid_argument);
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.transfer_bytes = 8; }), std::invalid_argument);
    EXPECT_THROW(bad([](Ft232hOptions& o) { o.where = "1-2"; }), BusError);
}

// Run outside umockdev: a VID:PID no device has.
TEST(Ft232hAbsent, NotFoundNamesTheDeviceAndWhatToCheck) {
    Ft232hOptions o;
    o.vid = 0xFFFF;
    o.pid = 0xFFFE;
    try {
        Ft232hBus bus(o);
        FAIL() << "opened a device that does not exist";
    } catch (const DeviceGone& e) {
        FAIL() << "DeviceGone for a device that was never there: " << e.what();
    } catch (const BusError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("ft232h ffff:fffe: not found"), std::string::npos) << what;
        EXPECT_NE(what.find("plugged in"), std::string::npos) << what;
        EXPECT_NE(what.find("udev rule"), std::string::npos) << what;
    }
}

// ---- under umockdev

class Ft232hReplay : public ::testing::Test {
protected:
    void SetUp() override {
        const char* path = env("GLINT_FT232H_CASE");
        if (!path) GTEST_SKIP() << "GLINT_FT232H_CASE not set: run by ctest under umockdev-run";
        c_ = load_case(path);
    }
    Case c_;
};

TEST_F(Ft232hReplay, Capture) {
    const Ft232hOptions opt = options_of(c_);
    const std::vector<BusEvent> events = read_events(c_.at("record"), c_.num("join") != 0);
    const std::string expect = c_.at("expect");
    const auto t0 = Clock::now();
    unsigned timeout_ms = 0;
    std::string error;
    bool gone = false;
    try {
        Ft232hBus bus(opt);
        timeout_ms = bus.transfer_timeout_ms();
        EXPECT_EQ(bus.clock_hz(), static_cast<std::uint32_t>(c_.num("expect_clock_hz")));
        EXPECT_EQ(bus.name(), "ft232h 0403:6014 at " + c_.at("where"));
        glint::sim::replay(events, bus);
        bus.wait();
        if (expect == "complete") {
            // Every transfer of the capture happened (a shorter C++ stream would also have completed).
            EXPECT_EQ(bus.counters().calls, static_cast<std::uint64_t>(c_.num("transfers")));
            EXPECT_EQ(bus.usb_out_bytes(), static_cast<std::uint64_t>(c_.num("bulk_out_bytes")));
            EXPECT_EQ(bus.counters().command_bytes, static_cast<std::uint64_t>(c_.num("command_bytes")));
            EXPECT_EQ(bus.counters().data_bytes, static_cast<std::uint64_t>(c_.num("data_bytes")));
            EXPECT_GT(bus.counters().in_transfer.count(), 0);
        }
    } catch (const DeviceGone& e) {
        error = e.what();
        gone = true;
    } catch (const BusError& e) {
        error = e.what();
    }
    const auto elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count();
    std::printf("ft232h replay (%s): %lld ms%s%s\n", expect.c_str(), static_cast<long long>(elapsed),
                error.empty() ? "" : ": ", error.c_str());
    if (expect == "complete") {
        EXPECT_EQ(error, "");
        // umockdev does not time the replay: the host must have slept the record's delays itself.
        std::uint64_t delays = 0;
        for (const BusEvent& e : events) delays += e.kind == BusEvent::Kind::delay ? e.value : 0;
        EXPECT_GE(static_cast<std::uint64_t>(elapsed), delays);
        return;
    }
    ASSERT_NE(error, "") << "the faulty capture replayed without an error";
    // Never a hang: the record's own delays (< 1 s) plus one transfer timeout plus the cancellation.
    EXPECT_LT(elapsed, static_cast<long long>(timeout_ms) + 4000);
    const std::string transfer = "bulk OUT transfer " + c_.at("at") + " ";
    if (expect == "gone") {
        EXPECT_TRUE(gone) << error;
        EXPECT_NE(error.find("LIBUSB_TRANSFER_NO_DEVICE"), std::string::npos) << error;
        EXPECT_NE(error.find(transfer), std::string::npos) << error;
    } else {
        EXPECT_FALSE(gone) << error;
        EXPECT_NE(error.find("timed out after " + std::to_string(timeout_ms) + " ms"), std::string::npos) << error;
        EXPECT_NE(error.find(transfer), std::string::npos) << error;
    }
}

// A broken bus stays broken: the next call reports the same error at once instead of sending more.
TEST_F(Ft232hReplay, BrokenBusKeepsFailing) {
    if (c_.at("expect") == "complete") GTEST_SKIP() << "for fault captures";
    const std::vector<BusEvent> events = read_events(c_.at("record"), c_.num("join") != 0);
    Ft232hBus bus(options_of(c_));
    std::string first;
    try {
        glint::sim::replay(events, bus);
        bus.wait();
    } catch (const BusError& e) {
        first = e.what();
    }
    ASSERT_NE(first, "");
    const auto t0 = Clock::now();
    const std::uint8_t byte = 0x2C;
    try {
        bus.write(glint::panel::Dc::command, &byte, 1);
        bus.wait();
        FAIL() << "a broken bus accepted more";
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()), first);
    }
    EXPECT_LT(Clock::now() - t0, std::chrono::milliseconds(100));
}

// The device is at 1:2 in the mock: another address is "not found", another VID:PID at 1:2 is named.
TEST_F(Ft232hReplay, WhereSelectsTheDevice) {
    Ft232hOptions o = options_of(c_);
    o.where = "1:3";
    try {
        Ft232hBus bus(o);
        FAIL() << "opened a device at an empty address";
    } catch (const BusError& e) {
        EXPECT_NE(std::string(e.what()).find("ft232h 0403:6014 at 1:3: not found"), std::string::npos) << e.what();
    }
    o.where = c_.at("where");
    o.pid = 0x6010;
    try {
        Ft232hBus bus(o);
        FAIL() << "opened a device with another PID";
    } catch (const BusError& e) {
        EXPECT_NE(std::string(e.what()).find("is not 0403:6010"), std::string::npos) << e.what();
    }
}

// ---- the capture decoded onto the panel

std::vector<std::uint8_t> read_png_rgb(const std::string& path, int& width, int& height) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str()))
        throw std::runtime_error(path + ": " + image.message);
    image.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) {
        png_image_free(&image);
        throw std::runtime_error(path + ": " + image.message);
    }
    width = static_cast<int>(image.width);
    height = static_cast<int>(image.height);
    return rgb;
}

TEST(Ft232hDecoded, CaptureShowsGlintSimGlass) {
    const char* decoded = env("GLINT_FT232H_DECODED");
    const char* glass = env("GLINT_FT232H_GLASS");
    const char* panel = env("GLINT_FT232H_PANEL");
    if (!decoded || !glass || !panel) GTEST_SKIP() << "GLINT_FT232H_DECODED/GLASS/PANEL not set: run by ctest";
    const glint::panel::PanelSpec* spec = glint::sim::find_panel(panel);
    ASSERT_NE(spec, nullptr) << panel;
    const auto emu = glint::sim::PanelEmulator::make(*spec);
    std::ifstream in(decoded);
    ASSERT_TRUE(in) << decoded;
    const std::vector<BusEvent> events = glint::sim::read_record(in, decoded);
    glint::sim::replay(events, *emu);  // throws PanelStreamError on a framing mistake
    emu->finish();
    int w = 0, h = 0;
    const std::vector<std::uint8_t> want = read_png_rgb(glass, w, h);
    ASSERT_EQ(w, emu->glass_width());
    ASSERT_EQ(h, emu->glass_height());
    const std::vector<std::uint8_t> got = emu->glass();
    ASSERT_EQ(got.size(), want.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < got.size(); ++i) differ += got[i] != want[i];
    EXPECT_EQ(differ, 0u) << "bytes of the glass differ from glint-sim's";
    EXPECT_GT(emu->stats().pixels, 0u);
    bool lit = false;
    for (std::uint8_t v : got) lit = lit || v != 0;
    EXPECT_TRUE(lit) << "an all-black glass proves little";
}

}  // namespace
