// glint/detail/phong_rows_asm.hpp — the rows of a Phong triangle from its chunk's anchor, in ARMv7-M assembly
// (render.hpp's PhongSpans::unit_rows for a triangle that is unit, lit and close, RGB565): without the view
// (phong_free_rows_rgb565_asm) and with the highlight's test, colour and skip (phong_view_rows_rgb565_asm).
//
// Conventions
//   - The same pixels as unit_rows' C++ walk, bit for bit (the QEMU benchmarks' checksums on Cortex-M3 equal the
//     host's, which walks them in C++; so do those of Cortex-M0+, which walks them by runs()): each row's
//     run from the anchor by DirectionalPhong::from_anchor's polynomials, every product and sum modulo 2^32 as
//     there; per pixel the depth acc >> 14 as 16 bits, drawn when below the stored one, N·L with 29 fraction
//     bits as hi(a, 2^31 + e + 3·hi(e, e)) (series_root<false, true>, e = 2^30 - |n|²), the ramp's entry
//     (N·L + 2^13) >> 19 (PhongSpans::entry29) copied; then e, its difference, n·L and the depth step. With
//     the view, the tests, the highlight's colour and the skip as DirectionalPhong and PhongSpans form them
//     (below, each step named after its C++).
//   - Why assembly: GCC 12 spills the rows' values (the anchor's polynomials, the pointers, the checks: about
//     77 instructions per row in C++ against some 45 here, where a chunk's rows hold about nine pixels each),
//     and with the view seven of the pixel loop's values per pixel, besides calling the highlight's colour and
//     the skip (tests/mcu/profile.py).
//   - Rows are walked from the block's `spans` until one is not this walk's (longer than a long run, or not
//     within the anchor's reach: DirectionalPhong::Anchor::reaches) or the chunk ends; `spans` is left at that
//     row, the only field the caller reads back.
//   - Halfword stores: the caller checks that the frame and the ramp are 2-byte aligned.
//   - Compiled only for ARMv7-M (GLINT_PHONG_ROWS_ASM): elsewhere unit_rows walks in C++ (ARMv6-M has no
//     unit_rows at all: its 64-bit products are emulated).
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/power_table.hpp"

#if defined(__GNUC__) && (defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__))
#define GLINT_PHONG_ROWS_ASM 1

namespace glint::detail {

// The block phong_free_rows_rgb565_asm reads (offsets asserted below). A row's offset from the anchor, dy, is
// stepped here; its pointers and depth are formed from dy (zA, pA, zaA: those of the row dy = 0, modulo 2^32).
struct PhongFreeRows {
    const std::int32_t* spans;      // (c0, c1) of the current row, c0 >= c1 for an empty one
    std::int32_t dy;                // the current row's offset from the anchor's
    const std::int32_t* spans_end;  // past the chunk's last row's
    std::int32_t dx0;               // minus the anchor's column: a span's dx = c0 + dx0
    std::uint32_t zA, z_stride;     // the depth of column 0 at dy = 0 (an address modulo 2^32); bytes per row
    std::uint32_t pA, pixel_stride; // the pixel of column 0 at dy = 0, likewise; bytes per row
    std::uint32_t zaA, dzy;         // the depth accumulator at column 0 at dy = 0; its step per row
    // from_anchor's coefficients: the anchor's run (|n|²: nn0 + dy·(nny + dy·nn_yy), its coefficient of dx
    // nn1 + dy·nn_xy; n·L: a + dy·a_y) and the triangle's nn2 (of dx²).
    std::uint32_t nn0, nny, nn_yy, nn1, nn_xy, a, a_y, nn2;
    // Loaded once: the depth's step per column, 2·nn2 (the step of e's difference), n·L's step, the ramp.
    std::uint32_t dz, ddn, da;
    const std::uint16_t* ramp;
};
static_assert(offsetof(PhongFreeRows, zA) == 16 && offsetof(PhongFreeRows, zaA) == 32 && offsetof(PhongFreeRows, nn0) == 40 &&
              offsetof(PhongFreeRows, a) == 60 && offsetof(PhongFreeRows, nn2) == 68 && offsetof(PhongFreeRows, dz) == 72 &&
              offsetof(PhongFreeRows, ramp) == 84 && sizeof(void*) == 4,
              "phong_free_rows_rgb565_asm: the block's layout");

// Registers in the pixel loop: r0 the depth accumulator, r2 e, r1 e's difference, r3 n·L, r4-r7 the constants
// (dz, ddn, da, the ramp), r9 the byte index from -2n up to 0, r10 and r11 the ends of the pixels and the depths,
// r8 and r12 temporaries; lr the block throughout.
[[gnu::naked, gnu::noinline]] inline void phong_free_rows_rgb565_asm([[maybe_unused]] PhongFreeRows* rows) {
    asm volatile(
        "push  {r4-r11, lr}\n\t"
        "mov   lr, r0\n\t"
        "ldrd  r4, r5, [lr, #72]\n\t"    // dz, ddn
        "ldrd  r6, r7, [lr, #80]\n"      // da, the ramp
        "1:\n\t"
        "ldm   lr, {r0-r3}\n\t"          // spans, dy, spans_end, dx0
        "cmp   r0, r2\n\t"
        "beq   9f\n\t"
        "ldrd  r8, r9, [r0], #8\n\t"     // c0, c1
        "cmp   r8, r9\n\t"
        "bge   5f\n\t"                   // an empty row
        "sub   r11, r9, r8\n\t"          // its length
        "cmp   r11, #64\n\t"             // (longer than a long run: runs()')
        "bgt   9f\n\t"
        "add   r3, r3, r8\n\t"           // dx
        "sub   r10, r1, r3\n\t"          // Anchor::reaches: dy - dx <= 63,
        "cmp   r10, #63\n\t"
        "bgt   9f\n\t"
        "add   r10, r1, r3\n\t"
        "add   r10, r10, r11\n\t"        // dy + dx + len <= 64
        "cmp   r10, #64\n\t"
        "bgt   9f\n\t"
        "add   r2, r1, #1\n\t"
        "strd  r0, r2, [lr]\n\t"         // the next row's spans and dy
        "ldrd  r10, r11, [lr, #16]\n\t"
        "mla   r11, r1, r11, r10\n\t"    // the row's depths
        "ldrd  r0, r2, [lr, #24]\n\t"
        "mla   r10, r1, r2, r0\n\t"      // and pixels
        "add   r11, r11, r9, lsl #1\n\t" // their ends
        "add   r10, r10, r9, lsl #1\n\t"
        "sub   r9, r8, r9\n\t"
        "lsl   r9, r9, #1\n\t"           // -2n
        "ldrd  r0, r2, [lr, #32]\n\t"
        "mla   r0, r1, r2, r0\n\t"
        "mla   r0, r8, r4, r0\n\t"       // the depth at c0
        // from_anchor: r1 = dy, r3 = dx.
        "ldrd  r2, r8, [lr, #44]\n\t"    // nny, nn_yy
        "mla   r2, r1, r8, r2\n\t"
        "ldr   r8, [lr, #40]\n\t"        // nn0
        "mla   r2, r1, r2, r8\n\t"       // |n|² at the row's dx = 0
        "ldrd  r8, r12, [lr, #52]\n\t"   // nn1, nn_xy
        "mla   r12, r1, r12, r8\n\t"     // its coefficient of dx
        "ldr   r8, [lr, #68]\n\t"        // nn2
        "mla   r12, r3, r8, r12\n\t"
        "mla   r2, r3, r12, r2\n\t"      // |n|² at dx
        "mla   r12, r3, r8, r12\n\t"     // the coefficient of i there
        "add   r12, r12, r8\n\t"
        "rsb   r2, r2, #0x40000000\n\t"  // e = 2^30 - |n|²
        "ldr   r8, [lr, #64]\n\t"        // a_y
        "mul   r8, r1, r8\n\t"
        "ldr   r1, [lr, #60]\n\t"        // a
        "add   r8, r8, r1\n\t"
        "mla   r3, r3, r6, r8\n\t"       // n·L
        "rsb   r1, r12, #0\n"             // e's difference: -(nn[1] + nn2)
        "2:\n\t"
        "ldrh  r12, [r11, r9]\n\t"
        "ubfx  r8, r0, #14, #16\n\t"
        "cmp   r8, r12\n\t"
        "bhs   3f\n\t"
        "strh  r8, [r11, r9]\n\t"
        "smull r8, r12, r2, r2\n\t"      // e²
        "add   r12, r12, r12, lsl #1\n\t"
        "add   r12, r12, r2\n\t"
        "add   r12, r12, #0x80000000\n\t" // 2^31 + e + 3 e²: the inverse root
        "umull r8, r12, r3, r12\n\t"     // N·L, 29 fraction bits
        "add   r12, r12, #8192\n\t"
        "lsr   r12, r12, #19\n\t"        // its entry
        "ldrh  r12, [r7, r12, lsl #1]\n\t"
        "strh  r12, [r10, r9]\n"
        "3:\n\t"
        "add   r0, r0, r4\n\t"
        "add   r2, r2, r1\n\t"
        "sub   r1, r1, r5\n\t"
        "add   r3, r3, r6\n\t"
        "adds  r9, r9, #2\n\t"
        "bne   2b\n\t"
        "b     1b\n"
        "5:\n\t"                          // an empty row: the next one's spans and dy
        "add   r1, r1, #1\n\t"
        "strd  r0, r1, [lr]\n\t"
        "b     1b\n"
        "9:\n\t"
        "pop   {r4-r11, pc}\n\t");
}

// The block phong_view_rows_rgb565_asm reads and writes (offsets asserted below): phong_free_rows_rgb565_asm's
// (the constants first here), the view's coefficients (|v|², n·v: as |n|²'s; L·v: lv + dy·lv_y + dx·lv1), the row's
// run of them for the tests, what the tests, the skip and the highlight's colour read of the model.
struct PhongViewRows {
    std::uint32_t dz, ddn, da;  // loaded at each row (the tests take their registers)
    const std::uint16_t* ramp;
    const std::int32_t* spans;
    std::int32_t dy;
    const std::int32_t* spans_end;
    std::int32_t dx0;
    std::uint32_t zA, z_stride, pA, pixel_stride, zaA, dzy;
    std::uint32_t nn0, nny, nn_yy, nn1, nn_xy, a, a_y, nn2;
    std::uint32_t vv0a, vvy, vv_yy, vv1a, vv_xy;
    std::uint32_t nv0a, nvy, nv_yy, nv1a, nv_xy;
    std::uint32_t lva, lv_y;
    std::uint32_t n;                    // the row's pixels
    std::uint32_t vv0, vv1, vv2;        // the row's run: |v|² = vv0 + i·(vv1 + i·vv2)
    std::uint32_t nv0, nv1, nv2;        // n·v, likewise
    std::uint32_t lv0, lv1;             // L·v = lv0 + i·lv1
    const std::uint32_t* floors;        // the highlight test's bound per entry (HighlightFloors), and its mask
    std::uint32_t floor_mask;
    std::uint32_t below;                // the model's bound
    // The skip (DirectionalPhong::run_skip, long runs): r0 less 2^-10, the triangle's lip (0: no skip), the fine
    // seeds (fine_rsqrt_seed).
    std::uint32_t r0_margin, lip;
    const std::uint16_t* fine_seed;
    std::uint32_t unused0;
    // The highlight's colour (DirectionalPhong::run_power, run_colour, Rgb565::store): the root's seeds
    // (rsqrt_seed), the power table and its rounding 2^(shift - 1) (0 for shift 0), per channel the ambient
    // term with the rounding bias (47 fraction bits) and Ip·kd, Ip·ks (26).
    const std::uint16_t* seed;
    const PowerTable<>* power;
    std::uint32_t half;
    std::uint32_t unused;
    std::uint64_t ambient[3];
    std::uint32_t kd_ks[3][2];
};
static_assert(offsetof(PhongViewRows, spans) == 16 && offsetof(PhongViewRows, zA) == 32 && offsetof(PhongViewRows, nn0) == 56 &&
              offsetof(PhongViewRows, a) == 76 && offsetof(PhongViewRows, nn2) == 84 && offsetof(PhongViewRows, vv0a) == 88 &&
              offsetof(PhongViewRows, nv0a) == 108 && offsetof(PhongViewRows, lva) == 128 && offsetof(PhongViewRows, n) == 136 &&
              offsetof(PhongViewRows, vv0) == 140 && offsetof(PhongViewRows, nv0) == 152 && offsetof(PhongViewRows, lv0) == 164 &&
              offsetof(PhongViewRows, floors) == 172 && offsetof(PhongViewRows, below) == 180 && offsetof(PhongViewRows, r0_margin) == 184 &&
              offsetof(PhongViewRows, lip) == 188 && offsetof(PhongViewRows, fine_seed) == 192 && offsetof(PhongViewRows, seed) == 200 &&
              offsetof(PhongViewRows, power) == 204 && offsetof(PhongViewRows, half) == 208 && offsetof(PhongViewRows, ambient) == 216 &&
              offsetof(PhongViewRows, kd_ks) == 240,
              "phong_view_rows_rgb565_asm: the block's layout");
static_assert(offsetof(PowerTable<>, scale) == 0 && offsetof(PowerTable<>, tk_end) == 4 && offsetof(PowerTable<>, shift) == 8 &&
              offsetof(PowerTable<>, entry) == 10 && PowerTable<>::pos_frac == 24,
              "phong_view_rows_rgb565_asm: the power table's layout");

// unit_rows<true, true, true>: the free walk's rows and pixels, and at each pixel from the run's next to test on
// (`next`: PhongSpans::tested) the highlight's test as unit_rows makes it: N·L refined by a Newton step
// (refine_ndl), its entry's floor, n·v, |v|² and L·v by Horner at i, s = ((N·L · hi(n·v, rn/2)) >> 24) - L·v,
// may_show's s > 0 and s² >= 16·bound·|v|²; where it may show, the highlight (PhongSpans::highlight: stored
// unless the power table gives 0); where not, the skip (PhongSpans::skip) unless only the entry's floor failed
// (s² >= 16·below·|v|²); a pixel without a stored highlight takes the entry of the refined N·L. Registers in
// the pixel loop: r0 the depth accumulator, r1 e, r2 its difference, r3 n·L, lr `next` as a byte index like
// r9's (-2n + 2·next), the rest as the free walk's, the block at [sp]; a test saves r0-r3 on the stack, takes
// r4-r8 and r12 and reloads the constants after.
[[gnu::naked, gnu::noinline]] inline void phong_view_rows_rgb565_asm([[maybe_unused]] PhongViewRows* rows) {
    asm volatile(
        "push  {r4-r11, lr}\n\t"
        "sub   sp, sp, #4\n\t"
        "str   r0, [sp]\n\t"
        "ldm   r0, {r4-r7}\n"            // dz, ddn, da, the ramp
        "1:\n\t"
        "ldr   lr, [sp]\n\t"             // the block
        "add   r12, lr, #16\n\t"
        "ldm   r12, {r0-r3}\n\t"         // spans, dy, spans_end, dx0
        "cmp   r0, r2\n\t"
        "beq   9f\n\t"
        "ldrd  r8, r9, [r0], #8\n\t"     // c0, c1
        "cmp   r8, r9\n\t"
        "bge   5f\n\t"
        "sub   r11, r9, r8\n\t"
        "cmp   r11, #64\n\t"
        "bgt   9f\n\t"
        "add   r3, r3, r8\n\t"           // dx
        "sub   r10, r1, r3\n\t"
        "cmp   r10, #63\n\t"
        "bgt   9f\n\t"
        "add   r10, r1, r3\n\t"
        "add   r10, r10, r11\n\t"
        "cmp   r10, #64\n\t"
        "bgt   9f\n\t"
        "str   r11, [lr, #136]\n\t"      // n
        "add   r2, r1, #1\n\t"
        "strd  r0, r2, [lr, #16]\n\t"    // the next row's spans and dy
        "ldrd  r10, r11, [lr, #32]\n\t"
        "mla   r11, r1, r11, r10\n\t"
        "ldrd  r0, r2, [lr, #40]\n\t"
        "mla   r10, r1, r2, r0\n\t"
        "add   r11, r11, r9, lsl #1\n\t" // the depths' and the pixels' ends
        "add   r10, r10, r9, lsl #1\n\t"
        "sub   r9, r8, r9\n\t"
        "lsl   r9, r9, #1\n\t"           // -2n
        "ldrd  r0, r2, [lr, #48]\n\t"
        "mla   r0, r1, r2, r0\n\t"
        "mla   r0, r8, r4, r0\n\t"       // the depth at c0
        // from_anchor, r1 = dy, r3 = dx: L·v, |v|², n·v into the row's run,
        "ldrd  r2, r4, [lr, #128]\n\t"   // lva, lv_y
        "mla   r2, r1, r4, r2\n\t"
        "ldr   r4, [lr, #168]\n\t"       // lv1
        "mla   r2, r3, r4, r2\n\t"
        "str   r2, [lr, #164]\n\t"
        "add   r12, lr, #88\n\t"
        "ldm   r12, {r2, r4-r7}\n\t"     // vv0a, vvy, vv_yy, vv1a, vv_xy
        "mla   r4, r1, r5, r4\n\t"
        "mla   r2, r1, r4, r2\n\t"
        "mla   r6, r1, r7, r6\n\t"
        "ldr   r5, [lr, #148]\n\t"       // vv2
        "mla   r7, r3, r5, r6\n\t"
        "mla   r2, r3, r7, r2\n\t"
        "mla   r7, r3, r5, r7\n\t"
        "strd  r2, r7, [lr, #140]\n\t"
        "add   r12, lr, #108\n\t"
        "ldm   r12, {r2, r4-r7}\n\t"     // nv0a, nvy, nv_yy, nv1a, nv_xy
        "mla   r4, r1, r5, r4\n\t"
        "mla   r2, r1, r4, r2\n\t"
        "mla   r6, r1, r7, r6\n\t"
        "ldr   r5, [lr, #160]\n\t"       // nv2
        "mla   r7, r3, r5, r6\n\t"
        "mla   r2, r3, r7, r2\n\t"
        "mla   r7, r3, r5, r7\n\t"
        "strd  r2, r7, [lr, #152]\n\t"
        // and n·L, |n|² as the free walk's.
        "ldrd  r2, r8, [lr, #60]\n\t"    // nny, nn_yy
        "mla   r2, r1, r8, r2\n\t"
        "ldr   r8, [lr, #56]\n\t"        // nn0
        "mla   r2, r1, r2, r8\n\t"
        "ldrd  r4, r5, [lr, #68]\n\t"    // nn1, nn_xy
        "mla   r5, r1, r5, r4\n\t"
        "ldr   r8, [lr, #84]\n\t"        // nn2
        "mla   r5, r3, r8, r5\n\t"
        "mla   r2, r3, r5, r2\n\t"
        "mla   r5, r3, r8, r5\n\t"
        "add   r5, r5, r8\n\t"
        "ldrd  r4, r6, [lr, #76]\n\t"    // a, a_y
        "mla   r4, r1, r6, r4\n\t"
        "ldr   r6, [lr, #8]\n\t"         // da
        "mla   r3, r3, r6, r4\n\t"       // n·L
        "rsb   r1, r2, #0x40000000\n\t"  // e
        "rsb   r2, r5, #0\n\t"           // its difference
        "ldm   lr, {r4-r7}\n\t"
        "mov   lr, r9\n"                 // next: the row's first pixel
        "2:\n\t"
        "ldrh  r12, [r11, r9]\n\t"
        "ubfx  r8, r0, #14, #16\n\t"
        "cmp   r8, r12\n\t"
        "bhs   3f\n\t"
        "strh  r8, [r11, r9]\n\t"
        "smull r8, r12, r1, r1\n\t"
        "add   r12, r12, r12, lsl #1\n\t"
        "add   r12, r12, r1\n\t"
        "add   r12, r12, #0x80000000\n\t" // the coarse inverse root
        "cmp   r9, lr\n\t"
        "bge   6f\n\t"                   // a pixel to test
        "umull r8, r12, r3, r12\n"
        "4:\n\t"
        "add   r12, r12, #8192\n\t"
        "lsr   r12, r12, #19\n\t"
        "ldrh  r12, [r7, r12, lsl #1]\n\t"
        "strh  r12, [r10, r9]\n"
        "3:\n\t"
        "add   r0, r0, r4\n\t"
        "add   r1, r1, r2\n\t"
        "sub   r2, r2, r5\n\t"
        "add   r3, r3, r6\n\t"
        "adds  r9, r9, #2\n\t"
        "bne   2b\n\t"
        "b     1b\n"
        "5:\n\t"                          // an empty row
        "add   r1, r1, #1\n\t"
        "strd  r0, r1, [lr, #16]\n\t"
        "b     1b\n"
        "9:\n\t"
        "add   sp, sp, #4\n\t"
        "pop   {r4-r11, pc}\n"
        // The test (r12 the coarse root).
        "6:\n\t"
        "push  {r0-r3}\n\t"
        "ldr   r4, [sp, #16]\n\t"        // the block
        "rsb   r0, r1, #0x40000000\n\t"  // |n|²
        "umull r2, r1, r12, r12\n\t"     // refine_ndl: a Newton step
        "umull r2, r1, r0, r1\n\t"
        "rsb   r1, r1, #0x30000000\n\t"
        "umull r2, r1, r12, r1\n\t"
        "lsr   r2, r2, #29\n\t"
        "orr   r12, r2, r1, lsl #3\n\t"  // the root
        "umull r2, r6, r3, r12\n\t"
        "lsr   r6, r6, #2\n\t"           // N·L, 27 fraction bits, at most 1
        "cmp   r6, #0x08000000\n\t"
        "it    hi\n\t"
        "movhi r6, #0x08000000\n\t"
        "ldr   r7, [r4, #136]\n\t"
        "add   r7, r7, r9, asr #1\n\t"   // i
        "ldrd  r0, r1, [r4, #152]\n\t"   // n·v
        "ldr   r2, [r4, #160]\n\t"
        "mla   r1, r7, r2, r1\n\t"
        "mla   r0, r7, r1, r0\n\t"
        "lsr   r12, r12, #1\n\t"
        "smull r1, r0, r0, r12\n\t"
        "smull r1, r0, r6, r0\n\t"
        "lsr   r1, r1, #24\n\t"
        "orr   r0, r1, r0, lsl #8\n\t"
        "ldrd  r1, r2, [r4, #164]\n\t"   // L·v
        "mla   r1, r7, r2, r1\n\t"
        "subs  r8, r0, r1\n\t"           // s
        "ble   7f\n\t"                   // (not positive: the skip, without |v|² or the floor)
        "ldrd  r0, r1, [r4, #140]\n\t"   // |v|²
        "ldr   r2, [r4, #148]\n\t"
        "mla   r1, r7, r2, r1\n\t"
        "mla   r12, r7, r1, r0\n\t"
        "ldrd  r0, r1, [r4, #172]\n\t"   // floors, mask
        "add   r2, r6, #2048\n\t"
        "and   r1, r1, r2, lsr #17\n\t"
        "ldr   r5, [r0, r1, lsl #2]\n\t" // the bound: the floor of N·L's entry
        "umull r0, r1, r8, r8\n\t"
        "lsl   r2, r5, #4\n\t"
        "umull r2, r3, r2, r12\n\t"
        "cmp   r0, r2\n\t"
        "sbcs  r3, r1, r3\n\t"
        "bcc   8f\n\t"
        // May show: R·V = s / |v| (run_rv: rsqrt31 of |v|² shifted by an even 2h into [2^30, 2^32), two Newton steps),
        "add   lr, r9, #2\n\t"          // (next: the pixel after this one)
        "clz   r0, r12\n\t"
        "bic   r0, r0, #1\n\t"
        "lsl   r2, r12, r0\n\t"        // m
        "lsr   r1, r0, #1\n\t"         // h
        "ldr   r3, [r4, #200]\n\t"
        "lsr   r5, r2, #26\n\t"
        "sub   r5, r5, #16\n\t"
        "ldrh  r5, [r3, r5, lsl #1]\n\t"
        "lsl   r5, r5, #15\n\t"        // the seed
        "umull r0, r3, r5, r5\n\t"
        "umull r0, r3, r2, r3\n\t"
        "rsb   r3, r3, #0x30000000\n\t"
        "umull r0, r3, r5, r3\n\t"
        "lsr   r0, r0, #29\n\t"
        "orr   r5, r0, r3, lsl #3\n\t"
        "umull r0, r3, r5, r5\n\t"
        "umull r0, r3, r2, r3\n\t"
        "rsb   r3, r3, #0x30000000\n\t"
        "umull r0, r3, r5, r3\n\t"
        "lsr   r0, r0, #29\n\t"
        "orr   r5, r0, r3, lsl #3\n\t"  // 2^46 / |v| (shifted)
        "umull r0, r3, r8, r5\n\t"
        "lsl   r3, r3, r1\n\t"
        "lsr   r3, r3, #2\n\t"         // R·V, 26 fraction bits
        // x^n from the power table (PowerTable::operator() at x = min(R·V, 1) in q2_30),
        "cmp   r3, #0x04000000\n\t"
        "it    cs\n\t"
        "movcs r3, #0x04000000\n\t"
        "lsls  r3, r3, #4\n\t"
        "beq   11f\n\t"                // (x = 0: none)
        "ldr   r5, [r4, #204]\n\t"     // the table
        "rsb   r3, r3, #0x40000000\n\t" // t = 1 - x (at x = 1, position 0: entry[0])
        "ldr   r0, [r4, #208]\n\t"
        "add   r3, r3, r0\n\t"
        "ldrh  r0, [r5, #8]\n\t"
        "lsr   r3, r3, r0\n\t"         // tk
        "ldr   r0, [r5, #4]\n\t"
        "cmp   r3, r0\n\t"
        "bhs   11f\n\t"                // past the window: none
        "ldr   r0, [r5]\n\t"
        "mul   r3, r3, r0\n\t"         // the position, 24 fraction bits
        "lsr   r0, r3, #24\n\t"
        "ubfx  r3, r3, #8, #16\n\t"    // the weight of entry[i + 1]
        "add   r0, r5, r0, lsl #1\n\t"
        "ldrh  r2, [r0, #10]\n\t"
        "ldrh  r0, [r0, #12]\n\t"
        "sub   r0, r2, r0\n\t"
        "mul   r0, r0, r3\n\t"
        "add   r0, r0, #0x8000\n\t"
        "sub   r0, r2, r0, lsr #16\n\t"   // (between the entries, as they do not increase: no UXTH needed)
        "lsls  r0, r0, #6\n\t"         // x^n, 21 fraction bits
        "beq   11f\n\t"
        // and the colour (run_colour: per channel ambient + Ip·kd·(N·L) + Ip·ks·x^n, the high word) in RGB565:
        // round(min(c, 1)·31) is the level round(c·31) saturated at 31 (c below 2^23: no overflow).
        "add   r6, r6, #32\n\t"
        "lsr   r6, r6, #6\n\t"         // N·L, 21 fraction bits
        "ldrd  r2, r3, [r4, #216]\n\t"
        "ldrd  r5, r7, [r4, #240]\n\t"
        "umlal r2, r3, r5, r6\n\t"
        "umlal r2, r3, r7, r0\n\t"     // red
        "ldrd  r2, r8, [r4, #224]\n\t"
        "ldrd  r5, r7, [r4, #248]\n\t"
        "umlal r2, r8, r5, r6\n\t"
        "umlal r2, r8, r7, r0\n\t"     // green
        "ldrd  r2, r12, [r4, #232]\n\t"
        "ldrd  r5, r7, [r4, #256]\n\t"
        "umlal r2, r12, r5, r6\n\t"
        "umlal r2, r12, r7, r0\n\t"    // blue
        "rsb   r3, r3, r3, lsl #5\n\t"
        "add   r3, r3, #16384\n\t"
        "usat  r3, #5, r3, asr #15\n\t"
        "rsb   r8, r8, r8, lsl #6\n\t"
        "add   r8, r8, #16384\n\t"
        "usat  r8, #6, r8, asr #15\n\t"
        "rsb   r12, r12, r12, lsl #5\n\t"
        "add   r12, r12, #16384\n\t"
        "usat  r12, #5, r12, asr #15\n\t"
        "orr   r12, r12, r8, lsl #5\n\t"
        "orr   r12, r12, r3, lsl #11\n\t"
        "strh  r12, [r10, r9]\n\t"
        "pop   {r0-r3}\n\t"
        "ldm   r4, {r4-r7}\n\t"
        "b     3b\n"
        "8:\n\t"                          // below the bound: a skip unless only the entry's floor failed
        "ldr   r2, [r4, #180]\n\t"
        "cmp   r5, r2\n\t"
        "beq   7f\n\t"
        "lsl   r2, r2, #4\n\t"
        "umull r2, r3, r2, r12\n\t"
        "cmp   r0, r2\n\t"
        "sbcs  r3, r1, r3\n\t"
        "add   lr, r9, #2\n\t"
        "bcs   11f\n"
        // The skip (run_skip): R·V from the coarse root (rsqrt31_coarse: the fine seed, one Newton step), 0 where s
        // is not positive; the pixels after this one that r0_margin - R·V rules out at lip per pixel, at most 63.
        "7:\n\t"
        "add   lr, r9, #2\n\t"
        "ldr   r0, [r4, #188]\n\t"     // lip (0: none)
        "cmp   r0, #0\n\t"
        "beq   11f\n\t"
        "movs  r3, #0\n\t"
        "cmp   r8, #0\n\t"
        "ble   12f\n\t"
        "clz   r1, r12\n\t"
        "bic   r1, r1, #1\n\t"
        "lsl   r2, r12, r1\n\t"
        "lsr   r1, r1, #1\n\t"
        "ldr   r3, [r4, #192]\n\t"
        "lsr   r5, r2, #23\n\t"
        "sub   r5, r5, #128\n\t"
        "ldrh  r5, [r3, r5, lsl #1]\n\t"
        "lsl   r5, r5, #15\n\t"
        "umull r3, r7, r5, r5\n\t"
        "umull r3, r7, r2, r7\n\t"
        "rsb   r7, r7, #0x30000000\n\t"
        "umull r3, r7, r5, r7\n\t"
        "lsr   r3, r3, #29\n\t"
        "orr   r5, r3, r7, lsl #3\n\t"
        "umull r3, r7, r8, r5\n\t"
        "lsl   r7, r7, r1\n\t"
        "lsr   r3, r7, #2\n"            // R·V
        "12:\n\t"
        "ldr   r2, [r4, #184]\n\t"     // r0_margin
        "subs  r2, r2, r3\n\t"
        "bls   11f\n\t"
        "udiv  r2, r2, r0\n\t"
        "cmp   r2, #63\n\t"
        "it    hi\n\t"
        "movhi r2, #63\n\t"
        "add   lr, lr, r2, lsl #1\n"
        "11:\n\t"                         // the entry of the refined N·L
        "lsl   r12, r6, #2\n\t"
        "pop   {r0-r3}\n\t"
        "ldm   r4, {r4-r7}\n\t"
        "b     4b\n\t");
}

}  // namespace glint::detail

#endif
