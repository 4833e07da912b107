// glint_sim/accuracy.hpp — measuring the fixed-point core against the double-precision judge.
//
// Used by the glint-accuracy tool and by the tests, so the figures the README quotes and the bounds the tests
// assert come from the same code. Errors are in LSB of an 8-bit channel (1 LSB = 1/255), measured before the
// final rounding to 8 bits.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "glint/power_table.hpp"

namespace glint::sim {

// Exhaustive check of one table against std::pow over every q2_30 input in [0, 1]. The table's output depends
// only on the rounded t = 1 − x, so inputs fall into classes of equal output; pow is monotone, so checking both
// ends of every class (and the first input of the zero region) covers all 2^30 + 1 inputs.
struct TableAccuracy {
    double n = 0;
    double max_error_lsb = 0;
    double worst_x = 0;
    bool monotone = true;
    bool classes_constant = true;  // the output was equal at both ends of every class, as the proof assumes
    std::uint64_t classes = 0;
};
TableAccuracy measure_table(const PowerTable<>& table, double n);

// Randomised comparison of glint::illuminate with glint::ref::illuminate on the same quantized inputs.
struct ModelOptions {
    std::uint64_t cases = 1000000;
    std::uint64_t first_case = 0;  // cases first_case .. first_case + cases - 1: reproduces a reported case
    std::uint64_t seed = 20261213;
    double max_n = 1024;         // exponents drawn log-uniformly in [1, max_n], plus the standard list
    double max_intensity = 1.5;  // Ip per channel drawn in [0, max_intensity]
    bool fast_directions = false;  // q2_14 directions (32-bit products only) instead of q2_30
    bool spots = true;             // include spotlights (a cone's hard edge flips with direction error)
    bool directional_phong = false;  // directional lights and Phong's R·V only, by detail::DirectionalPhong (the
                                     // Phong-shading path of render.hpp) instead of illuminate(); q2_30 only
};

struct ErrorStats {
    std::uint64_t samples = 0;  // channels compared
    double max_lsb = 0;
    double mean_lsb = 0;
    // Bins: [0, 0.05), [0.05, 0.1) ... [0.45, 0.5) LSB, then [0.5, 1), [1, 2), [2, 4), [4, 8), >= 8 LSB.
    std::array<std::uint64_t, 15> histogram{};
    static double bin_low(std::size_t i);
    std::uint64_t worst_case = 0;
    std::string worst;  // a description of the worst case, to reproduce it
    std::string summary() const;
};
ErrorStats compare_model(const ModelOptions& options);

// The exponents the tests check exhaustively, and the seeded random reals in [1, 1024] (the same values the
// compile-time tables in tests/ are built from; test_power_table asserts they agree).
const std::vector<double>& standard_exponents();

}  // namespace glint::sim
