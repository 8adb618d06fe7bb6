// One `simulate` run directory: timeseries.tsv, profile.tsv and summary.json (the format of the
// engine issue), read and checked in one place.
#pragma once

#include "tsv_table.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gfdr::analysis {

struct GravityStep {
    double time = 0.0;  // t_step, on the time series' clock
    double delta = 0.0; // Δg
};

// The fields of summary.json's "scene" that the analysis uses; `json` keeps the whole object.
struct RunScene {
    nlohmann::json json;
    long long particles = 0; // N (M = N with m = 1)
    double width = 0.0;      // L
    double gravity = 0.0;    // g
    double restitution = 0.0;
    double wall_temperature = 0.0;
    double sample_interval = 0.0;
    std::optional<GravityStep> gravity_step;
};

struct RunTimeSeries {
    std::vector<double> time;           // τ
    std::vector<double> height;         // Z, σ
    std::vector<double> velocity;       // V_z, σ/τ
    std::vector<double> kinetic_energy; // K per disk, k_B T0
    // Its x and z parts (timeseries.tsv's Kx, Kz), empty where the table has no such columns.
    std::vector<double> kinetic_x, kinetic_z;
};

// What summary.json's "this_run" says of the run alone (not since t = 0: a restart's run counts
// from its own start), where it is there.
struct RunTotals {
    double duration = 0.0; // end_time - start_time, τ
    double bottom_wall_collisions = 0.0;
    double bottom_wall_energy = 0.0; // injected by the wall, k_B T0
    double dissipated_energy = 0.0;  // lost in pair collisions, k_B T0
};

struct RunDirectory {
    std::filesystem::path path;
    RunScene scene;
    std::optional<RunTotals> this_run;
    RunTimeSeries series;
    TsvTable profile;
};

// Throws ConfigError naming the file for anything missing or malformed: absent files, JSON
// syntax, missing or mistyped scene keys, non-positive N, L, g or sample interval, missing
// columns, fewer than 4 rows, or rows not uniformly spaced by sample_interval. Kx and Kz are read
// when the table has both.
RunDirectory read_run_directory(const std::filesystem::path& directory);

} // namespace gfdr::analysis
