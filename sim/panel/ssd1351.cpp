// SSD1351 (Solomon RGB OLED): commands with D/C low, their parameters and the pixels after WRITERAM with D/C
// high (DISPLAYS.md 1.5). RGB565 pixels through the remap register 0xA0; start line and COM remap on the scan.
#include <utility>

#include "families.hpp"

namespace glint::sim::detail {

namespace {

constexpr std::uint8_t writeram = 0x5C, commandlock = 0xFD;
// Remap register bits.
constexpr std::uint8_t vertical_increment = 0x01, column_remap = 0x02, colour_cba = 0x04, com_remap = 0x10;

class Ssd1351 final : public PanelEmulator {
public:
    explicit Ssd1351(const panel::PanelSpec& spec)
        : PanelEmulator(spec, Framing::params_high), ram_(static_cast<std::size_t>(spec.ram_width) * spec.ram_height, 0) {
        power_on();
    }

protected:
    // Mnemonics as Adafruit's SSD1351 library names them.
    Command command(std::uint8_t code) const override {
        switch (code) {
        case 0x15: return {"SETCOLUMN", 2};
        case 0x75: return {"SETROW", 2};
        case writeram: return {"WRITERAM", open_ended};
        case 0xA0: return {"SETREMAP", 1};
        case 0xA1: return {"STARTLINE", 1};
        case 0xA2: return {"DISPLAYOFFSET", 1};
        case 0xA4: return {"DISPLAYALLOFF", 0};
        case 0xA5: return {"DISPLAYALLON", 0};
        case 0xA6: return {"NORMALDISPLAY", 0};
        case 0xA7: return {"INVERTDISPLAY", 0};
        case 0xAB: return {"FUNCTIONSELECT", 1};
        case 0xAE: return {"DISPLAYOFF", 0};
        case 0xAF: return {"DISPLAYON", 0};
        case 0xB1: return {"PRECHARGE", 1};
        case 0xB2: return {"DISPLAYENHANCE", 3};
        case 0xB3: return {"CLOCKDIV", 1};
        case 0xB4: return {"SETVSL", 3};
        case 0xB5: return {"SETGPIO", 1};
        case 0xB6: return {"PRECHARGE2", 1};
        case 0xB8: return {"SETGRAY", 63};
        case 0xB9: return {"USELUT", 0};
        case 0xBB: return {"PRECHARGELEVEL", 1};
        case 0xBE: return {"VCOMH", 1};
        case 0xC1: return {"CONTRASTABC", 3};
        case 0xC7: return {"CONTRASTMASTER", 1};
        case 0xCA: return {"MUXRATIO", 1};
        case commandlock: return {"COMMANDLOCK", 1};
        default: return {};
        }
    }

    void execute(std::uint8_t code, const std::uint8_t* p) override {
        // A locked chip ignores everything but the unlock: a driver that locks it and goes on is wrong.
        if (locked_ && code != commandlock) fail(name_of(code) + " sent while the command lock is set (COMMANDLOCK 0x16)");
        switch (code) {
        case 0x15: set_range(code, p, spec().ram_width, "columns", cols_); break;
        case 0x75: set_range(code, p, spec().ram_height, "rows", rows_); break;
        case writeram:
            c_ = cols_.start;
            r_ = rows_.start;
            pixel_bytes_ = 0;
            break;
        case 0xA0: remap_ = p[0]; break;
        case 0xA1: start_line_ = p[0]; break;
        case 0xA2:
            if (p[0] != 0) fail(name_of(code) + " offset " + std::to_string(p[0]) + " not supported (only 0)");
            break;
        case 0xA4:
        case 0xA5:
        case 0xA6:
        case 0xA7: mode_ = code; break;
        case 0xAE: on_ = false; break;
        case 0xAF: on_ = true; break;
        case commandlock:
            // 0x12/0x16 unlock/lock the interface, 0xB0/0xB1 guard A2, B1, B3, BB, BE, C1 (not modelled).
            if (p[0] != 0x12 && p[0] != 0x16 && p[0] != 0xB0 && p[0] != 0xB1)
                fail(name_of(code) + " value " + hex(p[0]) + " is none of 0x12, 0x16, 0xB0, 0xB1");
            if (p[0] == 0x12 || p[0] == 0x16) locked_ = p[0] == 0x16;
            break;
        default: break;  // timing, voltages, contrast, grey table, GPIO: not part of the picture
        }
    }

    void data(std::uint8_t byte) override {
        if (!cols_.set || !rows_.set)
            fail(name_of(writeram) + " data before a window was set (" +
                 (cols_.set ? "SETROW (0x75)" : rows_.set ? "SETCOLUMN (0x15)" : "SETCOLUMN (0x15) and SETROW (0x75)") +
                 " missing since reset)");
        if ((remap_ & 0xC0) != 0x40)
            fail(name_of(writeram) + " data: remap " + hex(remap_) + " does not select 65k colours (bits 7:6 must be 01)");
        if (pixel_bytes_++ % 2 == 0) {
            high_ = byte;
            return;
        }
        const int x = remap_ & column_remap ? spec().ram_width - 1 - c_ : c_;
        ram_[static_cast<std::size_t>(r_) * spec().ram_width + static_cast<std::size_t>(x)] =
            static_cast<std::uint16_t>(high_ << 8 | byte);
        count_pixels(1);
        if (remap_ & vertical_increment) {
            if (++r_ > rows_.end) {
                r_ = rows_.start;
                if (++c_ > cols_.end) c_ = cols_.start;
            }
        } else if (++c_ > cols_.end) {
            c_ = cols_.start;
            if (++r_ > rows_.end) r_ = rows_.start;
        }
    }

    void end_data() override {
        if (pixel_bytes_ % 2 != 0)
            fail(name_of(writeram) + " ended after an odd number of pixel bytes (" + std::to_string(pixel_bytes_) + ")");
    }

    void power_on() override {
        remap_ = 0x40;  // the datasheet's reset value: 65k colours, horizontal increment, no remaps
        start_line_ = 0;
        mode_ = 0xA6;
        on_ = locked_ = false;
        cols_ = rows_ = {};
        pixel_bytes_ = 0;
    }

    bool showing() const override { return on_; }

    Rgb physical(int px, int py) const override {
        if (mode_ == 0xA4) return {};
        if (mode_ == 0xA5) return {255, 255, 255};
        // Display row py scans COM py (or the mirrored one), which shows RAM row (row + start line).
        const int h = spec().ram_height;
        const int display_row = remap_ & com_remap ? h - 1 - py : py;
        const int r = (display_row + start_line_) % h;
        const unsigned v = ram_[static_cast<std::size_t>(r) * spec().ram_width + static_cast<std::size_t>(px)];
        Rgb c{widen5(v >> 11), widen6(v >> 5 & 63), widen5(v & 31)};
        if (((remap_ & colour_cba) != 0) != spec().bgr) std::swap(c.r, c.b);
        if (mode_ == 0xA7)
            for (std::uint8_t* ch : {&c.r, &c.g, &c.b}) *ch = static_cast<std::uint8_t>(255 - *ch);
        return c;
    }

private:
    struct Range {
        int start = 0, end = 0;
        bool set = false;
    };

    void set_range(std::uint8_t code, const std::uint8_t* p, int limit, const char* what, Range& range) {
        if (p[0] > p[1]) fail(name_of(code) + " start " + std::to_string(p[0]) + " > end " + std::to_string(p[1]));
        if (p[1] >= limit)
            fail(name_of(code) + " end " + std::to_string(p[1]) + " beyond the " + std::to_string(limit) + " " + what);
        range = {p[0], p[1], true};
    }

    std::vector<std::uint16_t> ram_;  // row-major by row address; columns after the column remap

    std::uint8_t remap_ = 0, start_line_ = 0, mode_ = 0;  // mode_: the last of A4..A7
    bool on_ = false, locked_ = false;
    Range cols_, rows_;

    // The WRITERAM in progress.
    int c_ = 0, r_ = 0;
    std::uint64_t pixel_bytes_ = 0;
    std::uint8_t high_ = 0;
};

}  // namespace

std::unique_ptr<PanelEmulator> make_ssd1351(const panel::PanelSpec& spec) { return std::make_unique<Ssd1351>(spec); }

}  // namespace glint::sim::detail
