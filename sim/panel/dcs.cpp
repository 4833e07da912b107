// MIPI-DCS controllers (ST7789, ILI9341, ST7735): the DCS commands of DISPLAYS.md 1.0 and each part's vendor
// registers, which are accepted by their exact parameter count and do not change the picture; RGB565
// pixels through the MADCTL address mapping.
#include <span>
#include <string_view>
#include <utility>

#include "families.hpp"

namespace glint::sim::detail {

namespace {

struct Vendor {
    std::uint8_t code;
    std::uint8_t params;
    const char* name;
};

// Register names as the Linux drivers spell them (DISPLAYS.md 1.1-1.3).
constexpr Vendor st7789_vendor[] = {
    {0xB0, 2, "RAMCTRL"}, {0xB1, 3, "RGBCTRL"},  {0xB2, 5, "PORCTRL"},  {0xB7, 1, "GCTRL"},     {0xBB, 1, "VCOMS"},
    {0xC0, 1, "LCMCTRL"}, {0xC2, 1, "VDVVRHEN"}, {0xC3, 1, "VRHS"},     {0xC4, 1, "VDVS"},      {0xC5, 1, "VCMOFSET"},
    {0xC6, 1, "FRCTRL2"}, {0xD0, 2, "PWCTRL1"},  {0xE0, 14, "PVGAMCTRL"}, {0xE1, 14, "NVGAMCTRL"},
};
constexpr Vendor ili9341_vendor[] = {
    {0xCF, 3, "PWCTRLB"}, {0xED, 4, "PWRSEQ"},  {0xE8, 3, "DTCTRLA"},   {0xCB, 5, "PWCTRLA"},   {0xF7, 1, "PUMPCTRL"},
    {0xEA, 2, "DTCTRLB"}, {0xC0, 1, "PWCTRL1"}, {0xC1, 1, "PWCTRL2"},   {0xC5, 2, "VMCTRL1"},   {0xC7, 1, "VMCTRL2"},
    {0xB1, 2, "FRMCTR1"}, {0xF2, 1, "EN3GAM"},  {0xE0, 15, "PGAMCTRL"}, {0xE1, 15, "NGAMCTRL"}, {0xB7, 1, "ETMOD"},
    {0xB6, 4, "DISCTRL"},
};
constexpr Vendor st7735_vendor[] = {
    {0xB1, 3, "FRMCTR1"}, {0xB2, 3, "FRMCTR2"}, {0xB3, 6, "FRMCTR3"}, {0xB4, 1, "INVCTR"},   {0xB6, 2, "DISSET5"},
    {0xC0, 3, "PWCTR1"},  {0xC1, 1, "PWCTR2"},  {0xC2, 2, "PWCTR3"},  {0xC3, 2, "PWCTR4"},   {0xC4, 2, "PWCTR5"},
    {0xC5, 1, "VMCTR1"},  {0xFC, 2, "PWCTR6"},  {0xE0, 16, "GMCTRP1"}, {0xE1, 16, "GMCTRN1"},
};

constexpr std::uint8_t ramwr = 0x2C;
constexpr std::uint8_t madctl_my = 0x80, madctl_mx = 0x40, madctl_mv = 0x20, madctl_bgr = 0x08;

class Dcs final : public PanelEmulator {
public:
    Dcs(const panel::PanelSpec& spec, std::span<const Vendor> vendor)
        : PanelEmulator(spec, Framing::params_high),
          vendor_(vendor),
          ram_(static_cast<std::size_t>(spec.ram_width) * spec.ram_height, 0) {
        power_on();
    }

protected:
    Command command(std::uint8_t code) const override {
        switch (code) {
        case 0x00: return {"NOP", 0};
        case 0x01: return {"SWRESET", 0};
        case 0x10: return {"SLPIN", 0};
        case 0x11: return {"SLPOUT", 0};
        case 0x12: return {"PTLON", 0};
        case 0x13: return {"NORON", 0};
        case 0x20: return {"INVOFF", 0};
        case 0x21: return {"INVON", 0};
        case 0x26: return {"GAMSET", 1};
        case 0x28: return {"DISPOFF", 0};
        case 0x29: return {"DISPON", 0};
        case 0x2A: return {"CASET", 4};
        case 0x2B: return {"RASET", 4};
        case ramwr: return {"RAMWR", open_ended};
        case 0x34: return {"TEOFF", 0};
        case 0x35: return {"TEON", 1};
        case 0x36: return {"MADCTL", 1};
        case 0x37: return {"VSCSAD", 2};
        case 0x38: return {"IDMOFF", 0};
        case 0x39: return {"IDMON", 0};
        case 0x3A: return {"COLMOD", 1};
        default: break;
        }
        for (const Vendor& v : vendor_)
            if (v.code == code) return {v.name, v.params};
        return {};
    }

    void execute(std::uint8_t code, const std::uint8_t* p) override {
        switch (code) {
        case 0x01:
            power_on();
            needs_quiet(code, 5);
            break;
        case 0x10: awake_ = false; break;
        case 0x11:
            awake_ = true;
            needs_quiet(code, 5);
            break;
        case 0x20: invon_ = false; break;
        case 0x21: invon_ = true; break;
        case 0x28: on_ = false; break;
        case 0x29: on_ = true; break;
        case 0x2A: set_range(code, p, columns(), "columns", cols_); break;
        case 0x2B: set_range(code, p, rows(), "rows", rows_); break;
        case ramwr:
            c_ = cols_.start;
            r_ = rows_.start;
            pixel_bytes_ = 0;
            checked_ = false;
            break;
        case 0x36: madctl_ = p[0]; break;
        case 0x37:
            if (const int start = p[0] << 8 | p[1]; start != 0)
                fail(name_of(code) + " scroll start " + std::to_string(start) + " not supported (only 0)");
            break;
        case 0x38: idle_ = false; break;
        case 0x39: idle_ = true; break;
        case 0x3A: colmod_ = p[0]; break;
        default: break;  // NOP, PTLON, NORON, GAMSET, TEOFF, TEON and vendor registers leave the picture as it is
        }
    }

    void data(std::uint8_t byte) override {
        if (!checked_) {  // once per RAMWR: no command, hence no state, changes until it ends
            if (!cols_.set || !rows_.set)
                fail(name_of(ramwr) + " data before a column/row window was set (" +
                     (cols_.set ? "RASET" : rows_.set ? "CASET" : "CASET and RASET") + " missing since reset)");
            if ((colmod_ & 0x0F) != 5) fail(name_of(ramwr) + " data: pixel format not 16-bit (COLMOD " + hex(colmod_) + ")");
            if (cols_.end >= columns() || rows_.end >= rows())
                fail(name_of(ramwr) + " data: window columns " + span_text(cols_) + ", rows " + span_text(rows_) +
                     " outside the " + std::to_string(columns()) + "x" + std::to_string(rows()) +
                     " address space of MADCTL " + hex(madctl_));
            checked_ = true;
        }
        if (pixel_bytes_++ % 2 == 0) {
            high_ = byte;
            return;
        }
        // Counters mirrored within the address space, then exchanged: the MADCTL mapping to physical RAM.
        const int c = madctl_ & madctl_mx ? columns() - 1 - c_ : c_;
        const int r = madctl_ & madctl_my ? rows() - 1 - r_ : r_;
        const int px = madctl_ & madctl_mv ? r : c, py = madctl_ & madctl_mv ? c : r;
        ram_[static_cast<std::size_t>(py) * spec().ram_width + static_cast<std::size_t>(px)] =
            static_cast<std::uint16_t>(high_ << 8 | byte);
        count_pixels(1);
        if (++c_ > cols_.end) {
            c_ = cols_.start;
            if (++r_ > rows_.end) r_ = rows_.start;
        }
    }

    void end_data() override {
        if (pixel_bytes_ % 2 != 0)
            fail(name_of(ramwr) + " ended after an odd number of pixel bytes (" + std::to_string(pixel_bytes_) + ")");
    }

    void power_on() override {
        madctl_ = 0;
        colmod_ = 0x66;  // 18 bits per pixel (fb_st7789v.c: "power-up default pixel format is 18-bit")
        awake_ = on_ = invon_ = idle_ = false;
        cols_ = rows_ = {};
        pixel_bytes_ = 0;
        checked_ = false;
    }

    bool showing() const override { return awake_ && on_; }

    Rgb physical(int px, int py) const override {
        const unsigned v = ram_[static_cast<std::size_t>(py) * spec().ram_width + static_cast<std::size_t>(px)];
        Rgb c{widen5(v >> 11), widen6(v >> 5 & 63), widen5(v & 31)};
        if (((madctl_ & madctl_bgr) != 0) != spec().bgr) std::swap(c.r, c.b);
        const bool invert = invon_ != spec().inverted;
        for (std::uint8_t* ch : {&c.r, &c.g, &c.b}) {
            if (idle_) *ch = *ch & 0x80 ? 255 : 0;  // idle mode: 8 colours, the top bit of each channel
            if (invert) *ch = static_cast<std::uint8_t>(255 - *ch);
        }
        return c;
    }

private:
    struct Range {
        int start = 0, end = 0;
        bool set = false;
    };

    static std::string span_text(const Range& r) { return std::to_string(r.start) + ".." + std::to_string(r.end); }

    // The address space MADCTL.MV gives: physical columns and rows, exchanged when MV is set.
    int columns() const { return madctl_ & madctl_mv ? spec().ram_height : spec().ram_width; }
    int rows() const { return madctl_ & madctl_mv ? spec().ram_width : spec().ram_height; }

    void set_range(std::uint8_t code, const std::uint8_t* p, int limit, const char* what, Range& range) {
        const int start = p[0] << 8 | p[1], end = p[2] << 8 | p[3];
        if (start > end) fail(name_of(code) + " start " + std::to_string(start) + " > end " + std::to_string(end));
        if (end >= limit)
            fail(name_of(code) + " end " + std::to_string(end) + " beyond the " + std::to_string(limit) + " " + what +
                 " of the address space (MADCTL " + hex(madctl_) + ")");
        range = {start, end, true};
    }

    const std::span<const Vendor> vendor_;
    std::vector<std::uint16_t> ram_;  // physical, row-major, RGB565 as received

    std::uint8_t madctl_ = 0, colmod_ = 0;
    bool awake_ = false, on_ = false, invon_ = false, idle_ = false;
    Range cols_, rows_;

    // The RAMWR in progress: the address counters, bytes so far, the first byte of a pixel.
    int c_ = 0, r_ = 0;
    std::uint64_t pixel_bytes_ = 0;
    std::uint8_t high_ = 0;
    bool checked_ = false;
};

}  // namespace

std::unique_ptr<PanelEmulator> make_dcs(const panel::PanelSpec& spec) {
    const std::string_view name = spec.name;
    if (name.starts_with("st7789")) return std::make_unique<Dcs>(spec, st7789_vendor);
    if (name.starts_with("ili9341")) return std::make_unique<Dcs>(spec, ili9341_vendor);
    if (name.starts_with("st7735")) return std::make_unique<Dcs>(spec, st7735_vendor);
    throw std::invalid_argument(std::string(spec.name) +
                                ": a MIPI-DCS panel's name must start with st7789, ili9341 or st7735 (its vendor commands)");
}

}  // namespace glint::sim::detail
