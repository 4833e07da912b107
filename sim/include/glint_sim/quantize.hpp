// glint_sim/quantize.hpp — host-side conversions between real numbers and glint's fixed-point formats.
//
// The firmware converts reals only at compile time (Fixed::from_real is consteval). Host tools read scenes
// and generate test cases at run time; these helpers do the same rounding (nearest, halves up) at run time,
// and report values that do not fit instead of saturating them silently.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "glint/fixed.hpp"
#include "glint/power_table.hpp"
#include "glint/vec3.hpp"

namespace glint::sim {

template <typename T>
T quantize(double v, const char* what = "value") {
    const double scaled = std::floor(v * std::ldexp(1.0, T::frac_bits) + 0.5);
    if (!(scaled >= static_cast<double>(std::numeric_limits<typename T::rep>::min()) &&
          scaled <= static_cast<double>(std::numeric_limits<typename T::rep>::max()))) {
        throw std::out_of_range(std::string(what) + " = " + std::to_string(v) + " does not fit the fixed-point format");
    }
    return T::from_raw(static_cast<typename T::rep>(scaled));
}

template <typename T>
double real(T v) {
    return std::ldexp(static_cast<double>(v.raw), -T::frac_bits);
}

template <typename T>
Vec3<T> quantize3(double x, double y, double z, const char* what = "vector") {
    return {quantize<T>(x, what), quantize<T>(y, what), quantize<T>(z, what)};
}

// The same table glint::power_table(n) builds at compile time, built at run time (bit-identical: the maker
// uses only IEEE double + - * /, which constant evaluation rounds exactly like the host FPU).
inline PowerTable<> power_table_at_run_time(double n) {
    if (!(n >= 1.0 && n <= 1e6)) throw std::out_of_range("specular exponent n = " + std::to_string(n) + " is outside [1, 1e6]");
    return glint::detail::make_power_table<128>(n);
}

}  // namespace glint::sim
