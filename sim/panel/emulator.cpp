// Framing a byte stream into commands, parameters and RAM data; the clock; the viewer's picture. The
// controller families (dcs.cpp, ssd1351.cpp, ssd1306.cpp, ssd0323.cpp) say what the bytes mean.
#include "families.hpp"

namespace glint::sim {

std::unique_ptr<PanelEmulator> PanelEmulator::make(const panel::PanelSpec& spec) {
    switch (spec.controller) {
    case panel::Controller::mipi_dcs: return detail::make_dcs(spec);
    case panel::Controller::ssd1351: return detail::make_ssd1351(spec);
    case panel::Controller::ssd1306: return detail::make_ssd1306(spec);
    case panel::Controller::ssd0323: return detail::make_ssd0323(spec);
    }
    throw std::invalid_argument(std::string(spec.name) + ": unknown controller family");
}

PanelEmulator::PanelEmulator(const panel::PanelSpec& spec, Framing framing) : spec_(spec), framing_(framing) {}

PanelEmulator::~PanelEmulator() = default;

void PanelEmulator::write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) {
    ++stats_.writes;
    (dc == panel::Dc::command ? stats_.command_bytes : stats_.data_bytes) += n;
    for (std::size_t i = 0; i < n; ++i) {
        take(dc, bytes[i]);
        ++offset_;
    }
}

void PanelEmulator::set_reset(bool asserted) {
    // A reset drops whatever was being framed: the chip forgets a half-sent command.
    if (asserted) {
        reset_asserted_ = true;
        have_command_ = false;
        quiet_ms_ = 0;
    } else if (reset_asserted_) {
        reset_asserted_ = false;
        power_on();
    }
}

void PanelEmulator::delay_ms(std::uint32_t ms) { clock_ms_ += ms; }

void PanelEmulator::finish() {
    if (!have_command_) return;
    if (params_needed_ == open_ended) end_data();
    else if (params_got_ < params_needed_) truncated("at the end of the stream");
}

std::vector<std::uint8_t> PanelEmulator::glass() const {
    const int w = spec_.glass_width, h = spec_.glass_height;
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0);
    if (!showing()) return rgb;
    std::size_t i = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int gx = spec_.mirror_x ? w - 1 - x : x, gy = spec_.mirror_y ? h - 1 - y : y;
            const Rgb c = physical(spec_.x_offset + gx, spec_.y_offset + gy);
            rgb[i++] = c.r;
            rgb[i++] = c.g;
            rgb[i++] = c.b;
        }
    return rgb;
}

std::string PanelEmulator::name_of(std::uint8_t code) const {
    const char* name = command(code).name;
    return name ? std::string(name) + " (" + detail::hex(code) + ")" : detail::hex(code);
}

void PanelEmulator::fail(const std::string& what) const {
    throw PanelStreamError(std::string(spec_.name) + ": byte " + std::to_string(offset_) + ": " + what);
}

void PanelEmulator::needs_quiet(std::uint8_t code, std::uint32_t ms) {
    quiet_code_ = code;
    quiet_since_ = clock_ms_;
    quiet_ms_ = ms;
}

void PanelEmulator::truncated(const char* where) const {
    fail(name_of(code_) + " truncated: " + std::to_string(params_got_) + " of " + std::to_string(params_needed_) +
         " parameter bytes " + where);
}

void PanelEmulator::take(panel::Dc dc, std::uint8_t byte) {
    if (reset_asserted_)
        fail((dc == panel::Dc::command ? "command " : "data ") + detail::hex(byte) + " while RESET is asserted");
    const bool awaiting = have_command_ && params_needed_ != open_ended && params_got_ < params_needed_;
    if (dc == panel::Dc::command) {
        if (framing_ == Framing::params_low && awaiting) parameter(byte);
        else begin(byte);
        return;
    }
    if (framing_ == Framing::params_low) {
        if (awaiting) truncated("before RAM data");
        data(byte);
    } else if (awaiting) {
        parameter(byte);
    } else if (have_command_ && params_needed_ == open_ended) {
        data(byte);
    } else if (have_command_) {
        fail(name_of(code_) + " unexpected data " + detail::hex(byte) + ": it takes " + std::to_string(params_needed_) + " parameter bytes");
    } else {
        fail("unexpected data " + detail::hex(byte) + " before any command");
    }
}

void PanelEmulator::begin(std::uint8_t code) {
    if (have_command_ && params_needed_ == open_ended) end_data();
    else if (have_command_ && params_got_ < params_needed_) truncated(("before " + name_of(code)).c_str());
    if (quiet_ms_ != 0) {
        const std::uint64_t since = clock_ms_ - quiet_since_;
        if (since < quiet_ms_)
            fail(name_of(code) + " sent " + std::to_string(since) + " ms after " + name_of(quiet_code_) + ", needs " +
                 std::to_string(quiet_ms_) + " ms");
        quiet_ms_ = 0;
    }
    const Command c = command(code);
    if (!c.name) fail("unknown command " + detail::hex(code));
    have_command_ = true;
    code_ = code;
    params_needed_ = c.params;
    params_got_ = 0;
    if (c.params <= 0) execute(code, params_);
}

void PanelEmulator::parameter(std::uint8_t byte) {
    params_[params_got_++] = byte;
    if (params_got_ == params_needed_) execute(code_, params_);
}

}  // namespace glint::sim
