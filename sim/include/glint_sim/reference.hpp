// glint_sim/reference.hpp — the double-precision judge of the fixed-point illumination model.
//
// An independent implementation of the lecture's formulas, written for clarity, not speed: plain doubles,
// std::pow and std::sqrt, no tables, no code shared with firmware/include/glint beyond the meaning of the
// inputs. Tests feed it the same quantized inputs as the fixed-point model (each raw value / 2^F), so any
// difference is the fixed-point arithmetic's own error.
//
//   I = Ia·ka + Σ_i f_att,i · Ip,i · [ kd·(N·Li) + ks·(Ri·V)^n ],   Ri = 2N(N·Li) − Li,
//   f_att = min(1 / (a + b·d + c·d²), 1)                               (1 for directional lights)
//
// Conventions match glint/light.hpp: L points from the surface to the light (given directions are normalised
// here: quantized unit vectors are off by ~1e-9, which matters for cones narrower than ~0.01 degrees); a spot's axis points away from
// the light; inside the cone (cos α >= cos θc, cos α = −L·axis) the factor is cos^p α. N is normalised here;
// a zero normal leaves the ambient term; a light at the point itself adds nothing; no specular without a view.
// The result is not clamped: callers compare min(I, 1) with the fixed-point output.
#pragma once

#include <array>
#include <vector>

namespace glint::ref {

struct V3 {
    double x = 0, y = 0, z = 0;
};

enum class Kind { directional, point, spot };

struct Light {
    Kind kind = Kind::directional;
    std::array<double, 3> ip{};  // intensity per channel
    V3 direction;                // directional: toward the light; spot: beam axis
    V3 position;                 // point, spot
    double a = 1, b = 0, c = 0;  // attenuation coefficients
    double cos_cutoff = 0;       // spot
    double falloff = 0;          // spot exponent p (0: none)
};

struct Material {
    std::array<double, 3> ka{}, kd{}, ks{};
    double n = 1;
    bool specular = false;
    bool blinn = false;
};

double attenuation(double a, double b, double c, double d);

std::array<double, 3> illuminate(V3 position, V3 normal, V3 eye, const Material& m, std::array<double, 3> ambient,
                                 const std::vector<Light>& lights);

}  // namespace glint::ref
