// glint/detail/span_asm.hpp — Gouraud's span loop for RGB565 behind the depth test, in Cortex-M assembly
// (ARMv6-M and ARMv7-M): a span at a time, and the rows of a chunk at a time.
//
// Conventions
//   - The same pixels as the rasterizer's own loop (raster.hpp's draw_span) storing through render.hpp's
//     GouraudSpans, bit for bit (the QEMU benchmark's frame checksums equal the host's, for the standard
//     scene and for sim/scenes/edges.toml, whose spans are clipped and hidden): the depth is
//     acc0 >> 14 as 16 bits, drawn when below the stored one; the colour
//     ((acc1 >> 22) << 11) | ((acc2 >> 22) << 5) | (acc3 >> 22), stored little-endian (Rgb565; the
//     big-endian Rgb565Be would need a REV16, and no QEMU test draws it yet: it takes the C loop); every
//     accumulator then steps by its step, modulo 2^32.
//   - Why assembly: the loop has 13 live values. On ARMv6-M GCC 12 cannot keep them in registers (eight low
//     ones serve shifts, loads and stores; the high ones only move, add and compare) and spills two per
//     pixel; here the accumulators, the pointer and the temporaries take r0-r7 and the steps and the end the
//     high registers: 21 instructions per drawn pixel instead of 31 (20 in the rows routine, whose depth
//     needs no UXTH: see GouraudRows). On ARMv7-M one index counting up to zero
//     addresses both the depth and the pixel and ends the loop: 17 instead of 18.
//   - Halfword stores: the caller checks that the pixels are 2-byte aligned (ARMv6-M has no unaligned
//     access; on ARMv7-M it would be slower).
//   - A function of its own (not inlined): its 13 registers would otherwise crowd the rasterizer's walk around
//     it (measured: inlined, the walk lost more on Cortex-M3 than the loop gained).
//   - Compiled only for ARMv6-M and ARMv7-M (GLINT_SPAN_ASM, GLINT_ROWS_ASM); nothing here elsewhere.
#pragma once

#include <cstddef>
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

#define GLINT_ROWS_ASM 1

// The rows of one chunk of a triangle (raster.hpp's rasterize_in, up to 16 rows), each span as
// gouraud_span_rgb565_asm draws it, with the spans' starting values formed here: what the rasterizer's walk
// does per row in C++ (the start values, the depth and pixel addresses, a call per span) in fewer
// instructions (bench_gouraud in tests/mcu; tests/mcu/profile.py counts each). The assembly reads and updates this block (offsets asserted below). The depth
// accumulator stays below 2^30 (raster.hpp: a stepped value within 0.07 raw units of its vertices' range,
// half a unit added), so acc >> 14 is the 16-bit depth without masking.
struct GouraudRows {
    const std::int32_t* spans;      // (c0, c1) per row, c0 >= c1 for an empty row
    const std::int32_t* spans_end;  // past the last row's
    std::uint16_t* z;               // depth of the current row's column 0
    std::uint8_t* pixel;            // pixel of the current row's column 0, 2-byte aligned
    std::int32_t z_stride, pixel_stride;  // bytes from one row to the next (pixel_stride even)
    std::uint32_t unused[2];
    std::uint32_t at[4];  // depth, red, green, blue at the current row's column 0 (modulo 2^32)
    std::uint32_t dy[4];  // their steps per row
    std::uint32_t dx[4];  // and per column
};
static_assert(offsetof(GouraudRows, z_stride) == 16 && offsetof(GouraudRows, at) == 32 && offsetof(GouraudRows, dy) == 48 &&
              offsetof(GouraudRows, dx) == 64 && sizeof(void*) == 4, "gouraud_rows_rgb565_asm: the block's layout");

#if defined(__ARM_ARCH_6M__)
// ARMv6-M: eight low registers only for loads, stores, shifts and MULS. In the pixel loop r2 walks the depths
// (r3 the pixels' offset from them), r0, r1, r5, r6 are the accumulators, r4 and r7 temporaries, r8-r11 the
// steps per column (loaded once), r12 the depths' end; lr the block. Per row: the block's pointers stepped,
// and per accumulator at += dy and the start at + c0·dx (two loads, a store, a MOV from the step's high
// register, MULS and two ADDS).
[[gnu::naked, gnu::noinline]] inline void gouraud_rows_rgb565_asm([[maybe_unused]] GouraudRows* rows) {
    asm volatile(
        ".syntax unified\n\t"
        "push  {r4-r7, lr}\n\t"
        "mov   r4, r8\n\t"
        "mov   r5, r9\n\t"
        "mov   r6, r10\n\t"
        "mov   r7, r11\n\t"
        "push  {r4-r7}\n\t"
        "mov   lr, r0\n\t"
        "movs  r1, #64\n\t"
        "adds  r1, r0, r1\n\t"
        "ldm   r1!, {r4-r7}\n\t"         // dx
        "mov   r8, r4\n\t"
        "mov   r9, r5\n\t"
        "mov   r10, r6\n\t"
        "mov   r11, r7\n"
        "1:\n\t"
        "mov   r7, lr\n\t"
        "ldm   r7!, {r0-r3}\n\t"         // spans, spans_end, z, pixel
        "cmp   r0, r1\n\t"
        "beq   9f\n\t"
        "ldm   r0!, {r4, r5}\n\t"        // c0, c1
        "mov   r6, lr\n\t"
        "str   r0, [r6]\n\t"
        "ldm   r7!, {r0, r1}\n\t"        // the strides
        "adds  r0, r2, r0\n\t"
        "adds  r1, r3, r1\n\t"
        "str   r0, [r6, #8]\n\t"
        "str   r1, [r6, #12]\n\t"        // the next row's z and pixel
        "adds  r7, #8\n\t"               // at
        "cmp   r4, r5\n\t"
        "bge   5f\n\t"                   // an empty span
        "subs  r3, r3, r2\n\t"           // the pixels' offset from the depths
        "lsls  r0, r4, #1\n\t"
        "adds  r2, r2, r0\n\t"           // the depth of c0
        "mov   r12, r5\n\t"
        "ldr   r0, [r7]\n\t"
        "ldr   r1, [r7, #16]\n\t"
        "adds  r1, r0, r1\n\t"
        "str   r1, [r7]\n\t"
        "mov   r1, r8\n\t"
        "muls  r1, r4, r1\n\t"
        "adds  r0, r0, r1\n\t"
        "ldr   r1, [r7, #4]\n\t"
        "ldr   r5, [r7, #20]\n\t"
        "adds  r5, r1, r5\n\t"
        "str   r5, [r7, #4]\n\t"
        "mov   r5, r9\n\t"
        "muls  r5, r4, r5\n\t"
        "adds  r1, r1, r5\n\t"
        "ldr   r5, [r7, #8]\n\t"
        "ldr   r6, [r7, #24]\n\t"
        "adds  r6, r5, r6\n\t"
        "str   r6, [r7, #8]\n\t"
        "mov   r6, r10\n\t"
        "muls  r6, r4, r6\n\t"
        "adds  r5, r5, r6\n\t"
        "push  {r3}\n\t"
        "ldr   r6, [r7, #12]\n\t"
        "ldr   r3, [r7, #28]\n\t"
        "adds  r3, r6, r3\n\t"
        "str   r3, [r7, #12]\n\t"
        "mov   r3, r11\n\t"
        "muls  r3, r4, r3\n\t"
        "adds  r6, r6, r3\n\t"
        "pop   {r3}\n\t"
        "mov   r7, r12\n\t"
        "subs  r7, r7, r4\n\t"
        "lsls  r7, r7, #1\n\t"
        "adds  r7, r2, r7\n\t"
        "mov   r12, r7\n"                // the depths' end
        "2:\n\t"
        "lsrs  r4, r0, #14\n\t"
        "ldrh  r7, [r2]\n\t"
        "cmp   r4, r7\n\t"
        "bhs   3f\n\t"
        "strh  r4, [r2]\n\t"
        "lsrs  r4, r1, #22\n\t"
        "lsls  r4, r4, #11\n\t"
        "lsrs  r7, r5, #22\n\t"
        "lsls  r7, r7, #5\n\t"
        "orrs  r4, r7\n\t"
        "lsrs  r7, r6, #22\n\t"
        "orrs  r4, r7\n\t"
        "strh  r4, [r2, r3]\n"
        "3:\n\t"
        "adds  r2, #2\n\t"
        "add   r0, r8\n\t"
        "add   r1, r9\n\t"
        "add   r5, r10\n\t"
        "add   r6, r11\n\t"
        "cmp   r2, r12\n\t"
        "bne   2b\n\t"
        "b     1b\n"
        "5:\n\t"
        "ldr   r0, [r7]\n\t"
        "ldr   r1, [r7, #16]\n\t"
        "adds  r0, r0, r1\n\t"
        "str   r0, [r7]\n\t"
        "ldr   r0, [r7, #4]\n\t"
        "ldr   r1, [r7, #20]\n\t"
        "adds  r0, r0, r1\n\t"
        "str   r0, [r7, #4]\n\t"
        "ldr   r0, [r7, #8]\n\t"
        "ldr   r1, [r7, #24]\n\t"
        "adds  r0, r0, r1\n\t"
        "str   r0, [r7, #8]\n\t"
        "ldr   r0, [r7, #12]\n\t"
        "ldr   r1, [r7, #28]\n\t"
        "adds  r0, r0, r1\n\t"
        "str   r0, [r7, #12]\n\t"
        "b     1b\n"
        "9:\n\t"
        "pop   {r4-r7}\n\t"
        "mov   r8, r4\n\t"
        "mov   r9, r5\n\t"
        "mov   r10, r6\n\t"
        "mov   r11, r7\n\t"
        "pop   {r4-r7, pc}\n\t"
        ".syntax divided\n\t");
}
#else
// ARMv7-M. Registers in the pixel loop: r0-r3 the accumulators, r4-r7 their steps, r9 the byte index from -2n up to
// 0, r10 and r11 the ends of the pixels and the depths, r8 and r12 temporaries; lr the block throughout.
// Per row: the block's pointers stepped (one LDM, one STM), at += dy (LDM, four ADDs, STM), the span's
// start at + c0·dx (four MLAs).
[[gnu::naked, gnu::noinline]] inline void gouraud_rows_rgb565_asm([[maybe_unused]] GouraudRows* rows) {
    asm volatile(
        "push  {r4-r11, lr}\n\t"
        "mov   lr, r0\n"
        "1:\n\t"
        "ldm   lr, {r0-r3}\n\t"          // spans, spans_end, z, pixel
        "cmp   r0, r1\n\t"
        "beq   9f\n\t"
        "ldrd  r8, r9, [r0], #8\n\t"     // c0, c1
        "ldrd  r10, r11, [lr, #16]\n\t"
        "add   r10, r10, r2\n\t"
        "add   r11, r11, r3\n\t"
        "stm   lr, {r0, r1, r10, r11}\n\t"  // the next row's
        "add   r11, r2, r9, lsl #1\n\t"  // the depths' end
        "add   r10, r3, r9, lsl #1\n\t"  // the pixels' end
        "add   r12, lr, #32\n\t"
        "ldm   r12, {r0-r3}\n\t"          // at
        "ldrd  r4, r5, [lr, #48]\n\t"
        "ldrd  r6, r7, [lr, #56]\n\t"
        "add   r4, r4, r0\n\t"
        "add   r5, r5, r1\n\t"
        "add   r6, r6, r2\n\t"
        "add   r7, r7, r3\n\t"
        "stm   r12, {r4-r7}\n\t"          // the next row's at
        "cmp   r8, r9\n\t"
        "bge   1b\n\t"                    // an empty span
        "sub   r9, r8, r9\n\t"
        "lsl   r9, r9, #1\n\t"            // -2n
        "ldrd  r4, r5, [lr, #64]\n\t"
        "ldrd  r6, r7, [lr, #72]\n\t"
        "mla   r0, r4, r8, r0\n\t"
        "mla   r1, r5, r8, r1\n\t"
        "mla   r2, r6, r8, r2\n\t"
        "mla   r3, r7, r8, r3\n"
        "2:\n\t"
        "ldrh  r12, [r11, r9]\n\t"
        "ubfx  r8, r0, #14, #16\n\t"
        "cmp   r8, r12\n\t"
        "bhs   3f\n\t"
        "strh  r8, [r11, r9]\n\t"
        "lsrs  r8, r1, #22\n\t"
        "lsrs  r12, r2, #22\n\t"
        "orr   r8, r12, r8, lsl #6\n\t"
        "lsrs  r12, r3, #22\n\t"
        "orr   r8, r12, r8, lsl #5\n\t"
        "strh  r8, [r10, r9]\n"
        "3:\n\t"
        "add   r0, r0, r4\n\t"
        "add   r1, r1, r5\n\t"
        "add   r2, r2, r6\n\t"
        "add   r3, r3, r7\n\t"
        "adds  r9, r9, #2\n\t"
        "bne   2b\n\t"
        "b     1b\n"
        "9:\n\t"
        "pop   {r4-r11, pc}\n\t");
}
#endif

// Gouraud through a colour ramp (ramp.hpp, render.hpp's RampSpans): the rows of one chunk as
// gouraud_rows_rgb565_asm walks them, with two accumulators, depth and the intensity t, and the colour read
// from the ramp: entry acc_t >> 19 (ramp_shift<Rgb565>), stored when the depth passes. The same pixels as RampSpans'
// C++ loop (the QEMU benchmark's checksums equal the host's).
struct RampRows {
    const std::int32_t* spans;      // (c0, c1) per row, c0 >= c1 for an empty row
    const std::int32_t* spans_end;  // past the last row's
    std::uint16_t* z;               // depth of the current row's column 0
    std::uint8_t* pixel;            // pixel of the current row's column 0, 2-byte aligned
    std::int32_t z_stride, pixel_stride;  // bytes from one row to the next (pixel_stride even)
    const std::uint16_t* ramp;      // the ramp's pixels, 2-byte aligned
    std::uint32_t unused;
    std::uint32_t at[2];  // depth and t at the current row's column 0 (modulo 2^32)
    std::uint32_t dy[2];  // their steps per row
    std::uint32_t dx[2];  // and per column
};
static_assert(offsetof(RampRows, z_stride) == 16 && offsetof(RampRows, ramp) == 24 && offsetof(RampRows, at) == 32 &&
              offsetof(RampRows, dy) == 40 && offsetof(RampRows, dx) == 48 && sizeof(void*) == 4, "ramp_rows_rgb565_asm: the block's layout");
inline constexpr int ramp_rows_shift = 19;  // ramp.hpp's ramp_shift<Rgb565>, written into the assembly below (checked there)

#if defined(__ARM_ARCH_6M__)
// ARMv6-M. In the pixel loop r2 walks the depths (r3 the pixels' offset from them), r0 and r1 are the
// accumulators, r5 the ramp, r4 and r7 temporaries, r8 and r9 the steps per column, r12 the depths' end; lr
// the block. Per row: the block's pointers stepped, at += dy, and the starts at + c0·dx.
[[gnu::naked, gnu::noinline]] inline void ramp_rows_rgb565_asm([[maybe_unused]] RampRows* rows) {
    asm volatile(
        ".syntax unified\n\t"
        "push  {r4-r7, lr}\n\t"
        "mov   r4, r8\n\t"
        "mov   r5, r9\n\t"
        "push  {r4, r5}\n\t"
        "mov   lr, r0\n\t"
        "ldr   r4, [r0, #48]\n\t"       // dx
        "mov   r8, r4\n\t"
        "ldr   r4, [r0, #52]\n\t"
        "mov   r9, r4\n\t"
        "ldr   r5, [r0, #24]\n"          // the ramp
        "1:\n\t"
        "mov   r7, lr\n\t"
        "ldm   r7!, {r0-r3}\n\t"         // spans, spans_end, z, pixel
        "cmp   r0, r1\n\t"
        "beq   9f\n\t"
        "ldm   r0!, {r4, r6}\n\t"        // c0, c1
        "mov   r1, lr\n\t"
        "str   r0, [r1]\n\t"
        "ldm   r7!, {r0, r1}\n\t"        // the strides
        "adds  r0, r2, r0\n\t"
        "adds  r1, r3, r1\n\t"
        "mov   r7, lr\n\t"
        "str   r0, [r7, #8]\n\t"
        "str   r1, [r7, #12]\n\t"        // the next row's z and pixel
        "adds  r7, #32\n\t"               // at
        "ldr   r0, [r7]\n\t"
        "ldr   r1, [r7, #8]\n\t"
        "adds  r1, r0, r1\n\t"
        "str   r1, [r7]\n\t"
        "ldr   r1, [r7, #4]\n\t"
        "push  {r0}\n\t"
        "ldr   r0, [r7, #12]\n\t"
        "adds  r0, r1, r0\n\t"
        "str   r0, [r7, #4]\n\t"
        "pop   {r0}\n\t"
        "cmp   r4, r6\n\t"
        "bge   1b\n\t"                   // an empty span
        "subs  r3, r3, r2\n\t"           // the pixels' offset from the depths
        "lsls  r7, r4, #1\n\t"
        "adds  r2, r2, r7\n\t"           // the depth of c0
        "subs  r6, r6, r4\n\t"
        "lsls  r6, r6, #1\n\t"
        "adds  r6, r2, r6\n\t"
        "mov   r12, r6\n\t"              // the depths' end
        "mov   r7, r8\n\t"
        "muls  r7, r4, r7\n\t"
        "adds  r0, r0, r7\n\t"           // the starts
        "mov   r7, r9\n\t"
        "muls  r7, r4, r7\n\t"
        "adds  r1, r1, r7\n"
        "2:\n\t"
        "lsrs  r4, r0, #14\n\t"
        "ldrh  r7, [r2]\n\t"
        "cmp   r4, r7\n\t"
        "bhs   3f\n\t"
        "strh  r4, [r2]\n\t"
        "lsrs  r4, r1, #19\n\t"
        "lsls  r4, r4, #1\n\t"
        "ldrh  r4, [r5, r4]\n\t"
        "strh  r4, [r2, r3]\n"
        "3:\n\t"
        "adds  r2, #2\n\t"
        "add   r0, r8\n\t"
        "add   r1, r9\n\t"
        "cmp   r2, r12\n\t"
        "bne   2b\n\t"
        "b     1b\n"
        "9:\n\t"
        "pop   {r4, r5}\n\t"
        "mov   r8, r4\n\t"
        "mov   r9, r5\n\t"
        "pop   {r4-r7, pc}\n\t"
        ".syntax divided\n\t");
}
#else
// ARMv7-M. Registers in the pixel loop: r0 and r1 the accumulators, r4 and r5 their steps, r6 the ramp, r9
// the byte index from -2n up to 0, r10 and r11 the ends of the pixels and the depths, r2 and r12
// temporaries; lr the block throughout.
[[gnu::naked, gnu::noinline]] inline void ramp_rows_rgb565_asm([[maybe_unused]] RampRows* rows) {
    asm volatile(
        "push  {r4-r11, lr}\n\t"
        "mov   lr, r0\n\t"
        "ldr   r6, [lr, #24]\n\t"        // the ramp
        "ldrd  r4, r5, [lr, #48]\n"       // dx
        "1:\n\t"
        "ldm   lr, {r0-r3}\n\t"          // spans, spans_end, z, pixel
        "cmp   r0, r1\n\t"
        "beq   9f\n\t"
        "ldrd  r8, r9, [r0], #8\n\t"     // c0, c1
        "ldrd  r10, r11, [lr, #16]\n\t"
        "add   r10, r10, r2\n\t"
        "add   r11, r11, r3\n\t"
        "stm   lr, {r0, r1, r10, r11}\n\t"  // the next row's
        "add   r11, r2, r9, lsl #1\n\t"  // the depths' end
        "add   r10, r3, r9, lsl #1\n\t"  // the pixels' end
        "ldrd  r0, r1, [lr, #32]\n\t"    // at
        "ldrd  r2, r3, [lr, #40]\n\t"
        "add   r2, r2, r0\n\t"
        "add   r3, r3, r1\n\t"
        "strd  r2, r3, [lr, #32]\n\t"    // the next row's at
        "cmp   r8, r9\n\t"
        "bge   1b\n\t"                    // an empty span
        "sub   r9, r8, r9\n\t"
        "lsl   r9, r9, #1\n\t"            // -2n
        "mla   r0, r4, r8, r0\n\t"
        "mla   r1, r5, r8, r1\n"
        "2:\n\t"
        "ldrh  r12, [r11, r9]\n\t"
        "ubfx  r2, r0, #14, #16\n\t"
        "cmp   r2, r12\n\t"
        "bhs   3f\n\t"
        "strh  r2, [r11, r9]\n\t"
        "lsrs  r2, r1, #19\n\t"
        "ldrh  r2, [r6, r2, lsl #1]\n\t"
        "strh  r2, [r10, r9]\n"
        "3:\n\t"
        "add   r0, r0, r4\n\t"
        "add   r1, r1, r5\n\t"
        "adds  r9, r9, #2\n\t"
        "bne   2b\n\t"
        "b     1b\n"
        "9:\n\t"
        "pop   {r4-r11, pc}\n\t");
}
#endif

}  // namespace glint::detail

#endif
