// glint/color.hpp — RGB triples of one fixed-point format.
//
// Conventions
//   - Linear intensities, channel order r, g, b. No gamma: the illumination model is linear; gamma and the
//     panel's wire format belong to the pixel-format stage.
#pragma once

#include <cstddef>

#include "glint/fixed.hpp"

namespace glint {

template <typename T>
struct Rgb {
    T r{}, g{}, b{};
    constexpr T& operator[](std::size_t i) { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr const T& operator[](std::size_t i) const { return i == 0 ? r : (i == 1 ? g : b); }
    friend constexpr bool operator==(const Rgb&, const Rgb&) = default;
};

template <typename T>
consteval Rgb<T> rgb(double r, double g, double b) {
    return {T::from_real(r), T::from_real(g), T::from_real(b)};
}

}  // namespace glint
