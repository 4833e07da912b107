// glint/detail/span_armv6m.hpp — Gouraud's span loop for RGB565 behind the depth test, in ARMv6-M assembly.
//
// Conventions
//   - The same pixels as the C loop of render.hpp's GouraudSpans, bit for bit (the QEMU benchmark's frame
//     checksums equal the host's): the depth is acc0 >> 14 as 16 bits, drawn when below the stored one; the
//     colour ((acc1 >> 22) << 11) | ((acc2 >> 22) << 5) | (acc3 >> 22), byte-swapped for big-endian RGB565;
//     every accumulator then steps by its step, modulo 2^32.
//   - Why assembly: GCC 12 cannot keep the loop's 13 live values in ARMv6-M's registers (eight low ones for
//     shifts, loads and stores; the steps fit the high ones, which only move, add and compare) and spills two
//     of them per pixel. Here the accumulators, pointers and temporaries take r0-r7 and the steps and the end
//     r8 and up: 21 instructions per drawn pixel instead of 31.
//   - Halfword stores: the caller checks that the pixels are 2-byte aligned (else it takes the C loop).
//   - Compiled only for ARMv6-M (Cortex-M0/M0+); nothing here elsewhere.
#pragma once

#include <cstdint>

#if defined(__ARM_ARCH_6M__) && defined(__GNUC__)
#define GLINT_SPAN_ARMV6M 1

namespace glint::detail {

// Pixels [0, n) from z (depth, 2 bytes each) and pixel (2 bytes each, aligned), n > 0; acc and step: depth,
// red, green, blue. Swap: big-endian pixels (REV16 before the store).
template <bool Swap>
inline void gouraud_span_rgb565_armv6m(std::uint16_t* z, std::uint8_t* pixel, int n, const std::uint32_t (&acc)[4],
                                       const std::uint32_t (&step)[4]) {
    std::uint32_t za = acc[0], ra = acc[1], ga = acc[2], ba = acc[3];
    std::uint16_t* const end = z + n;
    // The pixel's offset from its depth: one pointer walks both.
    const std::int32_t off = static_cast<std::int32_t>(reinterpret_cast<std::intptr_t>(pixel) - reinterpret_cast<std::intptr_t>(z));
    std::uint32_t t0, t1;
    // GCC hands inline assembly to the assembler in divided syntax on ARMv6-M (-masm-syntax-unified is off by
    // default): unified syntax for the block, then back.
    asm volatile(
        ".syntax unified\n"
        "1:\n\t"
        "lsrs  %[t0], %[za], #14\n\t"
        "uxth  %[t0], %[t0]\n\t"
        "ldrh  %[t1], [%[z]]\n\t"
        "cmp   %[t0], %[t1]\n\t"
        "bhs   2f\n\t"
        "strh  %[t0], [%[z]]\n\t"
        "lsrs  %[t0], %[ra], #22\n\t"
        "lsls  %[t0], %[t0], #11\n\t"
        "lsrs  %[t1], %[ga], #22\n\t"
        "lsls  %[t1], %[t1], #5\n\t"
        "orrs  %[t0], %[t1]\n\t"
        "lsrs  %[t1], %[ba], #22\n\t"
        "orrs  %[t0], %[t1]\n\t"
        ".if %c[swap]\n\t"
        "rev16 %[t0], %[t0]\n\t"
        ".endif\n\t"
        "strh  %[t0], [%[z], %[off]]\n"
        "2:\n\t"
        "adds  %[z], #2\n\t"
        "add   %[za], %[dz]\n\t"
        "add   %[ra], %[dr]\n\t"
        "add   %[ga], %[dg]\n\t"
        "add   %[ba], %[db]\n\t"
        "cmp   %[z], %[end]\n\t"
        "bne   1b\n\t"
        ".syntax divided\n"
        : [z] "+l"(z), [za] "+l"(za), [ra] "+l"(ra), [ga] "+l"(ga), [ba] "+l"(ba), [t0] "=&l"(t0), [t1] "=&l"(t1)
        : [off] "l"(off), [dz] "h"(step[0]), [dr] "h"(step[1]), [dg] "h"(step[2]), [db] "h"(step[3]), [end] "h"(end),
          [swap] "i"(Swap ? 1 : 0)
        : "cc", "memory");
}

}  // namespace glint::detail

#endif
