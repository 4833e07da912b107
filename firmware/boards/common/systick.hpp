// firmware/boards/common/systick.hpp — SysTick, the Cortex-M core's 24-bit timer, as a long-running counter.
//
// Conventions
//   - SysTick is part of every ARMv6-M and ARMv7-M core (System Control Space at 0xE000E010), not of a board.
//     It counts down from 0xFFFFFF at the processor clock (CLKSOURCE = 1); each wrap raises the SysTick
//     exception, whose handler (SysTick_Handler below, replacing the startup's weak one) counts wraps, so
//     ticks() spans 2^24 · 2^32 ticks.
//   - Under QEMU with `-icount shift=N`, virtual time advances 2^N ns per instruction, so ticks count
//     instructions exactly: on mps2-an385 (25 MHz, 40 ns) with shift = 7, 3.2 ticks per instruction
//     (TESTRIGS §2). The handler's few instructions per wrap (one wrap per 5.2 M instructions there) are
//     part of what is counted.
//   - Reading the counter touches a device register, which QEMU's -icount executes twice: the same cost in
//     every reading, so it cancels in a calibrated difference (measure an empty region and subtract).
#pragma once

#include <cstdint>

namespace glint::board::systick {

inline volatile std::uint32_t& reg(std::uint32_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }
inline constexpr std::uint32_t csr = 0xE000E010, rvr = 0xE000E014, cvr = 0xE000E018;

inline volatile std::uint32_t wraps = 0;  // counted by SysTick_Handler (systick.cpp: link it in)

// Starts counting from 0: reload 0xFFFFFF, exception on wrap, processor clock.
inline void start() {
    reg(csr) = 0;
    wraps = 0;
    reg(rvr) = 0xFFFFFFu;
    reg(cvr) = 0;  // any write clears the counter: it reloads on the next tick
    reg(csr) = 0x7;
}

// Ticks since start(), consistent across a wrap.
inline std::uint64_t ticks() {
    std::uint32_t w, v;
    do {
        w = wraps;
        v = reg(cvr);
    } while (w != wraps);
    return (std::uint64_t{w} << 24) + (0xFFFFFFu - v);
}

}  // namespace glint::board::systick
