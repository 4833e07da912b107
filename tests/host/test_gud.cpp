// test_gud.cpp — GudDisplay (host/src/gud.cpp) against emulated GUD displays: umockdev-run replays a usbmon
// capture that gud_capture.py wrote from the protocol, so real libusb calls meet a device that answers
// only when the host's requests and pixels are the expected ones, in order (TESTRIGS §4).
//
// Conventions
//   - GudReplay.<Case> runs under `umockdev-run -d <case>.umockdev -p <sysfs>=<case>.pcap`, one case a
//     ctest entry (tests/host/CMakeLists.txt); GLINT_GUD_DATA names the directory with the captures and
//     the two frames. Outside umockdev (no UMOCKDEV_DIR) those tests skip.
//   - A replay that completes proves the bytes; <case>.expect adds what a replay cannot show: that nothing
//     was left out at the end (transfer and byte counts) and that both sides cut the same damage rectangle.
//   - Failure cases check the error's type and text and that it came within the timeout: a mismatch
//     in umockdev never completes, so every wait is bounded by GudDisplay's own timeouts.
//   - GudPack/GudBands/GudOptions run without a device. main() fails a run that selected no test, so a
//     stale filter in the CMake registration cannot pass silently.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "glint_host/gud.hpp"

namespace {

using glint::host::BusError;
using glint::host::DeviceGone;
using glint::host::GudBand;
using glint::host::GudDisplay;
using glint::host::GudFormat;
using glint::host::GudOptions;
using glint::panel::Rect;
using Clock = std::chrono::steady_clock;

constexpr int W = 240, H = 240;

std::string data_dir() {
    const char* d = std::getenv("GLINT_GUD_DATA");
    return d ? d : "";
}

bool under_umockdev() { return std::getenv("UMOCKDEV_DIR") != nullptr; }

#define REQUIRE_UMOCKDEV()                                                                       \
    do {                                                                                         \
        if (!under_umockdev()) GTEST_SKIP() << "runs under umockdev-run (ctest -R host.gud)";    \
        ASSERT_FALSE(data_dir().empty()) << "GLINT_GUD_DATA is not set";                         \
    } while (0)

std::vector<std::uint8_t> read_frame(int n) {
    const std::string path = data_dir() + "/frame" + std::to_string(n) + ".raw";
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> f(static_cast<std::size_t>(W * H * 2));
    in.read(reinterpret_cast<char*>(f.data()), static_cast<std::streamsize>(f.size()));
    if (!in) throw std::runtime_error(path + ": cannot read a 240x240 RGB565 frame");
    return f;
}

// <case>.expect: "key values..." lines.
std::map<std::string, std::vector<long long>> read_expect(const std::string& name) {
    const std::string path = data_dir() + "/" + name + ".expect";
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    std::map<std::string, std::vector<long long>> m;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream f(line);
        std::string key;
        f >> key;
        long long v;
        while (f >> v) m[key].push_back(v);
    }
    return m;
}

// The bounding box of the pixels that differ (the test's side of the damage rectangle).
Rect damage(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    int x0 = W, y0 = H, x1 = -1, y1 = -1;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const auto i = static_cast<std::size_t>((y * W + x) * 2);
            if (a[i] != b[i] || a[i + 1] != b[i + 1]) {
                x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
            }
        }
    return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

void expect_counters(const GudDisplay& d, const std::string& name) {
    const auto e = read_expect(name);
    EXPECT_EQ(d.counters().calls, static_cast<std::uint64_t>(e.at("transfers").at(0))) << "USB transfers";
    EXPECT_EQ(d.counters().command_bytes, static_cast<std::uint64_t>(e.at("command_bytes").at(0))) << "control bytes";
    EXPECT_EQ(d.counters().data_bytes, static_cast<std::uint64_t>(e.at("data_bytes").at(0))) << "bulk bytes";
    EXPECT_GT(d.counters().in_transfer.count(), 0);
}

Rect expected_damage(const std::string& name) {
    const auto d = read_expect(name).at("damage");
    return {static_cast<int>(d.at(0)), static_cast<int>(d.at(1)), static_cast<int>(d.at(2)), static_cast<int>(d.at(3))};
}

// Runs f, which must throw E whose text contains every one of `parts`, within `limit`.
template <typename E, typename F>
void expect_error(F&& f, std::initializer_list<const char*> parts, std::chrono::milliseconds limit) {
    const auto t0 = Clock::now();
    try {
        f();
        ADD_FAILURE() << "no exception";
    } catch (const E& e) {
        const std::string what = e.what();
        for (const char* p : parts) EXPECT_NE(what.find(p), std::string::npos) << "\"" << p << "\" not in: " << what;
        std::printf("  error (as expected): %s\n", e.what());
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
    EXPECT_LT(Clock::now() - t0, limit);
}

std::uint16_t rgb565(unsigned r5, unsigned g6, unsigned b5) { return static_cast<std::uint16_t>((r5 << 11) | (g6 << 5) | b5); }
void put(std::vector<std::uint8_t>& f, int width, int x, int y, std::uint16_t v) {
    const auto i = static_cast<std::size_t>((y * width + x) * 2);
    std::memcpy(&f[i], &v, 2);  // native order, as glint's Rgb565 stores it
}

// ---- without a device

TEST(GudPack, Rgb565GoesOutLittleEndian) {
    std::vector<std::uint8_t> f(4 * 2 * 2);
    put(f, 4, 1, 1, 0xF81F);
    put(f, 4, 2, 1, 0x07E0);
    std::uint8_t out[4] = {};
    glint::host::gud_pack(GudFormat::rgb565, {1, 1, 2, 1}, f.data(), 4, out);
    EXPECT_EQ(out[0], 0x1F);
    EXPECT_EQ(out[1], 0xF8);
    EXPECT_EQ(out[2], 0xE0);
    EXPECT_EQ(out[3], 0x07);
}

TEST(GudPack, R1LeftmostPixelInTheMsb) {
    // 10 pixels: white, black, white x 8 -> 0b10111111 0b11000000 (last byte padded with zeros).
    std::vector<std::uint8_t> f(10 * 2);
    for (int x = 0; x < 10; ++x) put(f, 10, x, 0, x == 1 ? 0 : 0xFFFF);
    std::uint8_t out[2] = {};
    glint::host::gud_pack(GudFormat::r1, {0, 0, 10, 1}, f.data(), 10, out);
    EXPECT_EQ(out[0], 0xBF);
    EXPECT_EQ(out[1], 0xC0);
    // The threshold on BT.601 grey: pure green (grey 153) is lit, pure red (76) and blue (25) are not.
    std::vector<std::uint8_t> g(3 * 2);
    put(g, 3, 0, 0, rgb565(31, 0, 0));
    put(g, 3, 1, 0, rgb565(0, 63, 0));
    put(g, 3, 2, 0, rgb565(0, 0, 31));
    glint::host::gud_pack(GudFormat::r1, {0, 0, 3, 1}, g.data(), 3, out);
    EXPECT_EQ(out[0], 0x40);
}

TEST(GudPack, Xrgb8888WidensByBitReplication) {
    std::vector<std::uint8_t> f(2 * 2);
    put(f, 2, 0, 0, rgb565(31, 0, 16));
    put(f, 2, 1, 0, rgb565(1, 32, 0));
    std::uint8_t out[8] = {};
    glint::host::gud_pack(GudFormat::xrgb8888, {0, 0, 2, 1}, f.data(), 2, out);
    const std::uint8_t want[8] = {0x84, 0x00, 0xFF, 0x00, 0x00, 0x82, 0x08, 0x00};  // B G R X, little-endian
    for (int i = 0; i < 8; ++i) EXPECT_EQ(out[i], want[i]) << "byte " << i;
}

TEST(GudBands, WholeRowsThatFitTheBuffer) {
    const auto b = glint::host::gud_bands(GudFormat::rgb565, {0, 0, 240, 240}, 32768);
    ASSERT_EQ(b.size(), 4u);  // 68 rows of 480 bytes fit in 32 KiB
    EXPECT_EQ(b[0].rect, (Rect{0, 0, 240, 68}));
    EXPECT_EQ(b[3].rect, (Rect{0, 204, 240, 36}));
    EXPECT_EQ(b[3].length, 36u * 480u);
    EXPECT_EQ(glint::host::gud_bands(GudFormat::rgb565, {5, 5, 10, 10}, 1 << 20).size(), 1u);
    EXPECT_TRUE(glint::host::gud_bands(GudFormat::rgb565, {5, 5, 0, 10}, 1 << 20).empty());
}

TEST(GudBands, R1RowsStartOnAByte) {
    const auto b = glint::host::gud_bands(GudFormat::r1, {19, 3, 10, 2}, 1 << 20);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0].rect, (Rect{16, 3, 13, 2}));
    EXPECT_EQ(b[0].length, 4u);  // 2 bytes a row
}

TEST(GudBands, ARowLargerThanTheBufferIsAnError) {
    EXPECT_THROW(glint::host::gud_bands(GudFormat::xrgb8888, {0, 0, 240, 1}, 959), BusError);
}

TEST(GudOptionsCheck, RefusedBeforeAnyUsb) {
    GudOptions o;
    o.bulk_timeout_ms = 0;
    EXPECT_THROW(GudDisplay{o}, BusError);
    GudOptions half;
    half.width = 240;
    EXPECT_THROW(GudDisplay{half}, BusError);
}

// ---- replays (under umockdev-run)

TEST(GudReplay, Stream) {
    REQUIRE_UMOCKDEV();
    const auto f0 = read_frame(0), f1 = read_frame(1);
    const Rect dmg = damage(f0, f1);
    ASSERT_EQ(dmg, expected_damage("stream"));
    GudDisplay d;  // the defaults: either known ID, the preferred mode, asynchronous flushes
    EXPECT_EQ(d.name(), "gud 16d0:10a9");
    EXPECT_EQ(d.width(), 240);
    EXPECT_EQ(d.height(), 240);
    EXPECT_EQ(d.format(), GudFormat::rgb565);
    EXPECT_EQ(d.max_buffer_size(), 32768u);
    EXPECT_EQ(d.modes().size(), 2u);
    d.flush(f0.data());
    d.flush(dmg, f1.data());
    d.wait();
    expect_counters(d, "stream");
    std::printf("  %llu transfers, %llu control + %llu bulk bytes, %.1f ms in libusb\n",
                static_cast<unsigned long long>(d.counters().calls), static_cast<unsigned long long>(d.counters().command_bytes),
                static_cast<unsigned long long>(d.counters().data_bytes),
                std::chrono::duration<double, std::milli>(d.counters().in_transfer).count());
}

TEST(GudReplay, StreamSized) {
    REQUIRE_UMOCKDEV();
    const auto f0 = read_frame(0), f1 = read_frame(1);
    GudOptions o;
    o.width = 240;
    o.height = 240;
    o.async_flush = false;
    o.ids = {{0x16d0, 0x10a9}};
    o.where = "1:2";
    GudDisplay d(o);
    EXPECT_EQ(d.name(), "gud 16d0:10a9 at 1:2");
    EXPECT_FALSE(d.mode().preferred());
    d.flush(f0.data());
    d.flush(damage(f0, f1), f1.data());
    d.wait();  // nothing in flight: a no-op
    expect_counters(d, "stream_sized");
}

TEST(GudReplay, Mono) {
    REQUIRE_UMOCKDEV();
    const auto f0 = read_frame(0), f1 = read_frame(1);
    GudDisplay d;
    EXPECT_EQ(d.name(), "gud 1d50:614d");
    EXPECT_EQ(d.format(), GudFormat::r1);
    EXPECT_TRUE(d.descriptor().status_on_set());
    EXPECT_EQ(d.max_buffer_size(), 240u * 240u);  // computed from R8, the largest format offered
    d.flush(f0.data());
    d.flush(damage(f0, f1), f1.data());
    d.wait();
    expect_counters(d, "mono");
}

TEST(GudReplay, FullUpdate) {
    REQUIRE_UMOCKDEV();
    const auto f0 = read_frame(0), f1 = read_frame(1);
    const Rect dmg = damage(f0, f1);
    GudDisplay d;
    EXPECT_EQ(d.format(), GudFormat::xrgb8888);
    EXPECT_TRUE(d.descriptor().full_update());
    d.flush(dmg, f0.data());  // the whole frame, no SET_BUFFER
    d.flush(dmg, f1.data());  // asynchronous: its stall shows in wait()
    expect_error<BusError>([&] { d.wait(); }, {"gud 16d0:10a9: bulk OUT ep 0x03", "LIBUSB_ERROR_PIPE"}, std::chrono::seconds(2));
    d.flush(dmg, f1.data());  // after the failure: SET_BUFFER first
    d.wait();
    expect_counters(d, "full_update");
}

TEST(GudReplay, BadMagic) {
    REQUIRE_UMOCKDEV();
    expect_error<BusError>([] { GudDisplay d; }, {"gud 16d0:10a9: descriptor magic 0x12345678 (not a GUD device)"},
                           std::chrono::seconds(2));
}

TEST(GudReplay, BadVersion) {
    REQUIRE_UMOCKDEV();
    expect_error<BusError>([] { GudDisplay d; }, {"gud 16d0:10a9: protocol version 2"}, std::chrono::seconds(2));
}

TEST(GudReplay, SizeNotOffered) {
    REQUIRE_UMOCKDEV();
    GudOptions o;
    o.width = 320;
    o.height = 240;
    expect_error<BusError>([&] { GudDisplay d(o); }, {"no 320x240 mode (the device offers 240x240, 240x135)"},
                           std::chrono::seconds(2));
}

TEST(GudReplay, StatusError) {
    REQUIRE_UMOCKDEV();
    expect_error<BusError>([] { GudDisplay d; }, {"gud 16d0:10a9: SET_STATE_CHECK: device status INVALID_PARAMETER (4)"},
                           std::chrono::seconds(2));
}

TEST(GudReplay, Stall) {
    REQUIRE_UMOCKDEV();
    const auto f0 = read_frame(0);
    GudDisplay d;
    expect_error<BusError>([&] { d.flush(f0.data()); }, {"gud 16d0:10a9: SET_BUFFER stalled: device status BUSY (1)"},
                           std::chrono::seconds(2));
}

TEST(GudReplay, Absent) {
    REQUIRE_UMOCKDEV();
    expect_error<BusError>([] { GudDisplay d; }, {"gud: no device 1d50:614d or 16d0:10a9 found"}, std::chrono::seconds(2));
    GudOptions o;
    o.where = "1:2";
    expect_error<BusError>([&] { GudDisplay d(o); }, {"gud: the device at 1:2 is 0403:6014, not 1d50:614d or 16d0:10a9"},
                           std::chrono::seconds(2));
}

TEST(GudReplay, Unplug) {
    REQUIRE_UMOCKDEV();
    const auto f0 = read_frame(0);
    GudDisplay d;
    expect_error<DeviceGone>([&] { d.flush(f0.data()); }, {"bulk OUT ep 0x03 of band 2/4", "LIBUSB_ERROR_NO_DEVICE"},
                             std::chrono::seconds(2));
    d.reopen();  // the device is back (the capture goes on with a new setup)
    d.flush(f0.data());
    d.wait();
    expect_counters(d, "unplug");
}

TEST(GudReplay, TruncatedControl) {
    REQUIRE_UMOCKDEV();
    GudOptions o;
    o.control_timeout_ms = 500;
    expect_error<BusError>([&] { GudDisplay d(o); }, {"GET_CONNECTORS (control in, timeout 500 ms): LIBUSB_ERROR_TIMEOUT"},
                           std::chrono::milliseconds(500 + 1500));
}

TEST(GudReplay, TruncatedBulk) {
    REQUIRE_UMOCKDEV();
    const auto f0 = read_frame(0);
    GudDisplay d;  // bulk timeout 3000 ms, like the kernel
    const auto t0 = Clock::now();
    d.flush(f0.data());  // one band, left in flight
    EXPECT_LT(Clock::now() - t0, std::chrono::milliseconds(1000)) << "flush() waited for the asynchronous transfer";
    expect_error<BusError>([&] { d.wait(); }, {"bulk OUT ep 0x03 of band 1/1", "timeout 3000 ms", "LIBUSB_ERROR_TIMEOUT"},
                           std::chrono::milliseconds(3000 + 1500));
    EXPECT_GE(Clock::now() - t0, std::chrono::milliseconds(2900));
    expect_counters(d, "truncated_bulk");
}

}  // namespace
