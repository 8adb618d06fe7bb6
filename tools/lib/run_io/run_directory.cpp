#include "run_directory.hpp"

#include "reference_engine/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <string_view>

namespace gfdr::analysis {

namespace {

using nlohmann::json;

const json& require(const json& object, const char* key, const std::filesystem::path& file,
                    const char* where) {
    if (!object.is_object() || !object.contains(key))
        throw gfdr::ConfigError(file.string() + ": " + where + " lacks key \"" + key + "\"");
    return object.at(key);
}

double require_number(const json& object, const char* key, const std::filesystem::path& file,
                      const char* where) {
    const json& v = require(object, key, file, where);
    if (!v.is_number())
        throw gfdr::ConfigError(file.string() + ": " + where + "." + key +
                                " must be a number, got " + v.dump());
    return v.get<double>();
}

void require_positive(double value, const char* key, const std::filesystem::path& file) {
    if (!(std::isfinite(value) && value > 0.0))
        throw gfdr::ConfigError(file.string() + ": scene." + key + " must be > 0, got " +
                                std::to_string(value));
}

RunScene read_scene(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw gfdr::ConfigError(file.string() + ": cannot open (missing file?)");
    json summary;
    try {
        summary = json::parse(in);
    } catch (const json::parse_error& e) {
        throw gfdr::ConfigError(file.string() + ": not valid JSON (" + e.what() + ")");
    }
    const json& scene = require(summary, "scene", file, "summary");
    RunScene s;
    s.json = scene;
    const json& particles = require(scene, "particles", file, "scene");
    if (!particles.is_number_integer() || particles.get<long long>() < 1)
        throw gfdr::ConfigError(file.string() +
                                ": scene.particles must be a positive integer, got " +
                                particles.dump());
    s.particles = particles.get<long long>();
    s.width = require_number(scene, "width", file, "scene");
    s.gravity = require_number(scene, "gravity", file, "scene");
    s.restitution = require_number(scene, "restitution", file, "scene");
    s.wall_temperature = require_number(scene, "wall_temperature", file, "scene");
    s.sample_interval = require_number(scene, "sample_interval", file, "scene");
    require_positive(s.width, "width", file);
    require_positive(s.gravity, "gravity", file);
    require_positive(s.sample_interval, "sample_interval", file);
    if (scene.contains("gravity_step") && !scene.at("gravity_step").is_null()) {
        const json& step = scene.at("gravity_step");
        GravityStep g;
        g.time = require_number(step, "time", file, "scene.gravity_step");
        g.delta = require_number(step, "delta", file, "scene.gravity_step");
        if (!(std::isfinite(g.delta) && g.delta != 0.0 && s.gravity + g.delta > 0.0))
            throw gfdr::ConfigError(file.string() +
                                    ": scene.gravity_step.delta must be non-zero with "
                                    "g + delta > 0, got " +
                                    std::to_string(g.delta));
        s.gravity_step = g;
    }
    return s;
}

// "this_run" of summary.json, if the file has it with all the keys used (older and fake runs
// do not); a malformed one is an error.
std::optional<RunTotals> read_this_run(const std::filesystem::path& file) {
    std::ifstream in(file);
    const json summary = json::parse(in);
    if (!summary.contains("this_run") || !summary.at("this_run").contains("counts")) return {};
    const json& run = summary.at("this_run");
    RunTotals t;
    t.duration = require_number(summary, "end_time", file, "summary") -
                 require_number(summary, "start_time", file, "summary");
    t.bottom_wall_collisions = require_number(require(run, "counts", file, "this_run"),
                                              "bottom_wall_collisions", file, "this_run.counts");
    const json& totals = require(run, "totals", file, "this_run");
    t.bottom_wall_energy = require_number(totals, "bottom_wall_energy", file, "this_run.totals");
    t.dissipated_energy = require_number(totals, "dissipated_energy", file, "this_run.totals");
    if (!(t.duration > 0.0))
        throw gfdr::ConfigError(file.string() + ": end_time - start_time must be > 0");
    return t;
}

} // namespace

RunDirectory read_run_directory(const std::filesystem::path& directory) {
    if (!std::filesystem::is_directory(directory))
        throw gfdr::ConfigError(directory.string() + ": not a directory");
    RunDirectory run;
    run.path = directory;
    run.scene = read_scene(directory / "summary.json");
    run.this_run = read_this_run(directory / "summary.json");

    constexpr std::array<std::string_view, 4> series_columns{"time", "Z", "Vz", "K"};
    const std::filesystem::path series_file = directory / "timeseries.tsv";
    TsvTable series = read_tsv_table(series_file, series_columns);
    if (series.rows() < 4)
        throw gfdr::ConfigError(series_file.string() + ": only " + std::to_string(series.rows()) +
                                " rows (need at least 4)");
    run.series.time = series.column("time");
    run.series.height = series.column("Z");
    run.series.velocity = series.column("Vz");
    run.series.kinetic_energy = series.column("K");
    const auto has = [&](std::string_view name) {
        return std::find(series.header.begin(), series.header.end(), name) != series.header.end();
    };
    if (has("Kx") && has("Kz")) {
        run.series.kinetic_x = series.column("Kx");
        run.series.kinetic_z = series.column("Kz");
    }
    // Uniform spacing by sample_interval: the spectra and the step transform assume it. The
    // times carry 17 digits, so 1e-6 of an interval is a generous roundoff allowance.
    const double dt = run.scene.sample_interval;
    const double t0 = run.series.time.front();
    for (std::size_t k = 0; k < run.series.time.size(); ++k) {
        const double expected = t0 + static_cast<double>(k) * dt;
        if (std::abs(run.series.time[k] - expected) > 1e-6 * dt + 1e-12 * std::abs(expected))
            throw gfdr::ConfigError(series_file.string() + ": row " + std::to_string(k + 1) +
                                    " is at time " + std::to_string(run.series.time[k]) +
                                    ", expected " + std::to_string(expected) +
                                    " (rows must be sample_interval apart)");
        if (!std::isfinite(run.series.height[k]) || !std::isfinite(run.series.velocity[k]) ||
            !std::isfinite(run.series.kinetic_energy[k]))
            throw gfdr::ConfigError(series_file.string() + ": row " + std::to_string(k + 1) +
                                    " has a non-finite Z, Vz or K");
    }

    constexpr std::array<std::string_view, 1> profile_columns{"z"};
    run.profile = read_tsv_table(directory / "profile.tsv", profile_columns);
    return run;
}

} // namespace gfdr::analysis
