// The double-precision reference renderer. See glint_sim/render.hpp for what it shares with the fixed path
// (the quantized meshes and transforms, the screen triangles and their coverage) and what it does not
// (every shading computation: normals, the illumination model, interpolation).
#include <algorithm>
#include <cmath>

#include "glint/render.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/reference.hpp"
#include "prepare.hpp"

namespace glint::sim {

namespace {
// A Phong pixel's normal: the interpolated one renormalised, or zero where interpolation cancelled it (opposite
// vertex normals). "Cancelled" is below 2^-30, the resolution of the core's q2_30 normals: the double
// weights leave a residue of ~1e-16 there, which renormalising would turn into an arbitrary unit vector.
Real3 interpolated_normal(const Real3& n) {
    return std::sqrt(detail::dot3(n, n)) < 0x1p-30 ? Real3{0, 0, 0} : detail::normalized(n);
}
}  // namespace

namespace {

using detail::M3;
constexpr double pi = 3.14159265358979323846;

ref::V3 v3(const Real3& a) { return {a[0], a[1], a[2]}; }

// Corner normals estimated in double precision from the same (quantized) positions.
std::vector<Real3> estimate_normals_double(const std::vector<Real3>& pos, const std::vector<std::uint16_t>& index, NormalMode mode,
                                           double crease_deg) {
    const std::size_t T = index.size() / 3;
    std::vector<Real3> face(T);
    std::vector<std::array<double, 3>> weight(T);
    for (std::size_t t = 0; t < T; ++t) {
        const Real3 &p0 = pos[index[3 * t]], &p1 = pos[index[3 * t + 1]], &p2 = pos[index[3 * t + 2]];
        const Real3 c = detail::cross3(detail::sub3(p1, p0), detail::sub3(p2, p0));
        face[t] = detail::normalized(c);
        for (std::size_t k = 0; k < 3; ++k) {
            if (mode == NormalMode::area) {
                weight[t][k] = std::sqrt(detail::dot3(c, c)) / 2;
            } else {
                const Real3& pv = pos[index[3 * t + k]];
                const Real3 a = detail::sub3(pos[index[3 * t + (k + 1) % 3]], pv), b = detail::sub3(pos[index[3 * t + (k + 2) % 3]], pv);
                const Real3 ab = detail::cross3(a, b);
                weight[t][k] = std::atan2(std::sqrt(detail::dot3(ab, ab)), detail::dot3(a, b));
            }
        }
    }
    std::vector<std::vector<std::size_t>> around(pos.size());  // corners at each vertex
    for (std::size_t c = 0; c < index.size(); ++c) around[index[c]].push_back(c);
    const double cos_crease = std::cos(crease_deg * pi / 180);
    std::vector<Real3> out(index.size());
    for (std::size_t c = 0; c < index.size(); ++c) {
        const Real3& nf = face[c / 3];
        if (mode == NormalMode::face) {
            out[c] = nf;
            continue;
        }
        Real3 sum{0, 0, 0};
        for (std::size_t g : around[index[c]]) {
            if (detail::dot3(nf, face[g / 3]) < cos_crease) continue;
            sum = detail::add3(sum, detail::scale3(weight[g / 3][g % 3], face[g / 3]));
        }
        const Real3 n = detail::normalized(sum);
        out[c] = detail::dot3(n, n) == 0 ? nf : n;
    }
    return out;
}

struct Corner {
    Real3 colour{}, normal{}, position{};
    double w = 1;
};

Corner blend(const double (&b)[3], const Corner (&c)[3]) {
    Corner r;
    for (std::size_t k = 0; k < 3; ++k) {
        r.colour = detail::add3(r.colour, detail::scale3(b[k], c[k].colour));
        r.normal = detail::add3(r.normal, detail::scale3(b[k], c[k].normal));
        r.position = detail::add3(r.position, detail::scale3(b[k], c[k].position));
    }
    r.w = b[0] * c[0].w + b[1] * c[1].w + b[2] * c[2].w;
    return r;
}

Real3 clamp01(const std::array<double, 3>& c) {
    return {std::clamp(c[0], 0.0, 1.0), std::clamp(c[1], 0.0, 1.0), std::clamp(c[2], 0.0, 1.0)};
}

double q(double c, double levels) { return std::floor(std::clamp(c, 0.0, 1.0) * levels + 0.5); }

}  // namespace

Image render_reference(const Scene& scene, const RenderOptions& options) {
    detail::PreparedScene ps = detail::prepare(scene, options);
    const int w = ps.width, h = ps.height;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    std::vector<Real3> colour(n, scene.background);
    std::vector<std::uint8_t> covered(n, 0);
    std::vector<std::uint16_t> depth(n, 0xFFFF);

    // Lights in view space, in double, from the scene's own values.
    std::vector<ref::Light> lights;
    for (const LightDesc& d : scene.lights) {
        ref::Light l;
        l.kind = d.kind == LightKind::directional ? ref::Kind::directional : d.kind == LightKind::point ? ref::Kind::point : ref::Kind::spot;
        l.ip = d.intensity;
        l.direction = v3(detail::normalized(detail::mul(ps.view_linear, d.kind == LightKind::spot ? d.axis : d.direction)));
        l.position = v3(detail::add3(detail::mul(ps.view_linear, d.position), ps.view_translate));
        if (d.kind != LightKind::directional) {
            l.a = d.a;
            l.b = d.b;
            l.c = d.c;
        }
        l.cos_cutoff = std::cos(d.cutoff * pi / 180);
        l.falloff = d.falloff;
        lights.push_back(l);
    }
    const ref::V3 eye{0, 0, 0};

    for (const detail::PreparedObject& o : ps.objects) {
        const ObjectDesc& desc = *o.desc;
        const MaterialDesc& md = scene.materials.at(desc.material);
        ref::Material m;
        m.ka = md.ka;
        m.kd = md.kd;
        m.ks = md.ks;
        m.n = md.n;
        m.specular = md.ks[0] > 0 || md.ks[1] > 0 || md.ks[2] > 0;
        m.blinn = md.blinn;
        auto shade = [&](const Real3& p, const Real3& nrm) { return ref::illuminate(v3(p), v3(nrm), eye, m, scene.ambient, lights); };

        std::vector<Real3> pos(o.positions.size()), view_pos(o.positions.size());
        for (std::size_t i = 0; i < pos.size(); ++i) {
            pos[i] = {real(o.positions[i].x), real(o.positions[i].y), real(o.positions[i].z)};
            view_pos[i] = detail::add3(detail::mul(o.mv_linear, pos[i]), o.mv_translate);
        }
        std::vector<Real3> normals;
        if (desc.use_mesh_normals && !desc.mesh.normals.empty())
            for (std::uint16_t v : o.index) normals.push_back(detail::normalized(desc.mesh.normals[v]));
        else
            normals = estimate_normals_double(pos, o.index, desc.normals, desc.crease);
        const M3 nm = detail::inverse_transpose(o.mv_linear);

        std::vector<VertexScratch> scratch(o.positions.size());
        std::uint32_t shaded = 0xFFFFFFFFu;
        Corner corner[3];
        Real3 flat{};
        for_each_screen_triangle(o.view(), o.model_view, ps.projection, desc.cull_backfaces, false, w, h, scratch.data(),
                                 [&](std::uint32_t t, const Vec3<q2_30>&, const ClipVertex* const (&clip)[3], const ScreenVertex (&sv)[3]) {
            if (t != shaded) {
                shaded = t;
                const Real3 &p0 = view_pos[o.index[3 * t]], &p1 = view_pos[o.index[3 * t + 1]], &p2 = view_pos[o.index[3 * t + 2]];
                const Real3 face = detail::normalized(detail::cross3(detail::sub3(p1, p0), detail::sub3(p2, p0)));
                if (o.shading == Shading::flat) {
                    flat = clamp01(shade(detail::scale3(1.0 / 3, detail::add3(p0, detail::add3(p1, p2))), face));
                } else {
                    const Real3* p[3] = {&p0, &p1, &p2};
                    for (std::size_t k = 0; k < 3; ++k) {
                        corner[k].position = *p[k];
                        corner[k].normal = detail::normalized(detail::mul(nm, normals[3 * t + k]));
                        corner[k].w = ps.projection.perspective ? -(*p[k])[2] : 1.0;
                        if (o.shading == Shading::gouraud) corner[k].colour = clamp01(shade(*p[k], corner[k].normal));
                    }
                }
            }
            Corner c[3];
            for (int k = 0; k < 3; ++k) {
                const double b[3] = {real(clip[k]->b[0]), real(clip[k]->b[1]), real(clip[k]->b[2])};
                c[k] = blend(b, corner);
            }
            const bool correct = desc.perspective_correct && ps.projection.perspective && o.shading != Shading::flat;
            rasterize(sv, w, h, depth.data(), [&](const Fragment& fr) {
                const std::size_t i = static_cast<std::size_t>(fr.y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(fr.x);
                covered[i] = 1;
                if (o.shading == Shading::flat) {
                    colour[i] = flat;
                    return;
                }
                // The exact screen-space weights at the pixel centre (integers below 2^53: exact in double).
                const double px = 16.0 * fr.x + 8 - sv[0].x, py = 16.0 * fr.y + 8 - sv[0].y;
                const double dx10 = double(sv[1].x) - sv[0].x, dy10 = double(sv[1].y) - sv[0].y;
                const double dx20 = double(sv[2].x) - sv[0].x, dy20 = double(sv[2].y) - sv[0].y;
                const double area = dx10 * dy20 - dx20 * dy10;
                const double l1 = (px * dy20 - dx20 * py) / area, l2 = (dx10 * py - px * dy10) / area;
                double l[3] = {1 - l1 - l2, l1, l2};
                if (correct) {
                    const double s = l[0] / c[0].w + l[1] / c[1].w + l[2] / c[2].w;
                    for (int k = 0; k < 3; ++k) l[k] = l[k] / c[k].w / s;
                }
                const Corner here = blend(l, c);
                colour[i] = o.shading == Shading::gouraud ? here.colour : clamp01(shade(here.position, interpolated_normal(here.normal)));
            });
        });
    }

    Image img = blank_image(scene);
    img.covered = covered;
    for (std::size_t i = 0; i < n; ++i) {
        const Real3& c = colour[i];
        for (std::size_t k = 0; k < 3; ++k) img.shade[3 * i + k] = static_cast<std::uint8_t>(q(c[k], 255));
        // The pixel format's own rounding, applied to the exact colour, then shown as 8 bits.
        double shown[3] = {c[0], c[1], c[2]};
        if (scene.format == PixelFormat::rgb565) {
            shown[0] = q(c[0], 31) / 31;
            shown[1] = q(c[1], 63) / 63;
            shown[2] = q(c[2], 31) / 31;
        } else if (scene.format == PixelFormat::grey8 || scene.format == PixelFormat::grey4) {
            const double levels = scene.format == PixelFormat::grey8 ? 255 : 15;
            const double y = q((77 * std::clamp(c[0], 0.0, 1.0) + 150 * std::clamp(c[1], 0.0, 1.0) + 29 * std::clamp(c[2], 0.0, 1.0)) / 256, levels) / levels;
            shown[0] = shown[1] = shown[2] = y;
        }
        for (std::size_t k = 0; k < 3; ++k) img.pixels[3 * i + k] = static_cast<std::uint8_t>(q(shown[k], 255));
    }
    return img;
}

}  // namespace glint::sim
