#include "simulation.hpp"

#include "atomic_file.hpp"
#include "errors.hpp"
#include "run_info.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace gfdr {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

nlohmann::json scene_json(const Scene& scene) {
    nlohmann::json j;
    j["particles"] = scene.particles;
    j["width"] = scene.width;
    j["gravity"] = scene.gravity;
    j["restitution"] = scene.restitution;
    j["wall_temperature"] = scene.wall_temperature;
    j["bottom_wall"] = scene.bottom_wall == BottomWall::thermal ? "thermal" : "elastic";
    j["top_wall_height"] =
        scene.top_wall_height ? nlohmann::json(*scene.top_wall_height) : nlohmann::json(nullptr);
    j["initial_area_fraction"] = scene.initial_area_fraction;
    j["initial_checkpoint"] = scene.initial_checkpoint;
    j["equilibration"] = scene.equilibration;
    j["duration"] = scene.duration;
    j["sample_interval"] = scene.sample_interval;
    j["profile_bin_width"] = scene.profile_bin_width;
    j["seed"] = scene.seed;
    j["realization"] = scene.realization;
    j["gravity_step"] = scene.gravity_step ? nlohmann::json{{"time", scene.gravity_step->time},
                                                            {"delta", scene.gravity_step->delta}}
                                           : nlohmann::json(nullptr);
    j["tc_model_time"] = scene.tc_model_time;
    j["watchdog_interval"] = scene.watchdog_interval;
    j["watchdog_collisions"] = scene.watchdog_collisions;
    j["cell_size"] = cell_size_for(scene);
    j["cell_size_automatic"] = scene.cell_size == 0.0;
    j["grid_height"] = scene.grid_height;
    return j;
}

std::string number(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    return buffer;
}

std::string provenance_header(const Scene& scene) {
    std::ostringstream out;
    out << "# granular-fdr " << version_string() << " (" << compiler_string() << ")\n"
        << "# scene: " << scene.source << "  seed: " << scene.seed
        << "  realization: " << scene.realization << "\n"
        << "# units: sigma = m = k_B T0 = 1 (time in sigma (m/k_B T0)^1/2)\n";
    return out.str();
}

std::string timeseries_text(const Scene& scene, const RunResult& run) {
    std::ostringstream out;
    out << provenance_header(scene)
        << "# time [tau]  Z: centre-of-mass height [sigma]  Vz: its velocity [sigma/tau]\n"
        << "# K, Kx, Kz: kinetic energy per disk, total and x, z parts [k_B T0]\n"
        << "time\tZ\tVz\tK\tKx\tKz\n";
    for (const SystemSample& s : run.timeseries.rows())
        out << number(s.time) << '\t' << number(s.Z) << '\t' << number(s.Vz) << '\t' << number(s.K)
            << '\t' << number(s.Kx) << '\t' << number(s.Kz) << '\n';
    return out.str();
}

std::string profile_text(const Scene& scene, const RunResult& run) {
    std::ostringstream out;
    out << provenance_header(scene) << "# averaged over " << run.profile.samples()
        << " samples; bin width " << number(scene.profile_bin_width) << " sigma\n"
        << "# z: bin centre [sigma]  number_density [1/sigma^2]  area_fraction (centre-based: "
           "n pi sigma^2/4)\n"
        << "# kinetic_energy: per disk in the bin [k_B T0]  m_vx2, m_vz2: <m v_x^2>, <m v_z^2> "
           "[k_B T0]  count: disk-samples\n"
        << "z\tnumber_density\tarea_fraction\tkinetic_energy\tm_vx2\tm_vz2\tcount\n";
    for (const ProfileRow& r : run.profile.rows())
        out << number(r.z) << '\t' << number(r.number_density) << '\t' << number(r.area_fraction)
            << '\t' << number(r.kinetic_energy) << '\t' << number(r.m_vx2) << '\t'
            << number(r.m_vz2) << '\t' << number(r.count) << '\n';
    return out.str();
}

// Counts and totals of the engine (since time 0), or of a run (a difference of two).
nlohmann::json totals_json(const EngineTotals& t) {
    const EventCounts& c = t.counts;
    const Bookkeeping& b = t.books;
    return {{"counts",
             {{"events", c.events},
              {"pair_collisions", c.pair_collisions},
              {"bottom_wall_collisions", c.bottom_wall_collisions},
              {"top_wall_collisions", c.top_wall_collisions},
              {"cell_crossings", c.cell_crossings},
              {"invalidated", c.invalidated},
              {"tc_firings", c.tc_firings}}},
            {"totals",
             {{"bottom_wall_momentum", b.bottom_wall_momentum},
              {"bottom_wall_energy", b.bottom_wall_energy},
              {"top_wall_momentum", b.top_wall_momentum},
              {"dissipated_energy", b.dissipated_energy},
              {"gravity_impulse", t.gravity_impulse}}}};
}

EngineTotals difference(const EngineTotals& end, const EngineTotals& start) {
    EngineTotals d;
    const EventCounts &e = end.counts, &s = start.counts;
    d.counts = {e.events - s.events,
                e.pair_collisions - s.pair_collisions,
                e.bottom_wall_collisions - s.bottom_wall_collisions,
                e.top_wall_collisions - s.top_wall_collisions,
                e.cell_crossings - s.cell_crossings,
                e.invalidated - s.invalidated,
                e.tc_firings - s.tc_firings,
                e.horizon - s.horizon};
    d.books.bottom_wall_momentum =
        end.books.bottom_wall_momentum - start.books.bottom_wall_momentum;
    d.books.bottom_wall_energy = end.books.bottom_wall_energy - start.books.bottom_wall_energy;
    d.books.top_wall_momentum = end.books.top_wall_momentum - start.books.top_wall_momentum;
    d.books.dissipated_energy = end.books.dissipated_energy - start.books.dissipated_energy;
    d.gravity_impulse = end.gravity_impulse - start.gravity_impulse;
    return d;
}

std::string summary_text(const Scene& scene, const RunResult& run) {
    nlohmann::json j;
    j["scene"] = scene_json(scene);
    j["seed"] = scene.seed;
    j["realization"] = scene.realization;
    j["version"] = version_string();
    j["compiler"] = compiler_string();
    j["flags"] = compile_flags();
    j["since_start"] = totals_json(run.at_end);
    j["this_run"] = totals_json(difference(run.at_end, run.at_start));
    double k = 0, kx = 0, kz = 0, z = 0, vz = 0, vz2 = 0;
    const auto& rows = run.timeseries.rows();
    for (const SystemSample& s : rows) {
        k += s.K;
        kx += s.Kx;
        kz += s.Kz;
        z += s.Z;
        vz += s.Vz;
        vz2 += s.Vz * s.Vz;
    }
    const double n = rows.empty() ? 1.0 : static_cast<double>(rows.size());
    j["means"] = {{"K", k / n},
                  {"Kx", kx / n},
                  {"Kz", kz / n},
                  {"Z", z / n},
                  {"Vz", vz / n},
                  {"Vz2", vz2 / n},
                  {"K_COMz", 0.5 * scene.particles * vz2 / n}};
    j["samples"] = rows.size();
    j["first_sample_time"] =
        rows.empty() ? nlohmann::json(nullptr) : nlohmann::json(rows.front().time);
    j["last_sample_time"] =
        rows.empty() ? nlohmann::json(nullptr) : nlohmann::json(rows.back().time);
    j["start_time"] = run.start_time;
    j["end_time"] = run.end_time;
    j["wall_time_s"] = run.wall_seconds;
    j["events_processed"] = run.events_processed;
    j["events_per_second"] =
        run.wall_seconds > 0 ? static_cast<double>(run.events_processed) / run.wall_seconds : 0.0;
    return j.dump(2) + "\n";
}

} // namespace

Engine branch_engine(const Scene& scene, const EngineState& s) {
    if (s.x.size() != static_cast<std::size_t>(scene.particles))
        throw ConfigError(scene.source + ": the starting state holds " +
                          std::to_string(s.x.size()) + " disks: valid range [" +
                          std::to_string(scene.particles) + ", " + std::to_string(scene.particles) +
                          "] (system.particles)");
    // Bring every disk to the state's clock, and restart time at 0.
    std::vector<double> x(s.x.size()), z(s.x.size()), vx(s.x.size()), vz(s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        const double dt = s.now - s.local_time[i];
        x[i] = s.x[i] + s.vx[i] * dt;
        z[i] = s.z[i] + dt * (s.vz[i] - 0.5 * s.gravity * dt);
        vx[i] = s.vx[i];
        vz[i] = s.vz[i] - s.gravity * dt;
    }
    return Engine::from_positions(scene, x, z, vx, vz);
}

Engine make_engine(const Scene& scene) {
    if (scene.initial_checkpoint.empty()) return Engine(scene);
    try {
        return branch_engine(scene, read_checkpoint(scene.initial_checkpoint).state);
    } catch (const ConfigError& error) {
        throw ConfigError(scene.source + ": initial.checkpoint = \"" + scene.initial_checkpoint +
                          "\": " + error.what());
    }
}

std::uint64_t first_grid_point_at_or_after(double from, double interval) {
    if (!(from > 0.0)) return 0;
    auto k = static_cast<std::uint64_t>(std::ceil(from / interval));
    while (k > 0 && static_cast<double>(k - 1) * interval >= from) --k;
    while (static_cast<double>(k) * interval < from) ++k;
    return k;
}

// The last grid point not beyond `end`, with the tolerance that keeps a point a rounding error
// past the end (k * interval for end = k * interval computed another way) in the run.
std::uint64_t last_grid_point_until(double end, double interval) {
    return static_cast<std::uint64_t>(std::floor(end / interval * (1.0 + 1e-15) + 1e-12));
}

std::uint64_t first_grid_point_after(std::uint64_t last_index, double last_interval,
                                     double interval) {
    if (last_interval == interval) return last_index + 1;
    return last_grid_point_until(static_cast<double>(last_index) * last_interval, interval) + 1;
}

namespace {

void report_progress(const Engine& engine, double start, double end, double elapsed,
                     std::uint64_t events) {
    const double done = engine.time() - start;
    const double eta = done > 0 ? elapsed * (end - engine.time()) / done : 0.0;
    std::fprintf(stderr, "\r[simulate] t = %.6g / %.6g  %.3g events/s  ETA %.0f s   ",
                 engine.time(), end, static_cast<double>(events) / elapsed, eta);
}

} // namespace

RunResult run_simulation(Engine& engine, std::uint64_t first_sample, bool quiet,
                         const RunControl& control) {
    const Scene& scene = engine.scene();
    const double interval = scene.sample_interval;
    const volatile std::sig_atomic_t* stop = control.stop;
    RunResult run;
    run.profile = ProfileAccumulator(scene.profile_bin_width, scene.width);
    run.start_time = engine.time();
    run.at_start = engine.totals();
    if (control.resume) {
        run.start_time = control.resume->run_start;
        if (!control.resume->run_start_totals)
            throw ConfigError("the in-progress checkpoint lacks the totals at its run's start "
                              "(written by an older build): resume it with that build, or "
                              "--restart it");
        run.at_start = *control.resume->run_start_totals;
        for (const SystemSample& sample : control.resume->samples) run.timeseries.restore(sample);
        run.profile.restore(control.resume->profile);
    }
    const double end = run.start_time + scene.equilibration + scene.duration;
    // Grid points are visited from the engine's time on (a stop request or an in-progress
    // checkpoint can come at any of them, in the equilibration too) and recorded in the window.
    const std::uint64_t first_recorded = std::max(
        first_sample, first_grid_point_at_or_after(run.start_time + scene.equilibration, interval));
    const std::uint64_t last = last_grid_point_until(end, interval);
    auto last_checkpoint = Clock::now();
    const std::uint64_t first_events = engine.counts().events;
    const auto wall_start = Clock::now();
    auto last_report = wall_start;
    std::uint64_t k = std::max(first_sample, first_grid_point_at_or_after(engine.time(), interval));
    for (; k <= last; ++k) {
        if (stop && *stop) {
            run.stopped = true;
            break;
        }
        engine.advance_to(static_cast<double>(k) * interval);
        if (k >= first_recorded) {
            run.timeseries.record(engine);
            run.profile.record(engine);
        }
        if (control.checkpoint_every > 0 &&
            seconds_since(last_checkpoint) > control.checkpoint_every) {
            last_checkpoint = Clock::now();
            Checkpoint checkpoint{scene_to_toml(scene), k + 1,
                                  engine.state(),       true,
                                  run.start_time,       run.timeseries.rows(),
                                  run.profile.sums(),   run.at_start};
            control.save(checkpoint);
        }
        if (!quiet && seconds_since(last_report) > 2.0) {
            last_report = Clock::now();
            report_progress(engine, run.start_time, end, seconds_since(wall_start),
                            engine.counts().events - first_events);
        }
    }
    // The last grid point may lie a rounding error past the end; the clock never goes back.
    if (!run.stopped && engine.time() < end) engine.advance_to(end);
    if (!quiet && seconds_since(wall_start) > 2.0) std::fprintf(stderr, "\n");
    run.end_time = engine.time();
    run.wall_seconds = seconds_since(wall_start);
    run.events_processed = engine.counts().events - first_events;
    run.at_end = engine.totals();
    run.final_checkpoint.scene_toml = scene_to_toml(scene);
    run.final_checkpoint.next_sample = k;
    run.final_checkpoint.state = engine.state();
    return run;
}

std::vector<SceneOverride> overrides_to_finish(const RunResult& run, const Scene& scene) {
    const double record_start = run.start_time + scene.equilibration;
    const double recorded_from = std::max(run.end_time, record_start);
    std::vector<SceneOverride> overrides{
        {"run.duration", number(record_start + scene.duration - recorded_from)}};
    if (scene.equilibration > 0.0)
        overrides.push_back({"run.equilibration", number(recorded_from - run.end_time)});
    return overrides;
}

Continuation continue_from(Checkpoint checkpoint, const std::string& source,
                           const std::vector<SceneOverride>& overrides) {
    for (const SceneOverride& change : overrides)
        if (std::find(std::begin(restart_overridable_fields), std::end(restart_overridable_fields),
                      change.key) == std::end(restart_overridable_fields))
            throw ConfigError("--restart --set " + change.key +
                              ": a restart can change only run.duration, run.equilibration, "
                              "run.sample_interval and run.profile_bin_width");
    const Scene parent = parse_scene(checkpoint.scene_toml, source + " (embedded scene)");
    Scene scene = parse_scene(checkpoint.scene_toml, source + " (embedded scene)", overrides);
    std::uint64_t first = 0;
    if (checkpoint.next_sample > 0)
        first = first_grid_point_after(checkpoint.next_sample - 1, parent.sample_interval,
                                       scene.sample_interval);
    Engine engine(scene, std::move(checkpoint.state));
    return {std::move(scene), std::move(engine), first};
}

void write_run_directory(const std::string& directory, const Scene& scene, const RunResult& run) {
    const std::string timeseries = timeseries_text(scene, run), profile = profile_text(scene, run),
                      checkpoint = serialize_checkpoint(run.final_checkpoint),
                      summary = summary_text(scene, run);
    const OutputFile files[] = {{"timeseries.tsv", timeseries},
                                {"profile.tsv", profile},
                                {"checkpoint.bin", checkpoint},
                                {"summary.json", summary}};
    write_files_atomically(directory, files);
}

} // namespace gfdr
