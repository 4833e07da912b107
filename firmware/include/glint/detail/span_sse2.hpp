// glint/detail/span_sse2.hpp — Gouraud's RGB565 span behind the depth test with SSE2, four pixels per step:
// the host's counterpart of span_asm.hpp (x86-64 always has SSE2; the simulator, the tests and the host
// benchmark take it).
//
// Conventions
//   - The same pixels as the rasterizer's own loop (raster.hpp's draw_span) storing through render.hpp's
//     GouraudSpans, bit for bit (test_raster compares the two on random spans; the QEMU checksums, which run
//     the assembly, equal the host's): the depth is acc0 >> 14 as 16 bits, drawn when below the stored one,
//     the colour ((acc1 >> 22) << 11) | ((acc2 >> 22) << 5) | (acc3 >> 22), little-endian.
//   - Four lanes of 32-bit accumulators (pixel i of a group: acc + i·step, modulo 2^32). SSE2 compares and
//     packs 16-bit values as signed only: depths and colours are biased by 0x8000 (the depth accumulator is
//     below 2^30, so its 16-bit depth and every colour fit), which keeps unsigned order and packs exactly.
//   - Every lane is written back, an undrawn pixel and depth with what they held: only pixels of the span
//     are touched. The last n mod 4 pixels are the group ending at the span's last pixel (overlapping the one
//     before it: done twice, a pixel gives the same result); spans under four pixels take the scalar loop.
//   - Cost per group of four: about 33 instructions (four additions, 11 for the depth test and its blend,
//     15 for the colours' packing and blend, the loop), against about 25 per pixel in the scalar loop.
//   - Compiled where the compiler defines __SSE2__ (GLINT_SPAN_SSE2); nothing here elsewhere.
#pragma once

#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#define GLINT_SPAN_SSE2 1

namespace glint::detail {

// The steps of a triangle's four planes (depth, red, green, blue) as SSE2 vectors, formed once per triangle
// chunk: per lane i the offset i·step, and 4·step per group.
struct Sse2Steps {
    __m128i ramp[4], by4[4];
    std::uint32_t step[4];
    explicit Sse2Steps(const std::uint32_t (&s)[4]) {
        for (int k = 0; k < 4; ++k) {
            step[k] = s[k];
            ramp[k] = _mm_set_epi32(static_cast<int>(3 * s[k]), static_cast<int>(2 * s[k]), static_cast<int>(s[k]), 0);
            by4[k] = _mm_set1_epi32(static_cast<int>(4 * s[k]));
        }
    }
};

// Pixels [0, n) from z (depth, 2 bytes each) and pixel (2 bytes each), n > 0, from the values acc (depth, red,
// green, blue) at pixel 0.
inline void gouraud_span_rgb565_sse2(std::uint16_t* z, std::uint8_t* pixel, int n, const std::uint32_t (&acc)[4], const Sse2Steps& st) {
    if (n < 4) {
        std::uint32_t a[4] = {acc[0], acc[1], acc[2], acc[3]};
        for (int i = 0; i < n; ++i) {
            const auto z16 = static_cast<std::uint16_t>(a[0] >> 14);
            if (z16 < z[i]) {
                z[i] = z16;
                const auto v = static_cast<std::uint16_t>(((a[1] >> 22) << 11) | ((a[2] >> 22) << 5) | (a[3] >> 22));
                __builtin_memcpy(pixel + 2 * i, &v, 2);
            }
            for (int k = 0; k < 4; ++k) a[k] += st.step[k];
        }
        return;
    }
    auto lanes = [&](int k) { return _mm_add_epi32(_mm_set1_epi32(static_cast<int>(acc[k])), st.ramp[k]); };
    __m128i za = lanes(0), ra = lanes(1), ga = lanes(2), ba = lanes(3);
    const __m128i bias32 = _mm_set1_epi32(0x8000), bias16 = _mm_set1_epi16(static_cast<short>(0x8000));
    auto group = [&](int at) {
        const __m128i zn = _mm_packs_epi32(_mm_sub_epi32(_mm_srli_epi32(za, 14), bias32), bias32);  // new depths - 0x8000
        void* zp = z + at;
        void* pp = pixel + 2 * at;
        const __m128i zs = _mm_loadl_epi64(static_cast<const __m128i*>(zp));
        const __m128i draw = _mm_cmplt_epi16(zn, _mm_xor_si128(zs, bias16));
        _mm_storel_epi64(static_cast<__m128i*>(zp), _mm_or_si128(_mm_and_si128(draw, _mm_xor_si128(zn, bias16)), _mm_andnot_si128(draw, zs)));
        const __m128i c = _mm_or_si128(_mm_or_si128(_mm_slli_epi32(_mm_srli_epi32(ra, 22), 11), _mm_slli_epi32(_mm_srli_epi32(ga, 22), 5)),
                                       _mm_srli_epi32(ba, 22));
        const __m128i cp = _mm_xor_si128(_mm_packs_epi32(_mm_sub_epi32(c, bias32), bias32), bias16);
        const __m128i old = _mm_loadl_epi64(static_cast<const __m128i*>(pp));
        _mm_storel_epi64(static_cast<__m128i*>(pp), _mm_or_si128(_mm_and_si128(draw, cp), _mm_andnot_si128(draw, old)));
    };
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        group(i);
        za = _mm_add_epi32(za, st.by4[0]);
        ra = _mm_add_epi32(ra, st.by4[1]);
        ga = _mm_add_epi32(ga, st.by4[2]);
        ba = _mm_add_epi32(ba, st.by4[3]);
    }
    if (i < n) {
        // The last n mod 4 pixels as the group ending at pixel n - 1, which overlaps pixels done already:
        // drawn ones now hold their own depth (not below itself: left alone), the others fail again.
        const auto back = static_cast<std::uint32_t>(4 - (n - i));
        auto back_by = [&](__m128i v, int k) { return _mm_sub_epi32(v, _mm_set1_epi32(static_cast<int>(back * st.step[k]))); };
        za = back_by(za, 0);
        ra = back_by(ra, 1);
        ga = back_by(ga, 2);
        ba = back_by(ba, 3);
        group(n - 4);
    }
}

}  // namespace glint::detail

#endif
