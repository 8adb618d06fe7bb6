// Scenes shared by the verification cases, built in code (the cases embed their scenes).
#pragma once

#include "reference_engine/scene.hpp"

#include <string>

namespace gfdr::verify {

// A column on the thermal wall at T0 = 1 with open top.
inline Scene column_scene(const std::string& name, int particles, double width, double gravity,
                          double restitution, std::uint64_t seed) {
    Scene scene;
    scene.source = "<" + name + ">";
    scene.particles = particles;
    scene.width = width;
    scene.gravity = gravity;
    scene.restitution = restitution;
    scene.duration = 1.0;
    scene.sample_interval = 1.0;
    scene.profile_bin_width = 2.0;
    scene.seed = seed;
    return scene;
}

} // namespace gfdr::verify
