// The scene drawn by glint's fixed-point core, exactly as firmware would draw it.
#include <algorithm>
#include <cstring>

#include "glint/checksum.hpp"
#include "glint/pixel_format.hpp"
#include "glint/render.hpp"
#include "glint_sim/quantize.hpp"
#include "prepare.hpp"

namespace glint::sim {

Image render_fixed(const Scene& scene, const RenderOptions& options) {
    const detail::PreparedScene ps = detail::prepare(scene, options);
    const int w = ps.width, h = ps.height;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    std::vector<std::uint8_t> capture(n * 6, 0xFF);  // 0xFFFF marks "not drawn" (colours never exceed 32768)
    std::vector<std::uint16_t> depth(n, 0xFFFF);
    RenderTarget<detail::Capture> target{{capture.data(), w, h, w * 6}, depth.data()};
    for (const detail::PreparedObject& o : ps.objects) {
        std::vector<VertexScratch> scratch(o.positions.size());
        render(o.render_object_for<detail::Capture>(), ps.projection, ps.lights, target, scratch.data());
    }

    Image img = blank_image(scene);
    const Rgb<u1_15> bg = ps.background;
    for (std::size_t i = 0; i < n; ++i) {
        const Rgb<u1_15> c = detail::Capture::load(&capture[i * 6]);
        const bool drawn = c.r.raw != 0xFFFF;
        img.covered[i] = drawn ? 1 : 0;
        Rgb888::store(&img.shade[i * 3], drawn ? c : bg);
    }
    // What firmware stores: the scene drawn again into its own pixel format, by the same code (Gouraud steps
    // colours in the format's levels, pixel_format.hpp), and that shown as 8-bit RGB.
    detail::with_format(scene.format, [&](auto format) {
        using Format = decltype(format);
        const auto bytes = static_cast<std::size_t>(Format::bytes);
        img.stored.resize(n * bytes);
        std::uint8_t px[Format::bytes];
        Format::store(px, bg);
        for (std::size_t i = 0; i < img.stored.size(); ++i) img.stored[i] = px[i % bytes];
        std::fill(depth.begin(), depth.end(), std::uint16_t{0xFFFF});
        RenderTarget<Format> out{{img.stored.data(), w, h, w * Format::bytes}, depth.data()};
        for (const detail::PreparedObject& o : ps.objects) {
            std::vector<VertexScratch> scratch(o.positions.size());
            render(o.render_object_for<Format>(), ps.projection, ps.lights, out, scratch.data());
        }
        for (std::size_t i = 0; i < n; ++i) Rgb888::store(&img.pixels[i * 3], Format::load(&img.stored[i * bytes]));
    });
    return img;
}

std::uint32_t checksum(const Image& fixed) {
    return fnv1a(fixed.stored.data(), static_cast<std::uint32_t>(fixed.stored.size()));
}

}  // namespace glint::sim
