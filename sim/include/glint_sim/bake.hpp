// glint_sim/bake.hpp — a scene written out as constant fixed-point data for firmware (glint/baked.hpp).
//
// The header holds the meshes (positions, indices, normals estimated on the host), materials and their
// power tables (built by the compiler from the exact exponents), the lights in view space, the projection,
// one pose per object and frame of the turntable, and the Features the scene uses, so the renderer compiled
// from it contains nothing else. Same scene and options, same bytes.
#pragma once

#include <optional>
#include <string>

#include "glint/features.hpp"
#include "glint_sim/scene.hpp"

namespace glint::sim {

struct BakeOptions {
    int frames = 1;                     // turntable frames to bake (poses per object)
    std::string name = "baked_scene";   // the C++ struct the header defines
    std::string source;                 // how the header names its scene file (default: scene.source)
    std::optional<Shading> shading;     // override every object's shading
    bool depth_buffer = false;          // keep the z-buffer even where the scene needs none (for comparisons)
    bool clusters = true;               // face clusters for culled meshes of 64 triangles or more (face_clusters.hpp)
};

// What the scene uses: light kinds, attenuation, specular models, shading modes, perspective correction, and
// whether it needs a depth buffer at all (not for a single convex object with back faces culled). Clipping
// stays on here; bake_header() turns it off when no baked pose takes a vertex out of the view volume.
Features scene_features(const Scene& scene);

std::string bake_header(const Scene& scene, const BakeOptions& options);

}  // namespace glint::sim
