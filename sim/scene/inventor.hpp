// sim/scene/inventor.hpp — bicubic Bézier patches from a binary Open Inventor 2.1 file (private to glint_scene).
//
// Conventions
//   - A patch is 16 control points, a 4 × 4 grid with u varying fastest (Inventor's order for a NurbsSurface):
//     the point at (u, v) is p[4·v + u]. Its front side is the one ∂P/∂u × ∂P/∂v points to.
//   - Coordinates are the file's own (single precision there, widened exactly to double here).
//   - Errors are std::runtime_error with the message "<file>: byte <offset>: <what is wrong>" (a binary file
//     has no lines; the offset is where the offending item starts), or "<file>: <why it cannot be read>".
#pragma once

#include <array>
#include <string>
#include <vector>

#include "glint_sim/scene.hpp"

namespace glint::sim::detail {

using BezierPatch = std::array<Real3, 16>;

// Every NurbsSurface of the file that is a single bicubic Bézier span (4 × 4 control points, knot vectors
// [a a a a b b b b] with a < b), in file order. Anything else in the file is an error, never skipped: see
// inventor.cpp for the subset that is read.
std::vector<BezierPatch> read_inventor_patches(const std::string& path);

}  // namespace glint::sim::detail
