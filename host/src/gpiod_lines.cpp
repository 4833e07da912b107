// GpiodLines (glint_host/gpiod_lines.hpp): the control lines through libgpiod, v1.6 or (GLINT_GPIOD_V2) v2.
//
// Conventions
//   - API facts: /work/shared/ref/DISPLAYS.md §3. Lines are indexed by glint::host::Line (dc, reset,
//     backlight); an unwired optional line simply has no handle.
//   - errno is read right after the libgpiod call that failed (both versions report through it).
#include "glint_host/gpiod_lines.hpp"

#include <gpiod.h>

#include <array>
#include <cerrno>
#include <system_error>

namespace glint::host {
namespace {

std::string errno_text(int err) {
    if (err == EBUSY) return "already in use (EBUSY)";
    return std::generic_category().message(err);
}

std::size_t index(Line line) { return static_cast<std::size_t>(line); }

[[noreturn]] void fail_set(const std::string& chip, unsigned offset, int err) {
    const std::string message = chip + " line " + std::to_string(offset) + ": set value: " + errno_text(err);
    if (err == ENODEV) throw DeviceGone(message);
    throw BusError(message);
}

}  // namespace

#ifndef GLINT_GPIOD_V2

// ---- libgpiod v1.6: a chip handle and one requested gpiod_line per wired line.
struct GpiodLines::Impl {
    gpiod_chip* chip = nullptr;
    std::string name;
    std::array<gpiod_line*, 3> lines{};
    std::array<unsigned, 3> offsets{};

    ~Impl() {
        for (gpiod_line* l : lines)
            if (l != nullptr) gpiod_line_release(l);
        if (chip != nullptr) gpiod_chip_close(chip);
    }

    void request(Line which, unsigned offset, int level, const std::string& consumer) {
        const std::string where = name + " line " + std::to_string(offset) + ": ";
        gpiod_line* l = gpiod_chip_get_line(chip, offset);
        if (l == nullptr) {
            const int err = errno;
            throw BusError(where + errno_text(err) + (err == EINVAL ? " (the chip has " + std::to_string(gpiod_chip_num_lines(chip)) + " lines)" : ""));
        }
        if (gpiod_line_request_output(l, consumer.c_str(), level) < 0) {
            const int err = errno;
            std::string message = where + errno_text(err);
            if (err == EBUSY) {
                // The kernel's line info says who holds it (a driver's label, another program's consumer).
                const char* holder = gpiod_line_update(l) == 0 ? gpiod_line_consumer(l) : nullptr;
                message += holder != nullptr ? " by \"" + std::string(holder) + "\"" : " by another consumer";
            }
            throw BusError(message);
        }
        lines[index(which)] = l;
        offsets[index(which)] = offset;
    }
};

GpiodLines::GpiodLines(const GpiodOptions& options) : impl_(std::make_unique<Impl>()) {
    impl_->chip = gpiod_chip_open_lookup(options.chip.c_str());
    if (impl_->chip == nullptr) {
        const int err = errno;
        throw BusError(options.chip + ": cannot open GPIO chip: " + errno_text(err));
    }
    impl_->name = gpiod_chip_name(impl_->chip);
    impl_->request(Line::dc, options.dc, 0, options.consumer);
    if (options.reset) impl_->request(Line::reset, *options.reset, 1, options.consumer);
    if (options.backlight) impl_->request(Line::backlight, *options.backlight, 1, options.consumer);
}

void GpiodLines::set(Line line, bool level) {
    gpiod_line* l = impl_->lines[index(line)];
    if (l == nullptr) return;
    if (gpiod_line_set_value(l, level ? 1 : 0) < 0) fail_set(impl_->name, impl_->offsets[index(line)], errno);
}

bool GpiodLines::has(Line line) const { return impl_->lines[index(line)] != nullptr; }

#else

// ---- libgpiod v2: one line request for all wired lines, values addressed by offset. UNTESTED HERE: the build
// machines have v1.6 only; this follows the v2.x header (DISPLAYS.md §3.2).
struct GpiodLines::Impl {
    gpiod_chip* chip = nullptr;
    gpiod_line_request* request = nullptr;
    std::string name;
    std::array<bool, 3> wired{};
    std::array<unsigned, 3> offsets{};

    ~Impl() {
        if (request != nullptr) gpiod_line_request_release(request);
        if (chip != nullptr) gpiod_chip_close(chip);
    }
};

namespace {
// v2 opens by path only: "gpiochip0" and "0" become "/dev/gpiochip0" as v1's lookup would find them.
std::string chip_path(const std::string& descr) {
    if (descr.find('/') != std::string::npos) return descr;
    if (!descr.empty() && descr.find_first_not_of("0123456789") == std::string::npos) return "/dev/gpiochip" + descr;
    return "/dev/" + descr;
}
}  // namespace

GpiodLines::GpiodLines(const GpiodOptions& options) : impl_(std::make_unique<Impl>()) {
    const std::string path = chip_path(options.chip);
    impl_->chip = gpiod_chip_open(path.c_str());
    if (impl_->chip == nullptr) {
        const int err = errno;
        throw BusError(options.chip + ": cannot open GPIO chip: " + errno_text(err));
    }
    impl_->name = options.chip;
    std::unique_ptr<gpiod_line_config, decltype(&gpiod_line_config_free)> config(gpiod_line_config_new(), gpiod_line_config_free);
    std::unique_ptr<gpiod_request_config, decltype(&gpiod_request_config_free)> request(gpiod_request_config_new(), gpiod_request_config_free);
    if (!config || !request) throw BusError(impl_->name + ": out of memory");
    gpiod_request_config_set_consumer(request.get(), options.consumer.c_str());
    const auto add = [&](Line which, unsigned offset, bool high) {
        std::unique_ptr<gpiod_line_settings, decltype(&gpiod_line_settings_free)> s(gpiod_line_settings_new(), gpiod_line_settings_free);
        if (!s || gpiod_line_settings_set_direction(s.get(), GPIOD_LINE_DIRECTION_OUTPUT) < 0 ||
            gpiod_line_settings_set_output_value(s.get(), high ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE) < 0 ||
            gpiod_line_config_add_line_settings(config.get(), &offset, 1, s.get()) < 0)
            throw BusError(impl_->name + " line " + std::to_string(offset) + ": " + errno_text(errno));
        impl_->wired[index(which)] = true;
        impl_->offsets[index(which)] = offset;
    };
    add(Line::dc, options.dc, false);
    if (options.reset) add(Line::reset, *options.reset, true);
    if (options.backlight) add(Line::backlight, *options.backlight, true);
    impl_->request = gpiod_chip_request_lines(impl_->chip, request.get(), config.get());
    if (impl_->request == nullptr) {
        const int err = errno;
        std::string message = impl_->name + " line " + std::to_string(options.dc) + ": " + errno_text(err);
        for (std::size_t i = 0; err == EBUSY && i < 3; ++i) {  // name the line that is taken, and by whom
            if (!impl_->wired[i]) continue;
            gpiod_line_info* info = gpiod_chip_get_line_info(impl_->chip, impl_->offsets[i]);
            if (info == nullptr) continue;
            const bool used = gpiod_line_info_is_used(info);
            const char* holder = gpiod_line_info_get_consumer(info);
            if (used)
                message = impl_->name + " line " + std::to_string(impl_->offsets[i]) + ": " + errno_text(err) +
                          (holder != nullptr ? " by \"" + std::string(holder) + "\"" : " by another consumer");
            gpiod_line_info_free(info);
            if (used) break;
        }
        throw BusError(message);
    }
}

void GpiodLines::set(Line line, bool level) {
    if (!impl_->wired[index(line)]) return;
    const unsigned offset = impl_->offsets[index(line)];
    if (gpiod_line_request_set_value(impl_->request, offset, level ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE) < 0)
        fail_set(impl_->name, offset, errno);
}

bool GpiodLines::has(Line line) const { return impl_->wired[index(line)]; }

#endif

GpiodLines::~GpiodLines() = default;

const std::string& GpiodLines::chip_name() const { return impl_->name; }

}  // namespace glint::host
