// glint/features.hpp — what one instance of the renderer contains, fixed at compile time.
//
// Conventions
//   - illuminate<F>() and render<F>() take a Features value as a template argument (default: everything).
//     A feature that is off costs nothing: its code is removed by `if constexpr`, its tables are never
//     referenced. The host tools use all_features with scenes read at run time; firmware baked from one scene
//     uses exactly the features that scene needs — the same code, specialised.
//   - What is off behaves as absent: a light of a kind that is off adds nothing, a specular model that is off
//     adds no highlight, an object whose shading mode is off is not drawn, attenuation off means f_att = 1,
//     clipping off drops a triangle with a vertex outside the view volume.
#pragma once

namespace glint {

struct Features {
    bool point_lights = true;         // point lights (and positions, distances: needed by spots too)
    bool spot_lights = true;          // the cone test and the falloff table
    bool attenuation = true;          // f_att = min(1/(a + b d + c d^2), 1); off: 1 for every light
    bool phong_specular = true;       // ks·(R·V)^n
    bool blinn_specular = true;       // ks·(N·H)^n
    bool flat = true;                 // shading algorithms
    bool gouraud = true;
    bool phong = true;
    bool depth_test = true;           // the 16-bit z-buffer
    bool perspective_correct = true;  // the per-pixel 1/w correction
    bool clipping = true;             // near/far/guard-band clipping; off: the scene never leaves the view volume
                                      // (the baker checks every pose), and a triangle that would is dropped
    bool wide_triangles = true;       // triangles 1024 pixels or more across (64-bit rasterizer walk); off:
                                      // the baker found none in any pose, and one that would be is not drawn
    bool normalize_normals = true;    // normals made unit again where a normal matrix changed their length (one
                                      // that scales unevenly); off: the baker found every normal the renderer
                                      // transforms unit after it in every pose (vec3.hpp is_unit), and
                                      // every mesh drawn flat carries face normals: no normalisation code
    bool phong_directional = true;    // Phong shading's own path when every light is directional (render.hpp);
                                      // off: every Phong pixel goes through illuminate() with exact weights.
                                      // The baker turns it off for scenes with positional lights (never taken)
    bool gouraud_ramp = true;         // Gouraud through an object's colour ramp where it has one (ramp.hpp); off:
                                      // every Gouraud object's colours interpolated channel by channel
    bool phong_ramp = true;           // Phong's pixels without a highlight, under one directional light, through
                                      // the object's colour ramp where it has one (ramp.hpp); off: their
                                      // colours formed per pixel
    bool derive_culling = true;       // what back-face culling needs (geometry.hpp), derived where the object
                                      // or its mesh lacks it: the object-space eye (object_eye) and the face
                                      // planes (from the corners); off: the baker supplies both (baked poses
                                      // carry the eye, culled meshes their face normals), neither compiled in
    bool cluster_culling = true;      // back faces culled a cluster of eight at a time where the object gives its
                                      // mesh's clusters (face_clusters.hpp); off: no clusters, each face tested

    constexpr bool specular() const { return phong_specular || blinn_specular; }
    friend constexpr bool operator==(const Features&, const Features&) = default;
};

inline constexpr Features all_features{};

}  // namespace glint
