// glint_sim/bus_record.hpp — a panel bus's traffic as text: what a driver sent, with its D/C levels, reset
// and delays, for tests of transports (host/) that must carry exactly these bytes, and for people reading it.
//
// Conventions
//   - One event a line: `C <hex>` command bytes (D/C low), `D <hex>` data bytes (D/C high), at most 32 bytes a
//     line (a longer write continues on the next line with the same letter), `R 1` / `R 0` RESET asserted /
//     released, `W <ms>` a delay. Consecutive writes of one kind may be split or joined anywhere: only the
//     order of bytes and events means anything.
//   - read_record() parses the same text (errors name the line) and replay() feeds it to any bus.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "glint/panel/bus.hpp"

namespace glint::sim {

class RecordingBus {
public:
    explicit RecordingBus(std::ostream& out) : out_(out) {}
    void write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n);
    void wait() {}
    void set_reset(bool asserted) { out_ << "R " << (asserted ? 1 : 0) << '\n'; }
    void delay_ms(std::uint32_t ms) { out_ << "W " << ms << '\n'; }

private:
    std::ostream& out_;
};

struct BusEvent {
    enum class Kind : std::uint8_t { command, data, reset, delay } kind;
    std::vector<std::uint8_t> bytes;  // command, data
    std::uint32_t value = 0;          // reset: 1 asserted / 0 released; delay: ms
};
std::vector<BusEvent> read_record(std::istream& in, const std::string& name);

template <typename Bus>
void replay(const std::vector<BusEvent>& events, Bus& bus) {
    for (const BusEvent& e : events) switch (e.kind) {
            case BusEvent::Kind::command: bus.write(panel::Dc::command, e.bytes.data(), e.bytes.size()); break;
            case BusEvent::Kind::data: bus.write(panel::Dc::data, e.bytes.data(), e.bytes.size()); break;
            case BusEvent::Kind::reset: bus.set_reset(e.value != 0); break;
            case BusEvent::Kind::delay: bus.delay_ms(e.value); break;
        }
}

}  // namespace glint::sim
