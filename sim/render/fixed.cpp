// The scene drawn by glint's fixed-point core, exactly as firmware would draw it.
#include <cstring>

#include "glint/checksum.hpp"
#include "glint/pixel_format.hpp"
#include "glint/render.hpp"
#include "glint_sim/quantize.hpp"
#include "prepare.hpp"

namespace glint::sim {

namespace detail {

// Keeps the shaded colour itself (u1_15 per channel) so the host can derive every pixel format from it.
struct Capture {
    static constexpr int bytes = 6;
    static void store(std::uint8_t* p, Rgb<u1_15> c) {
        const std::uint16_t v[3] = {c.r.raw, c.g.raw, c.b.raw};
        std::memcpy(p, v, sizeof v);
    }
    static Rgb<u1_15> load(const std::uint8_t* p) {
        std::uint16_t v[3];
        std::memcpy(v, p, sizeof v);
        return {u1_15::from_raw(v[0]), u1_15::from_raw(v[1]), u1_15::from_raw(v[2])};
    }
};

// Calls fn with the core's pixel format type of f (a value of it: the formats are empty structs).
template <typename Fn>
void with_format(PixelFormat f, Fn&& fn) {
    switch (f) {
    case PixelFormat::rgb565: fn(Rgb565{}); return;
    case PixelFormat::grey8: fn(Grey8{}); return;
    case PixelFormat::grey4: fn(Grey4{}); return;
    case PixelFormat::rgb888: fn(Rgb888{}); return;
    }
}

// One pixel in the scene's pixel format: the bytes firmware stores (`stored`, the format's bytes), and
// those expanded back to 8-bit RGB (what the panel would show).
void to_display(PixelFormat f, Rgb<u1_15> c, std::uint8_t* stored, std::uint8_t* rgb) {
    with_format(f, [&](auto format) {
        using Format = decltype(format);
        Format::store(stored, c);
        Rgb888::store(rgb, f == PixelFormat::rgb888 ? c : Format::load(stored));
    });
}

int bytes_per_pixel(PixelFormat f) {
    int n = 0;
    with_format(f, [&](auto format) { n = decltype(format)::bytes; });
    return n;
}

}  // namespace detail

Image render_fixed(const Scene& scene, const RenderOptions& options) {
    const detail::PreparedScene ps = detail::prepare(scene, options);
    const int w = ps.width, h = ps.height;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    std::vector<std::uint8_t> capture(n * 6, 0xFF);  // 0xFFFF marks "not drawn" (colours never exceed 32768)
    std::vector<std::uint16_t> depth(n, 0xFFFF);
    RenderTarget<detail::Capture> target{{capture.data(), w, h, w * 6}, depth.data()};
    for (const detail::PreparedObject& o : ps.objects) {
        std::vector<VertexScratch> scratch(o.positions.size());
        render(o.render_object(), ps.projection, ps.lights, target, scratch.data());
    }

    Image img = blank_image(scene);
    const Rgb<u1_15> bg = ps.background;
    const auto bytes = static_cast<std::size_t>(detail::bytes_per_pixel(scene.format));
    img.stored.resize(n * bytes);
    for (std::size_t i = 0; i < n; ++i) {
        const Rgb<u1_15> c = detail::Capture::load(&capture[i * 6]);
        const bool drawn = c.r.raw != 0xFFFF;
        img.covered[i] = drawn ? 1 : 0;
        Rgb888::store(&img.shade[i * 3], drawn ? c : bg);
        detail::to_display(scene.format, drawn ? c : bg, &img.stored[i * bytes], &img.pixels[i * 3]);
    }
    return img;
}

std::uint32_t checksum(const Image& fixed) {
    return fnv1a(fixed.stored.data(), static_cast<std::uint32_t>(fixed.stored.size()));
}

}  // namespace glint::sim
