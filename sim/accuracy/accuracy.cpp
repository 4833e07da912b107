// Accuracy measurements of the fixed-point core against the double judge. See glint_sim/accuracy.hpp.
#include "glint_sim/accuracy.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <type_traits>

#include "glint/illumination.hpp"
#include "glint_sim/exponents.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/reference.hpp"

namespace glint::sim {

namespace {
constexpr double lsb = 1.0 / 255.0;
constexpr std::int64_t one30 = std::int64_t{1} << 30;

double table_value(const PowerTable<>& t, std::int64_t x_raw) {
    return t(q2_30::from_raw(static_cast<std::int32_t>(x_raw))).raw / 32768.0;
}
}  // namespace

TableAccuracy measure_table(const PowerTable<>& table, double n) {
    TableAccuracy r;
    r.n = n;
    auto check = [&](std::int64_t x_raw, double v) {
        const double e = std::fabs(v - std::pow(std::ldexp(static_cast<double>(x_raw), -30), n)) / lsb;
        if (e > r.max_error_lsb) {
            r.max_error_lsb = e;
            r.worst_x = std::ldexp(static_cast<double>(x_raw), -30);
        }
    };
    check(one30, table_value(table, one30));
    const std::int64_t step = std::int64_t{1} << table.shift;
    const std::int64_t half = table.shift == 0 ? 0 : step / 2;
    double previous = 2.0;
    for (std::uint32_t tk = 0; tk <= table.tk_end; ++tk) {
        // Inputs whose rounded t equals tk: t in [tk·step − half, tk·step + step − half − 1] (clipped to [0, 2^30]).
        std::int64_t t_lo = static_cast<std::int64_t>(tk) * step - half;
        std::int64_t t_hi = t_lo + step - 1;
        if (t_lo < 0) t_lo = 0;
        if (t_hi > one30) t_hi = one30;
        if (t_lo > one30) break;
        if (tk == table.tk_end) t_hi = one30;  // the rest of [0, 1] returns 0: its largest input is the worst
        const double v_hi = table_value(table, one30 - t_lo);
        const double v_lo = table_value(table, one30 - t_hi);
        if (v_hi != v_lo && tk != table.tk_end) r.classes_constant = false;
        if (v_hi > previous) r.monotone = false;
        if (v_lo > v_hi) r.monotone = false;
        previous = v_lo;
        check(one30 - t_lo, v_hi);
        check(one30 - t_hi, v_lo);
        ++r.classes;
    }
    check(0, table_value(table, 0));
    return r;
}

const std::vector<double>& standard_exponents() {
    static const std::vector<double> all = [] {
        std::vector<double> v(listed_exponents.begin(), listed_exponents.end());
        v.insert(v.end(), random_exponents.begin(), random_exponents.end());
        return v;
    }();
    return all;
}

double ErrorStats::bin_low(std::size_t i) {
    return i <= 10 ? 0.05 * static_cast<double>(i) : std::ldexp(1.0, static_cast<int>(i) - 11);
}

std::string ErrorStats::summary() const {
    std::ostringstream o;
    o.precision(4);
    o << samples << " channels: max " << max_lsb << " LSB, mean " << mean_lsb << " LSB\n";
    for (std::size_t i = 0; i < histogram.size(); ++i) {
        if (i > 10 && histogram[i] == 0) continue;
        char label[64];
        if (i + 1 < histogram.size())
            std::snprintf(label, sizeof label, "  [%5.2f, %5.2f) LSB", bin_low(i), bin_low(i + 1));
        else
            std::snprintf(label, sizeof label, "  >= %5.2f LSB     ", bin_low(i));
        o << label << ": " << histogram[i] << '\n';
    }
    o << "  worst: case " << worst_case << ": " << worst;
    return o.str();
}

namespace {

struct Rng {
    std::uint64_t state;
    double uniform() { return static_cast<double>(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0); }
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    double log_uniform(double a, double b) { return a * std::pow(b / a, uniform()); }
    int below(int n) { return static_cast<int>(uniform() * n); }
    bool chance(double p) { return uniform() < p; }
};

ref::V3 add(ref::V3 a, ref::V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
ref::V3 mul(double k, ref::V3 a) { return {k * a.x, k * a.y, k * a.z}; }
double dot3(ref::V3 a, ref::V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
ref::V3 unit3(ref::V3 a) { return mul(1.0 / std::sqrt(dot3(a, a)), a); }
ref::V3 random_unit(Rng& g) {
    for (;;) {
        const ref::V3 v{g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1)};
        const double l2 = dot3(v, v);
        if (l2 > 1e-4 && l2 <= 1) return unit3(v);
    }
}
// A unit vector at angle ~theta from `around`.
ref::V3 perturb(Rng& g, ref::V3 around, double theta) {
    const ref::V3 r = random_unit(g);
    ref::V3 side = add(r, mul(-dot3(r, around), around));
    if (dot3(side, side) < 1e-12) return around;
    side = unit3(side);
    return add(mul(std::cos(theta), around), mul(std::sin(theta), side));
}

template <typename T>
ref::V3 real3(const Vec3<T>& v) { return {real(v.x), real(v.y), real(v.z)}; }

struct Tables {
    std::vector<double> n;
    std::vector<std::unique_ptr<PowerTable<>>> table;
};

Tables make_tables(double max_n, std::uint64_t seed) {
    Tables t;
    for (double n : standard_exponents())
        if (n <= max_n) t.n.push_back(n);
    Rng g{seed ^ 0x7AB1E5ull};
    for (int i = 0; i < 40; ++i) t.n.push_back(g.log_uniform(1.0, max_n));
    for (double n : t.n) t.table.push_back(std::make_unique<PowerTable<>>(power_table_at_run_time(n)));
    return t;
}

template <typename Dir>
void run_cases(const ModelOptions& o, ErrorStats& s) {
    const Tables tables = make_tables(o.max_n, o.seed);
    const int table_count = static_cast<int>(tables.n.size());
    double sum = 0;
    for (std::uint64_t k = o.first_case; k < o.first_case + o.cases; ++k) {
        Rng g{o.seed * 0x9E3779B97F4A7C15ull + k};
        LightSet<8> set;
        std::vector<ref::Light> rl;
        ref::Material rm;
        Material m;

        // Surface point, normal (sometimes not unit), eye.
        const auto p = quantize3<q16_16>(g.uniform(-8, 8), g.uniform(-8, 8), g.uniform(-8, 8));
        const ref::V3 n_dir = random_unit(g);
        const double n_len = g.chance(0.7) ? 1.0 : g.uniform(0.3, 1.7);
        const Vec3<Dir> normal = quantize3<Dir>(n_len * n_dir.x, n_len * n_dir.y, n_len * n_dir.z);
        const ref::V3 nq = unit3(real3(normal));
        const ref::V3 v_dir = g.chance(0.8) ? perturb(g, nq, g.uniform(0, 1.5)) : random_unit(g);
        const double eye_dist = g.log_uniform(0.5, 200);
        const auto eye = quantize3<q16_16>(real(p.x) + eye_dist * v_dir.x, real(p.y) + eye_dist * v_dir.y,
                                           real(p.z) + eye_dist * v_dir.z);
        const ref::V3 vq = unit3(add(real3(eye), mul(-1, real3(p))));

        // Material.
        for (std::size_t c = 0; c < 3; ++c) {
            m.ka[c] = quantize<u1_15>(g.uniform());
            m.kd[c] = quantize<u1_15>(g.uniform());
            m.ks[c] = quantize<u1_15>(g.uniform());
            rm.ka[c] = real(m.ka[c]);
            rm.kd[c] = real(m.kd[c]);
            rm.ks[c] = real(m.ks[c]);
        }
        const int ti = g.below(table_count);
        rm.specular = g.chance(0.9);
        m.shininess = rm.specular ? tables.table[static_cast<std::size_t>(ti)].get() : nullptr;
        rm.n = tables.n[static_cast<std::size_t>(ti)];
        rm.blinn = !o.directional_phong && g.chance(0.5);
        m.model = rm.blinn ? SpecularModel::blinn_phong : SpecularModel::phong;

        std::array<double, 3> ia{};
        for (std::size_t c = 0; c < 3; ++c) {
            set.ambient[c] = quantize<u5_11>(g.uniform(0, 0.3));
            ia[c] = real(set.ambient[c]);
        }

        // Lights.
        set.count = static_cast<std::uint8_t>(1 + g.below(8));
        std::string kinds;
        for (int i = 0; i < set.count; ++i) {
            Light& L = set.light[static_cast<unsigned>(i)];
            ref::Light r;
            const int kind = o.directional_phong ? 0 : g.below(o.spots ? 3 : 2);
            ref::V3 l_dir;
            const double mode = g.uniform();
            if (mode < 0.4) {
                l_dir = perturb(g, nq, g.uniform(0, 1.5707));
            } else if (mode < 0.6) {
                l_dir = perturb(g, nq, 1.5707963 + g.uniform(-0.02, 0.01));  // grazing
            } else {
                // Near the highlight: L close to the mirror image of V, within a few lobe widths.
                const ref::V3 mirror = add(mul(2 * dot3(nq, vq), nq), mul(-1, vq));
                l_dir = perturb(g, dot3(mirror, nq) > 0 ? mirror : nq, g.uniform(0, 3.0) / std::sqrt(rm.n));
            }
            for (std::size_t c = 0; c < 3; ++c) {
                L.intensity[c] = quantize<u5_11>(g.uniform(0, o.max_intensity));
                r.ip[c] = real(L.intensity[c]);
            }
            if (kind == 0) {
                L.type = LightType::directional;
                L.direction = quantize3<q2_30>(l_dir.x, l_dir.y, l_dir.z);
                r.kind = ref::Kind::directional;
                r.direction = real3(L.direction);
                kinds += 'D';
            } else {
                const double d = g.log_uniform(0.05, 1000);
                L.position = quantize3<q20_12>(real(p.x) + d * l_dir.x, real(p.y) + d * l_dir.y, real(p.z) + d * l_dir.z);
                r.position = real3(L.position);
                const double a = g.chance(0.5) ? 1.0 : (g.chance(0.5) ? 0.0 : g.uniform(0, 10));
                const double b = g.chance(0.5) ? 0.0 : g.log_uniform(1e-4, 10);
                const double c = g.chance(0.5) ? 0.0 : g.log_uniform(1e-4, 100);
                L.attenuation = {quantize<u16_16>(a), quantize<u16_16>(b), quantize<u16_16>(c)};
                r.a = real(L.attenuation.a);
                r.b = real(L.attenuation.b);
                r.c = real(L.attenuation.c);
                if (kind == 1) {
                    L.type = LightType::point;
                    r.kind = ref::Kind::point;
                    kinds += 'P';
                } else {
                    L.type = LightType::spot;
                    r.kind = ref::Kind::spot;
                    const double cutoff = g.uniform(0, 1.5707963);
                    const ref::V3 axis = perturb(g, mul(-1, l_dir), g.uniform(0, 1.2) * cutoff);
                    L.direction = quantize3<q2_30>(axis.x, axis.y, axis.z);
                    r.direction = real3(L.direction);
                    L.cutoff_chord = quantize<q2_30>(2 * std::sin(cutoff / 2));
                    r.cos_cutoff = 1 - real(L.cutoff_chord) * real(L.cutoff_chord) / 2;  // the same angle
                    if (g.chance(0.7)) {
                        const int fi = g.below(table_count);
                        L.falloff = tables.table[static_cast<std::size_t>(fi)].get();
                        r.falloff = tables.n[static_cast<std::size_t>(fi)];
                    }
                    kinds += 'S';
                }
            }
            rl.push_back(r);
        }

        auto evaluate = [&]() -> Rgb<u1_15> {
            if constexpr (std::is_same_v<Dir, q2_30>) {
                if (o.directional_phong) {
                    // In view space, as the renderer calls it: the eye at the origin.
                    const std::int32_t nr[3] = {normal.x.raw, normal.y.raw, normal.z.raw};
                    const std::int32_t pr[3] = {p.x.raw - eye.x.raw, p.y.raw - eye.y.raw, p.z.raw - eye.z.raw};
                    return glint::detail::DirectionalPhong<8>(m, set, true)(nr, pr);
                }
            }
            return illuminate(SurfacePoint<Dir>{p, normal}, eye, m, set);
        };
        const Rgb<u1_15> fixed = evaluate();
        const auto exact = ref::illuminate(real3(p), real3(normal), real3(eye), rm, ia, rl);
        for (std::size_t c = 0; c < 3; ++c) {
            const double want = std::min(std::max(exact[c], 0.0), 1.0);
            const double e = std::fabs(real(fixed[c]) - want) / lsb;
            sum += e;
            ++s.samples;
            std::size_t bin = s.histogram.size() - 1;
            while (bin > 0 && e < ErrorStats::bin_low(bin)) --bin;
            ++s.histogram[bin];
            if (e > s.max_lsb) {
                s.max_lsb = e;
                s.worst_case = k;
                std::ostringstream w;
                w << "channel " << c << ", lights " << kinds << ", n = " << rm.n << (rm.blinn ? " (Blinn)" : " (Phong)")
                  << (rm.specular ? "" : " no specular") << ", fixed " << real(fixed[c]) * 255 << ", judge "
                  << want * 255 << " (8-bit units)";
                s.worst = w.str();
            }
        }
    }
    s.mean_lsb = s.samples ? sum / static_cast<double>(s.samples) : 0;
}

}  // namespace

ErrorStats compare_model(const ModelOptions& options) {
    ErrorStats s;
    if (options.fast_directions)
        run_cases<q2_14>(options, s);
    else
        run_cases<q2_30>(options, s);
    return s;
}

}  // namespace glint::sim
