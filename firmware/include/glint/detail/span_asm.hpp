// glint/detail/span_asm.hpp — Gouraud's span loop for RGB565 behind the depth test, in Cortex-M assembly.
//
// Conventions
//   - The same pixels as the rasterizer's own loop (raster.hpp's draw_span) storing through render.hpp's
//     GouraudSpans, bit for bit (the QEMU benchmark's frame checksums equal the host's): the depth is
//     acc0 >> 14 as 16 bits, drawn when below the stored one; the colour
//     ((acc1 >> 22) << 11) | ((acc2 >> 22) << 5) | (acc3 >> 22), stored little-endian (Rgb565; the
//     big-endian Rgb565Be would need a REV16, and no QEMU test draws it yet: it takes the C loop); every
//     accumulator then steps by its step, modulo 2^32.
//   - Why assembly: the loop has 13 live values. On ARMv6-M GCC 12 cannot keep them in registers (eight low
//     ones serve shifts, loads and stores; the high ones only move, add and compare) and spills two per
//     pixel; here the accumulators, the pointer and the temporaries take r0-r7 and the steps and the end the
//     high registers: 21 instructions per drawn pixel instead of 31. On ARMv7-M one index counting up to zero
//     addresses both the depth and the pixel and ends the loop: 17 instead of 18.
//   - Halfword stores: the caller checks that the pixels are 2-byte aligned (ARMv6-M has no unaligned
//     access; on ARMv7-M it would be slower).
//   - A function of its own (not inlined): its 13 registers would otherwise crowd the rasterizer's walk around
//     it (measured: inlined, the walk lost more on Cortex-M3 than the loop gained).
//   - Compiled only for ARMv6-M and ARMv7-M (GLINT_SPAN_ASM); nothing here elsewhere.
#pragma once

#include <cstdint>

#if defined(__GNUC__) && (defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__))
#define GLINT_SPAN_ASM 1

namespace glint::detail {

// Pixels [0, n) from z (depth, 2 bytes each) and pixel (2 bytes each, aligned), n > 0; acc and step: depth,
// red, green, blue.
[[gnu::noinline]] inline void gouraud_span_rgb565_asm(std::uint16_t* z, std::uint8_t* pixel, int n, const std::uint32_t (&acc)[4],
                                    const std::uint32_t (&step)[4]) {
    std::uint32_t za = acc[0], ra = acc[1], ga = acc[2], ba = acc[3];
    std::uint32_t t0, t1;
#if defined(__ARM_ARCH_6M__)
    std::uint16_t* const end = z + n;
    // The pixel's offset from its depth: one pointer walks both.
    const std::int32_t off = static_cast<std::int32_t>(reinterpret_cast<std::intptr_t>(pixel) - reinterpret_cast<std::intptr_t>(z));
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
        : [off] "l"(off), [dz] "h"(step[0]), [dr] "h"(step[1]), [dg] "h"(step[2]), [db] "h"(step[3]), [end] "h"(end)
        : "cc", "memory");
#else
    // Both ends, and a byte index from -2n up to 0.
    std::uint16_t* const zend = z + n;
    std::uint8_t* const pend = pixel + 2 * n;
    std::int32_t i = -2 * n;
    asm volatile(
        "1:\n\t"
        "ldrh  %[t1], [%[zend], %[i]]\n\t"
        "ubfx  %[t0], %[za], #14, #16\n\t"
        "cmp   %[t0], %[t1]\n\t"
        "bhs   2f\n\t"
        "strh  %[t0], [%[zend], %[i]]\n\t"
        "lsrs  %[t0], %[ra], #22\n\t"
        "lsrs  %[t1], %[ga], #22\n\t"
        "orr   %[t0], %[t1], %[t0], lsl #6\n\t"
        "lsrs  %[t1], %[ba], #22\n\t"
        "orr   %[t0], %[t1], %[t0], lsl #5\n\t"
        "strh  %[t0], [%[pend], %[i]]\n"
        "2:\n\t"
        "add   %[za], %[za], %[dz]\n\t"
        "add   %[ra], %[ra], %[dr]\n\t"
        "add   %[ga], %[ga], %[dg]\n\t"
        "add   %[ba], %[ba], %[db]\n\t"
        "adds  %[i], %[i], #2\n\t"
        "bne   1b\n\t"
        : [i] "+r"(i), [za] "+r"(za), [ra] "+r"(ra), [ga] "+r"(ga), [ba] "+r"(ba), [t0] "=&r"(t0), [t1] "=&r"(t1)
        : [zend] "r"(zend), [pend] "r"(pend), [dz] "r"(step[0]), [dr] "r"(step[1]), [dg] "r"(step[2]), [db] "r"(step[3])
        : "cc", "memory");
#endif
}

}  // namespace glint::detail

#endif
