// glint/illumination.hpp — the Phong illumination model at one surface point.
//
//   I = Ia·ka + Σ_i f_att,i · Ip,i · [ kd·(N·Li) + ks·(Ri·V)^n ]        per channel r, g, b
//
// Conventions
//   - Surface points and the eye are q16_16 (directions to them keep 2^-16-unit precision, which the
//     highlight needs); light positions are q20_12 (range: a light 10^5 units away).
//   - N is normalised here (any non-zero length is fine; the zero normal leaves only the ambient term).
//     L_i and V are unit vectors toward the light and the eye, computed from positions (point and spot lights,
//     eye point) or given (directional lights). Diffuse and specular only where N·L > 0; the power only where
//     R·V > 0 (N·H for Blinn-Phong). The spot factor multiplies f_att.
//   - Dir selects the direction format: q2_30 (default, exact path: 64-bit products in the geometry, the
//     accuracy stated below) or q2_14 (32-bit products only, for per-pixel work on Cortex-M0; its error grows
//     with n, measured in tests/test_illumination.cpp).
//   - Colour arithmetic is 16 x 16 -> 32 bit throughout: each light's kd·(N·L) + ks·x^n is formed in u1_15,
//     scaled by f_att·spot and by Ip (u5_11), and summed in u8_24 with saturation. The returned channels are
//     u1_15 in [0, 1]: the sum saturates at full scale, never wraps.
//   - Error (q2_30, n <= 1024, Ip <= 1.5): <= 0.5 LSB of an 8-bit channel before the final rounding, asserted
//     over 10^6 random cases against the double-precision judge in sim/reference (tests/test_illumination.cpp).
//   - The number of lights is bounded at compile time by LightSet<Max>.
//   - detail::DirectionalPhong is the same model for Phong shading under directional lights only, from raw
//     interpolated vectors, with one inverse root per vector and no per-light dispatch; its error against
//     the judge is measured the same way (tests/test_illumination.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "glint/color.hpp"
#include "glint/features.hpp"
#include "glint/fixed.hpp"
#include "glint/light.hpp"
#include "glint/material.hpp"
#include "glint/power_table.hpp"
#include "glint/vec3.hpp"

namespace glint {

template <int MaxLights>
struct LightSet {
    static_assert(MaxLights >= 1 && MaxLights <= 255, "LightSet: 1 to 255 lights");
    static constexpr int capacity = MaxLights;
    Rgb<u5_11> ambient{};  // Ia
    Light light[static_cast<unsigned>(MaxLights)]{};
    std::uint8_t count = 0;
};

template <typename Dir = q2_30>
struct SurfacePoint {
    Vec3<q16_16> position{};
    Vec3<Dir> normal{};
};

namespace detail {

template <typename Dir>
constexpr q2_30 to_q2_30(Dir v) {
    return convert<q2_30>(v);
}

// The light's contribution factors at one point: geometric terms in [0, 1] (u1_15).
struct LightTerms {
    u1_15 ndl;      // N·L, clamped at 0
    u1_15 power;    // (R·V)^n or (N·H)^n, 0 without specular
    u1_15 scale;    // f_att · spot factor
    bool lit;       // false: the light adds nothing here
};

// The spot factor for direction l to the light: 0 outside the cone, cos^p inside (1 without falloff).
// Not inlined, so firmware images show whether they contain spotlight code.
[[gnu::noinline]] constexpr u1_15 spot_factor(const Light& light, const Vec3<q2_30>& l) {
    // d = (-L) - axis; |d|^2 = 2(1 - cos alpha), exact in Q.60 (each square >> 2 so three cannot overflow).
    const Vec3<q2_30> d = -l - light.direction;
    const std::int64_t d2 = ((std::int64_t{d.x.raw} * d.x.raw) >> 2) + ((std::int64_t{d.y.raw} * d.y.raw) >> 2) +
                            ((std::int64_t{d.z.raw} * d.z.raw) >> 2);
    const std::int64_t chord2 = (std::int64_t{light.cutoff_chord.raw} * light.cutoff_chord.raw) >> 2;
    if (d2 > chord2) return u1_15::zero();
    if (light.falloff == nullptr) return u1_15::one();
    const q2_30 cos_alpha = q2_30::from_raw(saturate<std::int32_t>((std::int64_t{1} << 30) - round_shift(d2, 29)));
    return (*light.falloff)(cos_alpha);
}

template <Features F, typename Dir>
constexpr LightTerms light_terms(const Light& light, const Vec3<q16_16>& p, const Vec3<Dir>& n, const Vec3<Dir>& v,
                                 bool has_view, const Material& m) {
    LightTerms out{u1_15::zero(), u1_15::zero(), u1_15::one(), false};
    Vec3<Dir> l{};
    if (light.type == LightType::directional) {
        l = {convert<Dir>(light.direction.x), convert<Dir>(light.direction.y), convert<Dir>(light.direction.z)};
    } else if constexpr (!F.point_lights && !F.spot_lights) {
        return out;  // no positional light compiled in
    } else {
        if (!F.point_lights && light.type == LightType::point) return out;
        if (!F.spot_lights && light.type == LightType::spot) return out;
        const auto dl = direction_between<Dir>(p, light.position);
        if (dl.length.is_zero()) return out;  // the light sits on the point: no direction
        l = dl.direction;
        if constexpr (F.attenuation) out.scale = attenuation(light.attenuation, dl.length);
        if constexpr (F.spot_lights) {
          if (light.type == LightType::spot) {
            const u1_15 spot = spot_factor(light, Vec3<q2_30>{to_q2_30(l.x), to_q2_30(l.y), to_q2_30(l.z)});
            if (spot.raw == 0) return out;
            out.scale = out.scale * spot;
          }
        }
    }
    const Dir ndl = dot(n, l);
    if (ndl.raw <= 0) return out;
    out.lit = true;
    out.ndl = convert<u1_15>(ndl);
    if constexpr (F.specular()) {
        if (has_view && m.has_specular()) {
            Dir x = Dir::zero();
            if (m.model == SpecularModel::phong) {
                if constexpr (F.phong_specular) x = dot(reflect(n, l), v);
            } else {
                if constexpr (F.blinn_specular) x = dot(n, half_vector(l, v));
            }
            out.power = (*m.shininess)(to_q2_30(x));
        }
    }
    return out;
}

// The model under directional lights and Phong's specular term, for Phong shading: per pixel, from the
// interpolated normal n (q2_30 raw, any length) and the view-space position p (raw, any fixed scale with
// |p| < 2^31 per component: only the direction to the eye is used). Written for cores whose multiply gives
// the high word of a 32 x 32-bit product in one instruction (Cortex-M3's SMULL/UMULL):
//   - each vector is scaled by a power of two to a length in [1, 2) · 2^30 (exact shifts) and its inverse
//     length taken once (rsqrt31: a table seed, two Newton steps on high words, 2^-22);
//   - no unit vector is formed: the cosines are scalars, the high words of dot products with the scaled
//     vectors times their inverse lengths: N·L (27 fraction bits) and R·V = 2(N·L)(N·V) - L·V (26), which is
//     dot(reflect(N, L), V) without forming R. R·V is first formed times |V|: its sign, and from its square
//     whether it is surely below the power table's window (`below`), are known without the view's inverse
//     root, which only a light whose highlight can show then takes (on the standard specular scene most
//     pixels do without it: tests/mcu/profile.py shows the root's execution count);
//   - colours: Ip·kd and Ip·ks are formed once per object (exact, 26 fraction bits); each channel is
//     ambient + Σ Ip·kd·(N·L) + Ip·ks·x^n in 47 fraction bits (N·L and x^n as 21-bit fractions), so that
//     the u1_15 result is the rounded high word, saturated at 1 (illuminate() rounds each product: the two
//     differ by rounding only). Error: the inverse roots within 2^-22.3, each high word below 2^-26; measured
//     against the judge in tests/test_illumination.cpp (n <= 1024).
// A normal shorter than 2^-16 has no direction (the rounding residue of normals that cancel): the ambient
// term alone, as for the zero normal.
template <int MaxLights>
struct DirectionalPhong {
    static constexpr int colour_frac = 47;
    struct Term {
        std::int32_t l[3];           // toward the light, q2_30 raw
        std::uint32_t kd[3], ks[3];  // Ip·kd, Ip·ks: 26 fraction bits
    };
    Term term[static_cast<unsigned>(MaxLights)] = {};
    int count = 0;
    const PowerTable<>* shininess = nullptr;  // null: no specular term
    std::uint64_t ambient[3] = {};            // Ia·ka, colour_frac fraction bits, plus the result's rounding bias
    // Where the table gives 0: R·V (26 fraction bits) below r0 for sure, with r0 = (2^30 - (tk_end << shift)) / 16
    // (t at or past tk_end << shift is past its window). below = r0² (1 - 2^-12) / 2^28, so that s² < below · M
    // (s = R·V |v| as formed, M = |v|² as rsqrt31 takes it) says R·V < r0 (1 - 2^-13) without the view's root.
    std::uint32_t below = 0;
    // r0 less 2^-10 (26 fraction bits): a run's pixel whose R·V is surely below it (run_skip) shows no highlight.
    std::uint32_t r0_margin = 0;
    // highlight_free()'s threshold: r0 less 3·2^-10 (26 fraction bits; negative for a window reaching R·V below
    // 3·2^-10, n below about 1.8); the least int32: none.
    std::int32_t free_t = INT32_MIN;
    // The table's window (1 - r0) at least 3/16 wide (n up to about 50, or no highlight): long runs
    // (RunSteps::length) keep the highlight's rounding, which grows as n·i², within the short runs' at n = 1000.
    bool long_highlight = true;

    constexpr DirectionalPhong(const Material& m, const LightSet<MaxLights>& ls, bool with_specular)
        : DirectionalPhong(m, ls, with_specular && m.has_specular(), 0) {}
    // The model with m's highlight, m.has_specular() known (not tested: in a constant expression GCC with
    // -fsanitize=null cannot compare the table's address with null).
    struct KnownHighlight {};
    constexpr DirectionalPhong(const Material& m, const LightSet<MaxLights>& ls, KnownHighlight) : DirectionalPhong(m, ls, true, 0) {}

  private:
    constexpr DirectionalPhong(const Material& m, const LightSet<MaxLights>& ls, bool specular, int)
        : count(ls.count < MaxLights ? ls.count : MaxLights), shininess(specular ? m.shininess : nullptr) {
        for (std::size_t c = 0; c < 3; ++c) ambient[c] = (std::uint64_t{ls.ambient[c].raw} * m.ka[c].raw << (colour_frac - 26)) + (std::uint64_t{1} << 31);
        if (specular) {
            const std::int64_t zero_from = (std::int64_t{1} << 30) - (std::int64_t{shininess->tk_end} << shininess->shift);  // q2_30
            long_highlight = (std::int64_t{1} << 30) - zero_from >= std::int64_t{3} << 26;
            if (zero_from > 0) {
                const auto r0 = static_cast<std::uint64_t>(zero_from >> 4);
                below = static_cast<std::uint32_t>((r0 * r0 - ((r0 * r0) >> 12)) >> 28);
                r0_margin = r0 > (1u << 16) ? static_cast<std::uint32_t>(r0 - (1u << 16)) : 0;
                free_t = static_cast<std::int32_t>(r0) - (3 << 16);
            }
        }
        for (int i = 0; i < count; ++i) {
            const Light& light = ls.light[static_cast<unsigned>(i)];
            Term& t = term[static_cast<unsigned>(i)];
            t.l[0] = light.direction.x.raw;
            t.l[1] = light.direction.y.raw;
            t.l[2] = light.direction.z.raw;
            for (std::size_t c = 0; c < 3; ++c) {
                t.kd[c] = std::uint32_t{light.intensity[c].raw} * m.kd[c].raw;
                t.ks[c] = std::uint32_t{light.intensity[c].raw} * m.ks[c].raw;
            }
        }
    }

  public:
    // Hides what the compiler knows of x's range, at no cost: GCC 12 forms a signed 32 x 32-bit product
    // whose one operand it knows non-negative as UMULL plus a correction for the other's sign (three
    // instructions on Cortex-M3 where SMULL is one). Not on ARMv6-M, whose products from 16-bit halves
    // (mul_wide) gain from knowing the sign.
    [[gnu::always_inline]] static constexpr void opaque([[maybe_unused]] std::int32_t& x) {
#if defined(__arm__) && !defined(__ARM_ARCH_6M__)
        if (!std::is_constant_evaluated()) asm("" : "+r"(x));
#endif
    }
    // The high word of a 32 x 32-bit product.
    template <typename A, typename B>
    [[gnu::always_inline]] static constexpr auto hi(A a, B b) {
        using R = std::conditional_t<std::is_signed_v<A> || std::is_signed_v<B>, std::int32_t, std::uint32_t>;
        return static_cast<R>(mul_wide(a, b) >> 32);
    }
    // 2^31 / sqrt(m) for m = M / 2^30 in [1, 4), in (2^30, 2^31): the 48-entry seed (relative error below
    // 2^-6) and two Newton steps y(3 - m y²)/2 on high words: below 2^-22.3 (measured over m; the steps
    // approach the root from below). rsqrt_1_4<30, 2> (vec3.hpp) is the same iteration with rounded 64-bit
    // steps, about a dozen instructions more per root on Cortex-M3. Seeds interpolated between 97 points and
    // one step would reach 2^-26, but cost the M3 more than the second step, and the model's error against
    // the judge is set by the power table's interpolation anyway (test_illumination).
    [[gnu::always_inline]] static constexpr std::uint32_t rsqrt31(std::uint32_t m) {
        return newton(m, newton(m, std::uint32_t{rsqrt_seed.v[(m >> 26) - 16]} << 15));
    }
    // One Newton step y(3 - m y²)/2 toward 2^31 / sqrt(m / 2^30).
    [[gnu::always_inline]] static constexpr std::uint32_t newton(std::uint32_t m, std::uint32_t y) {
        const std::uint32_t t = (3u << 28) - hi(m, hi(y, y));  // (3 - m y²) · 2^28
        return static_cast<std::uint32_t>(mul_wide(y, t) >> 29);
    }
    // The same root from the finer seed (vec3.hpp) and one step: within 2^-17.4, enough for a ramp entry (2^-10
    // wide) and a step cheaper per pixel; a second step (newton()) makes it closer than rsqrt31's.
    [[gnu::always_inline]] static constexpr std::uint32_t rsqrt31_coarse(std::uint32_t m) {
        return newton(m, std::uint32_t{fine_rsqrt_seed.v[(m >> 23) - 128]} << 15);
    }
    // v scaled by 2^e (exact; e = -1 halves) to a length in [2^30, 2^31), given s = |v|² in [1, 2^64); returns
    // |v · 2^e|² / 2^30 in [2^30, 2^32), rsqrt31's argument.
    [[gnu::always_inline]] static constexpr std::uint32_t scale(std::int32_t (&v)[3], std::uint64_t s) {
        const int e = (62 - bit_length(s)) >> 1;  // arithmetic: -1 when s >= 2^62
#pragma GCC unroll 3
        for (int k = 0; k < 3; ++k) v[k] = e < 0 ? v[k] >> 1 : static_cast<std::int32_t>(static_cast<std::uint32_t>(v[k]) << e);
        // |v|² now in [2^60, 2^62): its high word in [2^28, 2^30).
        return static_cast<std::uint32_t>(dot64(v, v) >> 32) << 2;
    }
    // a · b modulo 2^64 (the dot products here are below 2^62 in magnitude, squares below 2^64).
    [[gnu::always_inline]] static constexpr std::uint64_t dot64(const std::int32_t (&a)[3], const std::int32_t (&b)[3]) {
        return static_cast<std::uint64_t>(mul_wide(a[0], b[0])) + static_cast<std::uint64_t>(mul_wide(a[1], b[1])) +
               static_cast<std::uint64_t>(mul_wide(a[2], b[2]));
    }
    // Its high word, signed.
    [[gnu::always_inline]] static constexpr std::int32_t dot_hi(const std::int32_t (&a)[3], const std::int32_t (&b)[3]) {
        return static_cast<std::int32_t>(static_cast<std::uint32_t>(dot64(a, b) >> 32));
    }

    [[gnu::always_inline]] constexpr Rgb<u1_15> operator()(const std::int32_t (&n_in)[3], const std::int32_t (&p)[3]) const {
        // Each light's N·L and x^n (21 fraction bits; 0: the light adds nothing), then the colours; entries
        // from `terms` on are not written (nor read: a LightSet may hold many).
        std::uint32_t ndl_u[static_cast<unsigned>(MaxLights)], power[static_cast<unsigned>(MaxLights)];
        int terms = 0;
        std::int32_t n[3] = {n_in[0], n_in[1], n_in[2]};
        const std::uint64_t nn = dot64(n, n);
        if (nn >= (std::uint64_t{1} << 28)) {
            const std::uint32_t rn = rsqrt31(scale(n, nn));  // |n| in [2^30, 2^31) now; rn its inverse, Q1.31
            // The view: scaled like n, its inverse length taken only for a light whose highlight can show
            // (s = (2(N·L)(N·V) - L·V) |V|, formed without it, positive and not below the table's window).
            std::int32_t v[3] = {-p[0], -p[1], -p[2]};
            std::uint32_t mv = 0, rv_len = 0;  // |v|² as rsqrt31 takes it (0: no highlight); the inverse length once formed
            std::int32_t nv = 0;               // cos(N, V) |v| / 2^30, 26 fraction bits
            if (shininess != nullptr) {
                const std::uint64_t vv = dot64(v, v);
                if (vv != 0) {  // zero only at the eye
                    mv = scale(v, vv);
                    nv = hi(dot_hi(n, v), static_cast<std::int32_t>(rn >> 1));
                }
            }
            terms = count;
            for (int i = 0; i < count; ++i) {
                const Term& t = term[static_cast<unsigned>(i)];
                std::uint32_t d = 0, x_n = 0;
                const std::int32_t nl = dot_hi(n, t.l);
                if (nl > 0) {
                    const std::uint32_t ndl = hi(static_cast<std::uint32_t>(nl), rn);  // cos(N, L), 27 fraction bits
                    d = (ndl + 32u) >> 6;
                    if (mv != 0) {
                        // s = R·V |v| / 2^30, 27 fraction bits (|s| < 2^29): L·V |v| / 2^30 is half the high word.
                        const std::int32_t sv = static_cast<std::int32_t>(mul_wide(static_cast<std::int32_t>(ndl), nv) >> 25) - (dot_hi(t.l, v) >> 1);
                        // (below · mv here, not once before the loop: only a positive s needs it, and a product
                        // kept across the loop costs Cortex-M3 registers: more instructions in bench_phong.)
                        if (sv > 0 && static_cast<std::uint64_t>(mul_wide(sv, sv)) >= mul_wide(below, mv)) {
                            if (rv_len == 0) rv_len = rsqrt31(mv);
                            const std::uint32_t rv = hi(static_cast<std::uint32_t>(sv), rv_len);  // R·V, 26 fraction bits
                            constexpr std::uint32_t one = std::uint32_t{1} << 26;
                            const std::int32_t x = static_cast<std::int32_t>(rv >= one ? one << 4 : rv << 4);  // q2_30
                            x_n = static_cast<std::uint32_t>((*shininess)(q2_30::from_raw(x)).raw) << 6;
                        }
                    }
                }
                ndl_u[static_cast<unsigned>(i)] = d;
                power[static_cast<unsigned>(i)] = x_n;
            }
        }
        // One channel at a time (one accumulator live). `ambient` carries the rounding bias of the high word:
        // the sum saturates where it reaches 1 (2^47 plus the bias rounds to 2^15 there anyway).
        Rgb<u1_15> out{};
#pragma GCC unroll 3
        for (std::size_t c = 0; c < 3; ++c) {
            std::uint64_t acc = ambient[c];
            for (int i = 0; i < terms; ++i) {
                const Term& t = term[static_cast<unsigned>(i)];
                acc += mul_wide(t.kd[c], ndl_u[static_cast<unsigned>(i)]);  // one multiply-accumulate each
                acc += mul_wide(t.ks[c], power[static_cast<unsigned>(i)]);
            }
            const auto h = static_cast<std::uint32_t>(acc >> 32);
            out[c] = u1_15::from_raw(static_cast<std::uint16_t>(h > 32768u ? 32768u : h));
        }
        return out;
    }

    // One light (count == 1): the model along a run of pixels (up to 16 of a span, or 64: RunSteps::length), its dot
    // products as polynomials in the pixel's index i instead of formed from the vectors at each pixel. From the
    // vectors at the run's first pixel, n and v = -p, and their steps per pixel gn and gv (the pixels' vectors are n +
    // i·gn and v + i·gv, as the planes step them): |n|² = nn0 + i·nn1 + i²·nn2, and so n·v and |v|²; n·L and L·v are
    // linear. Each coefficient is exact in 64 bits and rounded once to 32 bits: within 16 pixels a value is within
    // 0.5·(1 + 15 + 225) units of the exact one, against values of 2^22 units and more (|n|² in 2^-30, n·L in 2^-30,
    // at least 2^22; |v|² in 2^30 of v's raw unit squared, below 2^32 as the positions are read below 2^30 per
    // component, at least 2^24; n·v and L·v in 2^-14 of v's raw unit times 2^15): relative errors below 2^-15 (|n|²)
    // and 2^-17 (|v|²), near 2^-23 on a smooth mesh at positions read near 2^30. A pixel whose |n|² or |v|² is below
    // its least takes operator() instead.
    // Runs of 64 pixels (long_run) only where every pixel's |n|² is within 1/16 of 1 (near_unit()) and, with
    // the view, every |v|² at least 2^28 units (growth()'s far) and the highlight's exponent moderate
    // (long_highlight): the error of 0.5·(1 + 63 + 63²) units is then below 2^-18.8 of |n|² and 2^-17 of
    // |v|², as the short runs' general bounds, but 16 times a short run's near unit length, which a highlight
    // amplifies by n (test_illumination: n = 32 in long runs within 9 units of u1_15, 5 in short ones; n = 48
    // within 11, below the short runs' 12 at n = 1000). Longer runs mean fewer starts and longer skips
    // (run_skip), and with rows() their starts from an anchor (Anchor, below).
    // The coefficients that do not depend on the run's start (those of i², and of i in the linear ones) are
    // formed once per triangle (RunSteps).
    static constexpr std::uint32_t short_run = 16, long_run = 64;
    struct RunSteps {
        std::int32_t gn[3], gv[3];
        std::uint32_t nn2 = 0, vv2 = 0;
        std::int32_t a1 = 0, nv2 = 0, lv1 = 0;
        bool view = false;  // the view's coefficients formed (specular, and a highlight can show)
        std::uint32_t lip = 0;  // with view: how fast R·V can grow along a run (growth()); 0: unknown
        bool unit = false;      // every pixel's |n|² within 1/16 of 1 (near_unit()): a coarse root by series
        bool close = false;     // with unit: within 1/40 (near_unit()'s series), the series to e² (series_root<Close>)
        bool lit = false;       // with unit: every pixel's n·L positive (lit()): not tested per pixel
        std::uint32_t length = short_run;  // pixels per run at most: long_run where its error bounds hold (above)
        // Run starts from an anchor (Anchor, row_steps()): the coefficients along y, with the view's where view.
        bool rows = false;  // formed: only with length == long_run
        std::int32_t gny[3] = {}, gvy[3] = {};
        std::uint32_t nn_yy = 0, nn_xy = 0, vv_yy = 0, vv_xy = 0;
        std::int32_t a_y = 0, nv_yy = 0, nv_xy = 0, lv_y = 0;
    };
    // A run's coefficients of 1 and i (those of i², and of i in the linear ones, are its triangle's: st).
    struct Run {
        const RunSteps* st;
        std::uint32_t nn[2];  // |n|², 2^-30 units
        std::int32_t a;       // n·L, 2^-30
        std::int32_t nv[2];   // n·v, 2^-14 of v's unit (2^15 raw: |v|² = vv in the unit squared); with st->view only
        std::uint32_t vv[2];
        std::int32_t lv;  // L·v, as n·v
    };
    // round(x / 2^s) modulo 2^32 for x modulo 2^64 (a dot64 sum), 0 < s <= 32: the bits s to s + 31 of
    // x + 2^(s-1), whatever x's sign.
    [[gnu::always_inline]] static constexpr std::int32_t round_down(std::uint64_t x, int s) {
        return static_cast<std::int32_t>(static_cast<std::uint32_t>((x + (std::uint64_t{1} << (s - 1))) >> s));
    }
    // Whether no pixel of a triangle can show a highlight, from its corners' normals n[k] (q2_30 raw, any
    // length below 2) and positions p[k] (raw, any common scale): true only if R·V stays below the power
    // table's window (r0, less 2^-10 for the pixels' own roundings) wherever the normal and the eye vector are
    // convex combinations of the corners' (every pixel of the triangle, as the planes interpolate them), with
    // the same weights w. A pixel's colour is then Ia·ka + Ip·kd·(N·L), as this model without its specular term
    // gives it.
    // Why it holds: with n = Σ w_k n_k and v = Σ w_k v_k (v = -p), R·V = (2 (n·L)(n·v) - |n|² (L·v)) / (|n|² |v|),
    // and |v| >= v·c / |c| for the corners' sum c, so R·V >= t somewhere (t > 0) makes
    //   h(w) = 2 (n·L)(n·v) - |n|² (L·v + t v·c / |c|)
    // non-negative there. h is a cubic form in w: h = Σ_ijk w_i w_j w_k (2 a_i b_jk - c_ij f_k) with a_i = n_i·L,
    // b_jk = n_j·v_k, c_ij = n_i·n_j, f_k = L·v_k + t v_k·c / |c|; on the triangle (w >= 0, Σ w = 1) it is a
    // weighted mean of its ten Bernstein coefficients, the means of those terms over the permutations of each
    // multiset {i, j, k}. All ten negative: h < 0 everywhere, no highlight. (tests/test_illumination.cpp checks
    // the claim against the model and prints how many of its random triangles pass: more than the normal and
    // view cones this replaced passed.)
    // In integers: the normals and L read at 2^-16 (about 14 bits), the eye vectors shifted to below 2^13 per
    // component; every dot product is then exact in 32 bits and every coefficient in 64. Reading the
    // corners so turns the pixels' directions by at most sqrt(3) / 2^12.5 (n, whose combinations are at least
    // 2^12.5 long by the least pairwise product), sqrt(3) / 2^12 (v, likewise by v·c) and sqrt(3) / 2^14 (L);
    // R·V moves by at most twice the first plus the others (a normal turned by d turns R by 2d): 2^-9.8. f is
    // rounded down (h up: |n|² >= 0), |c| rounded up; t = r0 - 3·2^-10 covers these, the pixels' 2^-10 and
    // L's length (2^14 less at most sqrt(3)). Where t <= 0 (a window reaching below 3·2^-10, n below about 1.8),
    // |v| <= max_k |v_k| bounds t |v| from below instead (each |v_k| by its components' magnitudes' sum: longer,
    // which only lowers the threshold), so f_k = L·v_k + t max |v_k|.
    // Cost per triangle: at most one inverse root, 25 dot products of 32 bits and 39 products of 64.
    [[gnu::noinline]] constexpr bool highlight_free(const std::int32_t (&n)[3][3], const std::int32_t (&p)[3][3]) const {
        if (shininess == nullptr) return true;
        if (count != 1) return false;
        const std::int32_t t = free_t;
        if (t < -(3 << 16)) return false;  // (no window: see free_t)
        std::int32_t m[3][3], v[3][3], l[3];
        std::uint32_t big = 0;
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j) big |= static_cast<std::uint32_t>(p[k][j] < 0 ? ~p[k][j] : p[k][j]);
        const int sh = bit_length(big) - 13;  // v below 2^13 per component (at most 2^13 for p = -2^31)
        for (int j = 0; j < 3; ++j) {
            l[j] = term[0].l[j] >> 16;
            for (int k = 0; k < 3; ++k) {
                m[k][j] = n[k][j] >> 16;
                v[k][j] = -(sh >= 0 ? p[k][j] >> sh : static_cast<std::int32_t>(static_cast<std::uint32_t>(p[k][j]) << -sh));
            }
        }
        auto dot = [](const std::int32_t (&x)[3], const std::int32_t (&y)[3]) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
        const std::int32_t c[3] = {v[0][0] + v[1][0] + v[2][0], v[0][1] + v[1][1] + v[2][1], v[0][2] + v[1][2] + v[2][2]};
        const auto cc = static_cast<std::uint32_t>(dot(c, c));  // below 2^30.8
        if (cc < (1u << 27)) return false;                     // (the eye near the triangle's plane of views)
        std::int32_t g[3];
        for (int k = 0; k < 3; ++k) {
            g[k] = dot(v[k], c);
            // v·c / |c| >= 2^12 at each corner, so at every combination: |v| at least that.
            if (g[k] <= 0 || static_cast<std::uint64_t>(mul_wide(g[k], g[k])) < (std::uint64_t{cc} << 24)) return false;
        }
        const std::int32_t c00 = dot(m[0], m[0]), c11 = dot(m[1], m[1]), c22 = dot(m[2], m[2]), c01 = dot(m[0], m[1]), c02 = dot(m[0], m[2]),
                           c12 = dot(m[1], m[2]);
        if (min3(c00, c11, c22) < (1 << 25) || min3(c01, c02, c12) < (1 << 25)) return false;  // |n| >= 2^12.5 everywhere
        // Per corner: 2 a_k, f_k, b_kk and -c_kk; per pair {j, k}: b_jk + b_kj and -2 c_jk (the terms they take).
        std::int32_t a2[3], f[3], bd[3], cd[3], sp[3], cp[3];
        if (t > 0) {
            // t |L| / |c| with 30 fraction bits, rounded down: rsqrt31 (from below) of |c|² shifted by 4^e into
            // [2^30, 2^32) is 2^46 / (|c| 2^e).
            const int e = (32 - bit_length(cc)) >> 1;
            const std::uint32_t rc = rsqrt31(cc << (2 * e));
            const auto q = static_cast<std::uint32_t>((static_cast<std::uint64_t>(t) * rc) >> (28 - e));  // (|L| as 2^14: below 2^30.5)
            for (int k = 0; k < 3; ++k) f[k] = dot(l, v[k]) + static_cast<std::int32_t>((std::uint64_t{static_cast<std::uint32_t>(g[k])} * q) >> 30);
        } else {
            std::int32_t most = 0;  // max_k of |v_k|'s bound, below 2^14.6
            for (const auto& vk : v) {
                const std::int32_t sum = (vk[0] < 0 ? -vk[0] : vk[0]) + (vk[1] < 0 ? -vk[1] : vk[1]) + (vk[2] < 0 ? -vk[2] : vk[2]);
                most = sum > most ? sum : most;
            }
            // t |L| max |v_k| (|L| as 2^14), rounded down: at least -3·2^-10 · 2^14.6 · 2^14.
            const auto tv = static_cast<std::int32_t>((std::int64_t{t} * most) >> 12);
            for (int k = 0; k < 3; ++k) f[k] = dot(l, v[k]) + tv;
        }
        for (int k = 0; k < 3; ++k) {
            a2[k] = 2 * dot(m[k], l);
            bd[k] = dot(m[k], v[k]);
        }
        cd[0] = -c00, cd[1] = -c11, cd[2] = -c22;
        cp[0] = -2 * c12, cp[1] = -2 * c02, cp[2] = -2 * c01;  // (pair k: the corners other than k)
        sp[0] = dot(m[1], v[2]) + dot(m[2], v[1]);
        sp[1] = dot(m[0], v[2]) + dot(m[2], v[0]);
        sp[2] = dot(m[0], v[1]) + dot(m[1], v[0]);
        auto mac = [](std::int64_t x, std::int32_t u, std::int32_t w) { return x + mul_wide(u, w); };
        // The corners' coefficients first (they fail first near a highlight), then those of {i, i, j}, then {0, 1, 2}.
        for (int i = 0; i < 3; ++i)
            if (mac(mul_wide(a2[i], bd[i]), cd[i], f[i]) >= 0) return false;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                if (i == j) continue;
                const int k = 3 - i - j;  // the pair {i, j}
                std::int64_t x = mul_wide(a2[i], sp[k]);
                x = mac(x, a2[j], bd[i]);
                x = mac(x, cd[i], f[j]);
                x = mac(x, cp[k], f[i]);
                if (x >= 0) return false;
            }
        std::int64_t x = mul_wide(a2[0], sp[0]);
        x = mac(x, a2[1], sp[1]);
        x = mac(x, a2[2], sp[2]);
        x = mac(x, cp[2], f[2]);
        x = mac(x, cp[1], f[1]);
        x = mac(x, cp[0], f[0]);
        return x < 0;
    }
    // A triangle's steps gn (normal) and gp (position, v = -p) per pixel; without the view's (|v|², n·v, L·v)
    // where no highlight can show in it (highlight_free): its runs then have N·L only.
    constexpr void run_steps(RunSteps& st, const std::int32_t (&gn)[3], const std::int32_t (&gp)[3], bool highlight = true) const {
        for (int k = 0; k < 3; ++k) {
            st.gn[k] = gn[k];
            st.gv[k] = static_cast<std::int32_t>(0u - static_cast<std::uint32_t>(gp[k]));
        }
        st.nn2 = static_cast<std::uint32_t>(round_down(dot64(st.gn, st.gn), 30));
        st.a1 = round_down(dot64(st.gn, term[0].l), 30);
        st.view = shininess != nullptr && highlight;
        if (!st.view) return;
        st.vv2 = static_cast<std::uint32_t>(round_down(dot64(st.gv, st.gv), 30));
        st.nv2 = round_down(dot64(st.gn, st.gv), 31);
        st.lv1 = round_down(dot64(term[0].l, st.gv), 31);
    }
    // v = -p (modulo 2^32, as the planes' values).
    static constexpr void eye_vector(const std::int32_t (&p)[3], std::int32_t (&v)[3]) {
        for (int k = 0; k < 3; ++k) v[k] = static_cast<std::int32_t>(0u - static_cast<std::uint32_t>(p[k]));
    }
    constexpr void start_run(Run& r, const RunSteps& st, const std::int32_t (&n)[3], const std::int32_t (&p)[3]) const {
        r.st = &st;
        r.nn[0] = static_cast<std::uint32_t>(round_down(dot64(n, n), 30));
        r.nn[1] = static_cast<std::uint32_t>(round_down(dot64(n, st.gn), 29));  // (2 n·gn, rounded at 2^30: the same bits)
        r.a = round_down(dot64(n, term[0].l), 30);
        if (!st.view) return;
        std::int32_t v[3];
        eye_vector(p, v);
        r.vv[0] = static_cast<std::uint32_t>(round_down(dot64(v, v), 30));
        r.vv[1] = static_cast<std::uint32_t>(round_down(dot64(v, st.gv), 29));  // (2 v·gv, as nn[1])
        r.nv[0] = round_down(dot64(n, v), 31);
        r.nv[1] = round_down(dot64(n, st.gv) + dot64(st.gn, v), 31);
        r.lv = round_down(dot64(term[0].l, v), 31);
    }
    // Run starts from an anchor, in 32 bits: where a triangle has long runs (RunSteps::rows), a run starting dx
    // columns and dy rows from the anchor (a run started exactly by start_anchor()) takes its coefficients
    // from the anchor's polynomials in dx and dy (from_anchor()) instead of from its first pixel's vectors:
    // a few 32-bit products instead of the planes' values and eight 64-bit dot products. Each coefficient of
    // those polynomials (those of 1, dx and dy at the anchor, those of dx², dx·dy and dy² the triangle's) is
    // exact in 64 bits and rounded once, so a pixel (DX, DY) from the anchor
    // is within 0.5·(1 + |DX| + |DY| + DX² + |DX·DY| + DY²) <= 0.5·(1 + m + m²) units of exact, m = |DX| + |DY|:
    // where every pixel of the run has m <= long_run - 1 (the walk's check), within a long run's bound
    // (above). (A run walked from pixel i of the anchor's row is that polynomial at DX = dx + i: the same bound.)
    struct Anchor {
        bool set = false;
        // (Read only where set: left unformed until then.)
        int c, row;  // the anchor's pixel
        Run at;      // the anchor's own run: the polynomials' coefficients of 1 and dx there
        std::uint32_t nny, vvy;  // their coefficients of dy there (|n|², |v|², n·v; a's and lv's are the triangle's)
        std::int32_t nvy;
        // Whether every pixel of a run of len pixels from dx columns right of the anchor and dy >= 0 rows below it
        // is within m = |DX| + DY <= long_run - 1 of it (a long run's bound): the run's two ends are.
        static constexpr bool reaches(int dx, int dy, int len) {
            constexpr int reach = static_cast<int>(long_run) - 1;
            return dy - dx <= reach && dy + dx + len - 1 <= reach;
        }
    };
    // The triangle's coefficients along y (gny, gpy: the normal's and the position's steps per row), as
    // run_steps() forms those along x.
    constexpr void row_steps(RunSteps& st, const std::int32_t (&gny)[3], const std::int32_t (&gpy)[3]) const {
        for (int k = 0; k < 3; ++k) st.gny[k] = gny[k];
        eye_vector(gpy, st.gvy);
        st.nn_yy = static_cast<std::uint32_t>(round_down(dot64(st.gny, st.gny), 30));
        st.nn_xy = static_cast<std::uint32_t>(round_down(dot64(st.gn, st.gny), 29));  // 2 gn·gny
        st.a_y = round_down(dot64(st.gny, term[0].l), 30);
        st.rows = true;
        if (!st.view) return;
        st.vv_yy = static_cast<std::uint32_t>(round_down(dot64(st.gvy, st.gvy), 30));
        st.vv_xy = static_cast<std::uint32_t>(round_down(dot64(st.gv, st.gvy), 29));
        st.nv_yy = round_down(dot64(st.gny, st.gvy), 31);
        st.nv_xy = round_down(dot64(st.gn, st.gvy) + dot64(st.gny, st.gv), 31);
        st.lv_y = round_down(dot64(term[0].l, st.gvy), 31);
    }
    // start_run() at pixel (c, row) into the anchor's run (an.at: the run from that pixel).
    constexpr void start_anchor(Anchor& an, const RunSteps& st, const std::int32_t (&n)[3], const std::int32_t (&p)[3], int c, int row) const {
        start_run(an.at, st, n, p);
        an.set = true;
        an.c = c;
        an.row = row;
        an.nny = static_cast<std::uint32_t>(round_down(dot64(n, st.gny), 29));
        if (!st.view) return;
        std::int32_t v[3];
        eye_vector(p, v);
        an.vvy = static_cast<std::uint32_t>(round_down(dot64(v, st.gvy), 29));
        an.nvy = round_down(dot64(n, st.gvy) + dot64(st.gny, v), 31);
    }
    // The coefficients of a run from the pixel dx columns right of the anchor and dy rows below it (modulo 2^32).
    template <bool View>
    [[gnu::always_inline]] static constexpr void from_anchor(Run& r, const Anchor& an, const RunSteps& st, int dx, int dy) {
        const auto u = static_cast<std::uint32_t>(dx), y = static_cast<std::uint32_t>(dy);
        auto w = [](std::int32_t x) { return static_cast<std::uint32_t>(x); };
        r.st = &st;
        const Run& a = an.at;
        const std::uint32_t nnx = a.nn[1] + y * st.nn_xy;  // the coefficient of dx on the row
        r.nn[0] = a.nn[0] + y * (an.nny + y * st.nn_yy) + u * (nnx + u * st.nn2);
        r.nn[1] = nnx + 2 * u * st.nn2;
        r.a = static_cast<std::int32_t>(w(a.a) + u * w(st.a1) + y * w(st.a_y));
        if constexpr (View) {
            const std::uint32_t vvx = a.vv[1] + y * st.vv_xy, nvx = w(a.nv[1]) + y * w(st.nv_xy);
            r.vv[0] = a.vv[0] + y * (an.vvy + y * st.vv_yy) + u * (vvx + u * st.vv2);
            r.vv[1] = vvx + 2 * u * st.vv2;
            r.nv[0] = static_cast<std::int32_t>(w(a.nv[0]) + y * (w(an.nvy) + y * w(st.nv_yy)) + u * (nvx + u * w(st.nv2)));
            r.nv[1] = static_cast<std::int32_t>(nvx + 2 * u * w(st.nv2));
            r.lv = static_cast<std::int32_t>(w(a.lv) + u * w(st.lv1) + y * w(st.lv_y));
        }
    }
    // s · 2^-t in [2^30, 2^32) for s in [1, 2^64), t even (negative: shifted up), truncated: rsqrt31's argument.
    static constexpr std::uint32_t reduce(std::uint64_t s, int& t) {
        t = (bit_length(s) - 31) & ~1;
        return static_cast<std::uint32_t>(t >= 0 ? s >> t : s << -t);
    }
    // sqrt(num / den) with 26 fraction bits for den >= 1, at most 2^31: within about 2^-21 below the root, +1.
    static constexpr std::uint32_t root_ratio(std::uint64_t num, std::uint64_t den) {
        if (num == 0) return 0;
        int tn = 0, td = 0;
        const std::uint32_t mn = reduce(num, tn), md = reduce(den, td);
        // rsqrt31(m) = 2^46 / sqrt(m): sqrt(mn) · 2^14, then sqrt(mn / md) · 2^60 (in (2^59, 2^61)).
        const std::uint64_t p = std::uint64_t{hi(mn, rsqrt31(mn))} * rsqrt31(md);
        const int sh = 34 - (tn - td) / 2;
        if (sh <= 4) return 1u << 31;
        const std::uint64_t r = (sh >= 64 ? 0 : p >> sh) + 1;
        return r >= (std::uint64_t{1} << 31) ? 1u << 31 : static_cast<std::uint32_t>(r);
    }
    // How fast R·V can grow along a run of a triangle (its RunSteps' lip), from its corners' normals n[k] and
    // positions q[k] (as the planes read them) and the steps per pixel gn and gq: at most 2|gn| / n_min +
    // |gq| / v_min per pixel (26 fraction bits, rounded up), where n_min and v_min bound |n| and |v| = |q|
    // inside from below. Why: along a run n moves by gn per pixel, so the unit normal turns by at most
    // |gn| / |n| (its derivative is gn's part across it, over |n|), R by twice that, V likewise by |gq| / |v|,
    // and R·V, a cosine, changes by at most the angles' sum. |x|² >= min over the corners' pairs of x_j·x_k
    // for every convex combination x (a convex combination of those products). 0 where a bound is not
    // positive, or where a pixel's |v|² could come near the least the runs take (4 least_nn, with 2^12 for
    // their rounding): a pixel the walk skips must not need the per-pixel model. far: whether every pixel's
    // |v|² is at least 2^28 units of 2^30 (long runs' bound: RunSteps::length), by the same least product.
    constexpr std::uint32_t growth(const std::int32_t (&n)[3][3], const std::int32_t (&q)[3][3], const std::int32_t (&gn)[3], const std::int32_t (&gq)[3],
                                   bool& far) const {
        auto least_dot = [](const std::int32_t (&x)[3][3]) {  // (|x_k| < 2^31.5 here: the products below 2^63)
            auto m = static_cast<std::int64_t>(dot64(x[0], x[0]));
            for (int j = 0; j < 3; ++j)
                for (int k = j; k < 3; ++k) {
                    const auto d = static_cast<std::int64_t>(dot64(x[j], x[k]));
                    m = d < m ? d : m;
                }
            return m;
        };
        const std::int64_t n2 = least_dot(n), v2 = least_dot(q);
        far = v2 >= (std::int64_t{1} << 58);
        if (n2 <= 0 || v2 <= 0 || (static_cast<std::uint64_t>(v2) >> 30) < (least_nn << 2) + (1u << 12)) return 0;
        std::uint64_t lip = 2 * std::uint64_t{root_ratio(dot64(gn, gn), static_cast<std::uint64_t>(n2))} +
                            root_ratio(dot64(gq, gq), static_cast<std::uint64_t>(v2));
        lip += (lip >> 12) + 2;  // the roots' errors
        return lip >= (std::uint64_t{1} << 31) ? 1u << 31 : static_cast<std::uint32_t>(lip);
    }
    // Whether every convex combination x of a triangle's corner normals n[k] (q2_30 raw, |n_k|² < 2^61) has
    // |x|² within 1/16 of 1 (the pixels' |n|² are such combinations, as the planes interpolate them: the runs'
    // bounds, RunSteps::length): |x|² lies between the least pairwise product n_j·n_k (j = k included) and
    // the greatest |n_k|². series: whether every |x|² is within 1/40 of 1 as well, series_root's range, by
    // the closer bound |x|² = Σ w_k |n_k|² - Σ_{j<k} w_j w_k |n_j - n_k|² >= min |n_k|² - f, where
    // f <= min(c_max / 3, c_sum / 4) over the c_jk = |n_j - n_k|² (Σ_{j<k} w_j w_k <= 1/3, each w_j w_k <=
    // 1/4): every triangle of the standard scene's sphere passes it (1984; the teapot's: 1907 of
    // 4032; test_features prints both and asserts the first).
    // In 32 bits from the normals' high halves (2^-14 units: each product within 2^-11 of the exact one,
    // against a margin of 2^-10; each c_jk, from four, within 2^-9, against 2^-8): a few instructions per
    // triangle, not six dot64.
    static constexpr bool near_unit(const std::int32_t (&n)[3][3]) {
        bool series = false;
        return near_unit(n, series);
    }
    [[gnu::noinline]] static constexpr bool near_unit(const std::int32_t (&n)[3][3], bool& series) {
        std::int32_t h[3][3];
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) h[k][a] = n[k][a] >> 16;  // |h| < 2^14.5: a sum of three products below 2^31
        auto dot = [&](int j, int k) { return h[j][0] * h[k][0] + h[j][1] * h[k][1] + h[j][2] * h[k][2]; };
        constexpr std::int32_t one = 1 << 28, lo = one - one / 16 + (1 << 18), hi_ = one + one / 16 - (1 << 18);
        const std::int32_t d00 = dot(0, 0), d11 = dot(1, 1), d22 = dot(2, 2), d01 = dot(0, 1), d02 = dot(0, 2), d12 = dot(1, 2);
        auto in = [&](std::int32_t d) { return d >= lo && d <= hi_; };  // (the pairs include each with itself)
        series = false;
        if (!(in(d00) && in(d11) && in(d22) && d01 >= lo && d02 >= lo && d12 >= lo)) return false;
        // (Each c_jk at most 2^27 here, each |n_k|² within 1/16 of 2^28: no sum below overflows.)
        const std::int32_t c01 = d00 + d11 - 2 * d01, c02 = d00 + d22 - 2 * d02, c12 = d11 + d22 - 2 * d12;
        const std::int32_t least = d00 < d11 ? (d00 < d22 ? d00 : d22) : (d11 < d22 ? d11 : d22);
        const std::int32_t most = max3(d00, d11, d22), c_max = max3(c01, c02, c12);
        const std::int32_t room = least - (one - one / 40 + (1 << 20));  // |x|² >= 1 - 1/40 where f <= room
        series = most <= one + one / 40 - (1 << 18) && room >= 0 && (3 * room >= c_max || 4 * room >= c01 + c02 + c12);
        return true;
    }
    // Whether every pixel of a triangle with corner normals n[k] (q2_30 raw, |n_k|² < 2^61) has n·L > 0 as the
    // runs form it: n·L is at least 2^-14 at each corner, so at least that at every convex combination, far
    // above the planes' and the runs' roundings (below 2^12 units of 2^-30 for a narrow triangle's pixels).
    constexpr bool lit(const std::int32_t (&n)[3][3]) const {
        constexpr auto margin = static_cast<std::int64_t>(std::uint64_t{1} << 46);  // 2^-14 in 2^-60 units
        for (const auto& nk : n)
            if (static_cast<std::int64_t>(dot64(nk, term[0].l)) < margin) return false;
        return true;
    }
    // After a run's lit pixel whose highlight may_show() ruled out (its s = R·V |v| in sv and |v|² in vv): how
    // many of the run's next pixels surely show none either, at most st.length - 1: R·V, formed here (as
    // run_power does, but from the coarse root), and r0_margin apart, grows by at most st.lip per pixel. (The
    // margin covers the pixels' roundings and the root's 2^-17.)
    constexpr std::uint32_t run_skip(const RunSteps& st, std::int32_t sv, std::uint32_t vv) const {
        if (st.lip == 0) return 0;
        const std::uint32_t rv = sv > 0 ? run_rv<true>(sv, vv) : 0;
        if (rv >= r0_margin) return 0;
        const std::uint32_t k = (r0_margin - rv) / st.lip;
        return k < st.length - 1 ? k : st.length - 1;
    }
    static constexpr std::uint32_t least_nn = 1u << 22;  // a run's pixel with a shorter |n|² takes operator()
    // A run's N·L (27 fraction bits, at most 1; 0 where n·L <= 0) from its |n|² (nn, at least least_nn) and
    // n·L (a), as at() forms it; h and rn as at() uses them: 1/|n| = rn·2^(h - 31). Coarse: rn from
    // rsqrt31_coarse (N·L within 2^-17, for a pixel read from the ramp); refine_ndl() then makes it fine.
    // Unit (with Coarse, where the triangle's RunSteps say unit): rn from series_root, h = 0. Coarse N·L is
    // not clamped to 1: it exceeds 1 by at most its 2^-17 and the runs' 2^-23 (2^10 and 2^4 units), far
    // inside what a ramp entry of 2^-10 or wider rounds to its last entry (render.hpp, PhongSpans::entry).
    template <bool Coarse = false, bool Unit = false>
    [[gnu::always_inline]] static constexpr std::uint32_t run_ndl(std::uint32_t nn, std::int32_t a, int& h, std::uint32_t& rn) {
        if constexpr (Coarse) return run_ndl29<Unit>(nn, a, h, rn) >> 2;
        if (a <= 0) return 0;
        h = (32 - bit_length(nn)) >> 1;
        rn = rsqrt31(nn << (2 * h));
        return ndl_of(a, h, rn);
    }
    // run_ndl<true, Unit> before its last shift: coarse N·L with 29 fraction bits, for a ramp's entry alone
    // (PhongSpans::entry29 rounds it as entry() rounds the 27-bit value: one shift fewer per pixel).
    // Lit: a > 0 known (RunSteps::lit).
    template <bool Unit = false, bool Lit = false, bool Close = false>
    [[gnu::always_inline]] static constexpr std::uint32_t run_ndl29(std::uint32_t nn, std::int32_t a, int& h, std::uint32_t& rn) {
        if (!Lit && a <= 0) return 0;
        if constexpr (Unit) {
            h = 0;
            rn = series_root<mul_wide_by_halves, Close>(nn);
            return hi(static_cast<std::uint32_t>(a), rn);
        }
        // nn in [2^22, 2^31): shifted by an even 2h to [2^30, 2^32), rsqrt31's range.
        h = (32 - bit_length(nn)) >> 1;
        rn = rsqrt31_coarse(nn << (2 * h));
        return hi(static_cast<std::uint32_t>(a), rn) << h;
    }
    // 2^31 / sqrt(nn / 2^30) for nn within 1/16 of 2^30, from the series 1/sqrt(1 - e) = 1 + e/2 + 3e²/8 +
    // 5e³/16 + ... at e = 1 - nn / 2^30 (the rest below 2^-17.7): no table, no Newton step. Close: nn within
    // 1/40 of 2^30, the series to its e² term (the rest below 5|e|³/16 (1 + 2|e|): 2^-17.6, two products
    // fewer). Its powers in 64-bit products' high words, or, where those are emulated (ARMv6-M: Narrow),
    // from e's high bits in 32-bit products (|e >> 11| <= 2^15; their roundings near 2^-23).
    template <bool Narrow = mul_wide_by_halves, bool Close = false>
    [[gnu::always_inline]] static constexpr std::uint32_t series_root(std::uint32_t nn) {
        // (Products and sums modulo 2^32: no overflow to fear where an nn lay outside the range.)
        auto u = [](std::int32_t x) { return static_cast<std::uint32_t>(x); };
        const auto e = static_cast<std::int32_t>((1u << 30) - nn);  // e · 2^30
        std::int32_t e2 = 0, e3 = 0;                                // e² · 2^28, e³ · 2^26
        if constexpr (Narrow) {
            const std::int32_t eh = e >> 11;  // e · 2^19
            e2 = static_cast<std::int32_t>((u(eh) * u(eh)) >> 10);
            if constexpr (!Close) e3 = static_cast<std::int32_t>(u(e2 >> 5) * u(eh)) >> 16;
        } else {
            e2 = static_cast<std::int32_t>(mul_wide(e, e) >> 32);
            if constexpr (!Close) e3 = static_cast<std::int32_t>(mul_wide(e2, e) >> 32);
        }
        if constexpr (Close) return (1u << 31) + u(e) + 3 * u(e2);  // 2^31 (1 + e/2 + 3e²/8)
        return (1u << 31) + u(e) + 3 * u(e2) + 10 * u(e3);          // 2^31 (1 + e/2 + 3e²/8 + 5e³/16)
    }
    template <bool Clamp = true>
    [[gnu::always_inline]] static constexpr std::uint32_t ndl_of(std::int32_t a, int h, std::uint32_t rn) {
        const std::uint32_t ndl = (hi(static_cast<std::uint32_t>(a), rn) << h) >> 2;  // cos(N, L), 27 fraction bits
        if constexpr (!Clamp) return ndl;
        return ndl > (1u << 27) ? 1u << 27 : ndl;
    }
    // A lit pixel's N·L from run_ndl<true>'s h and rn, with rn one Newton step finer (within 2^-29).
    [[gnu::always_inline]] static constexpr std::uint32_t refine_ndl(std::uint32_t nn, std::int32_t a, int h, std::uint32_t& rn) {
        rn = newton(nn << (2 * h), rn);
        return ndl_of(a, h, rn);
    }
    // Whether a run's lit pixel (n·L > 0) may show a highlight, from run_ndl's results and its n·v, |v|² (at
    // least 4 least_nn) and L·v: s = R·V |v| (27 fraction bits, in sv) positive and not surely below the
    // table's window.
    [[gnu::always_inline]] static constexpr bool may_show(std::uint32_t below, std::uint32_t ndl, int h, std::uint32_t rn, std::int32_t nv, std::uint32_t vv,
                                                          std::int32_t lv, std::int32_t& sv) {
        // (N·V)|v| / 4 = nv / |n| / 4, 2^-14 units; s = R·V |v| = 2 (N·L)(N·V)|v| - L·V |v|.
        auto r = static_cast<std::int32_t>(rn >> 1), d = static_cast<std::int32_t>(ndl);
        opaque(r);
        opaque(d);
        const auto nvn = static_cast<std::int32_t>(static_cast<std::uint32_t>(hi(nv, r)) << h);
        sv = static_cast<std::int32_t>(mul_wide(d, nvn) >> 24) - lv;
        return may_show_from(below, sv, vv);
    }
    // may_show()'s test of its bound, from its s (positive or not) and |v|²: R·V >= r0 (26 fraction bits) is
    // s² >= r0² |v|² 2^28 = below · vv · 2^4 (below's slack: surely below). (A bound is below 2^24.1, the
    // model's and the floors' alike, r0 at most 1 + 2^-10: shifted in 32 bits, the same product.)
    [[gnu::always_inline]] static constexpr bool may_show_from(std::uint32_t below, std::int32_t sv, std::uint32_t vv) {
        return sv > 0 && static_cast<std::uint64_t>(mul_wide(sv, sv)) >= static_cast<std::uint64_t>(mul_wide(below << 4, vv));
    }
    // R·V (26 fraction bits) from a positive s = R·V |v| and |v|² (at least 4 least_nn); Coarse: from
    // rsqrt31_coarse (within 2^-17).
    template <bool Coarse = false>
    [[gnu::always_inline]] static constexpr std::uint32_t run_rv(std::int32_t sv, std::uint32_t vv) {
        const int hv = (32 - bit_length(vv)) >> 1;
        const std::uint32_t m = vv << (2 * hv);
        const std::uint32_t rv_len = Coarse ? rsqrt31_coarse(m) : rsqrt31(m);  // 1/|v| = rv_len · 2^(hv - 46)
        return (hi(static_cast<std::uint32_t>(sv), rv_len) << hv) >> 2;
    }
    // x^n (21 fraction bits) where may_show() said the highlight may show, from its s and |v|².
    [[gnu::always_inline]] constexpr std::uint32_t run_power(std::int32_t sv, std::uint32_t vv) const {
        const std::uint32_t rv = run_rv(sv, vv);
        constexpr std::uint32_t one = std::uint32_t{1} << 26;
        const std::int32_t x = static_cast<std::int32_t>(rv >= one ? one << 4 : rv << 4);  // q2_30
        return static_cast<std::uint32_t>((*shininess)(q2_30::from_raw(x)).raw) << 6;
    }
    // The colour from N·L (27 fraction bits) and x^n (21).
    [[gnu::always_inline]] constexpr Rgb<u1_15> run_colour(std::uint32_t ndl, std::uint32_t x_n) const {
        const std::uint32_t d = (ndl + 32u) >> 6;
        const Term& t = term[0];
        Rgb<u1_15> colour{};
#pragma GCC unroll 3
        for (std::size_t c = 0; c < 3; ++c) {
            const std::uint64_t acc = ambient[c] + mul_wide(t.kd[c], d) + mul_wide(t.ks[c], x_n);
            const auto hw = static_cast<std::uint32_t>(acc >> 32);
            colour[c] = u1_15::from_raw(static_cast<std::uint16_t>(hw > 32768u ? 32768u : hw));
        }
        return colour;
    }
    // The run's pixel i into `colour`; false (and `colour` not written) where |n|² or |v|² is too short for the
    // run's units: operator() instead.
    [[gnu::always_inline]] constexpr bool at(const Run& r, std::uint32_t i, Rgb<u1_15>& colour) const {
        const RunSteps& st = *r.st;
        const std::uint32_t nn = r.nn[0] + i * (r.nn[1] + i * st.nn2);
        if (nn < least_nn) return false;
        const auto a = static_cast<std::int32_t>(static_cast<std::uint32_t>(r.a) + i * static_cast<std::uint32_t>(st.a1));
        int h = 0;
        std::uint32_t rn = 0, x_n = 0;
        const std::uint32_t ndl = run_ndl(nn, a, h, rn);
        if (a > 0) {
            if (st.view) {
                const std::uint32_t vv = r.vv[0] + i * (r.vv[1] + i * st.vv2);
                if (vv < (least_nn << 2)) return false;
                const auto nv = static_cast<std::int32_t>(static_cast<std::uint32_t>(r.nv[0]) + i * (static_cast<std::uint32_t>(r.nv[1]) + i * static_cast<std::uint32_t>(st.nv2)));
                const auto lv = static_cast<std::int32_t>(static_cast<std::uint32_t>(r.lv) + i * static_cast<std::uint32_t>(st.lv1));
                std::int32_t sv = 0;
                if (may_show(below, ndl, h, rn, nv, vv, lv, sv)) x_n = run_power(sv, vv);
            }
        }
        colour = run_colour(ndl, x_n);
        return true;
    }
};

}  // namespace detail

namespace detail {
// illuminate() under directional lights without a highlight: the general form's terms with x^n = 0 and a
// scale of 1, written on the raw integers with the same roundings (test_features checks both give the same
// colours), which GCC compiles to far less code than the general form with those constants folded in, and
// which needs no eye vector. n: the surface normal, unit (normalised already); positional lights add nothing.
// (Inlined: in a baked image its material and lights are constants, and most of it folds away.)
template <int MaxLights>
[[gnu::always_inline]] constexpr Rgb<u1_15> illuminate_diffuse(const Vec3<q2_30>& n, const Material& m, const LightSet<MaxLights>& lights) {
    std::uint32_t a[3];
#pragma GCC unroll 3
    for (std::size_t c = 0; c < 3; ++c) a[c] = (std::uint32_t{lights.ambient[c].raw} * m.ka[c].raw + 2) >> 2;  // mul<u8_24>
    const int count = lights.count < MaxLights ? lights.count : MaxLights;
    for (int i = 0; i < count; ++i) {
        const Light& light = lights.light[static_cast<unsigned>(i)];
        if (light.type != LightType::directional) continue;  // not compiled in: adds nothing
        const std::int32_t ndl = dot(n, light.direction).raw;
        if (ndl <= 0) continue;
        const std::uint32_t nd = (static_cast<std::uint32_t>(ndl) + 16384u) >> 15;  // convert<u1_15>, saturated below
        const std::uint32_t nd16 = nd > 65535u ? 65535u : nd;
#pragma GCC unroll 3
        for (std::size_t c = 0; c < 3; ++c) {
            const std::uint32_t surface = (m.kd[c].raw * nd16 + 16384u) >> 15;             // mul<u1_15>
            const std::uint32_t scaled = surface > 65535u ? 65535u : surface;
            const std::uint64_t sum = std::uint64_t{a[c]} + ((scaled * light.intensity[c].raw + 2u) >> 2);  // mul<u8_24>, +
            a[c] = sum > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(sum);
        }
    }
    Rgb<u1_15> out{};
#pragma GCC unroll 3
    for (std::size_t c = 0; c < 3; ++c) out[c] = u1_15::from_raw(static_cast<std::uint16_t>(a[c] >= (1u << 24) ? 32768u : (a[c] + 256u) >> 9));
    return out;
}

// The general form of illuminate(), with the normal n as illuminate() made it (s.normal, normalised unless
// unit already).
template <Features F, typename Dir, int MaxLights>
constexpr Rgb<u1_15> illuminate_general(const SurfacePoint<Dir>& s, const Vec3<Dir>& n, const Vec3<q16_16>& eye, const Material& m,
                                        const LightSet<MaxLights>& lights) {
    Rgb<u8_24> acc{};
    // The channel loops unrolled: each index then names its member (Rgb's operator[] is a choice otherwise).
#pragma GCC unroll 3
    for (std::size_t c = 0; c < 3; ++c) acc[c] = mul<u8_24>(lights.ambient[c], m.ka[c]);
    if (!is_zero(n)) {
        // The eye vector only matters for the specular term.
        Vec3<Dir> view{};
        if constexpr (F.specular()) view = direction_between<Dir, false>(s.position, eye).direction;
        const bool has_view = !is_zero(view);  // zero only for the eye itself
        const int count = lights.count < MaxLights ? lights.count : MaxLights;
        for (int i = 0; i < count; ++i) {
            const Light& light = lights.light[static_cast<unsigned>(i)];
            const LightTerms t = light_terms<F>(light, s.position, n, view, has_view, m);
            if (!t.lit || t.scale.raw == 0) continue;
#pragma GCC unroll 3
            for (std::size_t c = 0; c < 3; ++c) {
                // kd·(N·L) + ks·x^n can reach 2: u1_15 holds up to 1.99997 and saturates beyond.
                const u1_15 surface = mul<u1_15>(m.kd[c], t.ndl) + mul<u1_15>(m.ks[c], t.power);
                const u1_15 scaled = mul<u1_15>(surface, t.scale);
                acc[c] = acc[c] + mul<u8_24>(scaled, light.intensity[c]);
            }
        }
    }
    Rgb<u1_15> out{};
#pragma GCC unroll 3
    for (std::size_t c = 0; c < 3; ++c) {
        out[c] = acc[c] >= convert<u8_24>(u1_15::one()) ? u1_15::one() : convert<u1_15>(acc[c]);
    }
    return out;
}
}  // namespace detail

// Intensity reflected toward the eye at point s, per channel in [0, 1]. F: the features compiled in
// (features.hpp); Dir and MaxLights are deduced.
// UnitNormal: the caller knows s.normal is unit (is_unit, vec3.hpp), and no normalisation is compiled in.
template <Features F = all_features, bool UnitNormal = false, typename Dir, int MaxLights>
constexpr Rgb<u1_15> illuminate(const SurfacePoint<Dir>& s, const Vec3<q16_16>& eye, const Material& m,
                                const LightSet<MaxLights>& lights) {
    // Normals that arrive unit length (transformed and normalised by the caller, as the renderer's are) are
    // used as they are (is_unit: one dot product instead of a normalisation).
    Vec3<Dir> n = s.normal;
    if constexpr (!UnitNormal) {
        if (!is_unit(s.normal)) n = normalize(s.normal);
    }
    // Directional lights and no highlight: detail::illuminate_diffuse, where the features leave nothing else,
    // and at run time where the material has no highlight and every light is directional (a Gouraud vertex
    // through a colour ramp, a flat triangle of a diffuse material), unless size comes first (an image baked
    // with more features than that pays for the choice in flash: some 400 bytes on Cortex-M3).
    if constexpr (std::is_same_v<Dir, q2_30> && !F.specular() && !F.point_lights && !F.spot_lights) {
        return detail::illuminate_diffuse(n, m, lights);
    } else {
        if constexpr (std::is_same_v<Dir, q2_30> && !detail::optimise_size) {
            bool diffuse = !m.has_specular();
            for (int i = 0; i < lights.count && i < MaxLights && diffuse; ++i) diffuse = lights.light[static_cast<unsigned>(i)].type == LightType::directional;
            if (diffuse) return detail::illuminate_diffuse(n, m, lights);
        }
        return detail::illuminate_general<F>(s, n, eye, m, lights);
    }
}

}  // namespace glint
