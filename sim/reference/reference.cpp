// The double-precision judge: the formulas as written. See glint_sim/reference.hpp.
#include "glint_sim/reference.hpp"

#include <cmath>

namespace glint::ref {
namespace {

V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double k, V3 a) { return {k * a.x, k * a.y, k * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double length(V3 a) { return std::sqrt(dot(a, a)); }
V3 unit(V3 a) {
    const double l = length(a);
    return l == 0 ? V3{} : (1.0 / l) * a;
}

}  // namespace

double attenuation(double a, double b, double c, double d) {
    const double den = a + b * d + c * d * d;
    return den <= 1.0 ? 1.0 : 1.0 / den;  // min(1/den, 1), including den = 0
}

std::array<double, 3> illuminate(V3 position, V3 normal, V3 eye, const Material& m, std::array<double, 3> ambient,
                                 const std::vector<Light>& lights) {
    std::array<double, 3> out{};
    for (std::size_t c = 0; c < 3; ++c) out[c] = ambient[c] * m.ka[c];
    const V3 n = unit(normal);
    if (length(n) == 0) return out;
    const V3 to_eye = eye - position;
    const bool has_view = length(to_eye) > 0;
    const V3 v = unit(to_eye);

    for (const Light& light : lights) {
        V3 l;
        double f = 1.0;
        if (light.kind == Kind::directional) {
            l = unit(light.direction);
        } else {
            const V3 to_light = light.position - position;
            const double d = length(to_light);
            if (d == 0) continue;
            l = (1.0 / d) * to_light;
            f = attenuation(light.a, light.b, light.c, d);
            if (light.kind == Kind::spot) {
                const double cos_alpha = -dot(l, unit(light.direction));
                if (cos_alpha < light.cos_cutoff) continue;
                if (light.falloff > 0) f *= std::pow(cos_alpha, light.falloff);
            }
        }
        const double ndl = dot(n, l);
        if (ndl <= 0) continue;
        double power = 0;
        if (has_view && m.specular) {
            double x;
            if (m.blinn) {
                x = dot(n, unit(l + v));
            } else {
                const V3 r = (2.0 * ndl) * n - l;
                x = dot(r, v);
            }
            if (x > 0) power = std::pow(x, m.n);
        }
        for (std::size_t c = 0; c < 3; ++c) out[c] += f * light.ip[c] * (m.kd[c] * ndl + m.ks[c] * power);
    }
    return out;
}

}  // namespace glint::ref
