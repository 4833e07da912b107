// SSD1306 (Solomon monochrome OLED): every command and parameter with D/C low, GDDRAM data with D/C high
// (DISPLAYS.md 1.4). GDDRAM is pages of 8 rows, a byte one column of a page, bit 0 its top row.
#include "families.hpp"

namespace glint::sim::detail {

namespace {

enum class Addressing : std::uint8_t { horizontal = 0, vertical = 1, page = 2 };

class Ssd1306 final : public PanelEmulator {
public:
    explicit Ssd1306(const panel::PanelSpec& spec)
        : PanelEmulator(spec, Framing::params_low),
          pages_(spec.ram_height / 8),
          ram_(static_cast<std::size_t>(spec.ram_width) * static_cast<std::size_t>(spec.ram_height / 8), 0) {
        power_on();
    }

protected:
    // Mnemonics as Adafruit's SSD1306 library names them.
    Command command(std::uint8_t code) const override {
        if (code <= 0x0F) return {"SETLOWCOLUMN", 0};
        if (code <= 0x1F) return {"SETHIGHCOLUMN", 0};
        if (code >= 0x40 && code <= 0x7F) return {"SETSTARTLINE", 0};
        if (code >= 0xB0 && code <= 0xB7) return {"PAGESTART", 0};
        switch (code) {
        case 0x20: return {"MEMORYMODE", 1};
        case 0x21: return {"COLUMNADDR", 2};
        case 0x22: return {"PAGEADDR", 2};
        case 0x2E: return {"DEACTIVATE_SCROLL", 0};
        case 0x81: return {"SETCONTRAST", 1};
        case 0x8D: return {"CHARGEPUMP", 1};
        case 0xA0:
        case 0xA1: return {"SEGREMAP", 0};
        case 0xA4: return {"DISPLAYALLON_RESUME", 0};
        case 0xA5: return {"DISPLAYALLON", 0};
        case 0xA6: return {"NORMALDISPLAY", 0};
        case 0xA7: return {"INVERTDISPLAY", 0};
        case 0xA8: return {"SETMULTIPLEX", 1};
        case 0xAE: return {"DISPLAYOFF", 0};
        case 0xAF: return {"DISPLAYON", 0};
        case 0xC0: return {"COMSCANINC", 0};
        case 0xC8: return {"COMSCANDEC", 0};
        case 0xD3: return {"SETDISPLAYOFFSET", 1};
        case 0xD5: return {"SETDISPLAYCLOCKDIV", 1};
        case 0xD9: return {"SETPRECHARGE", 1};
        case 0xDA: return {"SETCOMPINS", 1};
        case 0xDB: return {"SETVCOMDETECT", 1};
        case 0xE3: return {"NOP", 0};
        default: return {};
        }
    }

    void execute(std::uint8_t code, const std::uint8_t* p) override {
        if (code <= 0x0F) {
            col_ = (col_ & 0xF0) | code;
            low_set_ = true;
        } else if (code <= 0x1F) {
            col_ = (col_ & 0x0F) | (code & 0x0F) << 4;
            high_set_ = true;
        } else if (code >= 0x40 && code <= 0x7F) {
            start_line_ = code & 0x3F;
        } else if (code >= 0xB0 && code <= 0xB7) {
            page_ = code & 0x07;
            if (page_ >= pages_) fail(name_of(code) + " page " + std::to_string(page_) + " beyond the " + std::to_string(pages_) + " pages");
            page_set_ = true;
        } else {
            switch (code) {
            case 0x20:
                if (p[0] > 2) fail(name_of(code) + " mode " + hex(p[0]) + " is none of 0 (horizontal), 1 (vertical), 2 (page)");
                mode_ = static_cast<Addressing>(p[0]);
                break;
            case 0x21:
                set_range(code, p, spec().ram_width, "columns", col_start_, col_end_);
                col_ = col_start_;
                col_range_set_ = true;
                break;
            case 0x22:
                set_range(code, p, pages_, "pages", page_start_, page_end_);
                page_ = page_start_;
                page_range_set_ = true;
                break;
            case 0x8D:
                if (p[0] != 0x14 && p[0] != 0x10) fail(name_of(code) + " value " + hex(p[0]) + " is neither 0x14 (on) nor 0x10 (off)");
                pump_ = p[0] == 0x14;
                break;
            case 0xA0:
            case 0xA1: seg_remap_ = code == 0xA1; break;
            case 0xA4:
            case 0xA5: all_on_ = code == 0xA5; break;
            case 0xA6:
            case 0xA7: inverse_ = code == 0xA7; break;
            case 0xA8:
                if (p[0] < 15 || p[0] >= spec().ram_height)
                    fail(name_of(code) + " " + std::to_string(p[0]) + " (" + std::to_string(p[0] + 1) + " rows) outside 16.." +
                         std::to_string(spec().ram_height) + " rows");
                mux_ = p[0] + 1;
                break;
            case 0xAE:
            case 0xAF: on_ = code == 0xAF; break;
            case 0xC0:
            case 0xC8: com_remap_ = code == 0xC8; break;
            case 0xD3:
                if (p[0] > 63) fail(name_of(code) + " offset " + std::to_string(p[0]) + " beyond 63");
                display_offset_ = p[0];
                break;
            default: break;  // scroll off, contrast, clock, precharge, COM pins, VCOMH, NOP: not part of the picture
            }
        }
    }

    void data(std::uint8_t byte) override {
        // Page mode addresses with PAGESTART and both column nibbles, the other modes with the two ranges.
        if (mode_ == Addressing::page ? !(page_set_ && low_set_ && high_set_) : !(col_range_set_ && page_range_set_))
            fail(std::string("GDDRAM data before a window was set since reset: ") +
                 (mode_ == Addressing::page ? "page addressing needs PAGESTART (0xB0-0xB7), SETLOWCOLUMN (0x00-0x0F) and "
                                              "SETHIGHCOLUMN (0x10-0x1F)"
                                            : "horizontal/vertical addressing needs COLUMNADDR (0x21) and PAGEADDR (0x22)"));
        if (col_ >= spec().ram_width)
            fail("GDDRAM data at column " + std::to_string(col_) + " (SETLOWCOLUMN/SETHIGHCOLUMN 0x00-0x1F) beyond the " +
                 std::to_string(spec().ram_width) + " columns");
        const int x = seg_remap_ ? spec().ram_width - 1 - col_ : col_;
        ram_[static_cast<std::size_t>(page_) * spec().ram_width + static_cast<std::size_t>(x)] = byte;
        count_pixels(8);
        switch (mode_) {
        case Addressing::horizontal:
            if (++col_ > col_end_) {
                col_ = col_start_;
                if (++page_ > page_end_) page_ = page_start_;
            }
            break;
        case Addressing::vertical:
            if (++page_ > page_end_) {
                page_ = page_start_;
                if (++col_ > col_end_) col_ = col_start_;
            }
            break;
        case Addressing::page:
            if (++col_ > col_end_) col_ = col_start_;  // the page stays
            break;
        }
    }

    void power_on() override {
        mode_ = Addressing::page;
        col_start_ = col_ = page_start_ = page_ = 0;
        col_end_ = spec().ram_width - 1;
        page_end_ = pages_ - 1;
        col_range_set_ = page_range_set_ = page_set_ = low_set_ = high_set_ = false;
        start_line_ = display_offset_ = 0;
        mux_ = spec().ram_height;
        seg_remap_ = com_remap_ = all_on_ = inverse_ = on_ = pump_ = false;
    }

    bool showing() const override { return on_ && pump_; }

    Rgb physical(int px, int py) const override {
        if (py >= mux_) return {};  // no COM drives this row
        const int com = com_remap_ ? mux_ - 1 - py : py;
        const int row = (com + start_line_ + display_offset_) % spec().ram_height;
        const bool bit = ram_[static_cast<std::size_t>(row / 8) * spec().ram_width + static_cast<std::size_t>(px)] >> (row % 8) & 1;
        const bool lit = all_on_ || bit != inverse_;
        return lit ? Rgb{255, 255, 255} : Rgb{};
    }

private:
    void set_range(std::uint8_t code, const std::uint8_t* p, int limit, const char* what, int& start, int& end) {
        if (p[0] > p[1]) fail(name_of(code) + " start " + std::to_string(p[0]) + " > end " + std::to_string(p[1]));
        if (p[1] >= limit) fail(name_of(code) + " end " + std::to_string(p[1]) + " beyond the " + std::to_string(limit) + " " + what);
        start = p[0];
        end = p[1];
    }

    const int pages_;
    std::vector<std::uint8_t> ram_;  // page-major: ram_[page * ram_width + column], columns after the segment remap

    Addressing mode_ = Addressing::page;
    int col_start_ = 0, col_end_ = 0, page_start_ = 0, page_end_ = 0;  // the ranges of COLUMNADDR and PAGEADDR
    int col_ = 0, page_ = 0;                                           // the pointer
    bool col_range_set_ = false, page_range_set_ = false, page_set_ = false, low_set_ = false, high_set_ = false;
    int start_line_ = 0, display_offset_ = 0, mux_ = 0;
    bool seg_remap_ = false, com_remap_ = false, all_on_ = false, inverse_ = false, on_ = false, pump_ = false;
};

}  // namespace

std::unique_ptr<PanelEmulator> make_ssd1306(const panel::PanelSpec& spec) { return std::make_unique<Ssd1306>(spec); }

}  // namespace glint::sim::detail
