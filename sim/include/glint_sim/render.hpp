// glint_sim/render.hpp — rendering a scene on the host: with glint's fixed-point core (what the firmware
// draws) and with the double-precision reference renderer (what it should draw), and comparing the two.
//
// Conventions
//   - prepare() turns a Scene into the fixed-point data the core draws: meshes quantized to q16_16 with
//     normals estimated by glint::estimate_normals, one model-view Affine per object (turntable at `frame`),
//     lights in view space, tables for every exponent. Both renderers draw from it.
//   - The reference takes the same quantized meshes and transforms (converted to double) and the scene's own
//     real materials and lights; it walks the same screen triangles (glint::for_each_screen_triangle and
//     glint::rasterize, so coverage, clipping and visibility are identical by construction) and does all the
//     shading in double precision with std::pow: normals estimated in double, the model at the corners,
//     at the centroid or at every pixel, interpolated with exact screen-space weights.
//   - Images are 8-bit RGB. `shade` is the shaded colour rounded to 8 bits (what comparisons use); `pixels`
//     is what the scene's pixel format stores, expanded to 8 bits (what a panel shows, what PNGs hold).
//     render_fixed() also keeps `stored`: the frame buffer byte for byte as firmware holds it (the format's
//     store() of each pixel, row-major), what glint/checksum.hpp and a device's frame are compared on.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "glint_sim/scene.hpp"

namespace glint::sim {

struct RenderOptions {
    std::optional<Shading> shading;  // override every object's shading
    int frame = 0;                   // turntable frame
};

struct Image {
    int width = 0, height = 0;
    PixelFormat format = PixelFormat::rgb888;
    std::vector<std::uint8_t> shade;    // 3 bytes per pixel
    std::vector<std::uint8_t> pixels;   // 3 bytes per pixel, after the pixel format
    std::vector<std::uint8_t> covered;  // 1 where a triangle was drawn
    std::vector<std::uint8_t> stored;   // render_fixed only: the format's bytes per pixel, as firmware stores them
};

// An image of the scene's size and format, every buffer allocated, nothing covered.
Image blank_image(const Scene& scene);

Image render_fixed(const Scene& scene, const RenderOptions& options = {});
Image render_reference(const Scene& scene, const RenderOptions& options = {});

struct Comparison {
    double max_error[3] = {0, 0, 0};   // per channel, 8-bit LSB, over covered pixels
    double mean_error[3] = {0, 0, 0};
    double psnr = 0;                   // dB over covered pixels and channels (infinite when identical)
    double exact_share = 0;            // share of covered pixels equal in all channels
    std::uint64_t covered = 0;
    std::uint64_t coverage_mismatches = 0;
    int worst_x = -1, worst_y = -1;
    double max_all() const;
    std::string summary() const;
};
Comparison compare(const Image& fixed, const Image& reference);

// |fixed - reference| per pixel, the largest channel, scaled so `full_scale` LSB is white (0 = black).
Image heat_map(const Image& fixed, const Image& reference, int full_scale = 4);

// Writes `image.pixels` (or `shade`) as PNG through libpng: grey8 scenes as 8-bit grey, others RGB. Writes a
// temporary file next to `path` and renames it, so a failure leaves nothing half-written.
void write_png(const std::string& path, const Image& image, bool use_shade = false);

// FNV-1a of `stored` (glint/checksum.hpp): the number firmware prints for the same scene and frame.
std::uint32_t checksum(const Image& fixed);

}  // namespace glint::sim
