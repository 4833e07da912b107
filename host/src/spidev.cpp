// SpidevBus (glint_host/spidev.hpp): the panel bus over Linux spidev.
//
// Conventions
//   - Kernel facts are from /work/shared/ref/DISPLAYS.md §2 (spidev.c): a message's transfers together may
//     carry at most bufsiz bytes (else EMSGSIZE); WR_MAX_SPEED_HZ sets the per-file default that a
//     transfer's speed_hz 0 uses.
//   - errno is read right after the call that set it and passed on as a value.
#include "glint_host/spidev.hpp"

#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>

namespace glint::host {
namespace {

std::string errno_text(int err) { return std::generic_category().message(err); }

std::size_t checked_max_transfer(const SpidevOptions& options) {
    if (options.mode > 3) throw std::invalid_argument("spidev " + options.device + ": SPI mode " + std::to_string(options.mode) + " (0-3)");
    if (options.clock_hz == 0) throw std::invalid_argument("spidev " + options.device + ": clock of 0 Hz");
    return options.max_transfer != 0 ? options.max_transfer : SpidevBus::default_max_transfer();
}

// ioctl, again while a signal interrupts it.
int ioctl_retrying(int fd, unsigned long request, void* arg) {
    int r;
    do r = ::ioctl(fd, request, arg);
    while (r < 0 && errno == EINTR);
    return r;
}

}  // namespace

std::size_t SpidevBus::default_max_transfer(const std::string& bufsiz_path) {
    std::ifstream in(bufsiz_path);
    unsigned long long v = 0;
    if (in >> v && v > 0 && v <= (1u << 30)) return static_cast<std::size_t>(v);
    return 4096;  // spidev.c's default
}

SpidevBus::SpidevBus(Lines& lines, const SpidevOptions& options, Transfer transfer)
    : lines_(lines), options_(options), transfer_(std::move(transfer)), chunk_(checked_max_transfer(options)), buffer_(chunk_) {
    if (!transfer_) throw std::invalid_argument("spidev " + options_.device + ": empty transfer function");
}

SpidevBus::SpidevBus(Lines& lines, const SpidevOptions& options)
    : lines_(lines), options_(options), chunk_(checked_max_transfer(options)), buffer_(chunk_) {
    fd_ = ::open(options_.device.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
        const int err = errno;
        std::string hint;
        if (err == ENOENT) hint = " (is the SPI interface enabled? dtparam=spi=on)";
        if (err == EACCES) hint = " (is the user in the spi group?)";
        throw BusError("spidev " + options_.device + ": cannot open: " + errno_text(err) + hint);
    }
    try {
        configure();
    } catch (...) {
        ::close(fd_);
        throw;
    }
}

void SpidevBus::configure() {
    // umockdev's spidev emulation answers only SPI_IOC_MESSAGE; every other spidev ioctl is ENOTTY there
    // (TESTRIGS §4). umockdev-run sets UMOCKDEV_DIR, so ENOTTY is accepted only then: on a real system it
    // means the path is not a spidev device and the bus would run at an unknown mode and clock.
    const bool mocked = std::getenv("UMOCKDEV_DIR") != nullptr;
    std::uint8_t mode = options_.mode;
    if (ioctl_retrying(fd_, SPI_IOC_WR_MODE, &mode) < 0) {
        const int err = errno;
        if (!(err == ENOTTY && mocked)) fail("SPI_IOC_WR_MODE", err);
    }
    std::uint32_t hz = options_.clock_hz;
    if (ioctl_retrying(fd_, SPI_IOC_WR_MAX_SPEED_HZ, &hz) < 0) {
        const int err = errno;
        if (!(err == ENOTTY && mocked)) fail("SPI_IOC_WR_MAX_SPEED_HZ", err);
    }
}

SpidevBus::~SpidevBus() {
    try {
        flush();
    } catch (const BusError&) {
        // Nowhere to report it; wait() before destruction is how a caller sees it.
    }
    if (fd_ >= 0) ::close(fd_);
}

void SpidevBus::write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) {
    if (n == 0) return;
    if (dc_ != dc) {
        flush();  // the gathered bytes go with the old level
        lines_.set(Line::dc, dc == panel::Dc::data);
        dc_ = dc;
    }
    (dc == panel::Dc::command ? counters_.command_bytes : counters_.data_bytes) += n;
    while (n > 0) {
        if (pending_ == 0 && n >= chunk_) {
            const std::size_t direct = n - n % chunk_;  // whole chunks: no copy needed
            send(bytes, direct);
            bytes += direct;
            n -= direct;
            continue;
        }
        const std::size_t take = std::min(n, chunk_ > pending_ ? chunk_ - pending_ : 0);
        std::copy_n(bytes, take, buffer_.begin() + static_cast<std::ptrdiff_t>(pending_));
        pending_ += take;
        bytes += take;
        n -= take;
        if (pending_ >= chunk_) flush();
    }
}

void SpidevBus::wait() { flush(); }

void SpidevBus::set_reset(bool asserted) {
    flush();
    if (lines_.has(Line::reset)) lines_.set(Line::reset, !asserted);  // active low
}

void SpidevBus::delay_ms(std::uint32_t ms) {
    flush();
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

void SpidevBus::flush() {
    // Taken before sending: after an error the gathered bytes are dropped, not sent again by the destructor.
    const std::size_t n = std::exchange(pending_, 0);
    if (n != 0) send(buffer_.data(), n);
}

void SpidevBus::send(const std::uint8_t* bytes, std::size_t n) {
    while (n > 0) {
        const std::size_t piece = std::min(n, chunk_);
        const auto start = std::chrono::steady_clock::now();
        const int err = transfer_once(bytes, piece);
        counters_.in_transfer += std::chrono::steady_clock::now() - start;
        if (err == 0) {
            ++counters_.calls;
            sent_ += piece;
            bytes += piece;
            n -= piece;
        } else if (err == EINTR) {
            continue;
        } else if (err == EMSGSIZE && piece > min_transfer) {
            // The controller or a smaller bufsiz than we were told: half of what was refused, from now on.
            chunk_ = std::max(piece / 2, min_transfer);
        } else {
            fail(err == EMSGSIZE ? "SPI_IOC_MESSAGE of " + std::to_string(piece) + " bytes" : "SPI_IOC_MESSAGE", err);
        }
    }
}

int SpidevBus::transfer_once(const std::uint8_t* bytes, std::size_t n) {
    if (transfer_) return transfer_(bytes, n);
    spi_ioc_transfer t{};  // zeroed: speed_hz 0 = the open file's clock, bits_per_word 0 = 8
    t.tx_buf = reinterpret_cast<std::uintptr_t>(bytes);
    t.len = static_cast<std::uint32_t>(n);
    const int r = ::ioctl(fd_, SPI_IOC_MESSAGE(1), &t);
    if (r < 0) return errno;
    // spidev returns the bytes moved; fewer than asked is not something it does, so treat it as an I/O error.
    return static_cast<std::size_t>(r) == n ? 0 : EIO;
}

void SpidevBus::fail(const std::string& what, int err) const {
    const std::string message = "spidev " + options_.device + ": " + what + ": " + errno_text(err);
    if (err == ENODEV || err == ESHUTDOWN) throw DeviceGone(message);
    throw BusError(message);
}

}  // namespace glint::host
