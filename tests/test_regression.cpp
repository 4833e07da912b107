// The accuracy guard: every example scene in every shading mode, fixed point against the double reference, may
// not fall below the committed baseline (tests/baseline/accuracy.csv): max LSB no higher, PSNR no more than
// 0.01 dB lower, share of exact pixels no more than 0.1 % (of the covered pixels) lower. A scene without a
// baseline, or a baseline without its scene, fails too. Regenerate: tests/baseline/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

using namespace glint::sim;

namespace {

struct Baseline {
    double max_lsb = 0, psnr = 0, exact = 0;
};

double number(const std::string& s) {
    if (s == "inf") return std::numeric_limits<double>::infinity();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0') throw std::runtime_error("not a number: \"" + s + "\"");
    return v;
}

std::map<std::string, Baseline> read_baseline(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    std::map<std::string, Baseline> out;
    std::string line;
    bool header = false;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (!header) {
            if (line != "scene,mode,max_lsb,psnr_db,exact_share") throw std::runtime_error(path + ": unexpected header " + line);
            header = true;
            continue;
        }
        std::vector<std::string> f;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) f.push_back(cell);
        if (f.size() != 5) throw std::runtime_error(path + ": expected 5 fields: " + line);
        out[f[0] + " " + f[1]] = {number(f[2]), number(f[3]), number(f[4])};
    }
    return out;
}

const char* mode_key(Shading m) { return m == Shading::flat ? "flat" : m == Shading::gouraud ? "gouraud" : "phong"; }

}  // namespace

TEST(Regression, EveryExampleSceneIsAtLeastAsAccurateAsItsBaseline) {
    // $GLINT_ACCURACY_BASELINE: another baseline file (to see the guard fail on a doctored one).
    const char* env = std::getenv("GLINT_ACCURACY_BASELINE");
    const std::string path = env != nullptr ? env : GLINT_BASELINE;
    std::map<std::string, Baseline> baseline;
    ASSERT_NO_THROW(baseline = read_baseline(path)) << path;
    std::vector<std::string> scenes;
    for (const auto& e : std::filesystem::directory_iterator(GLINT_SCENES))
        if (e.path().extension() == ".toml" && e.path().filename() != "gallery.toml") scenes.push_back(e.path().filename().string());
    std::sort(scenes.begin(), scenes.end());
    ASSERT_GE(scenes.size(), 12u);
    std::size_t checked = 0;
    for (const std::string& file : scenes) {
        const Scene scene = load_scene(std::string(GLINT_SCENES) + "/" + file);
        for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
            const std::string key = file + " " + mode_key(mode);
            const auto it = baseline.find(key);
            if (it == baseline.end()) {
                ADD_FAILURE() << key << ": no baseline in " << path << " (a new scene? regenerate it: tests/baseline/README.md)";
                continue;
            }
            RenderOptions opt;
            opt.shading = mode;
            const Comparison c = compare(render_fixed(scene, opt), render_reference(scene, opt));
            const Baseline& b = it->second;
            char now[160], then[160];
            std::snprintf(now, sizeof now, "max %.0f LSB, PSNR %.4f dB, exact %.4f %%", c.max_all(), c.psnr, 100 * c.exact_share);
            std::snprintf(then, sizeof then, "max %.0f LSB, PSNR %.4f dB, exact %.4f %%", b.max_lsb, b.psnr, 100 * b.exact);
            std::printf("%-36s %-8s now %s; baseline %s\n", file.c_str(), mode_key(mode), now, then);
            EXPECT_LE(c.max_all(), b.max_lsb) << key << ": max error above the baseline: now " << now << ", baseline " << then;
            // inf (identical images) >= inf; a finite PSNR where the baseline had inf fails.
            EXPECT_TRUE(c.psnr >= b.psnr - 0.01) << key << ": PSNR more than 0.01 dB below the baseline: now " << now << ", baseline " << then;
            EXPECT_GE(c.exact_share, b.exact - 0.001) << key << ": share of exact pixels more than 0.1 % below the baseline: now " << now
                                                      << ", baseline " << then;
            baseline.erase(it);
            ++checked;
        }
    }
    for (const auto& [key, b] : baseline) ADD_FAILURE() << key << ": in the baseline but no longer an example scene and mode (regenerate it)";
    EXPECT_EQ(checked, 3 * scenes.size());
}
