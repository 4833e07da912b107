// glint-sim view: a live SDL2 window showing a scene on an emulated panel (glint_sim/panel_emulator.hpp),
// frame after frame, each frame sent as a partial update through the panel's driver.
//
// Conventions
//   - The window shows the emulator's glass() (the viewer's picture, glass_width x glass_height at every
//     rotation: a rotation turns the picture on the glass), each panel pixel a scale x scale block, nothing
//     else: a screenshot of the window is the glass pixel for pixel.
//   - Frames are paced to what the real bus allows: the bytes of each update (commands and data) at spi_hz
//     take bytes * 8 / spi_hz seconds, and the next frame does not start sooner.
//   - Errors a user can fix (unknown panel, bad option, bad scene, no display) print one message and return 2.
#pragma once

#include <string>

namespace glint::sim {

struct ViewOptions {
    std::string scene;                   // scene file (TOML)
    std::string panel;                   // a name of glint/panel/panels.hpp
    std::string rotation = "0";          // degrees: 0, 90, 180 or 270
    std::string dither = "diffusion";    // threshold, bayer or diffusion (monochrome panels)
    int scale = 0;                       // window pixels per panel pixel; 0: the largest that fits 960 x 720
    double spi_hz = 0;                   // bus clock; 0: the panel's rated max_spi_hz
    std::string shading;                 // start mode: flat, gouraud or phong; empty: as in the scene
    int pause_at = -1;                   // >= 0: animate frames 0..K, then hold K and print "SHOWING frame K"
};

// Opens the window and runs until the user quits: 0, or 2 with a message on stderr.
int run_view(const ViewOptions& options);

}  // namespace glint::sim
