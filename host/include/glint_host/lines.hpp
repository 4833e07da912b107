// glint_host/lines.hpp — the control lines of an SPI panel (D/C, RESET, backlight) behind a small interface.
//
// Conventions
//   - Levels are electrical: set(Line::dc, true) drives D/C high (data). RESET is active-low on every panel
//     glint drives: set(Line::reset, false) holds the panel in reset.
//   - GpiodLines (gpiod_lines.cpp) is the libgpiod implementation (v1.6, Debian 12's; v2 when found at
//     build time); RecordingLines keeps every change with the bus byte count at which it happened, which is
//     how the tests check the sequencing: umockdev does not emulate GPIO chips (TESTRIGS §4), so the GPIO
//     side is tested through this interface and libgpiod's own part is only exercised against a real chip.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace glint::host {

enum class Line : std::uint8_t { dc, reset, backlight };

class Lines {
public:
    virtual ~Lines() = default;
    virtual void set(Line line, bool level) = 0;
    virtual bool has(Line line) const = 0;  // wired at all (backlight, RESET are optional)
};

// For tests: every change, with the number of bus bytes sent before it (set by the bus via `position`).
class RecordingLines : public Lines {
public:
    struct Change {
        Line line;
        bool level;
        std::uint64_t at_byte;
    };
    explicit RecordingLines(bool with_reset = true, bool with_backlight = true) : reset_(with_reset), backlight_(with_backlight) {}
    void set(Line line, bool level) override { changes.push_back({line, level, position}); }
    bool has(Line line) const override { return line == Line::dc || (line == Line::reset ? reset_ : backlight_); }
    std::vector<Change> changes;
    std::uint64_t position = 0;  // the bus keeps it current

private:
    bool reset_, backlight_;
};

}  // namespace glint::host
