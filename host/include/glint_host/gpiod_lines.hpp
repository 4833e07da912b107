// glint_host/gpiod_lines.hpp — a panel's control lines (D/C, RESET, backlight) as GPIO character-device
// lines through libgpiod.
//
// Conventions
//   - libgpiod v1.6 (Debian 12) is the implementation built and exercised here; with libgpiod >= 2.0 found
//     at build time a v2 implementation is compiled instead (GLINT_GPIOD_V2, set by host/CMakeLists.txt).
//     Neither touches real lines on the build machines (no GPIO chips; umockdev does not emulate them), so
//     only the error paths that need no chip are tested.
//   - All lines are requested as outputs at construction with the levels of an idle panel: D/C low, RESET
//     high (not in reset), backlight on (high). Everything is released in the destructor.
//   - Errors are BusError naming chip, line and errno's text, e.g.
//     "gpiochip0 line 25: already in use (EBUSY) by \"spi0 CS0\"".
//   - The header names no libgpiod type, so either version builds behind the same interface.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "glint_host/bus.hpp"
#include "glint_host/lines.hpp"

namespace glint::host {

struct GpiodOptions {
    // As gpiod_chip_open_lookup() takes it: a path ("/dev/gpiochip0"), a name ("gpiochip0"), a number ("0")
    // or (v1 only) a label ("pinctrl-bcm2711").
    std::string chip = "gpiochip0";
    unsigned dc = 25;                         // the common Raspberry Pi HAT wiring: D/C on GPIO 25,
    std::optional<unsigned> reset = 27;       // RESET on GPIO 27,
    std::optional<unsigned> backlight;        // backlight often hard-wired on (GPIO 24 or 18 when switched)
    std::string consumer = "glint";
};

class GpiodLines : public Lines {
public:
    explicit GpiodLines(const GpiodOptions& options);
    ~GpiodLines() override;
    GpiodLines(const GpiodLines&) = delete;
    GpiodLines& operator=(const GpiodLines&) = delete;

    void set(Line line, bool level) override;  // a line that is not wired: nothing happens
    bool has(Line line) const override;
    const std::string& chip_name() const;      // as the messages name it

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace glint::host
