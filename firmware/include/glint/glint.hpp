// glint/glint.hpp — everything of the fixed-point core in one include.
//
// The core is freestanding C++20: no <cmath>, no allocation, no exceptions or RTTI, no libc calls, and no
// floating point at run time (real numbers are converted by the compiler). One concern per header:
//   fixed.hpp         number formats (Fixed<Rep, F>, q2_30, u1_15, ...), rounding and saturating arithmetic
//   vec3.hpp          vectors, dot, normalize (reciprocal square root), reflect, half vector, Length
//   power_table.hpp   x^n by windowed lookup table (specular power, spot falloff)
//   attenuation.hpp   f_att = min(1 / (a + b d + c d^2), 1)
//   color.hpp         Rgb<T>
//   light.hpp         directional, point and spot lights
//   material.hpp      ka, kd, ks, exponent, Phong or Blinn-Phong
//   illumination.hpp  the Phong illumination model at a surface point
#pragma once

#include "glint/attenuation.hpp"
#include "glint/color.hpp"
#include "glint/fixed.hpp"
#include "glint/illumination.hpp"
#include "glint/light.hpp"
#include "glint/material.hpp"
#include "glint/power_table.hpp"
#include "glint/vec3.hpp"
