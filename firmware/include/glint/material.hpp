// glint/material.hpp — surface reflectances and the specular model.
//
// Conventions
//   - ka, kd, ks per channel in u1_15, each in [0, 1]. The exponent n lives in its PowerTable
//     (power_table.hpp); nullptr means no specular term, as does ks = 0.
//   - Phong: (R·V)^n with R = 2N(N·L) - L. Blinn-Phong: (N·H)^n with H = normalize(L + V). The same n gives a
//     wider lobe with Blinn-Phong (roughly Phong's n/4); glint does not rescale n behind the user's back.
#pragma once

#include <cstdint>

#include "glint/color.hpp"
#include "glint/fixed.hpp"
#include "glint/power_table.hpp"

namespace glint {

enum class SpecularModel : std::uint8_t { phong, blinn_phong };

struct Material {
    Rgb<u1_15> ka{}, kd{}, ks{};
    const PowerTable<>* shininess = nullptr;  // x^n for the specular term
    SpecularModel model = SpecularModel::phong;

    constexpr bool has_specular() const { return shininess != nullptr && (ks.r.raw | ks.g.raw | ks.b.raw) != 0; }
};

consteval Material material(Rgb<u1_15> ka, Rgb<u1_15> kd, Rgb<u1_15> ks, const PowerTable<>* shininess,
                            SpecularModel model = SpecularModel::phong) {
    const auto ok = [](Rgb<u1_15> k) {
        return k.r <= u1_15::one() && k.g <= u1_15::one() && k.b <= u1_15::one();
    };
    if (!ok(ka) || !ok(kd) || !ok(ks)) detail::compile_time_error_invalid_parameter();
    return {ka, kd, ks, shininess, model};
}

}  // namespace glint
