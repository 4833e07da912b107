// glint_sim/exponents.hpp — the specular exponents the accuracy checks use, available at compile time so the
// tests can build their tables with glint::power_table (consteval) as firmware does.
#pragma once

#include <array>
#include <cstdint>

#include "glint/detail/ctmath.hpp"

namespace glint::sim {

inline constexpr std::array<double, 18> listed_exponents = {1,   2,   3,   5,   8,   10,  16,   32,  50,
                                                            64,  100, 128, 200, 256, 500, 512, 1000, 1024};

constexpr std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// 20 real exponents, log-uniform in [1, 1024], from a fixed seed.
inline constexpr std::array<double, 20> random_exponents = [] {
    std::array<double, 20> out{};
    std::uint64_t state = 0x676C696E74ull;  // "glint"
    for (double& n : out) {
        const double u = static_cast<double>(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
        n = detail::ct::exp(u * 10.0 * detail::ct::ln2);
    }
    return out;
}();

// Beyond the accuracy target: bounded and monotone, error reported.
inline constexpr std::array<double, 5> extreme_exponents = {1500, 2048, 4096, 8000, 10000};

}  // namespace glint::sim
