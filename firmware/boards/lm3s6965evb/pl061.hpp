// firmware/boards/lm3s6965evb/pl061.hpp — a GPIO port of the LM3S6965 (an ARM PL061).
//
// Conventions
//   - DATA is address-masked: a write to base + (mask << 2) changes only the pins in mask, so one pin is
//     written without reading the port first. DIR at 0x400 (1 = output).
//   - Ports A..D at 0x40004000 + n·0x1000 (QEMU hw/arm/stellaris.c; E..G elsewhere, not needed here).
//   - QEMU forwards a pin's change to what it is wired to only against the last level it saw, and the board
//     model raises some pins itself (PD0, the OLED's select): leave pins alone that the board drives.
#pragma once

#include <cstdint>

namespace glint::board::lm3s6965evb {

class Pl061 {
public:
    explicit constexpr Pl061(std::uintptr_t base) : base_(base) {}

    void make_output(int pin) const { reg(dir) = reg(dir) | (1u << pin); }
    void write(int pin, bool level) const { reg((1u << pin) << 2) = level ? 1u << pin : 0u; }

private:
    static constexpr std::uintptr_t dir = 0x400;
    volatile std::uint32_t& reg(std::uintptr_t offset) const { return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset); }
    std::uintptr_t base_;
};

inline constexpr std::uintptr_t gpio_c_base = 0x40006000;

}  // namespace glint::board::lm3s6965evb
