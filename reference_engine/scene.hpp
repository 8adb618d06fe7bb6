// What to simulate: plain data, parsed and validated in one place (scene.cpp). Units: disk
// diameter sigma = 1, disk mass m = 1, k_B = 1; time in sigma (m / k_B T0)^(1/2) when the
// wall temperature T0 = 1.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gfdr {

enum class BottomWall { thermal, elastic };

// g -> g + delta at `time` (response measurements).
struct GravityStep {
    double time = 0.0;
    double delta = 0.0;
};

struct Scene {
    std::string source = "<scene>"; // file the scene came from, for messages

    // [system]
    int particles = 0;
    double width = 0.0;   // periodic in x
    double gravity = 0.0; // along -z
    double restitution = 1.0;
    double wall_temperature = 1.0;
    BottomWall bottom_wall = BottomWall::thermal;
    std::optional<double> top_wall_height; // elastic top wall; none by default

    // [initial]
    double initial_area_fraction = 0.2; // of the band the disks are placed in (open top)
    std::string initial_checkpoint;     // empty: random positions, Maxwellian velocities

    // [run] A run lasts equilibration + duration from its start; its samples fall on the grid
    // k * sample_interval (absolute time) from start + equilibration to the end.
    double equilibration = 0.0;
    double duration = 0.0;
    double sample_interval = 1.0;
    double profile_bin_width = 1.0;
    std::uint64_t seed = 1;
    std::uint64_t realization = 0;
    std::optional<GravityStep> gravity_step;

    // [collapse] Inelastic-collapse policies.
    // TC model (Luding & McNamara, Granular Matter 1, 113 (1998)): a collision is elastic if
    // either partner had a pair collision less than tc_model_time ago. Default 1e-5: far below
    // the mean free time of the densest layers of the paper's systems (about 0.1), so it only
    // acts on collapsing clusters. 0 turns the model off.
    double tc_model_time = 1e-5;
    // Stall watchdog: a disk that has more than watchdog_collisions consecutive pair collisions,
    // each within watchdog_interval of the previous one, stops the run with a SimulationError.
    double watchdog_interval = 1e-9;
    std::int64_t watchdog_collisions = 100000;

    // [numerics]
    double cell_size = 0.0;   // minimum cell edge (>= sigma); 0: automatic (cell_size_for)
    double grid_height = 0.0; // top of the cell grid; 0: automatic. The top row is unbounded.
};

// One `key=value` override (dotted key as in the file: "system.restitution=0.99").
struct SceneOverride {
    std::string key;
    std::string value;
};

// Parses and validates; throws ConfigError naming file, field, value and valid range.
Scene load_scene(const std::string& path, const std::vector<SceneOverride>& overrides = {});
Scene parse_scene(const std::string& toml_text, const std::string& source,
                  const std::vector<SceneOverride>& overrides = {});
SceneOverride parse_override(const std::string& assignment);

// The scene as TOML text that parse_scene reads back to the same Scene.
std::string scene_to_toml(const Scene& scene);

// Height up to which the initial band extends (open top), or the box (top wall).
double initial_band_top(const Scene& scene);

// The disk-weighted mean area fraction the scene is expected to reach: N pi/4 / (L H) in a
// closed box; in a column, the hydrostatic column (Henderson's equation of state) at the wall
// temperature, or for an inelastic open column on a thermal wall at the granular temperature
// of the paper's fit (scene.cpp). Inelastic columns cluster, so are denser than this.
double expected_area_fraction(const Scene& scene);

// The cell edge the engine uses: numerics.cell_size, or when it is 0 the size bench_events
// measures fastest (docs/performance.md) by the expected area fraction: 2 sigma below
// automatic_coarse_cell_threshold, 1.5 sigma below automatic_cell_threshold (each only where
// 4 such cells fit across), else 1 sigma; always 1 sigma for an inelastic scene that is not
// an open column on a thermal wall (it cools and packs without bound) or that clusters
// (the paper's Lambda above 3).
inline constexpr double automatic_coarse_cell_threshold = 0.06;
inline constexpr double automatic_cell_threshold = 0.1;
double cell_size_for(const Scene& scene);

} // namespace gfdr
