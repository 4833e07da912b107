// The text form of a bus's traffic (glint_sim/bus_record.hpp).
#include "glint_sim/bus_record.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace glint::sim {

void RecordingBus::write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) {
    const char kind = dc == panel::Dc::command ? 'C' : 'D';
    for (std::size_t i = 0; i < n; i += 32) {
        out_ << kind;
        char hex[4];
        for (std::size_t k = i; k < n && k < i + 32; ++k) {
            std::snprintf(hex, sizeof hex, " %02x", bytes[k]);
            out_ << hex;
        }
        out_ << '\n';
    }
}

std::vector<BusEvent> read_record(std::istream& in, const std::string& name) {
    std::vector<BusEvent> events;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        if (line.empty()) continue;
        const auto fail = [&](const std::string& what) { throw std::runtime_error(name + ":" + std::to_string(number) + ": " + what); };
        std::istringstream fields(line.substr(1));
        BusEvent e{};
        switch (line[0]) {
            case 'C':
            case 'D': {
                e.kind = line[0] == 'C' ? BusEvent::Kind::command : BusEvent::Kind::data;
                std::string byte;
                while (fields >> byte) {
                    if (byte.size() != 2 || byte.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
                        fail("\"" + byte + "\" is not a hex byte");
                    e.bytes.push_back(static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16)));
                }
                if (e.bytes.empty()) fail("no bytes");
                break;
            }
            case 'R':
            case 'W': {
                e.kind = line[0] == 'R' ? BusEvent::Kind::reset : BusEvent::Kind::delay;
                long long v = -1;
                if (!(fields >> v) || v < 0 || v > 60'000 || (e.kind == BusEvent::Kind::reset && v > 1)) fail("bad value");
                e.value = static_cast<std::uint32_t>(v);
                break;
            }
            default: fail("unknown event '" + line.substr(0, 1) + "' (expected C, D, R or W)");
        }
        events.push_back(std::move(e));
    }
    return events;
}

}  // namespace glint::sim
