// glint/baked.hpp — drawing a scene baked into constant data by `glint-sim bake`.
//
// Conventions
//   - A baked scene is a struct with static constexpr members (the generated header defines it):
//       using format = <pixel format>;            static constexpr int width, height;
//       static constexpr Features features;        static constexpr Projection projection;
//       static constexpr LightSet<N> lights;       (view space)
//       static constexpr BakedObject objects[];    static constexpr int object_count;
//       static constexpr BakedPose poses[frames][object_count];   static constexpr int frame_count;
//       static constexpr Rgb<u1_15> background;    static constexpr int max_vertices;
//   - render_baked() draws one frame with glint::render<features>: the same code the host runs with all
//     features, specialised to what the scene uses. The caller owns and clears the frame and depth buffers.
//   - What render() would otherwise form at run time is made by the compiler, for the objects that use it:
//     colour ramps and highlight floors (ramp.hpp), Phong's unit flags (unit_flags.hpp), the face clusters
//     back faces are culled by (face_clusters.hpp).
#pragma once

#include <cstdint>
#include <type_traits>
#include <utility>

#include "glint/face_clusters.hpp"
#include "glint/features.hpp"
#include "glint/detail/fill.hpp"
#include "glint/render.hpp"
#include "glint/unit_flags.hpp"

namespace glint {

struct BakedObject {
    MeshView mesh;
    Material material;
    Shading shading = Shading::gouraud;
    bool cull_backfaces = true;
    bool perspective_correct = false;
    // material.has_specular(), as the baker knew it: a constant where the compiler cannot compare the table's
    // address with null (GCC with -fsanitize=null, where an object may sit at address 0).
    bool highlight = false;
};

struct BakedPose {
    Affine model_view;
    NormalMatrix normal_matrix;
    ObjectEye eye;  // object_eye(model_view, projection.perspective), for culling (Features::derive_culling is off)
};

namespace detail {
// The colour ramps (ramp.hpp) of a baked scene's objects, made by the compiler in the scene's own pixel
// format, for the objects ramp_serves() (render.hpp) names: only those are instantiated (flash), one per
// distinct ka and kd (a ramp depends on nothing else of the material); the others have none.
template <typename Scene>
constexpr bool baked_has_ramp(std::size_t i) {
    const BakedObject& o = Scene::objects[i];
    return ramp_serves<Scene::features>(o.shading, o.material, Scene::lights);
}
// The first object with a ramp whose ka and kd are object I's.
template <typename Scene, std::size_t I>
constexpr std::size_t baked_ramp_owner() {
    const Material& m = Scene::objects[I].material;
    for (std::size_t j = 0; j < I; ++j) {
        const Material& o = Scene::objects[j].material;
        bool same = baked_has_ramp<Scene>(j);
        for (std::size_t c = 0; c < 3; ++c) same = same && o.ka[c].raw == m.ka[c].raw && o.kd[c].raw == m.kd[c].raw;
        if (same) return j;
    }
    return I;
}
template <typename Scene, std::size_t I>
inline constexpr ColourRamp<typename Scene::format> baked_ramp = colour_ramp<typename Scene::format>(Scene::objects[I].material, Scene::lights);
struct BakedRampOf {
    template <typename Scene, std::size_t I>
    static constexpr const std::uint8_t* of() {
        if constexpr (baked_has_ramp<Scene>(I)) return baked_ramp<Scene, baked_ramp_owner<Scene, I>()>.bytes;
        else return nullptr;
    }
};

// Phong's highlight floors (ramp.hpp) for the objects with a ramp, Phong shading and Phong's highlight:
// one table per such object, next to its ramp.
template <typename Scene>
constexpr bool baked_has_floors(std::size_t i) {
    const BakedObject& o = Scene::objects[i];
    return Scene::features.phong_ramp && Scene::features.phong_specular && baked_has_ramp<Scene>(i) && o.shading == Shading::phong &&
           o.highlight && o.material.model == SpecularModel::phong;
}
template <typename Scene, std::size_t I>
inline constexpr HighlightFloors<typename Scene::format> baked_floors =
    highlight_floors<typename Scene::format>(Scene::objects[I].material, Scene::lights, baked_ramp<Scene, baked_ramp_owner<Scene, I>()>);
struct BakedFloorsOf {
    template <typename Scene, std::size_t I>
    static constexpr const std::uint32_t* of() {
        if constexpr (baked_has_floors<Scene>(I)) return baked_floors<Scene, I>.below;
        else return nullptr;
    }
};

// The unit flags (unit_flags.hpp) of the objects drawn with Phong under directional lights, made by the
// compiler: two bits per triangle. (Told by the normals' count, not their address: a constant expression
// must not compare an address with null.)
template <typename Scene>
constexpr bool baked_has_unit_flags(std::size_t i) {
    const BakedObject& o = Scene::objects[i];
    return Scene::features.phong && Scene::features.phong_directional && o.shading == Shading::phong && o.mesh.normal_count > 0;
}
template <typename Scene, std::size_t I>
inline constexpr UnitFlags<unit_flags_bytes(Scene::objects[I].mesh.triangle_count)> baked_unit_flags =
    make_unit_flags<unit_flags_bytes(Scene::objects[I].mesh.triangle_count)>(Scene::objects[I].mesh);
struct BakedUnitFlagsOf {
    template <typename Scene, std::size_t I>
    static constexpr const std::uint8_t* of() {
        if constexpr (baked_has_unit_flags<Scene>(I)) return baked_unit_flags<Scene, I>.bytes;
        else return nullptr;
    }
};

// The face clusters (face_clusters.hpp) of the culled objects, made by the compiler: 20 bytes per eight
// triangles. (A baked object that is culled carries its face normals, which they are made from.)
template <typename Scene>
constexpr bool baked_has_clusters(std::size_t i) {
    const BakedObject& o = Scene::objects[i];
    return Scene::features.cluster_culling && o.cull_backfaces;
}
template <typename Scene, std::size_t I>
inline constexpr FaceClusters<face_cluster_count(Scene::objects[I].mesh.triangle_count)> baked_clusters =
    make_face_clusters<face_cluster_count(Scene::objects[I].mesh.triangle_count)>(Scene::objects[I].mesh);
struct BakedClustersOf {
    template <typename Scene, std::size_t I>
    static constexpr const FaceCluster* of() {
        if constexpr (baked_has_clusters<Scene>(I)) return baked_clusters<Scene, I>.c;
        else return nullptr;
    }
};

// Object i's entry of what Of::of<Scene, I>() gives each object I (its data made by the compiler, or null):
// one constant table, indexed at run time.
template <typename Of, typename Scene, std::size_t... I>
constexpr auto baked_each(int i, std::index_sequence<I...>) {
    constexpr decltype(Of::template of<Scene, 0>()) each[] = {Of::template of<Scene, I>()...};
    return each[i];
}
template <typename Of, typename Scene>
constexpr auto baked_each(int i) {
    return baked_each<Of, Scene>(i, std::make_index_sequence<static_cast<std::size_t>(Scene::object_count)>{});
}

// Object i of a baked scene in pose f, as render() takes it.
template <typename Scene>
constexpr RenderObject baked_object(int i, int f) {
    const BakedObject& o = Scene::objects[i];
    const BakedPose& pose = Scene::poses[f][i];
    RenderObject ro;
    ro.mesh = o.mesh;
    ro.model_view = pose.model_view;
    ro.normal_matrix = pose.normal_matrix;
    ro.eye = &pose.eye;
    ro.material = &o.material;
    ro.shading = o.shading;
    ro.cull_backfaces = o.cull_backfaces;
    ro.perspective_correct = o.perspective_correct;
    if constexpr (Scene::features.gouraud_ramp || Scene::features.phong_ramp) ro.ramp = baked_each<BakedRampOf, Scene>(i);
    if constexpr (Scene::features.phong_ramp && Scene::features.phong_specular)
        ro.highlight_floors = baked_each<BakedFloorsOf, Scene>(i);
    if constexpr (Scene::features.phong && Scene::features.phong_directional)
        ro.unit_flags = baked_each<BakedUnitFlagsOf, Scene>(i);
    if constexpr (Scene::features.cluster_culling) ro.face_clusters = baked_each<BakedClustersOf, Scene>(i);
    return ro;
}
}  // namespace detail

// The most triangles of any object (for a TriangleBands array).
template <typename Scene>
constexpr int max_triangles() {
    std::uint32_t n = 0;
    for (const BakedObject& o : Scene::objects) n = o.mesh.triangle_count > n ? o.mesh.triangle_count : n;
    return static_cast<int>(n);
}

template <typename Scene>
constexpr void render_baked(int frame, const RenderTarget<typename Scene::format>& target, VertexScratch* scratch) {
    const int f = frame % Scene::frame_count;
    for (int i = 0; i < Scene::object_count; ++i)
        render<Scene::features>(detail::baked_object<Scene>(i, f), Scene::projection, Scene::lights, target, scratch);
}

// Fills the frame with the scene's background and the depth buffer (when the scene has one) with "far".
// Word by word where the frame allows (pixels of 1, 2 or 4 bytes, rows of whole words, a word-aligned
// frame), four words per store instruction on Cortex-M (detail/fill.hpp); else byte by byte. The
// background's bytes are formed at compile time.
template <typename Scene>
constexpr void clear_baked(const RenderTarget<typename Scene::format>& target) {
    using Format = typename Scene::format;
    constexpr int bytes = Format::bytes;
    struct Pattern {
        std::uint8_t b[4];
    };
    constexpr Pattern pattern = [] {
        std::uint8_t px[static_cast<std::size_t>(bytes)] = {};
        Format::store(px, Scene::background);
        Pattern p{};
        for (std::size_t i = 0; i < 4; ++i) p.b[i] = px[i % static_cast<std::size_t>(bytes)];
        return p;
    }();
    const FrameView<Format>& f = target.frame;
    const int row = f.width * bytes;
    if (!std::is_constant_evaluated() && 4 % bytes == 0 && row % 4 == 0 && f.stride % 4 == 0 &&
        reinterpret_cast<std::uintptr_t>(f.pixels) % 4 == 0) {
        constexpr std::uint32_t word = __builtin_bit_cast(std::uint32_t, pattern);
        if (f.stride == row) {  // rows back to back: one run
            detail::fill_words(reinterpret_cast<std::uint32_t*>(f.pixels), static_cast<std::size_t>(row / 4) * static_cast<std::size_t>(f.height), word);
        } else {
            for (int y = 0; y < f.height; ++y) detail::fill_words(reinterpret_cast<std::uint32_t*>(f.at(0, y)), static_cast<std::size_t>(row / 4), word);
        }
    } else {
        for (int y = 0; y < f.height; ++y)
            for (int i = 0; i < row; ++i) f.at(0, y)[i] = pattern.b[static_cast<std::size_t>(i % bytes)];
    }
    if constexpr (Scene::features.depth_test) {
        if (target.depth != nullptr) {
            const int n = f.width * f.height;
            int i = 0;
            if (!std::is_constant_evaluated() && reinterpret_cast<std::uintptr_t>(target.depth) % 4 == 0) {  // two depths per word
                detail::fill_words(reinterpret_cast<std::uint32_t*>(target.depth), static_cast<std::size_t>(n / 2), 0xFFFFFFFFu);
                i = n - n % 2;
            }
            for (; i < n; ++i) target.depth[i] = 0xFFFF;
        }
    }
}

// Draws frame `frame` in bands of Band rows (any number): for each band, its colour and depth rows only
// (band_pixels: Band rows of the frame's width; band_depth: as many depths, or null without a depth buffer)
// are cleared and drawn, then handed to sink(first_row, rows, band_pixels) — to a panel, say. With two band
// buffers (the second overload) the bands alternate between them, so the sink may still be sending one
// (a DMA transfer, glint/panel/stream.hpp) while the next is drawn into the other. The bands together equal
// the frame drawn whole, byte for byte (raster.hpp). The per-vertex work is done once per frame for a
// single object; with several objects sharing one scratch it is redone per band. 240 x 240 RGB565 with a
// z-buffer in bands of 16 rows: 15,360 bytes of colour and depth (and 7,680 more for a second colour band).
// triangle_bands (optional, max_triangles<Scene>() entries): with a single object, the bands after the first
// skip the triangles outside them at 2 bytes of RAM per triangle (TriangleBands, render.hpp).
template <typename Scene, int Band, typename Sink, typename Bands = std::nullptr_t>
constexpr void render_baked_in_bands(int frame, std::uint8_t* const (&band_pixels)[2], std::uint16_t* band_depth,
                                     VertexScratch* scratch, Sink&& sink, Bands triangle_bands = nullptr) {
    static_assert(Band > 0, "render_baked_in_bands: Band must be at least one row");
    constexpr int bytes = Scene::format::bytes;
    const int f = frame % Scene::frame_count;
    int which = 0;
    for (int y0 = 0; y0 < Scene::height; y0 += Band) {
        const int rows = Scene::height - y0 < Band ? Scene::height - y0 : Band;
        std::uint8_t* const pixels = band_pixels[which];
        if (band_pixels[1] != nullptr) which ^= 1;
        RenderTarget<typename Scene::format> target{{pixels, Scene::width, rows, Scene::width * bytes},
                                                    Scene::features.depth_test ? band_depth : nullptr, y0, Scene::height};
        clear_baked<Scene>(target);
        for (int i = 0; i < Scene::object_count; ++i) {
            render<Scene::features>(detail::baked_object<Scene>(i, f), Scene::projection, Scene::lights, target, scratch,
                                    Scene::object_count == 1 && y0 > 0, Scene::object_count == 1 ? triangle_bands : Bands{});
        }
        sink(y0, rows, static_cast<const std::uint8_t*>(pixels));
    }
}
template <typename Scene, int Band, typename Sink, typename Bands = std::nullptr_t>
constexpr void render_baked_in_bands(int frame, std::uint8_t* band_pixels, std::uint16_t* band_depth, VertexScratch* scratch,
                                     Sink&& sink, Bands triangle_bands = nullptr) {
    std::uint8_t* const buffers[2] = {band_pixels, nullptr};
    render_baked_in_bands<Scene, Band>(frame, buffers, band_depth, scratch, static_cast<Sink&&>(sink), triangle_bands);
}

}  // namespace glint
