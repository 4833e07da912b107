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
#pragma once

#include <cstdint>
#include <type_traits>

#include "glint/features.hpp"
#include "glint/render.hpp"

namespace glint {

struct BakedObject {
    MeshView mesh;
    Material material;
    Shading shading = Shading::gouraud;
    bool cull_backfaces = true;
    bool perspective_correct = false;
};

struct BakedPose {
    Affine model_view;
    NormalMatrix normal_matrix;
};

template <typename Scene>
constexpr void render_baked(int frame, const RenderTarget<typename Scene::format>& target, VertexScratch* scratch) {
    const int f = frame % Scene::frame_count;
    for (int i = 0; i < Scene::object_count; ++i) {
        const BakedObject& o = Scene::objects[i];
        const BakedPose& pose = Scene::poses[f][i];
        RenderObject ro;
        ro.mesh = o.mesh;
        ro.model_view = pose.model_view;
        ro.normal_matrix = pose.normal_matrix;
        ro.material = &o.material;
        ro.shading = o.shading;
        ro.cull_backfaces = o.cull_backfaces;
        ro.perspective_correct = o.perspective_correct;
        render<Scene::features>(ro, Scene::projection, Scene::lights, target, scratch);
    }
}

// Fills the frame with the scene's background and the depth buffer with "far".
// Word by word where the frame allows (pixels of 1, 2 or 4 bytes, rows of whole words, a word-aligned
// frame): a 240 x 240 RGB565 frame is 28,800 word stores.
template <typename Scene>
constexpr void clear_baked(const RenderTarget<typename Scene::format>& target) {
    constexpr int bytes = Scene::format::bytes;
    std::uint8_t px[static_cast<std::size_t>(bytes)] = {};
    Scene::format::store(px, Scene::background);
    const FrameView<typename Scene::format>& f = target.frame;
    const int row = f.width * bytes;
    bool words = 4 % bytes == 0 && row % 4 == 0 && f.stride % 4 == 0 &&
                       reinterpret_cast<std::uintptr_t>(f.pixels) % 4 == 0;
    if (std::is_constant_evaluated()) words = false;
    if (words) {
        std::uint8_t pattern[4];
        for (std::size_t b = 0; b < 4; ++b) pattern[b] = px[b % static_cast<std::size_t>(bytes)];
        std::uint32_t w = 0;
        __builtin_memcpy(&w, pattern, 4);
        for (int y = 0; y < f.height; ++y) {
            auto* p = reinterpret_cast<std::uint32_t*>(f.at(0, y));
            for (int i = 0; i < row / 4; ++i) p[static_cast<std::size_t>(i)] = w;
        }
    } else {
        for (int y = 0; y < f.height; ++y)
            for (int x = 0; x < f.width; ++x)
                for (int b = 0; b < bytes; ++b) f.at(x, y)[b] = px[b];
    }
    if (target.depth != nullptr)
        for (int i = 0; i < f.width * f.height; ++i) target.depth[i] = 0xFFFF;
}

}  // namespace glint
