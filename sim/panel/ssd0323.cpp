// SSD0323 (Solomon 16-grey OLED, OSRAM Pictiva 128x64) as QEMU's hw/display/ssd0323.c models it (DISPLAYS.md
// 1.6), plus the real chip's remap bits and display on/off: every command and parameter with D/C low, RAM data
// with D/C high. RAM is byte columns of two pixels (the high nibble the left one) by ram_height rows.
#include "families.hpp"

namespace glint::sim::detail {

namespace {

// Remap register bits.
constexpr std::uint8_t column_remap = 0x01, nibble_remap = 0x02, vertical_increment = 0x04, com_remap = 0x10;
constexpr int visible_rows = 64;  // QEMU draws rows 0..63 of the 80

class Ssd0323 final : public PanelEmulator {
public:
    explicit Ssd0323(const panel::PanelSpec& spec)
        : PanelEmulator(spec, Framing::params_low),
          byte_columns_(spec.ram_width / 2),
          ram_(static_cast<std::size_t>(spec.ram_width / 2) * spec.ram_height, 0) {
        power_on();
    }

protected:
    Command command(std::uint8_t code) const override {
        switch (code) {
        case 0x15: return {"SETCOLUMN", 2};
        case 0x75: return {"SETROW", 2};
        case 0x81: return {"CONTRAST", 1};
        case 0x84: return {"CURRENT_QUARTER", 0};
        case 0x85: return {"CURRENT_HALF", 0};
        case 0x86: return {"CURRENT_FULL", 0};
        case 0xA0: return {"SETREMAP", 1};
        case 0xA1: return {"STARTLINE", 1};
        case 0xA2: return {"DISPLAYOFFSET", 1};
        case 0xA4: return {"NORMALDISPLAY", 0};
        case 0xA5: return {"DISPLAYMODE_A5", 0};
        case 0xA6: return {"DISPLAYMODE_A6", 0};
        case 0xA7: return {"INVERTDISPLAY", 0};
        case 0xA8: return {"MUXRATIO", 1};
        case 0xAD: return {"MASTERCONFIG", 1};
        case 0xAE: return {"DISPLAYOFF", 0};
        case 0xAF: return {"DISPLAYON", 0};
        case 0xB1: return {"PHASELENGTH", 1};
        case 0xB2: return {"ROWPERIOD", 1};
        case 0xB3: return {"CLOCKDIV", 1};
        case 0xB8: return {"GREYTABLE", 8};
        case 0xBC: return {"PRECHARGE", 1};
        case 0xBE: return {"VCOMH", 1};
        case 0xBF: return {"VSL", 1};
        case 0xE3: return {"NOP", 0};
        default: return {};
        }
    }

    void execute(std::uint8_t code, const std::uint8_t* p) override {
        switch (code) {
        case 0x15:
            set_range(code, p, byte_columns_, "byte columns", cols_);
            c_ = cols_.start;
            break;
        case 0x75:
            set_range(code, p, spec().ram_height, "rows", rows_);
            r_ = rows_.start;
            break;
        case 0xA0: remap_ = p[0]; break;
        case 0xA4:
        case 0xA7: inverse_ = code == 0xA7; break;
        case 0xAE:
        case 0xAF: on_ = code == 0xAF; break;
        default: break;  // what QEMU ignores too: currents, timing, voltages, grey table, start line, A5, A6
        }
    }

    void data(std::uint8_t byte) override {
        if (!cols_.set || !rows_.set)
            fail(std::string("RAM data before a window was set (") +
                 (cols_.set ? "SETROW (0x75)" : rows_.set ? "SETCOLUMN (0x15)" : "SETCOLUMN (0x15) and SETROW (0x75)") +
                 " missing since reset)");
        const int x = remap_ & column_remap ? byte_columns_ - 1 - c_ : c_;
        const auto stored = remap_ & nibble_remap ? static_cast<std::uint8_t>(byte << 4 | byte >> 4) : byte;
        ram_[static_cast<std::size_t>(r_) * static_cast<std::size_t>(byte_columns_) + static_cast<std::size_t>(x)] = stored;
        count_pixels(2);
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

    void power_on() override {
        remap_ = 0;
        inverse_ = on_ = false;
        cols_ = rows_ = {};
        c_ = r_ = 0;
    }

    bool showing() const override { return on_; }

    Rgb physical(int px, int py) const override {
        if (py >= visible_rows) return {};
        const int row = remap_ & com_remap ? visible_rows - 1 - py : py;
        const unsigned b = ram_[static_cast<std::size_t>(row) * static_cast<std::size_t>(byte_columns_) + static_cast<std::size_t>(px / 2)];
        unsigned n = px % 2 == 0 ? b >> 4 : b & 0x0F;
        if (inverse_) n = 15 - n;
        const auto v = static_cast<std::uint8_t>(n * 17);
        return {v, v, v};
    }

private:
    struct Range {
        int start = 0, end = 0;
        bool set = false;
    };

    void set_range(std::uint8_t code, const std::uint8_t* p, int limit, const char* what, Range& range) {
        if (p[0] > p[1]) fail(name_of(code) + " start " + std::to_string(p[0]) + " > end " + std::to_string(p[1]));
        if (p[1] >= limit) fail(name_of(code) + " end " + std::to_string(p[1]) + " beyond the " + std::to_string(limit) + " " + what);
        range = {p[0], p[1], true};
    }

    const int byte_columns_;
    std::vector<std::uint8_t> ram_;  // row-major by row address; byte columns after the column and nibble remaps

    std::uint8_t remap_ = 0;
    bool inverse_ = false, on_ = false;
    Range cols_, rows_;
    int c_ = 0, r_ = 0;  // the address pointer
};

}  // namespace

std::unique_ptr<PanelEmulator> make_ssd0323(const panel::PanelSpec& spec) { return std::make_unique<Ssd0323>(spec); }

}  // namespace glint::sim::detail
