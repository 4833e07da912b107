// tests/cross/core_instance.cpp — the whole public API of the core, instantiated for the target.
//
// Compiled (never linked) by check_object.cmake with the Cortex-M flags; the checker then reads the object's
// undefined symbols. For that to mean anything the object must really contain the code:
//   - scene data (tables, lights, materials) are constexpr namespace-scope objects, so the compile-time makers
//     run in the compiler, as they would in firmware;
//   - every run-time entry point is extern "C" (defined, unmangled: the checker requires these names) and takes
//     its inputs through pointers, so the optimiser cannot fold any of the arithmetic away;
//   - the scene is picked by a run-time index, so both specular models (and every light type) stay reachable.
#include "glint/glint.hpp"

namespace {

using namespace glint;

// Specular powers and a spot falloff: made by the compiler, read-only data on the target.
constexpr auto shiny_phong = power_table(32.0);
constexpr auto shiny_blinn = power_table(128.0);
constexpr auto spot_falloff = power_table(8.0);

constexpr LightSet<4> lights = {
    rgb<u5_11>(0.1, 0.1, 0.12),
    {
        directional_light(unit_vector<q2_30>(0.3, 1.0, 0.5), rgb<u5_11>(0.8, 0.8, 0.7)),
        point_light(vec3<q20_12>(2.0, 3.0, 4.0), rgb<u5_11>(1.5, 1.2, 1.0), attenuation_coefficients(1.0, 0.05, 0.01)),
        spot_light(vec3<q20_12>(-2.0, 5.0, 1.0), unit_vector<q2_30>(0.4, -1.0, -0.2), 30.0, &spot_falloff,
                   rgb<u5_11>(2.0, 2.0, 2.0), attenuation_coefficients(1.0, 0.0, 0.02)),
    },
    3,
};

constexpr Material phong = material(rgb<u1_15>(0.2, 0.2, 0.2), rgb<u1_15>(0.6, 0.5, 0.4), rgb<u1_15>(0.5, 0.5, 0.5),
                                    &shiny_phong, SpecularModel::phong);
constexpr Material blinn = material(rgb<u1_15>(0.1, 0.1, 0.1), rgb<u1_15>(0.3, 0.6, 0.3), rgb<u1_15>(0.8, 0.8, 0.8),
                                    &shiny_blinn, SpecularModel::blinn_phong);

// Index 0: Phong, anything else: Blinn-Phong. A run-time choice, so the compiler keeps both code paths.
constexpr const Material* materials[2] = {&phong, &blinn};

const Material& pick(unsigned which) { return *materials[which != 0u ? 1 : 0]; }

}  // namespace

extern "C" {

void glint_cross_illuminate_q2_30(const glint::SurfacePoint<glint::q2_30>* s, const glint::Vec3<glint::q16_16>* eye,
                                  unsigned which, glint::Rgb<glint::u1_15>* out) {
    *out = glint::illuminate(*s, *eye, pick(which), lights);
}

void glint_cross_illuminate_q2_14(const glint::SurfacePoint<glint::q2_14>* s, const glint::Vec3<glint::q16_16>* eye,
                                  unsigned which, glint::Rgb<glint::u1_15>* out) {
    *out = glint::illuminate(*s, *eye, pick(which), lights);
}

void glint_cross_attenuation(const glint::Attenuation* k, const glint::Length* d, glint::u1_15* out) {
    *out = glint::attenuation(*k, *d);
}

void glint_cross_power(const glint::q2_30* x, unsigned which, glint::u1_15* out) {
    *out = (*pick(which).shininess)(*x);
}

void glint_cross_normalize_q2_30(const glint::Vec3<glint::q2_30>* v, glint::Vec3<glint::q2_30>* out) {
    *out = glint::normalize(*v);
}

void glint_cross_normalize_q2_14(const glint::Vec3<glint::q2_14>* v, glint::Vec3<glint::q2_14>* out) {
    *out = glint::normalize(*v);
}

void glint_cross_reflect(const glint::Vec3<glint::q2_30>* n, const glint::Vec3<glint::q2_30>* l,
                         glint::Vec3<glint::q2_30>* out) {
    *out = glint::reflect(*n, *l);
}

void glint_cross_half_vector(const glint::Vec3<glint::q2_30>* l, const glint::Vec3<glint::q2_30>* v,
                             glint::Vec3<glint::q2_30>* out) {
    *out = glint::half_vector(*l, *v);
}

void glint_cross_direction_between(const glint::Vec3<glint::q20_12>* a, const glint::Vec3<glint::q20_12>* b,
                                   glint::DirectionAndLength<glint::q2_30>* out) {
    *out = glint::direction_between<glint::q2_30>(*a, *b);
}

}  // extern "C"
