#include "realization_adapter.hpp"

#include "reference_engine/errors.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace gfdr::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string number(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

// A column of a table, or NaN for every row where it has none.
std::vector<double> column_or_nan(const TsvTable& table, std::string_view name) {
    for (std::size_t c = 0; c < table.header.size(); ++c)
        if (table.header[c] == name) return table.columns[c];
    // NOLINTNEXTLINE(modernize-return-braced-init-list): braces would make a list of two values
    return std::vector<double>(table.rows(), kNaN);
}

std::vector<ProfileRow> profile_rows(const TsvTable& table) {
    const char* const names[] = {"z",     "number_density", "area_fraction", "kinetic_energy",
                                 "m_vx2", "m_vz2",          "count"};
    std::vector<std::vector<double>> c;
    for (const char* name : names) c.push_back(column_or_nan(table, name));
    std::vector<ProfileRow> rows;
    for (std::size_t i = 0; i < table.rows(); ++i)
        rows.push_back({c[0][i], c[1][i], c[2][i], c[3][i], c[4][i], c[5][i], c[6][i]});
    return rows;
}

Scene reduction_scene(const RunDirectory& run) {
    const RunScene& s = run.scene;
    Scene scene;
    scene.source = run.path.string();
    scene.particles = static_cast<int>(s.particles);
    scene.width = s.width;
    scene.gravity = s.gravity;
    scene.restitution = s.restitution;
    scene.wall_temperature = s.wall_temperature;
    scene.sample_interval = s.sample_interval;
    return scene;
}

} // namespace

std::size_t step_index(const RunDirectory& run) {
    const double dt = run.scene.sample_interval;
    const double position = (run.scene.gravity_step->time - run.series.time.front()) / dt;
    const long long index = std::llround(position);
    if (index < 0 || index + 4 > static_cast<long long>(run.series.time.size()))
        throw ConfigError(run.path.string() +
                          ": gravity step at t = " + number(run.scene.gravity_step->time) +
                          " leaves fewer than 4 samples of the recorded series after it");
    return static_cast<std::size_t>(index);
}

verify::Realization to_realization(const RunDirectory& run, std::size_t first) {
    const RunTimeSeries& s = run.series;
    const bool parts = s.kinetic_x.size() == s.time.size() && s.kinetic_z.size() == s.time.size();
    verify::Realization r;
    for (std::size_t k = first; k < s.time.size(); ++k)
        r.samples.push_back({s.time[k], s.height[k], s.velocity[k], s.kinetic_energy[k],
                             parts ? s.kinetic_x[k] : kNaN, parts ? s.kinetic_z[k] : kNaN});
    r.profile = profile_rows(run.profile);
    if (!r.samples.empty()) {
        r.record_start = r.samples.front().time;
        r.record_end = r.samples.back().time;
    }
    return r;
}

RunRealizations to_realizations(const RunSet& set) {
    RunRealizations out;
    out.scene = reduction_scene(set.any());
    for (const RunDirectory* r : set.steps())
        if (r->scene.sample_interval != out.scene.sample_interval)
            throw ConfigError("stationary runs sample every " + number(out.scene.sample_interval) +
                              ", step run " + r->path.string() + " every " +
                              number(r->scene.sample_interval) +
                              ": the reductions take one sample interval");
    for (const RunDirectory& r : set.stationary) out.stationary.push_back(to_realization(r));
    for (const RunDirectory& r : set.plus) out.plus.push_back(to_realization(r, step_index(r)));
    for (const RunDirectory& r : set.minus) out.minus.push_back(to_realization(r, step_index(r)));
    if (set.has_steps())
        out.relative_step =
            std::fabs(set.steps().front()->scene.gravity_step->delta) / out.scene.gravity;
    return out;
}

} // namespace gfdr::analysis
