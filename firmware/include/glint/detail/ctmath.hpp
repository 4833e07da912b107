// glint/detail/ctmath.hpp — double-precision functions for constant evaluation only.
//
// Conventions
//   - Everything here is constexpr and meant to run inside the compiler: it turns the real numbers a user writes
//     (exponents, angles, colours) into fixed-point data and tables. Firmware must call these only in constant
//     expressions (the public entry points that use them are consteval); the cross-build link check fails if any
//     floating-point helper reaches an image.
//   - Accuracy: relative error below 1e-14 over the ranges used (checked against <cmath> in test_ctmath).
//   - Host tools may call them at run time (e.g. to build a specular table for a scene read from a file).
#pragma once

namespace glint::detail::ct {

inline constexpr double ln2 = 0.693147180559945309417232121458176568;
inline constexpr double pi = 3.14159265358979323846264338327950288;

constexpr double abs(double x) { return x < 0 ? -x : x; }

// ln(1 + u) for |u| <= 0.42 via 2·atanh(u / (2 + u)): precise for small |u|, which the specular tables need
// (they evaluate x^n at x = 1 - t with t down to 2^-30).
constexpr double log1p_small(double u) {
    const double z = u / (2.0 + u);
    const double z2 = z * z;
    double term = z, sum = 0.0;
    for (int i = 1; i < 80; i += 2) {
        sum += term / i;
        term *= z2;
        if (abs(term) < 1e-30) break;
    }
    return 2.0 * sum;
}

// ln x for x > 0: x = m · 2^k with m in [sqrt(1/2), sqrt(2)); m - 1 is then exact (Sterbenz).
constexpr double log(double x) {
    int k = 0;
    while (x >= 1.41421356237309505) { x *= 0.5; ++k; }
    while (x < 0.70710678118654752) { x *= 2.0; --k; }
    return log1p_small(x - 1.0) + k * ln2;
}

constexpr double log1p(double u) { return (u > -0.29 && u < 0.41) ? log1p_small(u) : log(1.0 + u); }

constexpr double exp(double y) {
    if (y < -745.0) return 0.0;
    // y = k·ln2 + r with |r| <= ln2/2, then a Taylor series for e^r and an exact scaling by 2^k.
    const double kf = y / ln2;
    int k = static_cast<int>(kf < 0 ? kf - 0.5 : kf + 0.5);
    const double r = y - k * ln2;
    double term = 1.0, sum = 1.0;
    for (int i = 1; i < 40; ++i) {
        term *= r / i;
        sum += term;
        if (abs(term) < 1e-18) break;
    }
    while (k > 0) { sum *= 2.0; --k; }
    while (k < 0) { sum *= 0.5; ++k; }
    return sum;
}

// x^n for x >= 0, n > 0.
constexpr double pow(double x, double n) {
    if (x <= 0.0) return 0.0;
    return exp(n * log(x));
}

// (1 - t)^n for 0 <= t <= 1 without cancelling 1 - t.
constexpr double pow1m(double t, double n) {
    if (t >= 1.0) return 0.0;
    return exp(n * log1p(-t));
}

constexpr double sqrt(double x) {
    if (x <= 0.0) return 0.0;
    double y = x > 1.0 ? x : 1.0;
    for (int i = 0; i < 200; ++i) {
        const double next = 0.5 * (y + x / y);
        if (next >= y) break;
        y = next;
    }
    return y;
}

// cos of an angle in radians, |a| <= 2π is plenty for cut-off angles.
constexpr double cos(double a) {
    while (a > pi) a -= 2 * pi;
    while (a < -pi) a += 2 * pi;
    const double a2 = a * a;
    double term = 1.0, sum = 1.0;
    for (int i = 1; i < 40; ++i) {
        term *= -a2 / ((2 * i - 1) * (2 * i));
        sum += term;
        if (abs(term) < 1e-20) break;
    }
    return sum;
}

constexpr double sin(double a) {
    while (a > pi) a -= 2 * pi;
    while (a < -pi) a += 2 * pi;
    const double a2 = a * a;
    double term = a, sum = a;
    for (int i = 1; i < 40; ++i) {
        term *= -a2 / ((2 * i) * (2 * i + 1));
        sum += term;
        if (abs(term) < 1e-25 * abs(sum)) break;
    }
    return sum;
}

constexpr double cos_degrees(double deg) {
    // Exact at the angles where rounding matters most for a spotlight's cone.
    if (deg == 0.0) return 1.0;
    if (deg == 90.0) return 0.0;
    return cos(deg * pi / 180.0);
}

}  // namespace glint::detail::ct
