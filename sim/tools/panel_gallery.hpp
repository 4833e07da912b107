// glint-sim panels: one scene on every panel glint drives, as each glass would show it.
#pragma once

#include <string>

namespace glint::sim {

// Writes <out_dir>/<panel>.png for every panel (rotation 0; the one-bit panels once per dither mode) and
// <out_dir>/README.md, a page of them. Everything is rendered before anything is written.
int run_panel_gallery(const std::string& scene_path, const std::string& out_dir, int frame);

}  // namespace glint::sim
