// Small scenes for the engine tests, as TOML text (parsed by the real scene reader).
#pragma once

#include "reference_engine/scene.hpp"

#include <string>

namespace gfdr::test {

inline Scene scene_from(const std::string& toml) {
    return parse_scene(toml, "<test scene>");
}

// A dense column: N_z = 15 monolayers on a narrow strip, strong gravity.
inline const char* dense_column = R"(
[system]
particles = 150
width = 10.0
gravity = 0.5
restitution = 1.0
[initial]
area_fraction = 0.5
[run]
duration = 50.0
sample_interval = 0.5
seed = 11
)";

// A dilute column: few disks, long flights.
inline const char* dilute_column = R"(
[system]
particles = 40
width = 40.0
gravity = 0.05
[initial]
area_fraction = 0.05
[run]
duration = 400.0
seed = 12
)";

// An inelastic column with the TC model at its default.
inline const char* inelastic_column = R"(
[system]
particles = 120
width = 12.0
gravity = 0.2
restitution = 0.8
[run]
duration = 60.0
seed = 13
)";

// A column whose gravity steps from 0.2 to 0.26 at t = 5.
inline const char* gravity_step_column = R"(
[system]
particles = 100
width = 10.0
gravity = 0.2
restitution = 0.95
[run]
duration = 60.0
seed = 14
[gravity_step]
time = 5.0
delta = 0.06
)";

// A closed elastic box without gravity at area fraction ~0.5.
inline const char* closed_box = R"(
[system]
particles = 200
width = 20.0
gravity = 0.0
bottom_wall = "elastic"
top_wall_height = 15.7
[run]
duration = 100.0
seed = 15
)";

} // namespace gfdr::test
