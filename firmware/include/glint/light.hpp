// glint/light.hpp — light sources: directional, point and spot.
//
// Conventions
//   - Right-handed scene space (view space for the renderer). Light positions in q20_12 scene units (range:
//     ±524288); surface points and the eye are q16_16 in the same space (illumination.hpp).
//   - Directional: `direction` is the unit vector from the surface toward the light (the lecture's L); f_att = 1.
//   - Point: `position`; L = normalize(position - P); attenuated by `attenuation` at d = |position - P|.
//   - Spot: a point light plus a unit `direction` (the beam axis, pointing away from the light), a cut-off
//     angle theta_c and a falloff table for cos^p: with alpha the angle between the axis and -L the factor is
//     cos(alpha)^p when alpha <= theta_c (the cone's edge belongs to the cone), else 0. p = 0 is no falloff
//     (falloff == nullptr); otherwise p >= 1 as for any PowerTable.
//     The cut-off is stored as the chord 2·sin(theta_c / 2) = |(-L) - axis| at the edge, and alpha is tested as
//     |(-L) - axis|^2 <= chord^2 in 64-bit integers: unlike cos(alpha) >= cos(theta_c), whose two sides agree to
//     ~theta_c^2 / 2, this keeps cones down to ~10^-6 rad sharp. cos(alpha) = 1 - |(-L) - axis|^2 / 2 likewise.
//   - A light exactly at the surface point (d = 0) has no direction and contributes nothing; f_att itself is
//     still well defined there (attenuation.hpp).
//   - intensity: Ip per channel in u5_11 (HDR up to 31.9995).
#pragma once

#include <cstdint>

#include "glint/attenuation.hpp"
#include "glint/color.hpp"
#include "glint/fixed.hpp"
#include "glint/power_table.hpp"
#include "glint/vec3.hpp"

namespace glint {

enum class LightType : std::uint8_t { directional, point, spot };

struct Light {
    LightType type = LightType::directional;
    Rgb<u5_11> intensity{};
    Vec3<q2_30> direction{};  // directional: toward the light; spot: the beam axis
    Vec3<q20_12> position{};  // point and spot
    Attenuation attenuation{};
    q2_30 cutoff_chord = q2_30::zero();     // spot: 2·sin(theta_c / 2), in [0, sqrt 2]
    const PowerTable<>* falloff = nullptr;  // spot: cos^p, nullptr for p = 0
};

consteval Light directional_light(Vec3<q2_30> to_light, Rgb<u5_11> intensity) {
    return {LightType::directional, intensity, to_light, {}, {}, q2_30::zero(), nullptr};
}

consteval Light point_light(Vec3<q20_12> position, Rgb<u5_11> intensity, Attenuation att = {}) {
    return {LightType::point, intensity, {}, position, att, q2_30::zero(), nullptr};
}

// cutoff_degrees in [0, 90]; falloff: the table for cos^p, or nullptr for p = 0.
consteval Light spot_light(Vec3<q20_12> position, Vec3<q2_30> axis, double cutoff_degrees,
                           const PowerTable<>* falloff, Rgb<u5_11> intensity, Attenuation att = {}) {
    if (!(cutoff_degrees >= 0.0 && cutoff_degrees <= 90.0)) detail::compile_time_error_invalid_parameter();
    const double half = cutoff_degrees * detail::ct::pi / 360.0;
    return {LightType::spot, intensity, axis, position, att, q2_30::from_real(2.0 * detail::ct::sin(half)), falloff};
}

}  // namespace glint
