// tests/host/test_spidev.cpp — SpidevBus and GpiodLines (host/): the kernel-interface code against umockdev's
// spidev emulation, and the retry and error logic through SpidevBus's transfer seam.
//
// Conventions
//   - SpidevUmockdev.* run only under umockdev-run (tests/host/CMakeLists.txt registers each with its script):
//     the environment names the record (GLINT_SPIDEV_RECORD, written by glint-sim render --stream), the script
//     generated from it (GLINT_SPIDEV_SCRIPT, spidev_script.py) and the panel (GLINT_SPIDEV_PANEL). umockdev
//     lets an SPI_IOC_MESSAGE succeed only while its bytes continue the script (wrong byte: ENOMSG, past the
//     end: ENOENT), so a replay without error proves the ioctls carried exactly the driver's bytes.
//   - umockdev does not see D/C, RESET or time: TimelineLines records every line change with the bus's
//     bytes_sent() at that moment, and Timed records the delays, in one ordered timeline. Feeding the
//     script's bytes into a panel emulator by that timeline must give the glass the record itself gives.
//   - The other suites run outside umockdev. main() fails a run that selected no test, so a filter in the
//     CMake registration that no longer matches cannot pass silently.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "glint_host/gpiod_lines.hpp"
#include "glint_host/spidev.hpp"
#include "glint_sim/bus_record.hpp"
#include "glint_sim/panel.hpp"
#include "glint_sim/panel_emulator.hpp"

namespace {

using glint::host::BusError;
using glint::host::DeviceGone;
using glint::host::Line;
using glint::host::SpidevBus;
using glint::host::SpidevOptions;
using glint::panel::Dc;
using glint::sim::BusEvent;
using Clock = std::chrono::steady_clock;

std::string errno_text(int err) { return std::generic_category().message(err); }

// ---- the timeline of what umockdev cannot see

struct Event {
    enum class Kind { line, delay } kind;
    Line line = Line::dc;
    bool level = false;
    std::uint32_t ms = 0;
    std::uint64_t at_byte = 0;  // bus bytes sent before it
    std::uint64_t calls = 0;    // ioctls before it
    Clock::time_point time;
};

// Lines that log into the timeline; RecordingLines' idea plus time and a shared order with the delays.
class TimelineLines : public glint::host::Lines {
public:
    explicit TimelineLines(std::vector<Event>& timeline, bool with_reset = true) : timeline_(timeline), reset_(with_reset) {}
    void set(Line line, bool level) override {
        timeline_.push_back({Event::Kind::line, line, level, 0, bus ? bus->bytes_sent() : 0, bus ? bus->counters().calls : 0, Clock::now()});
    }
    bool has(Line line) const override { return line == Line::dc || (line == Line::reset && reset_); }
    const SpidevBus* bus = nullptr;  // set once the bus exists (it needs the Lines first)

private:
    std::vector<Event>& timeline_;
    bool reset_;
};

// The driver-facing bus for replay(): forwards to the SpidevBus and logs each delay after it (the bus sends
// what it gathered before sleeping, so bytes_sent() is then where the delay sits in the stream).
struct Timed {
    SpidevBus& bus;
    std::vector<Event>& timeline;
    void write(Dc dc, const std::uint8_t* b, std::size_t n) { bus.write(dc, b, n); }
    void wait() { bus.wait(); }
    void set_reset(bool asserted) { bus.set_reset(asserted); }
    void delay_ms(std::uint32_t ms) {
        bus.delay_ms(ms);
        timeline.push_back({Event::Kind::delay, Line::dc, false, ms, bus.bytes_sent(), bus.counters().calls, Clock::now()});
    }
};

// ---- files

std::string required_env(const char* name) {
    const char* v = std::getenv(name);
    return v != nullptr ? v : "";
}

std::vector<BusEvent> load_record(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    return glint::sim::read_record(in, path);
}

// The byte stream of a umockdev SPI script: what the ioctls had to carry.
std::vector<std::uint8_t> script_bytes(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    std::vector<std::uint8_t> bytes;
    std::string line;
    std::getline(in, line);
    if (line.rfind("@DEV ", 0) != 0) throw std::runtime_error(path + ": no @DEV line");
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        std::string kind, hex;
        if (!(fields >> kind >> hex) || (kind != "TW" && kind != "CW") || hex.size() % 2 != 0)
            throw std::runtime_error(path + ": unexpected line \"" + line + "\"");
        for (std::size_t i = 0; i < hex.size(); i += 2) bytes.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
    }
    return bytes;
}

// The record's D/C level byte by byte, and its runs of one level not interrupted by a reset or delay: the
// bus gathers exactly such a run and sends it in ceil(run / max_transfer) ioctls.
struct RecordShape {
    std::vector<Dc> dc;
    std::vector<std::size_t> runs;
    std::size_t level_changes = 0;  // D/C settings the bus needs: the first level and every change
};
RecordShape shape_of(const std::vector<BusEvent>& events) {
    RecordShape s;
    bool open = false;
    for (const BusEvent& e : events) {
        if (e.kind == BusEvent::Kind::reset || e.kind == BusEvent::Kind::delay) {
            open = false;
            continue;
        }
        const Dc dc = e.kind == BusEvent::Kind::command ? Dc::command : Dc::data;
        if (s.dc.empty() || s.dc.back() != dc) {
            ++s.level_changes;
            open = false;
        }
        if (!open) s.runs.push_back(0);
        open = true;
        s.runs.back() += e.bytes.size();
        s.dc.insert(s.dc.end(), e.bytes.size(), dc);
    }
    return s;
}

std::uint64_t ioctls_for(const std::vector<std::size_t>& runs, std::size_t max_transfer) {
    std::uint64_t n = 0;
    for (std::size_t r : runs) n += (r + max_transfer - 1) / max_transfer;
    return n;
}

const glint::panel::PanelSpec& panel_spec(const std::string& name) {
    const glint::panel::PanelSpec* spec = glint::sim::find_panel(name);
    if (spec == nullptr) throw std::runtime_error("no panel " + name);
    return *spec;
}

// ---- under umockdev

class SpidevUmockdev : public ::testing::Test {
protected:
    void SetUp() override {
        if (std::getenv("UMOCKDEV_DIR") == nullptr) GTEST_FAIL() << "run under umockdev-run: see tests/host/CMakeLists.txt";
        record_path = required_env("GLINT_SPIDEV_RECORD");
        script_path = required_env("GLINT_SPIDEV_SCRIPT");
        panel = required_env("GLINT_SPIDEV_PANEL");
        ASSERT_FALSE(record_path.empty() || script_path.empty() || panel.empty()) << "GLINT_SPIDEV_RECORD, _SCRIPT and _PANEL must be set";
    }
    std::string record_path, script_path, panel;
};

TEST_F(SpidevUmockdev, ReplaysRecord) {
    const std::vector<BusEvent> record = load_record(record_path);
    const RecordShape shape = shape_of(record);
    const glint::panel::PanelSpec& spec = panel_spec(panel);

    std::vector<Event> timeline;
    TimelineLines lines(timeline);
    SpidevBus bus(lines, SpidevOptions{});  // /dev/spidev0.0, max transfer from the (mocked, absent) bufsiz
    lines.bus = &bus;
    EXPECT_EQ(bus.max_transfer(), 4096u);
    Timed timed{bus, timeline};
    ASSERT_NO_THROW({
        glint::sim::replay(record, timed);
        bus.wait();  // the gathered tail of the frame
    });

    // Every byte went through an ioctl that umockdev accepted, and the script is used up: one more byte is
    // past its end.
    const std::vector<std::uint8_t> wire = script_bytes(script_path);
    ASSERT_EQ(bus.bytes_sent(), wire.size());
    ASSERT_EQ(wire.size(), shape.dc.size());
    const std::uint64_t calls = bus.counters().calls;
    const std::size_t timeline_length = timeline.size();
    try {
        const std::uint8_t extra = 0;
        bus.write(shape.dc.back(), &extra, 1);  // the last level: no D/C change
        bus.wait();
        ADD_FAILURE() << "a byte past the end of the script was accepted";
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()), "spidev /dev/spidev0.0: SPI_IOC_MESSAGE: " + errno_text(ENOENT));
    }
    EXPECT_EQ(timeline.size(), timeline_length);
    EXPECT_EQ(bus.counters().calls, calls);  // a refused ioctl moved nothing

    // Gathering: a run of one D/C level goes out in ceil(run / 4096) ioctls; the frame itself is the last run.
    EXPECT_EQ(calls, ioctls_for(shape.runs, 4096));
    const auto last_dc = std::find_if(timeline.rbegin(), timeline.rend(), [](const Event& e) { return e.kind == Event::Kind::line && e.line == Line::dc; });
    ASSERT_NE(last_dc, timeline.rend());
    const std::uint64_t frame_ioctls = ioctls_for({shape.runs.back()}, 4096);
    EXPECT_EQ(calls - last_dc->calls, frame_ioctls);
    if (panel == "st7789_240x240") {
        EXPECT_EQ(shape.runs.back(), 240u * 240u * 2u);
        EXPECT_EQ(frame_ioctls, 29u);  // 115200 = 28 x 4096 + 512
    }

    // D/C: set only on a change, low under every command byte and high under every data byte.
    std::vector<Dc> level_at(wire.size(), Dc::command);
    std::size_t dc_sets = 0;
    for (std::size_t i = 0; i < timeline.size(); ++i) {
        const Event& e = timeline[i];
        if (e.kind != Event::Kind::line || e.line != Line::dc) continue;
        ++dc_sets;
        std::fill(level_at.begin() + static_cast<std::ptrdiff_t>(e.at_byte), level_at.end(), e.level ? Dc::data : Dc::command);
    }
    EXPECT_EQ(dc_sets, shape.level_changes);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < wire.size(); ++i) wrong += level_at[i] != shape.dc[i] ? 1u : 0u;
    EXPECT_EQ(wrong, 0u) << "bytes sent with the wrong D/C level";

    // RESET: pulled low, then high at least the record's delay later, before any byte.
    std::vector<const Event*> resets;
    for (const Event& e : timeline)
        if (e.kind == Event::Kind::line && e.line == Line::reset) resets.push_back(&e);
    ASSERT_EQ(resets.size(), 2u);
    EXPECT_FALSE(resets[0]->level);
    EXPECT_TRUE(resets[1]->level);
    EXPECT_EQ(resets[1]->at_byte, 0u);
    std::uint32_t pulse_ms = 0;
    for (auto it = std::find_if(record.begin(), record.end(), [](const BusEvent& e) { return e.kind == BusEvent::Kind::reset && e.value == 1; });
         it != record.end() && !(it->kind == BusEvent::Kind::reset && it->value == 0); ++it)
        if (it->kind == BusEvent::Kind::delay) pulse_ms += it->value;
    EXPECT_GE(pulse_ms, 1u);
    EXPECT_GE(resets[1]->time - resets[0]->time, std::chrono::milliseconds(pulse_ms));

    // The glass: the bytes the ioctls carried, with the D/C, RESET and delays of the timeline, against the
    // record replayed straight into an emulator.
    auto direct = glint::sim::PanelEmulator::make(spec);
    glint::sim::replay(record, *direct);
    direct->finish();
    auto rebuilt = glint::sim::PanelEmulator::make(spec);
    std::uint64_t fed = 0;
    Dc dc = Dc::command;
    const auto feed_to = [&](std::uint64_t end) {
        if (end > fed) rebuilt->write(dc, wire.data() + fed, static_cast<std::size_t>(end - fed));
        fed = end;
    };
    ASSERT_NO_THROW({
        for (const Event& e : timeline) {
            ASSERT_GE(e.at_byte, fed);
            feed_to(e.at_byte);
            if (e.kind == Event::Kind::delay) rebuilt->delay_ms(e.ms);
            else if (e.line == Line::dc) dc = e.level ? Dc::data : Dc::command;
            else if (e.line == Line::reset) rebuilt->set_reset(!e.level);
        }
        feed_to(wire.size());
        rebuilt->finish();
    });
    const std::vector<std::uint8_t> glass = rebuilt->glass();
    EXPECT_TRUE(glass == direct->glass()) << "the glass differs from the record's";
    EXPECT_TRUE(std::any_of(glass.begin(), glass.end(), [](std::uint8_t v) { return v != 0; })) << "the scene shows nothing: a weak test";

    EXPECT_EQ(bus.counters().command_bytes + bus.counters().data_bytes, wire.size() + 1);
}

// The script has one byte inverted (GLINT_SPIDEV_CORRUPT_AT): the ioctl carrying it fails with ENOMSG.
TEST_F(SpidevUmockdev, WrongByteFails) {
    const std::string at_text = required_env("GLINT_SPIDEV_CORRUPT_AT");
    ASSERT_FALSE(at_text.empty());
    const std::uint64_t at = std::stoull(at_text);
    const std::vector<BusEvent> record = load_record(record_path);
    std::vector<Event> timeline;
    TimelineLines lines(timeline);
    SpidevBus bus(lines, SpidevOptions{});
    Timed timed{bus, timeline};
    try {
        glint::sim::replay(record, timed);
        bus.wait();
        FAIL() << "the altered byte was accepted";
    } catch (const DeviceGone& e) {
        FAIL() << "a wrong byte is not a vanished device: " << e.what();
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()), "spidev /dev/spidev0.0: SPI_IOC_MESSAGE: " + errno_text(ENOMSG));
    }
    // Everything before the transfer with the altered byte went through.
    EXPECT_LE(bus.bytes_sent(), at);
    EXPECT_GT(bus.bytes_sent() + bus.max_transfer(), at);
}

// ---- the transfer seam: no kernel

// Records each accepted transfer; `refuse` may answer an attempt with an errno instead.
struct FakeSpi {
    std::vector<std::vector<std::uint8_t>> transfers;
    std::vector<std::size_t> attempts;  // sizes, refused ones included
    std::function<int(std::size_t n)> refuse = [](std::size_t) { return 0; };
    SpidevBus::Transfer fn() {
        return [this](const std::uint8_t* b, std::size_t n) {
            attempts.push_back(n);
            if (const int err = refuse(n)) return err;
            transfers.emplace_back(b, b + n);
            return 0;
        };
    }
    std::vector<std::uint8_t> stream() const {
        std::vector<std::uint8_t> s;
        for (const auto& t : transfers) s.insert(s.end(), t.begin(), t.end());
        return s;
    }
    std::vector<std::size_t> sizes() const {
        std::vector<std::size_t> s;
        for (const auto& t : transfers) s.push_back(t.size());
        return s;
    }
};

std::vector<std::uint8_t> pattern(std::size_t n, unsigned seed = 1) {
    std::vector<std::uint8_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>((i * 131 + seed * 7 + i / 251) & 0xFF);
    return v;
}

SpidevOptions with_max(std::size_t max) {
    SpidevOptions o;
    o.max_transfer = max;
    return o;
}

TEST(SpidevSeam, FrameIn29TransfersOf4096) {
    FakeSpi spi;
    glint::host::RecordingLines lines;
    SpidevBus bus(lines, with_max(4096), spi.fn());
    const auto frame = pattern(240 * 240 * 2);
    bus.write(Dc::data, frame.data(), frame.size());
    EXPECT_EQ(spi.transfers.size(), 28u);  // whole chunks straight away, the 512-byte tail is gathered
    bus.wait();
    std::vector<std::size_t> expected(28, 4096);
    expected.push_back(512);
    EXPECT_EQ(spi.sizes(), expected);
    EXPECT_TRUE(spi.stream() == frame);
    EXPECT_EQ(bus.counters().calls, 29u);
    EXPECT_EQ(bus.counters().data_bytes, frame.size());
    EXPECT_EQ(bus.counters().command_bytes, 0u);
    EXPECT_EQ(bus.bytes_sent(), frame.size());
}

TEST(SpidevSeam, GathersWritesAndSetsDcOnlyOnChange) {
    FakeSpi spi;
    glint::host::RecordingLines lines;
    SpidevBus bus(lines, with_max(4096), spi.fn());
    const std::uint8_t caset = 0x2A, window[4] = {0, 0, 0, 0xEF}, ramwr = 0x2C;
    bus.write(Dc::command, &caset, 1);
    bus.write(Dc::data, window, 2);
    bus.write(Dc::data, window + 2, 2);  // same level: no D/C change, joined with the previous write
    bus.write(Dc::command, &ramwr, 1);
    const auto pixels = pattern(100 * 64);
    for (std::size_t i = 0; i < pixels.size(); i += 64) bus.write(Dc::data, pixels.data() + i, 64);
    bus.wait();
    EXPECT_EQ(spi.sizes(), (std::vector<std::size_t>{1, 4, 1, 4096, 6400 - 4096}));
    ASSERT_EQ(lines.changes.size(), 4u);
    const bool levels[] = {false, true, false, true};
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(lines.changes[i].line, Line::dc);
        EXPECT_EQ(lines.changes[i].level, levels[i]);
    }
    EXPECT_EQ(bus.counters().command_bytes, 2u);
    EXPECT_EQ(bus.counters().data_bytes, 4u + 6400u);
    bus.wait();  // nothing gathered: no transfer
    EXPECT_EQ(spi.transfers.size(), 5u);
}

TEST(SpidevSeam, EmsgsizeHalvesAndKeepsTheSmallerSize) {
    FakeSpi spi;
    spi.refuse = [](std::size_t n) { return n > 1000 ? EMSGSIZE : 0; };  // a controller limit below bufsiz
    glint::host::RecordingLines lines;
    SpidevBus bus(lines, with_max(4096), spi.fn());
    const auto bytes = pattern(10000);
    bus.write(Dc::data, bytes.data(), bytes.size());
    bus.wait();
    EXPECT_EQ(bus.max_transfer(), 512u);  // 4096 -> 2048 -> 1024 -> 512
    EXPECT_EQ(std::count(spi.attempts.begin(), spi.attempts.end(), 4096u) + std::count(spi.attempts.begin(), spi.attempts.end(), 2048u) +
                  std::count(spi.attempts.begin(), spi.attempts.end(), 1024u),
              3);
    EXPECT_TRUE(spi.stream() == bytes);
    for (std::size_t n : spi.sizes()) EXPECT_LE(n, 512u);

    const std::size_t attempts = spi.attempts.size();
    const auto more = pattern(2000, 2);
    bus.write(Dc::data, more.data(), more.size());
    bus.wait();
    EXPECT_EQ(spi.attempts.size() - attempts, 4u);  // 512 x 3 + 464: no refused attempt any more
    auto all = bytes;
    all.insert(all.end(), more.begin(), more.end());
    EXPECT_TRUE(spi.stream() == all);
    EXPECT_EQ(bus.counters().calls, spi.transfers.size());
}

TEST(SpidevSeam, EmsgsizeGivesUpAt64Bytes) {
    FakeSpi spi;
    spi.refuse = [](std::size_t) { return EMSGSIZE; };
    glint::host::RecordingLines lines;
    SpidevBus bus(lines, with_max(4096), spi.fn());
    const auto bytes = pattern(4096);
    try {
        bus.write(Dc::data, bytes.data(), bytes.size());
        FAIL() << "no error";
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()), "spidev /dev/spidev0.0: SPI_IOC_MESSAGE of 64 bytes: " + errno_text(EMSGSIZE));
    }
    EXPECT_EQ(spi.attempts, (std::vector<std::size_t>{4096, 2048, 1024, 512, 256, 128, 64}));
    EXPECT_EQ(bus.bytes_sent(), 0u);
}

TEST(SpidevSeam, EintrIsRetried) {
    FakeSpi spi;
    int interrupts = 2;
    spi.refuse = [&](std::size_t) { return interrupts-- > 0 ? EINTR : 0; };
    glint::host::RecordingLines lines;
    SpidevBus bus(lines, with_max(4096), spi.fn());
    const auto bytes = pattern(300);
    bus.write(Dc::data, bytes.data(), bytes.size());
    bus.wait();
    EXPECT_EQ(spi.attempts.size(), 3u);
    EXPECT_TRUE(spi.stream() == bytes);
    EXPECT_EQ(bus.counters().calls, 1u);
}

TEST(SpidevSeam, VanishedDeviceIsDeviceGone) {
    for (const int err : {ENODEV, ESHUTDOWN}) {
        FakeSpi spi;
        spi.refuse = [err](std::size_t) { return err; };
        glint::host::RecordingLines lines;
        SpidevBus bus(lines, with_max(4096), spi.fn());
        const std::uint8_t b = 0x2C;
        bus.write(Dc::command, &b, 1);
        try {
            bus.wait();
            FAIL() << "no error";
        } catch (const DeviceGone& e) {
            EXPECT_EQ(std::string(e.what()), "spidev /dev/spidev0.0: SPI_IOC_MESSAGE: " + errno_text(err));
        }
        bus.wait();  // the failed bytes are dropped, not sent again
        EXPECT_EQ(spi.attempts.size(), 1u);
    }
}

TEST(SpidevSeam, OtherErrorsAreBusErrors) {
    FakeSpi spi;
    spi.refuse = [](std::size_t) { return EIO; };
    glint::host::RecordingLines lines;
    SpidevBus bus(lines, with_max(4096), spi.fn());
    const std::uint8_t b = 0;
    bus.write(Dc::data, &b, 1);
    try {
        bus.wait();
        FAIL() << "no error";
    } catch (const DeviceGone&) {
        FAIL() << "EIO is not DeviceGone";
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()), "spidev /dev/spidev0.0: SPI_IOC_MESSAGE: " + errno_text(EIO));
    }
}

TEST(SpidevSeam, ResetDelayAndClock) {
    FakeSpi spi;
    std::vector<Event> timeline;
    TimelineLines lines(timeline);
    SpidevOptions o = with_max(4096);
    o.clock_hz = 24'000'000;
    SpidevBus bus(lines, o, spi.fn());
    lines.bus = &bus;
    EXPECT_EQ(bus.clock_hz(), 24'000'000u);
    const std::uint8_t b = 0x01;
    bus.write(Dc::command, &b, 1);
    bus.set_reset(true);  // sends the gathered byte first
    EXPECT_EQ(spi.transfers.size(), 1u);
    const auto start = Clock::now();
    bus.delay_ms(15);
    EXPECT_GE(Clock::now() - start, std::chrono::milliseconds(15));
    bus.set_reset(false);
    ASSERT_EQ(timeline.size(), 3u);
    EXPECT_EQ(timeline[1].line, Line::reset);
    EXPECT_FALSE(timeline[1].level);  // asserted = low
    EXPECT_EQ(timeline[1].at_byte, 1u);
    EXPECT_TRUE(timeline[2].level);
    bus.write(Dc::command, &b, 1);
    bus.delay_ms(0);  // a delay also sends what is gathered
    EXPECT_EQ(spi.transfers.size(), 2u);

    // Without a RESET line nothing is driven.
    std::vector<Event> none;
    TimelineLines no_reset(none, false);
    SpidevBus bus2(no_reset, with_max(4096), spi.fn());
    bus2.set_reset(true);
    bus2.set_reset(false);
    EXPECT_TRUE(none.empty());
}

TEST(SpidevSeam, DestructorSendsWhatIsGathered) {
    FakeSpi spi;
    glint::host::RecordingLines lines;
    {
        SpidevBus bus(lines, with_max(4096), spi.fn());
        const auto bytes = pattern(10);
        bus.write(Dc::data, bytes.data(), bytes.size());
    }
    EXPECT_EQ(spi.sizes(), std::vector<std::size_t>{10});
}

TEST(SpidevSeam, InvalidOptions) {
    FakeSpi spi;
    glint::host::RecordingLines lines;
    SpidevOptions mode = with_max(4096);
    mode.mode = 4;
    EXPECT_THROW(SpidevBus(lines, mode, spi.fn()), std::invalid_argument);
    SpidevOptions clock = with_max(4096);
    clock.clock_hz = 0;
    EXPECT_THROW(SpidevBus(lines, clock, spi.fn()), std::invalid_argument);
    EXPECT_THROW(SpidevBus(lines, with_max(4096), SpidevBus::Transfer{}), std::invalid_argument);
}

TEST(SpidevDefaults, MaxTransferFromBufsiz) {
    const std::string dir = ::testing::TempDir();
    const std::string good = dir + "/spidev_bufsiz_good", bad = dir + "/spidev_bufsiz_bad";
    std::ofstream(good) << "65536\n";
    std::ofstream(bad) << "lots\n";
    EXPECT_EQ(SpidevBus::default_max_transfer(good), 65536u);
    EXPECT_EQ(SpidevBus::default_max_transfer(bad), 4096u);
    EXPECT_EQ(SpidevBus::default_max_transfer(dir + "/spidev_bufsiz_missing"), 4096u);
    std::remove(good.c_str());
    std::remove(bad.c_str());
}

// ---- real opens, outside umockdev

TEST(SpidevOpen, MissingDeviceNamesThePath) {
    glint::host::RecordingLines lines;
    SpidevOptions o;
    o.device = "/nonexistent/spidev9.9";
    try {
        SpidevBus bus(lines, o);
        FAIL() << "opened a missing device";
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "spidev /nonexistent/spidev9.9: cannot open: " + errno_text(ENOENT) + " (is the SPI interface enabled? dtparam=spi=on)");
    }
}

TEST(SpidevOpen, NotASpidevDevice) {
    // Outside umockdev ENOTTY is an error: the bus would run at an unknown mode and clock.
    ASSERT_EQ(std::getenv("UMOCKDEV_DIR"), nullptr) << "registered to run outside umockdev-run";
    glint::host::RecordingLines lines;
    SpidevOptions o;
    o.device = "/dev/null";
    try {
        SpidevBus bus(lines, o);
        FAIL() << "/dev/null taken for spidev";
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()), "spidev /dev/null: SPI_IOC_WR_MODE: " + errno_text(ENOTTY));
    }
}

// libgpiod itself needs a GPIO chip, which neither the build machines nor umockdev have: only its errors.
TEST(GpiodLines, MissingChipNamesIt) {
    glint::host::GpiodOptions o;
    o.chip = "/nonexistent/gpiochip9";
    try {
        glint::host::GpiodLines lines(o);
        FAIL() << "opened a missing chip";
    } catch (const BusError& e) {
        EXPECT_EQ(std::string(e.what()), "/nonexistent/gpiochip9: cannot open GPIO chip: " + errno_text(ENOENT));
    }
}

TEST(GpiodLines, NotAChip) {
    glint::host::GpiodOptions o;
    o.chip = "/dev/null";
    EXPECT_THROW(glint::host::GpiodLines lines(o), BusError);
}

}  // namespace
