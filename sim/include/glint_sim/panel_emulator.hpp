// glint_sim/panel_emulator.hpp — what a panel's glass shows, rebuilt from the bytes a driver sends and the
// D/C level they came with: the host simulator's stand-in for the panels of glint/panel/panels.hpp.
//
// Conventions
//   - A PanelEmulator is a Bus (glint/panel/bus.hpp): a driver template takes a PanelEmulator& as it would take
//     an SPI bus. One emulator per PanelSpec; the spec must outlive it.
//   - Strict: every byte a real controller would reject, drop, or act on undefinedly is a PanelStreamError,
//     so a driver bug shows as an error and never as silently wrong pixels. After an error the emulator's
//     state is unspecified: build a new one.
//   - Errors read "<panel>: byte <n>: <command> <what was wrong>", the command as "RAMWR (0x2C)" (or bare hex
//     where a byte is not a known command). n is the count of bytes received before the offending one (at
//     finish(): all bytes received), counted since construction: resets and reset_stats() do not restart it.
//   - RAM starts black and survives resets; registers return to their power-on values on SWRESET (MIPI-DCS)
//     or when the RESET line is released. Power-on: display off, which (like sleep and "not initialised")
//     shows all black.
//   - Time passes only in delay_ms(). Commands that need quiet time (SWRESET, SLPOUT on MIPI-DCS) make the
//     next command an error if it comes sooner.
//   - Address-side remaps (MADCTL on MIPI-DCS, column and nibble remap on Solomon parts) act when a pixel is
//     written, as the SSD1306 datasheet says of its segment remap; scan-side settings (COM remap, start line,
//     display offset, colour order, inversion, display on/off) act on what glass() shows now.
//   - glass() is the viewer's picture: the spec's glass rectangle of RAM, mounting mirrors applied, RGB888
//     row-major. Colours: RGB565 channels to 8 bits as round(v*255/31), round(v*255/63); grey n as n*17; a lit
//     monochrome pixel white.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "glint/panel/bus.hpp"
#include "glint/panel/panels.hpp"

namespace glint::sim {

struct PanelStreamError : std::runtime_error {
    using runtime_error::runtime_error;
};

class PanelEmulator {
public:
    // Picks the controller family from spec.controller; MIPI-DCS parts also need the vendor command set,
    // which only the name says (prefix st7789, ili9341 or st7735): another name is std::invalid_argument.
    static std::unique_ptr<PanelEmulator> make(const panel::PanelSpec& spec);
    virtual ~PanelEmulator();
    PanelEmulator(const PanelEmulator&) = delete;
    PanelEmulator& operator=(const PanelEmulator&) = delete;

    // The bus side, exactly glint/panel/bus.hpp's members.
    void write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n);  // throws PanelStreamError
    void wait() {}
    void set_reset(bool asserted);    // the RESET line: writes while asserted are errors; release = power-on
    void delay_ms(std::uint32_t ms);  // the only thing that advances the clock
    void finish();                    // end of stream: throws if a command or pixel is left incomplete

    std::vector<std::uint8_t> glass() const;  // glass_width x glass_height, RGB888, 3 bytes per pixel
    int glass_width() const { return spec_.glass_width; }
    int glass_height() const { return spec_.glass_height; }
    const panel::PanelSpec& spec() const { return spec_; }
    std::uint64_t bytes_received() const { return offset_; }
    std::uint64_t clock_ms() const { return clock_ms_; }

    // command_bytes: D/C low; data_bytes: D/C high; pixels: written to RAM; writes: calls of write().
    struct Stats {
        std::uint64_t command_bytes = 0, data_bytes = 0, pixels = 0, writes = 0;
    };
    const Stats& stats() const { return stats_; }
    void reset_stats() { stats_ = {}; }

protected:
    struct Rgb {
        std::uint8_t r = 0, g = 0, b = 0;
    };
    // A command byte as the family knows it: its mnemonic (nullptr: not a command of this controller) and
    // its parameter count, or open_ended for a RAM write whose data runs until the next command.
    struct Command {
        const char* name = nullptr;
        int params = 0;
    };
    static constexpr int open_ended = -1;
    // Where parameters travel: with D/C high (MIPI-DCS, SSD1351; D/C high after a RAM write command is
    // pixels) or with D/C low like their command (SSD1306, SSD0323; every D/C-high byte is RAM data).
    enum class Framing { params_high, params_low };

    PanelEmulator(const panel::PanelSpec& spec, Framing framing);

    // The family's hooks. The base frames bytes into commands and parameters and reports framing errors.
    virtual Command command(std::uint8_t code) const = 0;
    virtual void execute(std::uint8_t code, const std::uint8_t* params) = 0;  // all parameters arrived
    virtual void data(std::uint8_t byte) = 0;  // a RAM data byte (params_high: only within an open-ended command)
    virtual void end_data() {}                 // the open-ended command ends here (next command or finish())
    virtual void power_on() = 0;               // registers to power-on values (derived constructors call it)
    virtual bool showing() const = 0;          // false: the glass is black
    virtual Rgb physical(int px, int py) const = 0;  // what physical RAM position (px, py) shows

    std::string name_of(std::uint8_t code) const;       // "RAMWR (0x2C)", or "0x2C" for an unknown byte
    [[noreturn]] void fail(const std::string& what) const;  // "<panel>: byte <n>: " + what
    void needs_quiet(std::uint8_t code, std::uint32_t ms);  // the next command may come ms after this one
    void count_pixels(std::uint64_t n) { stats_.pixels += n; }

private:
    void take(panel::Dc dc, std::uint8_t byte);
    void begin(std::uint8_t code);
    void parameter(std::uint8_t byte);
    [[noreturn]] void truncated(const char* where) const;

    const panel::PanelSpec& spec_;
    const Framing framing_;
    Stats stats_;
    std::uint64_t offset_ = 0;  // bytes received before the current one
    std::uint64_t clock_ms_ = 0;
    bool reset_asserted_ = false;

    // The command being framed.
    bool have_command_ = false;
    std::uint8_t code_ = 0;
    int params_needed_ = 0, params_got_ = 0;  // params_needed_ == open_ended: data follows
    std::uint8_t params_[64] = {};  // room for the longest: SSD1351's grey table, 63 bytes

    // Quiet time the last timed command asked for.
    std::uint8_t quiet_code_ = 0;
    std::uint64_t quiet_since_ = 0;
    std::uint32_t quiet_ms_ = 0;
};

}  // namespace glint::sim
