// glint/render.hpp — drawing a mesh: flat, Gouraud or Phong shading over the scanline rasterizer.
//
// Conventions
//   - Lighting happens in view space (eye at the origin): the caller gives the object's model-view transform,
//     its normal matrix, and the lights already in view space. Data flows one way: mesh -> transform ->
//     clip and snap (geometry.hpp) -> rasterize (raster.hpp) -> shade -> pixel format -> frame. Phong under
//     directional lights, where the pose is rigid (transform.hpp object_space), is lit in object space
//     instead: the same angles, with the lights and the eye brought to the mesh once, not every normal to
//     the view.
//   - Flat: the model once per triangle, at its centroid, with the normal of its plane. Gouraud: the model
//     at each corner (with one normal per vertex: once per vertex and frame, and only for vertices of drawn
//     triangles), colours interpolated. Phong: normals and positions interpolated, the normal renormalised
//     and the model evaluated at every pixel, with the per-pixel eye vector. When every light is directional
//     (and Features::phong_directional), normal and position are read from exact planes (raster.hpp's
//     AttributePlanes) and the model is detail::DirectionalPhong (illumination.hpp): under one light along
//     runs of up to 16 pixels (64 where that is as accurate: DirectionalPhong::RunSteps::length) whose dot
//     products are polynomials in the pixel's index (DirectionalPhong::Run), the pixels without a highlight
//     read from the object's colour ramp of N·L where it has one
//     (Features::phong_ramp, ramp.hpp), and a triangle where none can show a highlight
//     (DirectionalPhong::highlight_free) drawn without the per-pixel highlight test; otherwise exact weights
//     per pixel and illuminate().
//   - Back faces: by the face's plane against the eye in object space (geometry.hpp ObjectEye), three 32 x
//     32-bit products per triangle before any of its vertices is transformed; the vertices of back faces
//     alone are never transformed (VertexScratch::transformed).
//   - Interpolation is linear in screen space (the lecture's); with perspective_correct the weights are
//     corrected by 1/w per pixel (one 64-bit division per pixel).
//   - Buffers belong to the caller: the frame, the 16-bit depth buffer (may be null: no depth test) and one
//     scratch entry per mesh vertex. Nothing is allocated. A target may be one band of the frame
//     (RenderTarget::row_begin, frame_height): the later bands of a frame can reuse the scratch
//     (vertices_ready), and the bands together equal the frame drawn whole.
//   - Gouraud and Phong need normals in the mesh (normals.hpp estimates them). Flat takes the mesh's face
//     normals (MeshView::face_normals) through the normal matrix, or forms them from the view-space positions.
#pragma once

#include <cstdint>
#include <type_traits>

#include "glint/color.hpp"
#include "glint/detail/phong_rows_asm.hpp"
#include "glint/detail/span_asm.hpp"
#include "glint/detail/span_sse2.hpp"
#include "glint/face_clusters.hpp"
#include "glint/features.hpp"
#include "glint/fixed.hpp"
#include "glint/geometry.hpp"
#include "glint/illumination.hpp"
#include "glint/material.hpp"
#include "glint/mesh.hpp"
#include "glint/pixel_format.hpp"
#include "glint/ramp.hpp"
#include "glint/raster.hpp"
#include "glint/transform.hpp"
#include "glint/unit_flags.hpp"
#include "glint/vec3.hpp"

namespace glint {

enum class Shading : std::uint8_t { flat, gouraud, phong };

// Whether an object shaded `s` with material m under `lights` is drawn through a colour ramp (ramp.hpp) when
// the features F compile it in and it is given one: Gouraud where ramp_applies(), Phong where
// phong_ramp_applies(). The baker and the simulator give ramps to these objects.
template <Features F = all_features, int MaxLights>
constexpr bool ramp_serves(Shading s, const Material& m, const LightSet<MaxLights>& lights) {
    return (F.gouraud_ramp && s == Shading::gouraud && ramp_applies(m, lights)) || (F.phong_ramp && s == Shading::phong && phong_ramp_applies(m, lights));
}

struct RenderObject {
    MeshView mesh;
    Affine model_view;           // object space -> view space
    NormalMatrix normal_matrix;  // the same for normals
    const Material* material = nullptr;
    // Gouraud through a colour ramp (ramp.hpp): colour_ramp<Format>(*material, lights) in the target's
    // format, for an object where ramp_applies(); null: the colours interpolated channel by channel.
    const std::uint8_t* ramp = nullptr;
    // Phong with a ramp and a highlight: highlight_floors<Format>(*material, lights, ramp) (ramp.hpp), the
    // least R·V per entry whose highlight changes the entry's colour; null: every highlight the power table
    // gives is drawn.
    const std::uint32_t* highlight_floors = nullptr;
    // Phong: unit_flags(mesh) (unit_flags.hpp), which render() then reads instead of forming them per
    // triangle; null: formed.
    const std::uint8_t* unit_flags = nullptr;
    // Back-face culling: face_clusters(mesh) (face_clusters.hpp), one test per cluster of faces first; null: each
    // face tested. (Needs the mesh's face normals, which it is made from.)
    const FaceCluster* face_clusters = nullptr;
    Shading shading = Shading::gouraud;
    bool cull_backfaces = true;
    bool perspective_correct = false;
    const ObjectEye* eye = nullptr;  // object_eye(model_view, perspective), when known (baked poses carry it); null: derived
};

// What is drawn into: the whole frame, or one band of it. A band is rows [row_begin, row_begin +
// frame.height) of a frame frame_height rows tall; `frame` and `depth` then hold those rows only.
template <typename Format>
struct RenderTarget {
    FrameView<Format> frame;
    std::uint16_t* depth = nullptr;  // frame.width x frame.height, cleared to 0xFFFF by the caller; null: no depth test
    int row_begin = 0;               // bands: the frame row of the first row held (a multiple of 8)
    int frame_height = 0;            // bands: the whole frame's height (0: frame.height, no band)
    constexpr int full_height() const { return frame_height > 0 ? frame_height : frame.height; }
};

// One entry per mesh vertex, supplied by the caller: 32 bytes.
struct VertexScratch {
    enum Flag : std::uint8_t {
        inside = 1,       // within the view volume: a triangle of three such vertices needs no clipping
        has_depth = 2,    // screen.z is set: once per frame, when a triangle drawn first needs it
        lit = 4,          // colour is set (likewise)
        transformed = 8,  // position (and screen, when inside) are set (likewise); no flag: not yet this frame
    };
    Vec3<q16_16> position;    // view space (clip-space w follows from it: -z with perspective)
    ScreenVertex screen;      // snapped, when inside; its depth once has_depth
    Rgb<u1_15> colour;        // Gouraud with per-vertex normals: the model at the vertex
    std::uint8_t flags = 0;   // Flag bits
};
static_assert(sizeof(VertexScratch) == 32, "VertexScratch: 32 bytes, so that an index scales by one shift");

// Drawing in bands: for each triangle, the groups of 16 rows its pixels can reach (row / 16, at most 255),
// noted while the first band of a frame is drawn (the call that computes the vertices) and read by the later
// bands, which then skip the triangles outside them without touching their vertices. Optional, supplied by
// the caller: 2 bytes per triangle. Conservative: a triangle it keeps may still draw nothing in the band.
struct TriangleBands {
    std::uint8_t first = 0, last = 255;
};

namespace detail {

// Σ w_k · v_k for weights in q2_30 (they sum to 1), per component.
constexpr std::int64_t blend(const q2_30 (&w)[3], std::int32_t v0, std::int32_t v1, std::int32_t v2) {
    return round_shift(mul_wide(w[0].raw, v0) + mul_wide(w[1].raw, v1) + mul_wide(w[2].raw, v2), 30);
}

// What is interpolated across a triangle, per corner.
struct Corner {
    Rgb<u1_15> colour;      // gouraud
    Vec3<q2_30> normal;     // phong
    Vec3<q16_16> position;  // phong
};

// How Gouraud steps colours into a pixel format: in the format's own levels when it says how
// (pixel_format.hpp), else as u1_15 colours handed to its store(). The stepped values stay within the
// corners' range (raster.hpp), and the corners within [0, 1] (illuminate() saturates): no clamping. Said to
// the compiler, which drops the format's clamp; a build with -fsanitize=unreachable checks it.
template <typename Format>
struct ColourSteps {
    static constexpr int stepped_channels = 3;
    static constexpr std::uint32_t stepped_value(int k, Rgb<u1_15> c) { return c[static_cast<std::size_t>(k)].raw; }
    static constexpr void store_stepped(std::uint8_t* p, const std::uint32_t (&acc)[3]) {
        auto channel = [](std::uint32_t a) {
            const std::uint32_t x = a >> step_bits;  // the rasterizer's rounding bias included
            if (x > 32768u) __builtin_unreachable();
            return u1_15::from_raw(static_cast<std::uint16_t>(x));
        };
        Format::store(p, Rgb<u1_15>{channel(acc[0]), channel(acc[1]), channel(acc[2])});
    }
};
template <typename Format>
using Stepping = std::conditional_t<requires { Format::stepped_channels; }, Format, ColourSteps<Format>>;

#if defined(GLINT_ROWS_ASM)
// The block an assembly rows routine reads (detail/span_asm.hpp: GouraudRows, RampRows), from the rows hook's
// arguments: the planes' values moved to column 0, so that a span at c0 starts from at + c0·dx.
template <typename Job, std::size_t M>
void rows_job(Job& job, const std::int32_t (*spans)[2], int n, const std::uint32_t (&at)[M], const std::uint32_t (&dx)[M],
              const std::uint32_t (&dy)[M], std::uint32_t col, std::uint16_t* z, int z_stride, std::uint8_t* pixel, int pixel_stride) {
    static_assert(sizeof job.at / sizeof job.at[0] == M, "rows_job: one accumulator per plane");
    job.spans = spans[0];
    job.spans_end = spans[n];
    job.z = z;
    job.pixel = pixel;
    job.z_stride = 2 * z_stride;
    job.pixel_stride = pixel_stride;
    for (std::size_t k = 0; k < M; ++k) {
        job.at[k] = at[k] - col * dx[k];
        job.dy[k] = dy[k];
        job.dx[k] = dx[k];
    }
}
#endif

// Gouraud's pixels: the stepped colours stored in the pixel format (Stepping). An RGB565 span behind the
// depth test is walked on Cortex-M by the assembly loop (detail/span_asm.hpp), on x86-64 eight pixels at a
// time with SSE2 (detail/span_sse2.hpp); every other span by the rasterizer, a pixel at a time.
template <typename Format, bool Depth>
struct GouraudSpans {
    using Steps = Stepping<Format>;
    static constexpr std::size_t C = static_cast<std::size_t>(Steps::stepped_channels), M = C + (Depth ? 1 : 0);
    FrameView<Format> frame;
    int band;
    template <bool Test>
    constexpr bool span([[maybe_unused]] int row, [[maybe_unused]] int c0, [[maybe_unused]] int c1, [[maybe_unused]] std::uint16_t* z,
                        [[maybe_unused]] const std::uint32_t (&start)[M], [[maybe_unused]] const std::uint32_t (&step)[M]) const {
#if defined(GLINT_SPAN_ASM)
        if constexpr (Test && Depth && std::is_same_v<Format, Rgb565>) {
            std::uint8_t* p = frame.at(c0, row - band);
            if (!std::is_constant_evaluated() && (reinterpret_cast<std::uintptr_t>(p) & 1u) == 0 && c1 > c0) {  // aligned: halfword stores
                detail::gouraud_span_rgb565_asm(z, p, c1 - c0, start, step);
                return true;
            }
        }
#elif defined(GLINT_SPAN_SSE2)
        if constexpr (Test && Depth && std::is_same_v<Format, Rgb565>) {
            if (!std::is_constant_evaluated() && c1 > c0) {
                detail::gouraud_span_rgb565_sse2(z, frame.at(c0, row - band), c1 - c0, start, step);
                return true;
            }
        }
#endif
        return false;
    }
    // A chunk's rows at once (raster.hpp's rows hook), RGB565 behind the depth test: on Cortex-M by the
    // assembly (detail/span_asm.hpp), which forms the spans' starts itself; on x86-64 with SSE2, the steps'
    // vectors formed once for the chunk.
    constexpr bool rows([[maybe_unused]] int row, [[maybe_unused]] int n, [[maybe_unused]] const std::int32_t (*spans)[2],
                        [[maybe_unused]] const std::uint32_t (&at)[M], [[maybe_unused]] const std::uint32_t (&dx)[M],
                        [[maybe_unused]] const std::uint32_t (&dy)[M], [[maybe_unused]] std::uint32_t col, [[maybe_unused]] std::uint16_t* z,
                        [[maybe_unused]] int z_stride) const {
#if defined(GLINT_ROWS_ASM)
        if constexpr (Depth && std::is_same_v<Format, Rgb565>) {
            std::uint8_t* p = frame.at(0, row - band);
            if (!std::is_constant_evaluated() && ((reinterpret_cast<std::uintptr_t>(p) | static_cast<std::uintptr_t>(frame.stride)) & 1u) == 0) {
                detail::GouraudRows job;
                static_assert(M == 4, "GouraudSpans::rows: depth and three channels");
                rows_job(job, spans, n, at, dx, dy, col, z, z_stride, p, frame.stride);
                detail::gouraud_rows_rgb565_asm(&job);
                return true;
            }
        }
#elif defined(GLINT_SPAN_SSE2)
        if constexpr (Depth && std::is_same_v<Format, Rgb565>) {
            if (!std::is_constant_evaluated()) {
                detail::gouraud_rows_rgb565_sse2(z, z_stride, frame.at(0, row - band), frame.stride, n, spans, at, dx, dy, col);
                return true;
            }
        }
#endif
        return false;
    }
    constexpr void operator()(const BasicFragment<static_cast<int>(C)>& fr) const {
        Steps::store_stepped(frame.at(fr.x, fr.y - band), fr.value);
    }
};

// The ramp's entry e (ramp.hpp), copied to p.
template <typename Format>
[[gnu::always_inline]] constexpr void copy_entry(std::uint8_t* p, const std::uint8_t* ramp, std::uint32_t e) {
    const std::uint8_t* c = ramp + static_cast<std::size_t>(e) * Format::bytes;
#if !defined(__ARM_ARCH_6M__)
    if (!std::is_constant_evaluated()) {
        __builtin_memcpy(p, c, static_cast<std::size_t>(Format::bytes));  // one load and one store where the size allows
        return;
    }
#endif
    // (ARMv6-M has no unaligned access: there a two-byte memcpy would be a call.)
    for (std::size_t i = 0; i < static_cast<std::size_t>(Format::bytes); ++i) p[i] = c[i];
}

// Flat shading behind the depth test through RampSpans (a ramp of one entry: Flat) where its rows are walked with
// SSE2: on the host benchmark's standard scene faster than a call per pixel; on Cortex-M3 not (tests/mcu
// bench_flat counts more instructions through the ramp's assembly than by the call per pixel).
#if defined(GLINT_SPAN_SSE2)
inline constexpr bool flat_as_ramp = true;
#else
inline constexpr bool flat_as_ramp = false;
#endif

// Gouraud's pixels through a colour ramp (ramp.hpp): the stepped intensity's entry, copied. With the depth
// test the shading stage walks a chunk's rows itself (raster.hpp's rows hook): two accumulators, a shift and
// a copy per pixel; RGB565 on Cortex-M by the assembly (detail/span_asm.hpp), on x86-64 eight pixels at a
// time with SSE2 (detail/span_sse2.hpp). Flat: a ramp of one entry, every intensity 0 (flat_as_ramp).
template <typename Format, bool Depth, bool Flat = false>
struct RampSpans {
    static constexpr std::size_t M = plane_array<1, Depth>;
    static constexpr int last = Flat ? 0 : ramp_entries<Format> - 1;  // the ramp's last entry
    FrameView<Format> frame;
    int band;
    const std::uint8_t* ramp;
    [[gnu::always_inline]] constexpr void put(std::uint8_t* p, std::uint32_t t) const { copy_entry<Format>(p, ramp, t >> ramp_shift<Format>); }
    constexpr void operator()(const BasicFragment<1>& fr) const { put(frame.at(fr.x, fr.y - band), fr.value[0]); }
    constexpr bool rows(int row, int n, const std::int32_t (*spans)[2], const std::uint32_t (&at)[M], const std::uint32_t (&dx)[M],
                        const std::uint32_t (&dy)[M], std::uint32_t col, std::uint16_t* z, int z_stride) const {
#if defined(GLINT_ROWS_ASM)
        if constexpr (Depth && std::is_same_v<Format, Rgb565>) {
            static_assert(ramp_shift<Rgb565> == detail::ramp_rows_shift, "ramp_rows_rgb565_asm: the ramp's shift");
            std::uint8_t* p = frame.at(0, row - band);
            if (!std::is_constant_evaluated() &&
                ((reinterpret_cast<std::uintptr_t>(p) | reinterpret_cast<std::uintptr_t>(ramp) | static_cast<std::uintptr_t>(frame.stride)) & 1u) == 0) {
                detail::RampRows job;
                rows_job(job, spans, n, at, dx, dy, col, z, z_stride, p, frame.stride);
                job.ramp = reinterpret_cast<const std::uint16_t*>(ramp);
                detail::ramp_rows_rgb565_asm(&job);
                return true;
            }
        }
#endif
        if constexpr (Depth) {
            const std::uint32_t dz = dx[0], dt = dx[1];
            std::uint32_t za = at[0] - col * dz, ta = at[1] - col * dt;  // at column 0
            // A span's pixels [c0, c1) one at a time, z and p at column 0 of its row.
            auto pixels = [&](std::uint16_t* zr, std::uint8_t* p, int c0, int c1, std::uint32_t zs, std::uint32_t ts) __attribute__((always_inline)) {
                for (int c = c0; c < c1; ++c, zs += dz, ts += dt) {
                    const auto z16 = static_cast<std::uint16_t>(zs >> step_bits);
                    if (z16 < zr[c]) {
                        zr[c] = z16;
                        put(p + c * Format::bytes, ts);
                    }
                }
            };
#if defined(GLINT_SPAN_SSE2)
            if constexpr (std::is_same_v<Format, Rgb565>) {
#if defined(GLINT_SPAN_AVX512)
                if (!std::is_constant_evaluated() && detail::avx512_spans()) {
                    detail::ramp_rows_rgb565_avx512<ramp_shift<Format>>(z, z_stride, frame.at(0, row - band), frame.stride, n, spans, za, ta, dx, dy, ramp, last);
                    return true;
                }
#endif
                if (!std::is_constant_evaluated()) {
                    detail::ramp_rows_rgb565_sse2<ramp_shift<Format>>(z, z_stride, frame.at(0, row - band), frame.stride, frame.width < z_stride ? frame.width : z_stride,
                                                                       n, spans, za, ta, dx, dy, ramp, last, pixels);
                    return true;
                }
            }
#endif
            for (int i = 0; i < n; ++i, za += dy[0], ta += dy[1], z += z_stride) {
                const int c0 = spans[i][0], c1 = spans[i][1];
                if (c0 >= c1) continue;
                pixels(z, frame.at(0, row + i - band), c0, c1, za + static_cast<std::uint32_t>(c0) * dz, ta + static_cast<std::uint32_t>(c0) * dt);
            }
            return true;
        }
        return false;
    }
};

// Phong's pixels under directional lights: the normal and the position from exact planes (raster.hpp's
// AttributePlanes: exact at each span's first pixel and every `anchor` pixels after it, stepped in between),
// the model by DirectionalPhong. Under one light (`steps` given) in runs of up to RunSteps::length pixels
// instead, each run's polynomials from the planes' 32-bit values at its first pixel (AttributePlanes::near,
// formed for that: form_near), a pixel by DirectionalPhong::at (one inverse root); a pixel without a
// highlight is its entry of N·L in `ramp`, if
// given (runs(), which steps the polynomials and tests for the highlight itself, except in a triangle where
// none can show, whose `steps` have no view, and at the pixels a failed test rules out: run_skip). The
// rasterizer hands over whole spans (span()), or with the depth test and a ramp under one light a chunk's
// rows at once (rows(): the triangle's choices made once per chunk, M3 bench_phong -96 k; where the runs
// are long, each run's polynomials from the chunk's anchor, DirectionalPhong::Anchor: M3 -57 k, M0+ -1.6 M;
// a unit triangle's rows of one run each by a walk of their own, unit_rows, on cores with a 64-bit product,
// on ARMv7-M in assembly for one lit at its corners and close to unit length: detail/phong_rows_asm.hpp);
// the model's colour is a function of its own (it needs every register, the walk keeps its values and the
// depth in its own): in the QEMU benchmark (tests/mcu, bench_phong on Cortex-M3) fewer instructions than a
// fragment callback, than the model inlined into the walk, or than the depth test of a whole run first.
template <typename Format, bool Depth, int MaxLights>
struct PhongSpans {
    using Planes = AttributePlanes<6>;
    using Model = DirectionalPhong<MaxLights>;
    static constexpr std::size_t M = plane_array<0, Depth>;
    const Planes& planes;
    const Model& model;
    FrameView<Format> frame;
    int band;
    const typename Model::RunSteps* steps = nullptr;  // one light: the model along runs of pixels (Model::Run)
    const std::uint8_t* ramp = nullptr;               // with steps: the colour without a highlight, from N·L (ramp.hpp)
    // With ramp: the highlight test's bound per entry (HighlightFloors), or the model's `below` for every
    // entry (mask 0).
    const std::uint32_t* floors = nullptr;
    std::uint32_t floor_mask = 0;
    template <bool Test>
    [[gnu::noinline]] constexpr bool span(int row, int c0, int c1, [[maybe_unused]] std::uint16_t* z,
                                          [[maybe_unused]] const std::uint32_t (&start)[M], [[maybe_unused]] const std::uint32_t (&step)[M]) const {
        std::uint8_t* p = frame.at(c0, row - band);
        [[maybe_unused]] std::uint32_t zacc = Depth ? start[0] : 0;
        if (steps != nullptr) {  // runs of pixels, the model's dot products as polynomials (DirectionalPhong::Run)
            const std::uint32_t dz = Depth ? step[0] : 0;
            if (ramp == nullptr) {
                runs_without_ramp<Test>(p, z, zacc, dz, row, c0, c1);
            } else if constexpr (Test && MaxLights == 1) {
                // A row for rows(), which the rasterizer offers first with the depth test (so this is not
                // reached there): its walks, not a second copy of them (M3 image ~6.7 KB).
                const std::int32_t one[1][2] = {{c0, c1}};
                const std::uint32_t at[M] = {zacc}, dx[M] = {dz}, dy[M] = {0};
                rows(row, 1, one, at, dx, dy, static_cast<std::uint32_t>(c0), z - c0, 0);
            } else {
                runs_with_ramp<Test>(p, z, zacc, dz, row, c0, c1);
            }
            return true;
        }
        for (int c = c0; c < c1;) {
            std::int32_t v[6];
            planes.exact(c, row, v);
            const int end = c1 - c > Planes::anchor ? c + Planes::anchor : c1;
            for (; c < end; ++c, p += Format::bytes) {
                bool draw = true;
                if constexpr (Test) {
                    const auto z16 = static_cast<std::uint16_t>(zacc >> step_bits);  // rounding bias included
                    zacc += step[0];
                    draw = z16 < *z;
                    if (draw) *z = z16;
                    ++z;
                }
                if (draw) {
                    const std::int32_t n[3] = {v[0], v[1], v[2]}, q[3] = {v[3], v[4], v[5]};
                    pixel(p, n, q);
                }
#pragma GCC unroll 6
                for (std::size_t k = 0; k < 6; ++k) v[k] = static_cast<std::int32_t>(static_cast<std::uint32_t>(v[k]) + static_cast<std::uint32_t>(planes.step[k]));
            }
        }
        return true;
    }
    // A chunk's rows at once (raster.hpp's rows hook), where the runs walk them with a ramp: the triangle's
    // choices (by_steps) made once per chunk instead of once per span, and no call per span.
    // (Only for one light at most: with more, the runs may still serve a frame lit by one, but the hook
    // then costs the many-light walk its layout: M0+ edges_phong +3 %.)
    [[gnu::noinline]] constexpr bool rows(int row, int n, const std::int32_t (*spans)[2], const std::uint32_t (&at)[M], const std::uint32_t (&dx)[M],
                                          const std::uint32_t (&dy)[M], std::uint32_t col, std::uint16_t* z, int z_stride) const
        requires(MaxLights == 1)
    {
        if (!Depth || steps == nullptr || ramp == nullptr) return false;
        by_steps([&]<bool Spec, bool Unit, bool Lit, bool Close>() { rows_of<Spec, Unit, Lit, Close>(row, n, spans, at, dx, dy, col, z, z_stride); });
        return true;
    }
    // walk.operator()<Spec, Unit, Lit, Close>() for the triangle's steps (RunSteps: view, unit, lit, close).
    template <typename Walk>
    [[gnu::always_inline]] void by_steps(Walk&& walk) const {
        auto pick = [&]<bool Spec>() {
            if constexpr (close_series) {
                if (steps->unit && steps->lit && steps->close) return walk.template operator()<Spec, true, true, true>();
            }
            if (coarse_root && steps->unit && steps->lit) walk.template operator()<Spec, true, true, false>();
            else if (coarse_root && steps->unit) walk.template operator()<Spec, true, false, false>();
            else walk.template operator()<Spec, false, false, false>();
        };
        if (steps->view) pick.template operator()<true>();
        else pick.template operator()<false>();
    }
    template <bool Spec, bool Unit, bool Lit, bool Close = false>
    [[gnu::always_inline]] void rows_of(int row, int n, const std::int32_t (*spans)[2], const std::uint32_t (&at)[M], const std::uint32_t (&dx)[M],
                                        const std::uint32_t (&dy)[M], std::uint32_t col, std::uint16_t* z, int z_stride) const {
        const std::uint32_t dz = dx[0];
        std::uint32_t za = at[0] - col * dz;  // the depth at column 0 of the row (modulo 2^32, as the spans' starts)
        typename Model::Anchor an;  // (the chunk's runs from one anchor where they can: DirectionalPhong::Anchor)
        for (int i = 0; i < n; ++i, za += dy[0], z += z_stride) {
            if constexpr (Unit && coarse_root && !mul_wide_by_halves) {
                // Rows of one run each from the anchor, by a walk of their own (unit_rows) until one is not.
                // (Not on ARMv6-M, where the pixel's emulated product then crowds its eight registers: M0+
                // bench_phong +4 %.)
                // Where the assembly walks them (rows_asm), also the rows runs() would anchor: a row of one run that
                // is not within the anchor's reach (or the chunk's first, with none) becomes the anchor's row, as
                // runs() would make it, and unit_rows' first (M3 bench_phong -4 k).
                if constexpr (asm_rows<Lit, Close>) {
                    const int c0 = spans[i][0], c1 = spans[i][1];
                    if (steps->rows && c0 < c1 && c1 - c0 <= static_cast<int>(steps->length) &&
                        (!an.set || !Model::Anchor::reaches(c0 - an.c, row + i - an.row, c1 - c0))) {
                        start_anchor(an, c0, row + i);
                    }
                }
                if (an.set) {
                    const int j = unit_rows<Spec, Lit, Close>(row, i, n, spans, za, dz, dy[0], z, z_stride, an);
                    za += static_cast<std::uint32_t>(j - i) * dy[0];
                    z += (j - i) * z_stride;
                    i = j;
                    if (i == n) break;
                }
            }
            const int c0 = spans[i][0], c1 = spans[i][1];
            if (c0 >= c1) continue;
            runs<true, Spec, true, Unit, Lit, Close, true>(frame.at(c0, row + i - band), z + c0, za + static_cast<std::uint32_t>(c0) * dz, dz, row + i, c0, c1, &an);
        }
    }
    // rows_of()'s walk of a unit triangle's rows first.. from the anchor an (set), each row's span one run (at most
    // st.length pixels) within the anchor's reach (Anchor::reaches): returns the first row it does not draw (n: all). The pixels as runs() walks
    // them (Spec: with the highlight's tests), but where every |v|² is far above the least (long runs: growth()'s
    // far), so that no pixel needs the per-pixel model.
    template <bool Spec, bool Lit, bool Close>
    [[gnu::noinline]] int unit_rows(int row, const int first, int n, const std::int32_t (*spans)[2], std::uint32_t za, const std::uint32_t dz, const std::uint32_t dzy,
                                    std::uint16_t* z, const int z_stride, const typename Model::Anchor& an) const {
        const typename Model::RunSteps& st = *steps;
        if (!st.rows) return first;
#if defined(GLINT_PHONG_ROWS_ASM)
        // Lit and close (the common unit triangle) in RGB565: the assembly's walk.
        if constexpr (Lit && Close && std::is_same_v<Format, Rgb565>) {
            std::uint8_t* const p = frame.at(0, row + first - band);
            if (st.length == Model::long_run &&
                ((reinterpret_cast<std::uintptr_t>(p) | reinterpret_cast<std::uintptr_t>(ramp) | static_cast<std::uintptr_t>(frame.stride)) & 1u) == 0)
                return rows_asm<Spec>(row, first, n, spans, za, dz, dzy, z, z_stride, an, p);
        }
#endif
        const std::uint32_t ddn = 0u - 2 * st.nn2, da = static_cast<std::uint32_t>(st.a1);
        const std::uint8_t* const entries = ramp;
        std::uint8_t* line = frame.at(0, row + first - band);
        const int stride = frame.stride;
        for (int r = first; r < n; ++r, za += dzy, z += z_stride, line += stride) {
            const int c0 = spans[r][0], c1 = spans[r][1];
            if (c0 >= c1) continue;
            const int len = c1 - c0, dx = c0 - an.c, dy = row + r - an.row;
            // (A longer span is runs()'s, in runs of st.length: each tests its first pixel, so the pixels stay
            // those of the cores without this walk.)
            if (len > static_cast<int>(st.length) || !Model::Anchor::reaches(dx, dy, len)) return r;
            typename Model::Run run;
            Model::template from_anchor<Spec>(run, an, st, dx, dy);
            std::uint32_t ne = (1u << 30) - run.nn[0], dn = 0u - (run.nn[1] + st.nn2), a = static_cast<std::uint32_t>(run.a);
            std::uint32_t zacc = za + static_cast<std::uint32_t>(c0) * dz;
            std::uint16_t* zp = z + c0;
            // (A pixel as wide as its depth: one pointer walks both, the pixel at a fixed address offset from it,
            // the frame and the depth being separate arrays.)
            constexpr bool paired = Format::bytes == sizeof(std::uint16_t);
            const std::uintptr_t off = reinterpret_cast<std::uintptr_t>(line + c0 * Format::bytes) - reinterpret_cast<std::uintptr_t>(zp);
            std::uint8_t* q = line + c0 * Format::bytes;
            [[maybe_unused]] std::uint32_t next = 0;  // Spec: the run's next pixel to be tested (run_skip)
            const auto count = static_cast<std::uint32_t>(len);
            for (std::uint32_t left = count; left != 0; --left) {
                [&]() __attribute__((always_inline)) {
                    std::uint8_t* const p = paired ? reinterpret_cast<std::uint8_t*>(reinterpret_cast<std::uintptr_t>(zp) + off) : q;
                    const auto z16 = static_cast<std::uint16_t>(zacc >> step_bits);
                    zacc += dz;
                    if (z16 >= *zp) return;
                    *zp = z16;
                    const std::uint32_t nn = (1u << 30) - ne;
                    int h = 0;
                    std::uint32_t rn = 0;
                    std::uint32_t ndl = Model::template run_ndl29<true, Lit, Close>(nn, static_cast<std::int32_t>(a), h, rn);
                    if constexpr (Spec) {
                        const std::uint32_t i = count - left;
                        if ((Lit || static_cast<std::int32_t>(a) > 0) && i >= next) {
                            ndl = Model::refine_ndl(nn, static_cast<std::int32_t>(a), h, rn);  // as runs()
                            const std::uint32_t bound = floors[entry(ndl) & floor_mask];
                            const std::uint32_t vv = run.vv[0] + i * (run.vv[1] + i * st.vv2);  // (far: no least to test)
                            if (tested<true>(p, run, st, i, vv, bound, model.below, ndl, h, rn, next)) return;
                            ndl <<= 2;
                        }
                    }
                    copy_entry<Format>(p, entries, entry29(ndl));
                }();
                ++zp;
                if constexpr (!paired) q += Format::bytes;
                ne += dn, dn += ddn, a += da;
            }
        }
        return n;
    }
    // Whether unit_rows<Spec, Lit, Close> walks by the assembly (where the frame and the ramp are aligned).
    template <bool Lit, bool Close>
#if defined(GLINT_PHONG_ROWS_ASM)
    static constexpr bool asm_rows = Lit && Close && std::is_same_v<Format, Rgb565>;
#else
    static constexpr bool asm_rows = false;
#endif
#if defined(GLINT_PHONG_ROWS_ASM)
    // unit_rows<Spec, true, true> by the assembly (detail/phong_rows_asm.hpp): its block from the anchor, rows
    // first.. (line: row first's pixel of column 0); returns the first row it did not draw.
    template <bool Spec>
    int rows_asm(int row, int first, int n, const std::int32_t (*spans)[2], std::uint32_t za, std::uint32_t dz, std::uint32_t dzy,
                 std::uint16_t* z, int z_stride, const typename Model::Anchor& an, std::uint8_t* line) const {
        const typename Model::RunSteps& st = *steps;
        std::conditional_t<Spec, detail::PhongViewRows, detail::PhongFreeRows> job;
        const int dy = row + first - an.row;
        const auto y = static_cast<std::uint32_t>(dy);
        job.spans = spans[first];
        job.dy = dy;
        job.spans_end = spans[n];
        job.dx0 = -an.c;
        job.z_stride = 2 * static_cast<std::uint32_t>(z_stride);
        job.pixel_stride = static_cast<std::uint32_t>(frame.stride);
        job.zA = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(z)) - y * job.z_stride;
        job.pA = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(line)) - y * job.pixel_stride;
        job.zaA = za - y * dzy;
        job.dzy = dzy;
        job.nn0 = an.at.nn[0];
        job.nny = an.nny;
        job.nn_yy = st.nn_yy;
        job.nn1 = an.at.nn[1];
        job.nn_xy = st.nn_xy;
        job.a = static_cast<std::uint32_t>(an.at.a);
        job.a_y = static_cast<std::uint32_t>(st.a_y);
        job.nn2 = st.nn2;
        job.dz = dz;
        job.ddn = 2 * st.nn2;
        job.da = static_cast<std::uint32_t>(st.a1);
        job.ramp = reinterpret_cast<const std::uint16_t*>(ramp);
        if constexpr (Spec) {
            auto w = [](std::int32_t x) { return static_cast<std::uint32_t>(x); };
            job.vv0a = an.at.vv[0];
            job.vvy = an.vvy;
            job.vv_yy = st.vv_yy;
            job.vv1a = an.at.vv[1];
            job.vv_xy = st.vv_xy;
            job.nv0a = w(an.at.nv[0]);
            job.nvy = w(an.nvy);
            job.nv_yy = w(st.nv_yy);
            job.nv1a = w(an.at.nv[1]);
            job.nv_xy = w(st.nv_xy);
            job.lva = w(an.at.lv);
            job.lv_y = w(st.lv_y);
            job.vv2 = st.vv2;
            job.nv2 = w(st.nv2);
            job.lv1 = w(st.lv1);
            job.floors = floors;
            job.floor_mask = floor_mask;
            job.below = model.below;
            job.r0_margin = model.r0_margin;
            job.lip = st.lip;
            job.fine_seed = fine_rsqrt_seed.v;
            job.seed = rsqrt_seed.v;
            job.power = model.shininess;
            job.half = model.shininess->shift == 0 ? 0u : 1u << (model.shininess->shift - 1);
            for (std::size_t c = 0; c < 3; ++c) {
                job.ambient[c] = model.ambient[c];
                job.kd_ks[c][0] = model.term[0].kd[c];
                job.kd_ks[c][1] = model.term[0].ks[c];
            }
            detail::phong_view_rows_rgb565_asm(&job);
        } else {
            detail::phong_free_rows_rgb565_asm(&job);
        }
        return static_cast<int>(job.spans - spans[0]) / 2;
    }
#endif
    // Runs of pixels: each pixel's N·L, |n|² and n·L stepped by differences here (the same values as at()'s,
    // modulo 2^32); a pixel without a highlight takes its ramp entry (Ramp) or the diffuse colour, one that
    // may show one (Spec: the runs have the view's polynomials, DirectionalPhong::may_show, evaluated only at
    // the lit pixels tested: every one from the run's first on, except the run_skip() pixels that a failed
    // test rules out) the model's colour, one whose vectors are too short for the run's units pixel_run's (without
    // Spec only for a short |n|², where at() reads nothing of the view: the model then gives the diffuse
    // colour, highlight_free having passed the triangle).
    // A pixel read from a ramp whose entries are 2^-10 wide or wider (RGB565's) takes N·L from the coarse
    // root (within 2^-17: a 128th of an entry), refined where its highlight is tested; a finer ramp's
    // entries would come out different too often (test_regression: accuracy against the judge). In a
    // triangle whose normals stay near unit length (RunSteps::unit) that root comes from a series (Unit).
    static constexpr bool coarse_root = ramp_bits<Format> <= 10;
    // The shorter series (RunSteps::close) for one light at most (its walks are code the many-light images
    // carry for nothing).
    static constexpr bool close_series = coarse_root && MaxLights == 1;
    // Rows: rows_of()'s, whose runs may start from the chunk's anchor (an) where the triangle's steps allow
    // (RunSteps::rows) and the run's pixels are near enough to it (DirectionalPhong::Anchor).
    template <bool Test, bool Spec, bool Ramp, bool Unit = false, bool Lit = false, bool Close = false, bool Rows = false>
    [[gnu::always_inline]] void runs(std::uint8_t* p, [[maybe_unused]] std::uint16_t* z, [[maybe_unused]] std::uint32_t zacc,
                                          [[maybe_unused]] const std::uint32_t dz, int row, int c0, int c1,
                                          [[maybe_unused]] typename Model::Anchor* an = nullptr) const {
        const std::uint8_t* const entries = ramp;
        [[maybe_unused]] const std::uint32_t below = model.below;
        constexpr bool coarse = Ramp && coarse_root;
        // The second differences and the linear steps: the triangle's.
        const typename Model::RunSteps& st = *steps;
        // Unit: |n|² kept as e = 2^30 - |n|² (the series' variable: one subtraction fewer per pixel), stepped
        // by the negated differences.
        const std::uint32_t ddn = Unit ? 0u - 2 * st.nn2 : 2 * st.nn2, da = static_cast<std::uint32_t>(st.a1);
        const int most = static_cast<int>(st.length);
        // One run from column c, len pixels (at most `most`).
        auto run_at = [&](const int c, const int len) __attribute__((always_inline)) {
            typename Model::Run run;
            if constexpr (Rows) {
                // Every pixel of the run within a long run's reach of the anchor (dy >= 0: the rows go down).
                bool started = false;
                if (!st.rows) {
                    start_run(run, c, row);
                    started = true;
                } else if (an->set) {  // (an's pixel read only once set)
                    const int dx = c - an->c, dy = row - an->row;
                    started = Model::Anchor::reaches(dx, dy, len);
                    if (started) Model::template from_anchor<Spec>(run, *an, st, dx, dy);
                }
                if (!started) {
                    start_anchor(*an, c, row);
                    run = an->at;
                }
            } else {
                start_run(run, c, row);
            }
            std::uint32_t ne = Unit ? (1u << 30) - run.nn[0] : run.nn[0], dn = Unit ? 0u - (run.nn[1] + st.nn2) : run.nn[1] + st.nn2;
            std::uint32_t a = static_cast<std::uint32_t>(run.a);
            [[maybe_unused]] std::uint32_t next = 0;  // Spec: the run's next pixel to be tested (run_skip)
            const auto count = static_cast<std::uint32_t>(len);
            for (std::uint32_t left = count; left != 0; --left, p += Format::bytes) {
                [&]() __attribute__((always_inline)) {
                    const std::uint32_t i = count - left;  // (counting down: no bound to hold for the compare)
                    const std::uint32_t nn = Unit ? (1u << 30) - ne : ne;
                    if constexpr (Test) {
                        const auto z16 = static_cast<std::uint16_t>(zacc >> step_bits);
                        zacc += dz;
                        const bool behind = z16 >= *z;
                        if (!behind) *z = z16;
                        ++z;
                        if (behind) return;
                    }
                    // (Near unit length every |n|² is far above the least: no test.)
                    if (!Unit && nn < Model::least_nn) return pixel_run(p, run, i, c, row);
                    int h = 0;
                    std::uint32_t rn = 0;
                    // N·L: coarse with 29 fraction bits (the entry's alone), else 27 (run_ndl).
                    std::uint32_t ndl = coarse ? Model::template run_ndl29<Unit, Lit, Close>(nn, static_cast<std::int32_t>(a), h, rn)
                                               : Model::run_ndl(nn, static_cast<std::int32_t>(a), h, rn);
                    if constexpr (Spec) {
                        if ((Lit || static_cast<std::int32_t>(a) > 0) && i >= next) {
                            if constexpr (coarse) ndl = Model::refine_ndl(nn, static_cast<std::int32_t>(a), h, rn);  // the test's and the highlight's: fine, 27 bits
                            // The bound: the floor of the pixel's entry (HighlightFloors), else the model's.
                            std::uint32_t bound = below;
                            if constexpr (Ramp) bound = floors[entry(ndl) & floor_mask];
                            // The view's values at i (at()'s Horner forms), only where the pixel is tested.
                            const std::uint32_t vv = run.vv[0] + i * (run.vv[1] + i * st.vv2);
                            if (vv < (Model::least_nn << 2)) return pixel_run(p, run, i, c, row);
                            if (tested<Ramp>(p, run, st, i, vv, bound, below, ndl, h, rn, next)) return;
                            if constexpr (coarse) ndl <<= 2;  // (exact: the entry as from 29 bits)
                        }
                    }
                    if constexpr (Ramp) copy_entry<Format>(p, entries, coarse ? entry29(ndl) : entry(ndl));
                    else diffuse(p, ndl);
                }();
                ne += dn, dn += ddn, a += da;
            }
        };
        // (A chunk's row is mostly one run: walked apart, its pointers and depth are not carried past it.)
        if constexpr (Rows) {
            if (c1 - c0 <= most) return run_at(c0, c1 - c0);
        }
        for (int c = c0; c < c1;) {
            const int len = c1 - c > most ? most : c1 - c;
            run_at(c, len);
            c += len;
        }
    }
    // The highlight's test at a run's lit pixel i (runs(), unit_rows()), from its |v|² (vv), the bound of its entry
    // (or the model's below) and run_ndl's results: true where highlight() stored the pixel's colour; else the pixel
    // is its diffuse colour, and `next` (the run's next pixel to test) is past the pixels a failed test rules out.
    template <bool Ramp>
    [[gnu::always_inline]] bool tested(std::uint8_t* p, const typename Model::Run& run, const typename Model::RunSteps& st, std::uint32_t i, std::uint32_t vv,
                                       std::uint32_t bound, std::uint32_t below, std::uint32_t ndl, int h, std::uint32_t rn, std::uint32_t& next) const {
        const auto nv = static_cast<std::int32_t>(static_cast<std::uint32_t>(run.nv[0]) +
                                                  i * (static_cast<std::uint32_t>(run.nv[1]) + i * static_cast<std::uint32_t>(st.nv2)));
        const auto lv = static_cast<std::int32_t>(static_cast<std::uint32_t>(run.lv) + i * static_cast<std::uint32_t>(st.lv1));
        std::int32_t sv = 0;
        next = i + 1;
        if (Model::may_show(bound, ndl, h, rn, nv, vv, lv, sv)) {
            if (highlight(p, ndl, sv, vv)) return true;
        } else if (!Ramp || bound == below || !Model::may_show_from(below, sv, vv)) {
            // (Not where only the entry's floor failed: skip() would give 0 there, after its root, which costs
            // more than this test: M0+ bench_phong +0.29 M without it.)
            next += skip(sv, vv);
        }
        return false;
    }
    // (Functions of their own: span()'s walk of the exact planes keeps its registers.)
    template <bool Test>
    [[gnu::noinline]] void runs_with_ramp(std::uint8_t* p, std::uint16_t* z, std::uint32_t zacc, std::uint32_t dz, int row, int c0, int c1) const {
        by_steps([&]<bool Spec, bool Unit, bool Lit, bool Close>() { runs<Test, Spec, true, Unit, Lit, Close>(p, z, zacc, dz, row, c0, c1); });
    }
    template <bool Test>
    [[gnu::noinline]] void runs_without_ramp(std::uint8_t* p, std::uint16_t* z, std::uint32_t zacc, std::uint32_t dz, int row, int c0, int c1) const {
        if (steps->view) runs<Test, true, false>(p, z, zacc, dz, row, c0, c1);
        else runs<Test, false, false>(p, z, zacc, dz, row, c0, c1);
    }
    // (Functions of their own: the run's walk keeps its registers.)
    // The pixel's colour with its highlight, where the power table gives one (else false: nothing stored).
    [[gnu::noinline]] constexpr bool highlight(std::uint8_t* p, std::uint32_t ndl, std::int32_t sv, std::uint32_t vv) const {
        const std::uint32_t x_n = model.run_power(sv, vv);
        if (x_n == 0) return false;
        Format::store(p, model.run_colour(ndl, x_n));
        return true;
    }
    [[gnu::noinline]] constexpr std::uint32_t skip(std::int32_t sv, std::uint32_t vv) const { return model.run_skip(*steps, sv, vv); }
    [[gnu::noinline]] constexpr void diffuse(std::uint8_t* p, std::uint32_t ndl) const { Format::store(p, model.run_colour(ndl, 0)); }
    // A function of its own: the model needs every register, the span's walk keeps its own. (Flattened: on
    // ARMv6-M GCC otherwise calls the emulated 64-bit product out of line here, M0+ edges_phong +0.8 %.)
    [[gnu::noinline, gnu::flatten]] constexpr void pixel(std::uint8_t* p, const std::int32_t (&n)[3], const std::int32_t (&q)[3]) const {
        Format::store(p, model(n, q));
    }
    // The ramp entry of N·L (27 fraction bits): that of the stepped u1_15 value (ndl · 4, with half a unit),
    // ((ndl << 2) + 2^(step_bits - 1)) >> ramp_shift, with the shift by two taken out (one instruction less
    // per pixel). Coarse N·L (run_ndl) may exceed 1 by up to 2^11 units; below 1 + 2^-10 - 2^-16 it still
    // rounds to the last entry at most.
    static constexpr std::uint32_t entry(std::uint32_t ndl) { return (ndl + (1u << (step_bits - 3))) >> (ramp_shift<Format> - 2); }
    // The same entry from N·L with 29 fraction bits (run_ndl29): the two bits more round the same way, as
    // they add less than one to a numerator that is then divided by 2^(ramp_shift - 2), a whole number.
    static constexpr std::uint32_t entry29(std::uint32_t ndl) { return (ndl + (1u << (step_bits - 1))) >> ramp_shift<Format>; }
    // A run's start: inlined into the walk where 64-bit products are an instruction each (Cortex-M3: M3
    // bench_phong -24 k), a call of its own where they are emulated (ARMv6-M: there inlined, +0.3 M).
    [[gnu::always_inline]] constexpr void start_run(typename Model::Run& run, int c, int row) const {
        if constexpr (mul_wide_by_halves) start_run_call(run, c, row);
        else start_run_here(run, c, row);
    }
    [[gnu::noinline]] constexpr void start_run_call(typename Model::Run& run, int c, int row) const { start_run_here(run, c, row); }
    // start_run() with the run made the anchor (once or so per chunk: a call of its own).
    [[gnu::noinline]] constexpr void start_anchor(typename Model::Anchor& an, int c, int row) const {
        std::int32_t n[3], q[3] = {};
        run_vectors(c, row, n, q);
        model.start_anchor(an, *steps, n, q, c, row);
    }
    [[gnu::always_inline]] constexpr void start_run_here(typename Model::Run& run, int c, int row) const {
        std::int32_t n[3], q[3] = {};
        run_vectors(c, row, n, q);
        model.start_run(run, *steps, n, q);
    }
    // A run's first pixel's normal and position (the position only for the view's polynomials; else left).
    [[gnu::always_inline]] constexpr void run_vectors(int c, int row, std::int32_t (&n)[3], std::int32_t (&q)[3]) const {
        planes.template near<0>(c, row, n);
        if (steps->view) planes.template near<3>(c, row, q);
    }
    // Pixel i of the run from column c by the model (DirectionalPhong::at, or operator() where the run's units
    // are too coarse for it, from the planes' 32-bit values: a run's planes may have no exact ones).
    [[gnu::noinline]] constexpr void pixel_run(std::uint8_t* p, const typename Model::Run& run, std::uint32_t i, int c, int row) const {
        Rgb<u1_15> colour;
        if (!model.at(run, i, colour)) {
            std::int32_t n[3], q[3];
            planes.template near<0>(c + static_cast<int>(i), row, n);
            planes.template near<3>(c + static_cast<int>(i), row, q);
            colour = model(n, q);
        }
        Format::store(p, colour);
    }
    constexpr void operator()(const BasicFragment<0>&) const {}  // never called: span() walks every span
};

template <typename T>
constexpr T blend_fixed(const q2_30 (&w)[3], T a, T b, T c) {
    return T::from_raw(saturate<typename T::rep>(blend(w, a.raw, b.raw, c.raw)));
}

constexpr Rgb<u1_15> blend_colour(const q2_30 (&w)[3], const Corner (&c)[3]) {
    Rgb<u1_15> r;
    for (std::size_t k = 0; k < 3; ++k) r[k] = blend_fixed(w, c[0].colour[k], c[1].colour[k], c[2].colour[k]);
    return r;
}

// Normal and position only (what Phong shading interpolates).
constexpr Corner blend_geometry(const q2_30 (&w)[3], const Corner (&c)[3]) {
    Corner r;
    r.normal = {blend_fixed(w, c[0].normal.x, c[1].normal.x, c[2].normal.x), blend_fixed(w, c[0].normal.y, c[1].normal.y, c[2].normal.y),
                blend_fixed(w, c[0].normal.z, c[1].normal.z, c[2].normal.z)};
    r.position = {blend_fixed(w, c[0].position.x, c[1].position.x, c[2].position.x),
                  blend_fixed(w, c[0].position.y, c[1].position.y, c[2].position.y),
                  blend_fixed(w, c[0].position.z, c[1].position.z, c[2].position.z)};
    return r;
}

constexpr Corner blend_corner(const q2_30 (&w)[3], const Corner (&c)[3]) {
    Corner r = blend_geometry(w, c);
    r.colour = blend_colour(w, c);
    return r;
}

}  // namespace detail

// The geometry stage for one mesh: culls back faces (from the mesh: geometry.hpp), transforms the vertices of
// the others into view space (scratch, each vertex once), clips to the view volume and snaps to the screen.
// For each resulting screen triangle calls fn(source_triangle, face_normal, clip, screen), where clip[k]
// carries vertex k's weights of the source triangle's corners and its w, and face_normal is the unit normal
// of the triangle's plane (zero unless need_face_normal). A triangle cut by clipping yields several screen
// triangles, one after the other. Only triangles reaching rows [row_begin, row_end) are handed on (a band);
// vertices_ready: scratch already holds this frame's vertices; bands (optional, one per triangle): noted
// when the vertices are computed, read when they are ready (see TriangleBands). given_eye: the object-space
// eye (object_eye(model_view, proj.perspective)); null, it is derived here, as the face planes of a mesh
// without face normals are (unless !F.derive_culling: then nothing is culled). The reference renderer walks
// the same triangles, so both cover the same pixels.
// (Bands: TriangleBands*, or std::nullptr_t when not given: then the code for them is not compiled in.)
template <Features F = all_features, typename Fn, typename Bands = std::nullptr_t>
constexpr void for_each_screen_triangle(const MeshView& mesh, const Affine& model_view, const Projection& proj, bool cull_backfaces,
                                        bool need_face_normal, int width, int height, VertexScratch* scratch, Fn&& fn,
                                        bool vertices_ready = false, int row_begin = 0, int row_end = 1 << 20, Bands bands = nullptr,
                                        const ObjectEye* given_eye = nullptr, const FaceCluster* clusters = nullptr) {
    constexpr bool with_bands = std::is_same_v<Bands, TriangleBands*>;
    static_assert(with_bands || std::is_same_v<Bands, std::nullptr_t>, "for_each_screen_triangle: bands is a TriangleBands*");
    const ObjectEye* eye = given_eye;
    [[maybe_unused]] ObjectEye derived;  // (unused unless derived: dropped)
    if constexpr (F.derive_culling) {
        if (cull_backfaces && eye == nullptr) {
            derived = object_eye(model_view, proj.perspective);
            eye = &derived;
        }
    }
    const bool cull = cull_backfaces && eye != nullptr;
    // A mesh without face normals: each one formed from the corners as MeshView::face_normals holds it
    // (detail::face_normal), so such a mesh culls exactly the faces it would with them.
    auto faces_by_corners = [eye](const Vec3<q16_16>& p0, const Vec3<q16_16>& p1, const Vec3<q16_16>& p2) __attribute__((noinline)) {  // (rare: a call)
        const Vec3<q2_30> n = detail::face_normal(p0, p1, p2);
        return eye->faces(n.x.raw, n.y.raw, n.z.raw, p0);
    };
    // View space, and for a vertex inside the view volume its screen position (the depth later, for drawn
    // triangles only).
    auto transform = [&](VertexScratch& s, const Vec3<q16_16>& p) __attribute__((always_inline)) {
        s.position = apply(model_view, p);
        const ClipPoint c = clip_point(proj, s.position);
        const bool inside = in_view_volume(proj, c);
        s.flags = VertexScratch::transformed | (inside ? VertexScratch::inside : 0);
        if (inside) s.screen = to_screen<false>(proj, c, width, height);
    };
    // Vertices are transformed when a triangle that is drawn first needs them, none of a back face's alone (the
    // later bands of a frame find them in scratch); where size comes first, all of them here (the same values,
    // in less code).
    constexpr bool lazy = !detail::optimise_size;
    for (std::uint32_t i = 0; i < mesh.vertex_count && !vertices_ready; ++i) {
        if constexpr (lazy) scratch[i].flags = 0;
        else transform(scratch[i], mesh.positions[i]);
    }
    // Wholly above or below the rows being drawn (a band): nothing more to do with that triangle.
    const std::int32_t lo = 16 * row_begin - 8, hi = 16 * row_end + 8;
    auto outside_rows = [lo, hi](std::int32_t y0, std::int32_t y1, std::int32_t y2) {
        return (y0 >= hi && y1 >= hi && y2 >= hi) || (y0 < lo && y1 < lo && y2 < lo);
    };
    // An unclipped triangle's vertices are its corners: identity weights, set once (only w changes).
    ClipVertex unclipped[3];
    for (int k = 0; k < 3; ++k) unclipped[k].b[k] = q2_30::one();
    auto group = [](int r) { return r < 0 ? 0 : (r >> 4 > 255 ? 255 : r >> 4); };
    const int band_first = group(row_begin), band_last = group(row_end - 1);
    bool read_bands = false, note_bands = false;
    if constexpr (with_bands) {
        read_bands = bands != nullptr && vertices_ready;
        note_bands = bands != nullptr && !vertices_ready;
    }
    // Clusters of faces turned away skipped whole (face_clusters.hpp): the same faces drawn. (Not where the
    // bands are read: the first band noted every culled face.)
    [[maybe_unused]] const bool by_clusters = F.cluster_culling && cull && clusters != nullptr && mesh.face_normals != nullptr && !read_bands;
    [[maybe_unused]] const ClusterEye cluster_eye = by_clusters ? ClusterEye(*eye) : ClusterEye();
    [[maybe_unused]] std::uint32_t next_cluster = by_clusters ? 0 : mesh.triangle_count;  // the next cluster's first triangle
    for (std::uint32_t t = 0; t < mesh.triangle_count; ++t) {
        if constexpr (with_bands) {
            if (read_bands) {  // to the next triangle in the band (a loop of its own: its few values in registers)
                while (t < mesh.triangle_count && (bands[t].first > band_last || bands[t].last < band_first)) ++t;
                if (t == mesh.triangle_count) break;
            }
        }
        if constexpr (F.cluster_culling) {
            if (t == next_cluster) {
                const std::uint32_t end = mesh.triangle_count - t < cluster_triangles ? mesh.triangle_count : t + cluster_triangles;
                next_cluster = end;
                if (cluster_eye.turned_away(clusters[t / cluster_triangles])) {
                    if constexpr (with_bands) {
                        if (note_bands)
                            for (std::uint32_t u = t; u < end; ++u) bands[u] = {255, 0};  // in no band
                    }
                    t = end - 1;
                    continue;
                }
            }
        }
        const std::uint16_t* const idx = &mesh.index[3 * t];
        if (cull) {
            const Vec3<q16_16>& p0 = mesh.positions[idx[0]];
            bool front = true;  // (without face normals or the code to form them: drawn)
            if (mesh.face_normals != nullptr) {
                const Vec3<q2_30>& n = mesh.face_normals[t];
                front = eye->faces(n.x.raw, n.y.raw, n.z.raw, p0);
            } else if constexpr (F.derive_culling) {
                front = faces_by_corners(p0, mesh.positions[idx[1]], mesh.positions[idx[2]]);
            }
            if (!front) {
                if constexpr (with_bands) {
                    if (note_bands) bands[t] = {255, 0};  // in no band
                }
                continue;
            }
        }
        VertexScratch* v[3];
        for (int k = 0; k < 3; ++k) {
            VertexScratch& s = scratch[idx[k]];
            if constexpr (lazy) {
                if (s.flags == 0) transform(s, mesh.positions[idx[k]]);
            }
            v[k] = &s;
        }
        const Vec3<q16_16>&p0 = v[0]->position, &p1 = v[1]->position, &p2 = v[2]->position;
        const bool inside = (v[0]->flags & v[1]->flags & v[2]->flags & VertexScratch::inside) != 0;  // the common case: no clipping
        if constexpr (with_bands) {
            if (note_bands) {
                // The rows its pixel centres can reach, a row wider on each side (outside_rows keeps no more); a
                // triangle to be clipped: every group.
                TriangleBands b{};
                if (inside) {
                    const std::int32_t y0 = v[0]->screen.y, y1 = v[1]->screen.y, y2 = v[2]->screen.y;
                    b = {static_cast<std::uint8_t>(group((detail::min3(y0, y1, y2) >> 4) - 1)),
                         static_cast<std::uint8_t>(group((detail::max3(y0, y1, y2) >> 4) + 1))};
                }
                bands[t] = b;
            }
        }
        // Wholly above or below the rows drawn (a band): skipped here, before the triangle's setup; the
        // rasterizer would draw none of its rows either (so not compiled where size comes first, without bands).
        if constexpr (with_bands || !detail::optimise_size) {
            if (inside && outside_rows(v[0]->screen.y, v[1]->screen.y, v[2]->screen.y)) continue;
        }
        if constexpr (!F.clipping) {
            if (!inside) continue;  // cannot happen in a scene baked without clipping
        }
        Vec3<q2_30> face{};
        if (need_face_normal) {
            const detail::TriangleCross cross = detail::triangle_cross(p0, p1, p2);
            if (cross.x == 0 && cross.y == 0 && cross.z == 0) continue;  // degenerate
            face = detail::normalize_raw<q2_30, false>(cross.x, cross.y, cross.z, 0).direction;
        }
        if (inside) {
            if constexpr (F.depth_test) {
                for (VertexScratch* s : v) {
                    if ((s->flags & VertexScratch::has_depth) == 0) {
                        s->screen.z = screen_depth(proj, view_depth(s->position));
                        s->flags |= VertexScratch::has_depth;
                    }
                }
            }
            const ClipVertex* clip[3] = {&unclipped[0], &unclipped[1], &unclipped[2]};
            const ScreenVertex sv[3] = {v[0]->screen, v[1]->screen, v[2]->screen};
            if constexpr (F.perspective_correct) {  // only the perspective correction reads w
                for (int k = 0; k < 3; ++k) unclipped[k].w = clip_w(proj, v[k]->position);
            }
            fn(t, face, clip, sv);
            continue;
        }
        const ClipVertex cv[3] = {to_clip(proj, p0, 0), to_clip(proj, p1, 1), to_clip(proj, p2, 2)};
        ClipVertex poly[9];
        const int n = clip_triangle(proj, cv, poly);
        for (int f = 1; f + 1 < n; ++f) {
            const ClipVertex* clip[3] = {&poly[0], &poly[f], &poly[f + 1]};
            ScreenVertex sv[3];
            for (int k = 0; k < 3; ++k) sv[k] = to_screen<F.depth_test>(proj, *clip[k], width, height);
            if (!outside_rows(sv[0].y, sv[1].y, sv[2].y)) fn(t, face, clip, sv);
        }
    }
}

// Perspective-correct weights from screen-space ones: λ_k / w_k renormalised (inv_w_k ∝ 1/w_k, q2_30). One
// division per pixel (a reciprocal of the sum), then products: q_k <= sum, so q_k · 2^60 / sum <= 2^60.
constexpr void correct_perspective(q2_30 (&l)[3], const std::int64_t (&inv_w)[3]) {
    std::int64_t q[3], sum = 0;
    for (int k = 0; k < 3; ++k) sum += q[k] = detail::round_shift(std::int64_t{l[k].raw} * inv_w[k], 30);
    if (sum <= 0) return;
    const std::int64_t recip = (std::int64_t{1} << 60) / sum;
    for (int k = 0; k < 3; ++k) l[k] = q2_30::from_raw(static_cast<std::int32_t>(detail::round_shift(q[k] * recip, 30)));
}

// Draws one object. F: the features compiled in (features.hpp); Format and MaxLights are deduced.
//   vertices_ready: scratch already holds this object's vertices for this frame (from drawing an earlier band
//                   of it): the per-vertex work is not done again.
//   triangle_bands: optional, one per mesh triangle: lets the later bands of a frame skip the triangles outside
//                   them (see TriangleBands).
//                   (Bands: TriangleBands*, or std::nullptr_t: then none of that code is compiled in.)
template <Features F = all_features, typename Format, int MaxLights, typename Bands = std::nullptr_t>
constexpr void render(const RenderObject& obj, const Projection& proj, const LightSet<MaxLights>& lights,
                      const RenderTarget<Format>& target, VertexScratch* scratch, bool vertices_ready = false,
                      Bands triangle_bands = nullptr) {
    static_assert(F.flat || F.gouraud || F.phong, "render: at least one shading algorithm must be compiled in");
    if ((obj.shading == Shading::flat && !F.flat) || (obj.shading == Shading::gouraud && !F.gouraud) ||
        (obj.shading == Shading::phong && !F.phong))
        return;  // not compiled in: not drawn
    const MeshView& mesh = obj.mesh;
    const Material& mat = *obj.material;
    const Vec3<q16_16> eye{};
    std::uint16_t* const depth = F.depth_test ? target.depth : nullptr;
    std::uint32_t shaded = 0xFFFFFFFFu;  // the source triangle whose corners are in `corner`
    detail::Corner corner[3];
    Rgb<u1_15> flat_colour{};
    // With one normal per vertex, Gouraud evaluates the model once per vertex (not per corner).
    const bool per_vertex = obj.shading == Shading::gouraud && mesh.has_normals() && mesh.normal_index == nullptr;
    // Gouraud through the object's colour ramp (ramp.hpp): the vertices' intensity t, as a grey colour, from
    // the model with a white light of unit intensity and a white diffuse material without ambient.
    constexpr bool ramps = F.gouraud_ramp && F.gouraud;
    const bool ramp = ramps && obj.ramp != nullptr && obj.shading == Shading::gouraud && ramp_applies(mat, lights) &&
                      !(F.perspective_correct && obj.perspective_correct && proj.perspective);
    struct Unit {
        LightSet<MaxLights> lights{};
        Material material{};
    };
    struct NoUnit {};
    std::conditional_t<ramps, Unit, NoUnit> unit_lit;
    const Material* gouraud_material = &mat;
    const LightSet<MaxLights>* gouraud_lights = &lights;
    if constexpr (ramps) {
        if (ramp) {
            unit_lit.lights.count = 1;
            unit_lit.lights.light[0] = lights.light[0];
            unit_lit.lights.light[0].intensity = {u5_11::one(), u5_11::one(), u5_11::one()};
            unit_lit.material.kd = {u1_15::one(), u1_15::one(), u1_15::one()};
            gouraud_material = &unit_lit.material;
            gouraud_lights = &unit_lit.lights;
        }
    }
    // The normal of a triangle's plane (flat shading, and meshes without normals): the mesh's face normal
    // when it has them (one product by the normal matrix), else formed from the view-space positions (a
    // cross product and a 64-bit normalisation, by for_each_screen_triangle). Without normalize_normals the
    // baker gives every mesh drawn flat its face normals, and the second way is not compiled in (a mesh
    // drawn flat without them would then be lit by the ambient term alone).
    const bool need_face = F.normalize_normals && (obj.shading == Shading::flat || !mesh.has_normals()) && mesh.face_normals == nullptr;
    auto face_of = [&](std::uint32_t t, const Vec3<q2_30>& computed) {
        return mesh.face_normals != nullptr ? apply<F.normalize_normals>(obj.normal_matrix, mesh.face_normals[t]) : computed;
    };
    // Normals the renderer transformed (or formed) are unit already, as illuminate() would check (is_unit);
    // without normalize_normals it need not (the baker checked).
    constexpr bool unit = !F.normalize_normals;
    // Whether every light is directional (always, when no positional light is compiled in): Phong shading
    // then evaluates the model by detail::DirectionalPhong.
    bool directional = true;
    if constexpr (F.point_lights || F.spot_lights) {
        for (int i = 0; i < lights.count && i < MaxLights; ++i) directional = directional && lights.light[static_cast<unsigned>(i)].type == LightType::directional;
    }
    // A Blinn-Phong highlight needs the half vector's root per pixel: the general path (unless Blinn-Phong is not
    // compiled in, when it adds nothing).
    const bool fast_specular = !mat.has_specular() || mat.model == SpecularModel::phong || !F.blinn_specular;
    // Phong under one directional light: the pixels without a highlight from the object's ramp, if given.
    const bool phong_ramp = F.phong_ramp && obj.ramp != nullptr && obj.shading == Shading::phong && phong_ramp_applies(mat, lights);
    // Phong under directional lights where the pose is rigid (transform.hpp, object_space): shaded in object
    // space, every angle the model reads being the same there. The mesh's normals are taken as they are (not
    // multiplied by the normal matrix at every corner: on Cortex-M3 some 100 instructions each), the lights'
    // directions brought into object space once, and the positions taken relative to the object-space eye,
    // so that the eye stays the origin as in view space.
    constexpr bool object_phong = F.phong && F.phong_directional;
    ObjectSpace pose{};
    struct NoLights {};
    std::conditional_t<object_phong, LightSet<MaxLights>, NoLights> object_lights{};
    const LightSet<MaxLights>* shading_lights = &lights;  // the model's: view space, or object space (pose.rigid)
    if constexpr (object_phong) {
        if (obj.shading == Shading::phong && directional && fast_specular && mesh.has_normals() &&
            !(F.perspective_correct && obj.perspective_correct && proj.perspective))
            pose = object_space(obj.model_view, obj.normal_matrix);
        if (pose.rigid) {
            object_lights = lights;
            for (int i = 0; i < lights.count && i < MaxLights; ++i) {
                Light& light = object_lights.light[static_cast<unsigned>(i)];
                light.direction = to_object(obj.normal_matrix, light.direction);
            }
            shading_lights = &object_lights;
        }
    }
    struct NoModel {
        constexpr NoModel(const Material&, const LightSet<MaxLights>&, bool) {}
    };
    using Model = std::conditional_t<F.phong && F.phong_directional, detail::DirectionalPhong<MaxLights>, NoModel>;
    const Model model(mat, *shading_lights, F.phong_specular && mat.model == SpecularModel::phong);
    for_each_screen_triangle<F>(mesh, obj.model_view, proj, obj.cull_backfaces, need_face, target.frame.width, target.full_height(), scratch,
                             [&](std::uint32_t t, const Vec3<q2_30>& face, const ClipVertex* const (&clip)[3], const ScreenVertex (&sv)[3]) {
        const RasterWindow window{target.frame.width, target.row_begin, target.row_begin + target.frame.height};
        const int band = target.row_begin;
        if constexpr (F.flat) {
            if (obj.shading == Shading::flat) {
                if (!F.clipping || t != shaded) {  // the model once per source triangle, at its centroid (without
                                                    // clipping, each is one screen triangle: nothing kept across them)
                    shaded = t;
                    // Only positional lights and highlights look at the point (the 64-bit divisions are
                    // library calls, which the compiler would not drop).
                    Vec3<q16_16> centroid{};
                    if constexpr (F.point_lights || F.spot_lights || F.specular()) {
                        const Vec3<q16_16>&p0 = scratch[mesh.index[3 * t]].position, &p1 = scratch[mesh.index[3 * t + 1]].position,
                                           &p2 = scratch[mesh.index[3 * t + 2]].position;
                        auto mean = [](q16_16 a, q16_16 b, q16_16 c) {
                            return q16_16::from_raw(static_cast<std::int32_t>((std::int64_t{a.raw} + b.raw + c.raw) / 3));
                        };
                        centroid = {mean(p0.x, p1.x, p2.x), mean(p0.y, p1.y, p2.y), mean(p0.z, p1.z, p2.z)};
                    }
                    flat_colour = illuminate<F, unit>(SurfacePoint<q2_30>{centroid, face_of(t, face)}, eye, mat, lights);
                }
                // One colour: its stored bytes once per triangle, copied per pixel.
                struct Pixel {
                    std::uint8_t b[Format::bytes];
                } px{};
                Format::store(px.b, flat_colour);
                if constexpr (F.depth_test && detail::flat_as_ramp) {
                    // Behind the depth test as a ramp of one entry (an intensity of 0 everywhere): the ramp's
                    // walk of whole rows (RampSpans), not a call per pixel.
                    constexpr std::int32_t none[1][3] = {{0, 0, 0}};
                    rasterize<1, false, F.wide_triangles, true>(sv, none, window, depth, detail::RampSpans<Format, true, true>{target.frame, band, px.b});
                } else {
                    rasterize<0, false, F.wide_triangles, F.depth_test>(sv, nullptr, window, depth, [frame = target.frame, band, px](const Fragment& fr) {
                        std::uint8_t* p = frame.at(fr.x, fr.y - band);
                        for (std::size_t i = 0; i < sizeof px.b; ++i) p[i] = px.b[i];
                    });
                }
                return;
            }
        }
        if constexpr (F.gouraud || F.phong) {
            if (!F.clipping || t != shaded) {  // shading inputs at the source triangle's corners, once per source triangle
                shaded = t;
                if (F.gouraud && per_vertex) {
                    // The model at each vertex once per frame, when a triangle drawn first needs it: vertices of
                    // culled triangles only are never lit.
                    for (std::uint32_t k = 0; k < 3; ++k) {
                        const std::uint32_t i = mesh.index[3 * t + k];
                        VertexScratch& vs = scratch[i];
                        if ((vs.flags & VertexScratch::lit) == 0) {
                            vs.colour = illuminate<F, unit>(SurfacePoint<q2_30>{vs.position, apply<F.normalize_normals>(obj.normal_matrix, mesh.normals[i])},
                                                            eye, *gouraud_material, *gouraud_lights);
                            vs.flags |= VertexScratch::lit;
                        }
                        corner[k].colour = vs.colour;
                    }
                } else if (object_phong && pose.rigid) {  // Phong in object space (above)
                    for (std::uint32_t k = 0; k < 3; ++k) {
                        corner[k].normal = mesh.corner_normal(t, k);
                        const Vec3<q16_16>& p = mesh.corner_position(t, k);
                        auto from_eye = [](q16_16 c, q16_16 e) { return q16_16::from_raw(detail::sub_saturated(c.raw, e.raw)); };
                        corner[k].position = {from_eye(p.x, pose.eye.x), from_eye(p.y, pose.eye.y), from_eye(p.z, pose.eye.z)};
                    }
                } else {
                    for (std::uint32_t k = 0; k < 3; ++k) {
                        const Vec3<q2_30> n = mesh.has_normals() ? apply<F.normalize_normals>(obj.normal_matrix, mesh.corner_normal(t, k)) : face_of(t, face);
                        corner[k].normal = n;
                        corner[k].position = scratch[mesh.index[3 * t + k]].position;
                        if (F.gouraud && obj.shading == Shading::gouraud)
                            corner[k].colour = illuminate<F, unit>(SurfacePoint<q2_30>{corner[k].position, n}, eye, *gouraud_material, *gouraud_lights);
                    }
                }
            }
            // A clipped triangle's corners are blends of the source corners; an unclipped one's are the corners.
            // Weights are convex (clipping interpolates), so a weight of exactly one is that corner.
            const bool identity = clip[0]->b[0].raw == q2_30::one().raw && clip[1]->b[1].raw == q2_30::one().raw && clip[2]->b[2].raw == q2_30::one().raw;
            const bool correct = F.perspective_correct && obj.perspective_correct && proj.perspective;
            if constexpr (F.gouraud && F.gouraud_ramp) {
                if (ramp) {  // the intensity stepped, its colour from the ramp
                    std::int32_t values[1][3];
                    for (int k = 0; k < 3; ++k) values[0][k] = (identity ? corner[k].colour : detail::blend_colour(clip[k]->b, corner)).r.raw;
                    rasterize<1, false, F.wide_triangles, F.depth_test>(sv, values, window, depth, detail::RampSpans<Format, F.depth_test>{target.frame, band, obj.ramp});
                    return;
                }
            }
            if (F.gouraud && obj.shading == Shading::gouraud && !correct) {
                // The lecture's Gouraud: colours stepped along the edges and the scanline, in the pixel format's
                // own levels where it says how (pixel_format.hpp), else as u1_15 colours.
                using Steps = detail::Stepping<Format>;
                constexpr int C = Steps::stepped_channels;
                std::int32_t values[static_cast<std::size_t>(C)][3];
#pragma GCC unroll 3
                for (int k = 0; k < 3; ++k) {
                    const Rgb<u1_15> ck = identity ? corner[k].colour : detail::blend_colour(clip[k]->b, corner);
#pragma GCC unroll 3
                    for (int ch = 0; ch < C; ++ch) values[static_cast<std::size_t>(ch)][k] = static_cast<std::int32_t>(Steps::stepped_value(ch, ck));
                }
                rasterize<C, false, F.wide_triangles, F.depth_test>(sv, values, window, depth, detail::GouraudSpans<Format, F.depth_test>{target.frame, band});
                return;
            }
            if constexpr (F.phong && F.phong_directional) {
                // Directional lights only (the common case, and every baked scene without positional lights):
                // normal and position as exact planes, evaluated per pixel, then one inverse root each.
                if (obj.shading == Shading::phong && directional && !correct && fast_specular) {
                    const detail::TriangleBox box = detail::measure<F.wide_triangles>(sv);
                    if (box.area_signed == 0) return;  // draws nothing
                    if (box.narrow) {
                        std::int32_t values[6][3];
                        std::uint32_t p_bits = 1;  // the positions' magnitudes' OR (only its bit length is read)
                        for (int k = 0; k < 3; ++k) {
                            const detail::Corner ck = identity ? corner[k] : detail::blend_geometry(clip[k]->b, corner);
                            const std::int32_t v[6] = {ck.normal.x.raw, ck.normal.y.raw, ck.normal.z.raw,
                                                       ck.position.x.raw, ck.position.y.raw, ck.position.z.raw};
                            for (int a = 0; a < 6; ++a) values[a][k] = v[a];
                            for (int a = 3; a < 6; ++a) p_bits |= static_cast<std::uint32_t>(v[a] ^ (v[a] >> 31));  // (~v = |v| - 1 for negative v)
                        }
                        // Only the eye vector's direction matters: the position is read scaled by a power of
                        // two, up to 2^15 (more fraction bits), as far as keeps the corners below 2^30, and
                        // so the pixels' (between them) below 2^31, negated too.
                        using Planes = detail::AttributePlanes<6>;
                        const int sp_bits = 30 - detail::bit_length(p_bits);  // >= -1
                        const int p_shift = Planes::frac - (sp_bits > Planes::frac ? Planes::frac : sp_bits);
                        // One light: runs of pixels (DirectionalPhong::Run), where the corners' normals are below
                        // sqrt(2) long (so |n|² stays below 2^31 units inside: it is convex); with a ramp and
                        // no highlight anywhere in the triangle, by the model without its specular term.
                        bool runs = false, free = false, near_unit = false, series = false;
                        std::int32_t n[3][3], q[3][3];  // the corners' normals and positions (as read, below)
                        if (model.count == 1) {
                            for (int k = 0; k < 3; ++k) {
                                for (int a = 0; a < 3; ++a) {
                                    n[k][a] = values[a][k];
                                    q[k][a] = values[3 + a][k];
                                }
                            }
                            // (Corners within 1/16 of unit length are below sqrt(2): no 64-bit squares needed.)
                            // (The mesh's flags where the corners are the source triangle's, as the mesh holds them.)
                            if (identity && pose.rigid && obj.unit_flags != nullptr) {
                                const unsigned f = unit_flag(obj.unit_flags, t);
                                near_unit = (f & unit_near) != 0;
                                series = (f & unit_series) != 0;
                            } else {
                                near_unit = model.near_unit(n, series);
                            }
                            runs = near_unit;
                            if (!runs) {
                                std::uint64_t n_max = 0;
                                for (const auto& nk : n) {
                                    const std::uint64_t d = model.dot64(nk, nk);
                                    n_max = d > n_max ? d : n_max;
                                }
                                runs = n_max < (std::uint64_t{1} << 61);
                            }
                            free = runs && model.highlight_free(n, q);
                        }
                        // Where no highlight can show, nothing reads the position: its planes are left zero (the
                        // per-pixel model, which pixel_run may take, then sees the eye's point: no highlight).
                        // (The runs read the planes by near() alone: formed for that where they can be.)
                        const detail::BoxWithReciprocal boxed(box);  // (one reciprocal: the planes' and the depth's)
                        const Planes planes(sv, boxed, values, {Planes::frac, Planes::frac, Planes::frac, p_shift, p_shift, p_shift}, free ? 3 : 6, runs);
                        detail::PhongSpans<Format, F.depth_test, MaxLights> shade{planes, model, target.frame, band};
                        typename detail::DirectionalPhong<MaxLights>::RunSteps steps;
                        if (runs) {
                            const std::int32_t gn[3] = {planes.step[0], planes.step[1], planes.step[2]}, gq[3] = {planes.step[3], planes.step[4], planes.step[5]};
                            model.run_steps(steps, gn, gq, !free);
                            if constexpr (decltype(shade)::coarse_root) {
                                steps.unit = phong_ramp && near_unit;
                                steps.close = steps.unit && series;
                                steps.lit = steps.unit && model.lit(n);
                            }
                            bool far = true;
                            if (steps.view) {  // how far a pixel's highlight test rules out the run's next ones
                                const int read = sp_bits > Planes::frac ? Planes::frac : sp_bits;
                                for (auto& qk : q)
                                    for (std::int32_t& x : qk) x = read >= 0 ? static_cast<std::int32_t>(static_cast<std::uint32_t>(x) << read) : x >> 1;
                                steps.lip = model.growth(n, q, gn, gq, far);
                            }
                            if (near_unit && far && (!steps.view || model.long_highlight)) steps.length = model.long_run;
                            if constexpr (MaxLights == 1 && F.depth_test) {
                                // The chunks' run starts from anchors (rows(): with a ramp), where the runs are long.
                                if (phong_ramp && steps.length == model.long_run) {
                                    const std::int32_t gny[3] = {planes.step_y[0], planes.step_y[1], planes.step_y[2]},
                                                       gqy[3] = {planes.step_y[3], planes.step_y[4], planes.step_y[5]};
                                    model.row_steps(steps, gny, gqy);
                                }
                            }
                            shade.steps = &steps;
                            if (phong_ramp) {
                                shade.ramp = obj.ramp;
                                shade.floors = obj.highlight_floors != nullptr ? obj.highlight_floors : &model.below;
                                shade.floor_mask = obj.highlight_floors != nullptr ? ~0u : 0u;
                            }
                        }
                        // The box is measured already (and narrow, with an area): the 32-bit walk directly.
                        detail::rasterize_in<0, false, F.depth_test, std::int32_t>(sv, boxed, nullptr, window, depth, shade);
                        return;
                    }
                }
            }
            // The rest: exact weights per pixel, for perspective-correct Gouraud and the Phong shading that the
            // directional path above does not take. Not compiled for Phong under directional lights alone.
            // (Kept with Gouraud even without perspective correction, where it is never reached: without it,
            // GCC 12 allocates the Gouraud triangle loop's registers worse, +1 % on Cortex-M3.)
            constexpr bool general_phong = F.phong && (!F.phong_directional || F.point_lights || F.spot_lights || F.perspective_correct ||
                                                       F.blinn_specular || F.wide_triangles);
            if constexpr (!general_phong && !F.gouraud) {
                return;  // cannot happen: see above
            } else {
                detail::Corner c[3];
                for (int k = 0; k < 3; ++k) c[k] = identity ? corner[k] : detail::blend_corner(clip[k]->b, corner);
                std::int64_t inv_w[3] = {std::int64_t{1} << 30, std::int64_t{1} << 30, std::int64_t{1} << 30};
                if (correct) {
                    std::int64_t wmin = clip[0]->w;
                    for (int k = 1; k < 3; ++k) wmin = clip[k]->w < wmin ? clip[k]->w : wmin;
                    for (int k = 0; k < 3; ++k) inv_w[k] = (wmin << 30) / clip[k]->w;  // w >= near > 0 after clipping (geometry.hpp)
                }
                rasterize<0, true, F.wide_triangles, F.depth_test>(sv, nullptr, window, depth, [&](const Fragment& fr) {
                    q2_30 l[3] = {q2_30::from_raw(static_cast<std::int32_t>((std::int64_t{1} << 30) - fr.l1.raw - fr.l2.raw)), fr.l1, fr.l2};
                    if (correct) correct_perspective(l, inv_w);
                    Rgb<u1_15> colour{};
                    if (F.gouraud && obj.shading == Shading::gouraud) {
                        colour = detail::blend_colour(l, c);
                    } else if constexpr (general_phong) {
                        const detail::Corner here = detail::blend_geometry(l, c);
                        colour = illuminate<F>(SurfacePoint<q2_30>{here.position, here.normal}, eye, mat, *shading_lights);
                    }
                    Format::store(target.frame.at(fr.x, fr.y - band), colour);
                });
            }
        }
    }, vertices_ready, target.row_begin, target.row_begin + target.frame.height, triangle_bands, obj.eye, obj.face_clusters);
}

}  // namespace glint
