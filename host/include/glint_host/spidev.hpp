// glint_host/spidev.hpp — the panel bus over Linux spidev (SPI_IOC_MESSAGE) with the control lines behind a
// Lines (GpiodLines on a board, a recorder in tests).
//
// Conventions
//   - Writes are gathered: write() copies into a buffer of max_transfer bytes and sends it when it is full,
//     when D/C must change, and in wait(), set_reset() and delay_ms(). The drivers hand over one command byte
//     or 64 pixel bytes at a time; one ioctl each would be ~1800 system calls for a 240x240 frame where
//     gathering needs 29. Writes of whole chunks go straight from the caller's buffer. Every ioctl is
//     synchronous (spi_sync), so nothing is in flight when a call returns and the lifetime rule of
//     glint/panel/bus.hpp holds trivially. Call wait() at the end of a frame: the tail is sent only then.
//   - D/C changes only between ioctls and only when the level changes; RESET is driven only if the Lines
//     has it. bytes_sent() counts bytes whose ioctl returned: a Lines that wants to know where in the stream
//     a line changed (the tests' recorder) reads it from the bus, the bus knows nothing about recorders.
//   - Transfers are one spi_ioc_transfer per SPI_IOC_MESSAGE(1), bits_per_word 0 (8) and speed_hz 0 (the
//     clock set with SPI_IOC_WR_MAX_SPEED_HZ at open). EMSGSIZE halves the transfer size (not below 64
//     bytes) and the smaller size is kept; EINTR is retried; ENODEV and ESHUTDOWN are DeviceGone.
//   - Errors read "spidev <path>: <what>: <errno text>" (glint_host/bus.hpp).
//   - Counters: command/data bytes as written; calls = ioctls that moved bytes; in_transfer = time inside
//     every SPI_IOC_MESSAGE attempt, failed ones included.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "glint_host/bus.hpp"
#include "glint_host/lines.hpp"

namespace glint::host {

struct SpidevOptions {
    std::string device = "/dev/spidev0.0";
    std::uint32_t clock_hz = 32'000'000;
    std::uint8_t mode = 0;         // SPI mode 0-3 (CPOL << 1 | CPHA)
    std::size_t max_transfer = 0;  // bytes per SPI_IOC_MESSAGE; 0: spidev's bufsiz (default_max_transfer())
};

class SpidevBus : public HostBus {
public:
    // One SPI_IOC_MESSAGE(1) of n bytes: 0 when they were sent, else the errno value. The production one is
    // the ioctl; tests pass their own to reach EMSGSIZE, ENODEV and EINTR without a kernel.
    using Transfer = std::function<int(const std::uint8_t* bytes, std::size_t n)>;

    static constexpr std::size_t min_transfer = 64;  // EMSGSIZE halving stops here

    // Opens options.device and sets its mode and clock; throws BusError (std::invalid_argument for a mode
    // above 3, a clock of 0 or a max_transfer of 0 bytes after the default is applied).
    SpidevBus(Lines& lines, const SpidevOptions& options);
    // Opens nothing: every transfer goes to `transfer`. options.device only names the bus in messages.
    SpidevBus(Lines& lines, const SpidevOptions& options, Transfer transfer);
    // Sends what is still gathered; an error there is lost (a destructor cannot throw): call wait() first.
    ~SpidevBus() override;
    SpidevBus(const SpidevBus&) = delete;
    SpidevBus& operator=(const SpidevBus&) = delete;

    void write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) override;
    void wait() override;  // sends what is gathered
    void set_reset(bool asserted) override;
    void delay_ms(std::uint32_t ms) override;
    std::uint32_t clock_hz() const override { return options_.clock_hz; }

    std::uint64_t bytes_sent() const { return sent_; }        // bytes whose ioctl has returned
    std::size_t max_transfer() const { return chunk_; }       // now: smaller than configured after EMSGSIZE
    const std::string& device() const { return options_.device; }

    // spidev's bufsiz module parameter (the largest message it takes), or 4096, its default, when the file
    // is missing or unreadable (no spidev module loaded yet, or a test's mocked /sys).
    static std::size_t default_max_transfer(const std::string& bufsiz_path = "/sys/module/spidev/parameters/bufsiz");

private:
    void flush();
    void send(const std::uint8_t* bytes, std::size_t n);
    int transfer_once(const std::uint8_t* bytes, std::size_t n);
    void configure();
    [[noreturn]] void fail(const std::string& what, int err) const;

    Lines& lines_;
    SpidevOptions options_;
    Transfer transfer_;  // empty: the ioctl on fd_
    int fd_ = -1;
    std::size_t chunk_ = 0;
    std::optional<panel::Dc> dc_;  // the level last driven (none yet: the first write drives it)
    std::vector<std::uint8_t> buffer_;
    std::size_t pending_ = 0;  // gathered bytes at the start of buffer_
    std::uint64_t sent_ = 0;
};

}  // namespace glint::host
