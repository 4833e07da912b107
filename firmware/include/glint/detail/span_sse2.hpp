// glint/detail/span_sse2.hpp — Gouraud's RGB565 spans behind the depth test with SSE2, eight pixels per step:
// the host's counterpart of span_asm.hpp (x86-64 always has SSE2; the simulator, the tests and the host
// benchmark take it). Two kinds: the colour's three channels stepped (render.hpp's GouraudSpans) and the
// intensity stepped into a colour ramp (RampSpans, ramp.hpp: one light, one material colour). The ramp's rows
// also with AVX-512, sixteen pixels per step, where the CPU has it (asked at run time: the build assumes SSE2).
//
// Conventions
//   - The same pixels as the scalar loops they stand for, bit for bit (test_raster compares each with its
//     loop on random spans; the QEMU checksums, which run the assembly, equal the host's): the depth is
//     acc0 >> 14 as 16 bits, drawn when below the stored one; the colour ((acc1 >> 22) << 11) |
//     ((acc2 >> 22) << 5) | (acc3 >> 22), little-endian, or the ramp's entry acc1 >> Shift.
//   - Lanes of 32-bit accumulators (pixel i of a group: acc + i·step, modulo 2^32), two vectors of four per
//     plane. SSE2 compares and packs 16-bit values as signed only: depths and colours are biased by 0x8000
//     (the depth accumulator is below 2^30, so its 16-bit depth and every colour fit), which keeps unsigned
//     order and packs exactly.
//   - Every lane is written back, an undrawn pixel and depth with what they held. Three channels: only
//     pixels of the span are touched; a span's last pixels are the group ending at its last pixel,
//     overlapping the one before it (done twice, a pixel gives the same result: drawn, it holds its own
//     depth, which is not below itself); spans of four to seven pixels take two such groups of four, shorter
//     ones the scalar loop. A ramp: one group per eight pixels from the span's first, its lanes past the span
//     masked off (read and written back unchanged, within the row: a span without that room takes the scalar
//     loop), so that a span of any length up to eight is one group: no loop exit that depends on the
//     span's length for a predictor to miss.
//   - Cost per group of eight: eight additions, two 16-byte loads and stores, the depth compare and two
//     blends, the colours' shifts and packs (about 45 x86-64 instructions; a ramp's eight entries read one
//     by one, about 50); per span the lanes' starts (the steps' vectors are formed once per chunk of rows:
//     Sse2Steps). .ci/bench gives the frame's exact count.
//   - Compiled where the compiler defines __SSE2__ (GLINT_SPAN_SSE2); the AVX-512 rows on x86-64 with GCC or
//     Clang (GLINT_SPAN_AVX512: functions of their own with the target attribute, never inlined into code
//     built for SSE2 alone); nothing here elsewhere.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
// (GCC 12's AVX-512 intrinsics form their unused lanes from a self-initialised variable, which
// -Wmaybe-uninitialized reports at the header's lines where they are inlined: silenced for the header.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#define GLINT_SPAN_SSE2 1

namespace glint::detail {

// The steps of a triangle's K planes (Gouraud's depth, red, green, blue; a ramp's depth and intensity) as
// SSE2 vectors, formed once per chunk of rows: per lane i the offset i·step, and 4·step and 8·step per group.
template <std::size_t K>
struct Sse2Steps {
    __m128i ramp[K], by4[K], by8[K];
    std::uint32_t step[K];
    explicit Sse2Steps(const std::uint32_t (&s)[K]) {
        for (std::size_t k = 0; k < K; ++k) {
            step[k] = s[k];
            ramp[k] = _mm_set_epi32(static_cast<int>(3 * s[k]), static_cast<int>(2 * s[k]), static_cast<int>(s[k]), 0);
            by4[k] = _mm_set1_epi32(static_cast<int>(4 * s[k]));
            by8[k] = _mm_set1_epi32(static_cast<int>(8 * s[k]));
        }
    }
};

// Pixels [0, n) from z (depth, 2 bytes each) and pixel (2 bytes each), n > 0, from the values acc (depth, red,
// green, blue) at pixel 0.
[[gnu::always_inline]] inline void gouraud_span_rgb565_sse2(std::uint16_t* z, std::uint8_t* pixel, int n, const std::uint32_t (&acc)[4], const Sse2Steps<4>& st) {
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
    const __m128i bias32 = _mm_set1_epi32(0x8000), bias16 = _mm_set1_epi16(static_cast<short>(0x8000));
    // Eight pixels (lo: 0-3, hi: 4-7) or four (hi unused, its half of each store left as it was).
    auto depth16 = [&](__m128i lo, __m128i hi) { return _mm_packs_epi32(_mm_sub_epi32(_mm_srli_epi32(lo, 14), bias32), _mm_sub_epi32(_mm_srli_epi32(hi, 14), bias32)); };
    auto colour = [&](__m128i r, __m128i g, __m128i b) {
        return _mm_sub_epi32(_mm_or_si128(_mm_or_si128(_mm_slli_epi32(_mm_srli_epi32(r, 22), 11), _mm_slli_epi32(_mm_srli_epi32(g, 22), 5)), _mm_srli_epi32(b, 22)), bias32);
    };
    // Depths and pixels drawn where the new depth (biased) is below the stored one; each lane written back.
    auto blend = [&](void* zp, void* pp, __m128i zn, __m128i cn, bool eight) {
        const __m128i zs = eight ? _mm_loadu_si128(static_cast<const __m128i*>(zp)) : _mm_loadl_epi64(static_cast<const __m128i*>(zp));
        const __m128i draw = _mm_cmplt_epi16(zn, _mm_xor_si128(zs, bias16));
        const __m128i zw = _mm_or_si128(_mm_and_si128(draw, _mm_xor_si128(zn, bias16)), _mm_andnot_si128(draw, zs));
        const __m128i old = eight ? _mm_loadu_si128(static_cast<const __m128i*>(pp)) : _mm_loadl_epi64(static_cast<const __m128i*>(pp));
        const __m128i pw = _mm_or_si128(_mm_and_si128(draw, _mm_xor_si128(cn, bias16)), _mm_andnot_si128(draw, old));
        if (eight) {
            _mm_storeu_si128(static_cast<__m128i*>(zp), zw);
            _mm_storeu_si128(static_cast<__m128i*>(pp), pw);
        } else {
            _mm_storel_epi64(static_cast<__m128i*>(zp), zw);
            _mm_storel_epi64(static_cast<__m128i*>(pp), pw);
        }
    };
    // The last pixels of a span as the group ending at its last pixel, which overlaps pixels done already:
    // drawn ones now hold their own depth (not below itself: left alone), the others fail again.
    auto back_by = [&](__m128i v, int k, std::uint32_t back) { return _mm_sub_epi32(v, _mm_set1_epi32(static_cast<int>(back * st.step[k]))); };
    __m128i za = lanes(0), ra = lanes(1), ga = lanes(2), ba = lanes(3);
    if (n < 8) {
        auto group = [&](int at) { blend(z + at, pixel + 2 * at, depth16(za, za), _mm_packs_epi32(colour(ra, ga, ba), bias32), false); };
        group(0);
        if (n > 4) {
            const auto back = static_cast<std::uint32_t>(8 - n);  // from pixel 0 to pixel n - 4
            za = _mm_add_epi32(za, st.by4[0]);
            ra = _mm_add_epi32(ra, st.by4[1]);
            ga = _mm_add_epi32(ga, st.by4[2]);
            ba = _mm_add_epi32(ba, st.by4[3]);
            za = back_by(za, 0, back);
            ra = back_by(ra, 1, back);
            ga = back_by(ga, 2, back);
            ba = back_by(ba, 3, back);
            group(n - 4);
        }
        return;
    }
    __m128i zb = _mm_add_epi32(za, st.by4[0]), rb = _mm_add_epi32(ra, st.by4[1]), gb = _mm_add_epi32(ga, st.by4[2]), bb = _mm_add_epi32(ba, st.by4[3]);
    auto group8 = [&](int at) {
        blend(z + at, pixel + 2 * at, depth16(za, zb), _mm_packs_epi32(colour(ra, ga, ba), colour(rb, gb, bb)), true);
    };
    auto advance = [&](const __m128i (&d)[4]) {
        za = _mm_add_epi32(za, d[0]);
        zb = _mm_add_epi32(zb, d[0]);
        ra = _mm_add_epi32(ra, d[1]);
        rb = _mm_add_epi32(rb, d[1]);
        ga = _mm_add_epi32(ga, d[2]);
        gb = _mm_add_epi32(gb, d[2]);
        ba = _mm_add_epi32(ba, d[3]);
        bb = _mm_add_epi32(bb, d[3]);
    };
    int i = 0;
    for (; i + 8 <= n; i += 8) {
        group8(i);
        advance(st.by8);
    }
    if (i < n) {
        const auto back = static_cast<std::uint32_t>(8 - (n - i));
        za = back_by(za, 0, back);
        zb = back_by(zb, 0, back);
        ra = back_by(ra, 1, back);
        rb = back_by(rb, 1, back);
        ga = back_by(ga, 2, back);
        gb = back_by(gb, 2, back);
        ba = back_by(ba, 3, back);
        bb = back_by(bb, 3, back);
        group8(n - 8);
    }
}

// The same with the steps' vectors formed here (one span).
inline void gouraud_span_rgb565_sse2(std::uint16_t* z, std::uint8_t* pixel, int n, const std::uint32_t (&acc)[4], const std::uint32_t (&step)[4]) {
    gouraud_span_rgb565_sse2(z, pixel, n, acc, Sse2Steps(step));
}

// Rows [0, n) of a chunk (raster.hpp's rows hook): spans[i] = {c0, c1}, at the values at column col of row 0,
// dx and dy their steps per column and per row; z and pixel at column 0 of row 0, their strides in elements
// and bytes.
inline void gouraud_rows_rgb565_sse2(std::uint16_t* z, int z_stride, std::uint8_t* pixel, int pixel_stride, int n, const std::int32_t (*spans)[2],
                                     const std::uint32_t (&at)[4], const std::uint32_t (&dx)[4], const std::uint32_t (&dy)[4], std::uint32_t col) {
    const Sse2Steps<4> steps(dx);
    std::uint32_t a[4] = {at[0], at[1], at[2], at[3]};
    for (int i = 0; i < n; ++i, z += z_stride, pixel += pixel_stride) {
        const std::int32_t c0 = spans[i][0], c1 = spans[i][1];
        if (c0 < c1) {
            const auto dc = static_cast<std::uint32_t>(c0) - col;
            const std::uint32_t start[4] = {a[0] + dc * dx[0], a[1] + dc * dx[1], a[2] + dc * dx[2], a[3] + dc * dx[3]};
            gouraud_span_rgb565_sse2(z + c0, pixel + 2 * c0, c1 - c0, start, steps);
        }
        for (int k = 0; k < 4; ++k) a[k] += dy[k];
    }
}

// Pixels [0, n) of a span, n > 0, through a colour ramp (ramp.hpp's RGB565 entries, two bytes each: entry
// acc[1] >> Shift of ramp, last its final entry) behind the depth test (acc[0] >> 14), with room for whole
// groups of eight from pixel 0 in its row (8·ceil(n / 8) pixels). One group per eight pixels, whatever n
// is: a short span costs no mispredicted loop exit. A group's lanes past the span are read and written back
// as they were, and their entries are clamped to the ramp (the intensity extrapolated past the triangle).
template <int Shift>
[[gnu::always_inline]] inline void ramp_span_rgb565_sse2(std::uint16_t* z, std::uint8_t* pixel, int n, const std::uint32_t (&acc)[2], const Sse2Steps<2>& st,
                                                         const std::uint8_t* ramp, int last) {
    const __m128i bias32 = _mm_set1_epi32(0x8000), bias16 = _mm_set1_epi16(static_cast<short>(0x8000));
    const __m128i lane = _mm_set_epi16(7, 6, 5, 4, 3, 2, 1, 0), top = _mm_set1_epi16(static_cast<short>(last));
    __m128i zl = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(acc[0])), st.ramp[0]), zh = _mm_add_epi32(zl, st.by4[0]);
    __m128i tl = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(acc[1])), st.ramp[1]), th = _mm_add_epi32(tl, st.by4[1]);
    auto entry = [&](int lane_value) {  // (unsigned: the entry's offset needs no sign extension)
        std::uint16_t v;
        __builtin_memcpy(&v, ramp + 2 * std::size_t{static_cast<unsigned>(lane_value)}, 2);
        return static_cast<int>(v);
    };
    for (int i = 0;; i += 8) {
        const __m128i zn = _mm_packs_epi32(_mm_sub_epi32(_mm_srli_epi32(zl, 14), bias32), _mm_sub_epi32(_mm_srli_epi32(zh, 14), bias32));
        auto* zp = reinterpret_cast<__m128i*>(z + i);
        auto* pp = reinterpret_cast<__m128i*>(pixel + 2 * i);
        const __m128i zs = _mm_loadu_si128(zp);
        const __m128i draw = _mm_and_si128(_mm_cmplt_epi16(zn, _mm_xor_si128(zs, bias16)), _mm_cmpgt_epi16(_mm_set1_epi16(static_cast<short>(n - i)), lane));
        _mm_storeu_si128(zp, _mm_or_si128(_mm_and_si128(draw, _mm_xor_si128(zn, bias16)), _mm_andnot_si128(draw, zs)));
        // Entries below 2^13 (a 32-bit intensity >> 19 at least): exact through the signed pack.
        const __m128i e = _mm_min_epi16(_mm_packs_epi32(_mm_srli_epi32(tl, Shift), _mm_srli_epi32(th, Shift)), top);
        __m128i c = _mm_cvtsi32_si128(entry(_mm_extract_epi16(e, 0)));
        c = _mm_insert_epi16(c, entry(_mm_extract_epi16(e, 1)), 1);
        c = _mm_insert_epi16(c, entry(_mm_extract_epi16(e, 2)), 2);
        c = _mm_insert_epi16(c, entry(_mm_extract_epi16(e, 3)), 3);
        c = _mm_insert_epi16(c, entry(_mm_extract_epi16(e, 4)), 4);
        c = _mm_insert_epi16(c, entry(_mm_extract_epi16(e, 5)), 5);
        c = _mm_insert_epi16(c, entry(_mm_extract_epi16(e, 6)), 6);
        c = _mm_insert_epi16(c, entry(_mm_extract_epi16(e, 7)), 7);
        _mm_storeu_si128(pp, _mm_or_si128(_mm_and_si128(draw, c), _mm_andnot_si128(draw, _mm_loadu_si128(pp))));
        if (n - i <= 8) return;
        zl = _mm_add_epi32(zl, st.by8[0]);
        zh = _mm_add_epi32(zh, st.by8[0]);
        tl = _mm_add_epi32(tl, st.by8[1]);
        th = _mm_add_epi32(th, st.by8[1]);
    }
}

// Rows [0, n) of a chunk through a ramp (render.hpp's RampSpans, its rows hook): spans[i] = {c0, c1}, za and
// ta the depth and intensity at column 0 of row 0, dx and dy their steps per column and per row; z and pixel
// at column 0 of row 0, their strides in elements and bytes, room pixels in each row. A span without room
// for its groups (at a row's right end) goes to scalar(z, pixel, c0, c1, depth, intensity) of its row: the
// caller's own loop, a pixel at a time.
template <int Shift, typename Scalar>
inline void ramp_rows_rgb565_sse2(std::uint16_t* z, int z_stride, std::uint8_t* pixel, int pixel_stride, int room, int n, const std::int32_t (*spans)[2],
                                  std::uint32_t za, std::uint32_t ta, const std::uint32_t (&dx)[2], const std::uint32_t (&dy)[2], const std::uint8_t* ramp,
                                  int last, Scalar&& scalar) {
    const Sse2Steps<2> steps(dx);
    for (int i = 0; i < n; ++i, za += dy[0], ta += dy[1], z += z_stride, pixel += pixel_stride) {
        const std::int32_t c0 = spans[i][0], c1 = spans[i][1];
        if (c0 >= c1) continue;
        const std::uint32_t zs = za + static_cast<std::uint32_t>(c0) * dx[0], ts = ta + static_cast<std::uint32_t>(c0) * dx[1];
        if (c0 + ((c1 - c0 + 7) & ~7) <= room) ramp_span_rgb565_sse2<Shift>(z + c0, pixel + 2 * c0, c1 - c0, {zs, ts}, steps, ramp, last);
        else scalar(z, pixel, c0, c1, zs, ts);
    }
}

// The same rows with AVX-512 (F, BW, VL), where the CPU has it (avx512_spans(): asked once, at run time;
// the build itself assumes no more than SSE2): sixteen pixels per group, its lanes past the span masked off
// in every load and store (no room needed, nothing of the frame or depth outside the span touched), the
// depth compared as unsigned 16-bit lanes. The entries: a group's are monotonic along its span (the
// intensity is linear), so its least and greatest are those of its first and last pixel. Within 64 entries
// of each other (the common case: a few entries per pixel) in a ramp of 64 entries or more, they are
// permuted from the 64 entries from the least (VPERMI2W); all one entry in a smaller ramp (flat shading's, of
// one entry), that entry broadcast; otherwise gathered (VPGATHERDD): the 32-bit word at byte 2·entry - 2
// holds the entry in its high half (entry 0: the word at byte 0, its low half). `last`: the ramp's last
// entry; no byte outside [0, 2·last + 2) is read.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define GLINT_SPAN_AVX512 1
// false: the SSE2 rows even where the CPU has AVX-512 (the host benchmark's cases that compare the two).
inline bool avx512_spans_allowed = true;
inline bool avx512_spans() {
    static const bool cpu = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
    return cpu && avx512_spans_allowed;
}
template <int Shift>
__attribute__((target("avx512f,avx512bw,avx512vl"))) inline void ramp_rows_rgb565_avx512(std::uint16_t* z, int z_stride, std::uint8_t* pixel, int pixel_stride, int n,
                                                                                         const std::int32_t (*spans)[2], std::uint32_t za, std::uint32_t ta,
                                                                                         const std::uint32_t (&dx)[2], const std::uint32_t (&dy)[2],
                                                                                         const std::uint8_t* ramp, int last) {
    const __m512i lane = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
    const __m512i zlane = _mm512_mullo_epi32(lane, _mm512_set1_epi32(static_cast<int>(dx[0]))), tlane = _mm512_mullo_epi32(lane, _mm512_set1_epi32(static_cast<int>(dx[1])));
    const __m512i zby16 = _mm512_set1_epi32(static_cast<int>(16 * dx[0])), tby16 = _mm512_set1_epi32(static_cast<int>(16 * dx[1]));
    const __m512i top = _mm512_set1_epi32(last), zero = _mm512_setzero_si512(), two = _mm512_set1_epi32(2);
    const auto ulast = static_cast<std::uint32_t>(last);
    auto entry_of = [&](std::uint32_t t) { return (t >> Shift) < ulast ? t >> Shift : ulast; };
    for (int i = 0; i < n; ++i, za += dy[0], ta += dy[1], z += z_stride, pixel += pixel_stride) {
        const std::int32_t c0 = spans[i][0], c1 = spans[i][1];
        if (c0 >= c1) continue;
        std::uint32_t ts = ta + static_cast<std::uint32_t>(c0) * dx[1];
        __m512i zacc = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(za + static_cast<std::uint32_t>(c0) * dx[0])), zlane);
        __m512i tacc = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(ts)), tlane);
        std::uint16_t* zp = z + c0;
        std::uint8_t* pp = pixel + 2 * c0;
        for (int left = c1 - c0;; left -= 16, zp += 16, pp += 32, ts += 16 * dx[1]) {
            const int count = left >= 16 ? 16 : left;
            const auto in = static_cast<__mmask16>(left >= 16 ? 0xFFFFu : (1u << left) - 1);
            const __m256i zn = _mm512_cvtepi32_epi16(_mm512_srli_epi32(zacc, 14));
            const __mmask16 draw = _mm256_mask_cmplt_epu16_mask(in, zn, _mm256_maskz_loadu_epi16(in, zp));
            _mm256_mask_storeu_epi16(zp, draw, zn);
            const std::uint32_t e0 = entry_of(ts), e1 = entry_of(ts + static_cast<std::uint32_t>(count - 1) * dx[1]);
            const std::uint32_t lo = e0 < e1 ? e0 : e1, hi = e0 < e1 ? e1 : e0;
            __m256i colour;
            const __m512i e = _mm512_min_epu32(_mm512_srli_epi32(tacc, Shift), top);
            if (hi - lo < 64 && ulast >= 63) {
                const std::uint32_t base = lo < ulast - 63 ? lo : ulast - 63;  // the 64 entries from base lie in the ramp
                const __m512i w0 = _mm512_loadu_si512(ramp + 2 * std::size_t{base}), w1 = _mm512_loadu_si512(ramp + 2 * std::size_t{base} + 64);
                const __m256i at = _mm256_sub_epi16(_mm512_cvtepi32_epi16(e), _mm256_set1_epi16(static_cast<short>(base)));
                colour = _mm512_castsi512_si256(_mm512_permutex2var_epi16(w0, _mm512_castsi256_si512(at), w1));
            } else if (lo == hi) {
                std::uint16_t v;
                __builtin_memcpy(&v, ramp + 2 * std::size_t{lo}, 2);
                colour = _mm256_set1_epi16(static_cast<short>(v));
            } else {
                const __mmask16 first = _mm512_cmpeq_epi32_mask(e, zero);
                const __m512i at = _mm512_mask_mov_epi32(_mm512_sub_epi32(_mm512_add_epi32(e, e), two), first, zero);
                const __m512i word = _mm512_mask_i32gather_epi32(zero, draw, at, ramp, 1);
                colour = _mm512_cvtepi32_epi16(_mm512_mask_mov_epi32(_mm512_srli_epi32(word, 16), first, word));
            }
            _mm256_mask_storeu_epi16(pp, draw, colour);
            if (left <= 16) break;
            zacc = _mm512_add_epi32(zacc, zby16);
            tacc = _mm512_add_epi32(tacc, tby16);
        }
    }
}
#endif

}  // namespace glint::detail

#endif
