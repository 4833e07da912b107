// Comparing images, heat maps, and PNG output through libpng.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "glint_sim/render.hpp"

namespace glint::sim {

Image blank_image(const Scene& scene) {
    Image img;
    img.width = scene.width;
    img.height = scene.height;
    img.format = scene.format;
    const std::size_t n = static_cast<std::size_t>(scene.width) * static_cast<std::size_t>(scene.height);
    img.shade.resize(n * 3);
    img.pixels.resize(n * 3);
    img.covered.resize(n);
    return img;
}

double Comparison::max_all() const { return std::max({max_error[0], max_error[1], max_error[2]}); }

std::string Comparison::summary() const {
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(3);
    o << "max error (r g b) " << max_error[0] << " " << max_error[1] << " " << max_error[2] << " LSB, mean " << mean_error[0] << " "
      << mean_error[1] << " " << mean_error[2] << " LSB, PSNR ";
    if (covered == 0) o << "n/a (nothing covered)";
    else if (std::isinf(psnr)) o << "inf dB";
    else o << psnr << " dB";
    o << ", exact " << 100 * exact_share << " % of " << covered << " covered pixels, coverage mismatches " << coverage_mismatches;
    if (worst_x >= 0) o << ", worst at (" << worst_x << ", " << worst_y << ")";
    return o.str();
}

Comparison compare(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) throw std::invalid_argument("compare: images of different sizes");
    Comparison c;
    double sum[3] = {0, 0, 0}, sq = 0, worst = -1;
    std::uint64_t exact = 0;
    const std::size_t n = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
    for (std::size_t i = 0; i < n; ++i) {
        if (a.covered[i] != b.covered[i]) ++c.coverage_mismatches;
        if (!a.covered[i] && !b.covered[i]) continue;
        ++c.covered;
        bool same = true;
        for (std::size_t k = 0; k < 3; ++k) {
            const double e = std::fabs(static_cast<double>(a.shade[3 * i + k]) - b.shade[3 * i + k]);
            sum[k] += e;
            sq += e * e;
            c.max_error[k] = std::max(c.max_error[k], e);
            same = same && e == 0;
            if (e > worst) {
                worst = e;
                c.worst_x = static_cast<int>(i % static_cast<std::size_t>(a.width));
                c.worst_y = static_cast<int>(i / static_cast<std::size_t>(a.width));
            }
        }
        exact += same ? 1 : 0;
    }
    if (c.covered > 0) {
        for (std::size_t k = 0; k < 3; ++k) c.mean_error[k] = sum[k] / static_cast<double>(c.covered);
        const double mse = sq / (3.0 * static_cast<double>(c.covered));
        c.psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse);
        c.exact_share = static_cast<double>(exact) / static_cast<double>(c.covered);
    }
    return c;
}

Image heat_map(const Image& a, const Image& b, int full_scale) {
    Image h;
    h.width = a.width;
    h.height = a.height;
    const std::size_t n = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
    h.shade.assign(n * 3, 0);
    h.covered.assign(n, 1);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint8_t* p = &h.shade[3 * i];
        if (a.covered[i] != b.covered[i]) {  // coverage mismatch: pure red
            p[0] = 255;
            continue;
        }
        int e = 0;
        for (std::size_t k = 0; k < 3; ++k) e = std::max(e, std::abs(int{a.shade[3 * i + k]} - int{b.shade[3 * i + k]}));
        const auto v = static_cast<std::uint8_t>(std::min(255, e * 255 / std::max(1, full_scale)));
        p[0] = p[1] = p[2] = v;
        if (!a.covered[i]) p[2] = 40;  // background: dark blue, so the object's outline shows
    }
    h.pixels = h.shade;
    return h;
}

void write_png(const std::string& path, const Image& image, bool use_shade) {
    const std::vector<std::uint8_t>& rgb = use_shade ? image.shade : image.pixels;
    const bool grey = (image.format == PixelFormat::grey8 || image.format == PixelFormat::grey4) && !use_shade;
    std::vector<std::uint8_t> data;
    if (grey) {
        data.resize(rgb.size() / 3);
        for (std::size_t i = 0; i < data.size(); ++i) data[i] = rgb[3 * i];
    }
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    img.width = static_cast<png_uint_32>(image.width);
    img.height = static_cast<png_uint_32>(image.height);
    img.format = grey ? PNG_FORMAT_GRAY : PNG_FORMAT_RGB;
    const std::filesystem::path target(path);
    const std::filesystem::path tmp = target.string() + ".tmp";
    if (!png_image_write_to_file(&img, tmp.c_str(), 0, grey ? data.data() : rgb.data(), 0, nullptr)) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error(path + ": cannot write PNG: " + img.message);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error(path + ": cannot write PNG: " + ec.message());
    }
}

}  // namespace glint::sim
