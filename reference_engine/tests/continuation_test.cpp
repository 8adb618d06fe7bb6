// Continuations of a run: every override a restart accepts, alone and together, a resume from
// an in-progress checkpoint, a stopped run finished by the restart it names, and the
// equilibration window. Each is checked against the uninterrupted run (the trajectory), the
// documented sample grid (the times) and an independent computation of the profile and means.
#include "reference_engine/checkpoint.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/simulation.hpp"
#include "test_scenes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace gfdr {
namespace {

namespace fs = std::filesystem;

// A parent run whose end (20.3) is not on its sample grid (every 0.5): a finer continuation
// grid then has points between the parent's last sample (20) and the restart time.
constexpr const char* parent_scene = R"(
[system]
particles = 100
width = 10.0
gravity = 0.5
restitution = 0.9
[initial]
area_fraction = 0.4
[run]
duration = 20.3
sample_interval = 0.5
profile_bin_width = 1.0
seed = 21
)";

RunResult run_fresh(const Scene& scene, const RunControl& control = {}) {
    Engine engine = make_engine(scene);
    return run_simulation(engine, 0, true, control);
}

const Checkpoint& parent_checkpoint() {
    static const Checkpoint checkpoint = [] {
        return run_fresh(test::scene_from(parent_scene)).final_checkpoint;
    }();
    return checkpoint;
}

// The raw state alone, as checkpoint bytes (the scene text and the next sample index, which an
// override changes by design, left out).
std::string state_bytes(const EngineState& state) {
    Checkpoint c;
    c.state = state;
    return serialize_checkpoint(c);
}

// The uninterrupted run of the parent's scene up to `end`: the trajectory every continuation
// must reproduce.
const EngineState& uninterrupted_state(double end) {
    static std::map<double, EngineState> cache;
    auto it = cache.find(end);
    if (it == cache.end()) {
        Scene scene = test::scene_from(parent_scene);
        Engine engine = make_engine(scene);
        engine.advance_to(end);
        it = cache.emplace(end, engine.state()).first;
    }
    return it->second;
}

// The sample times the documentation promises, enumerated here without the engine's helpers:
// grid points k * interval after the parent's last sample, not before restart + equilibration,
// not after the end (a roundoff allowance of 1e-9 of an interval at each edge).
std::vector<double> documented_times(double parent_last, double restart, const Scene& scene) {
    const double interval = scene.sample_interval, slack = 1e-9 * interval;
    const double end = restart + scene.equilibration + scene.duration;
    std::vector<double> times;
    for (std::uint64_t k = 0; static_cast<double>(k) * interval <= end + slack; ++k) {
        const double t = static_cast<double>(k) * interval;
        if (t > parent_last + slack && t >= restart + scene.equilibration) times.push_back(t);
    }
    return times;
}

struct Expected {
    std::vector<ProfileRow> profile;
    std::map<std::string, double> means;
};

// The profile and the means from the samples at `times`, computed here from the disks: an
// engine continued from `start` is advanced to each time in turn.
Expected independent_observables(const Scene& scene, const EngineState& start,
                                 const std::vector<double>& times) {
    Engine engine(scene, start);
    const double bin = scene.profile_bin_width;
    std::vector<double> count, vx2, vz2;
    std::map<std::string, double> sums;
    for (const double t : times) {
        engine.advance_to(t);
        engine.for_each_disk([&](double, double z, double vx, double vz) {
            const auto b = static_cast<std::size_t>(std::floor(std::max(0.0, z) / bin));
            if (b >= count.size()) {
                count.resize(b + 1, 0.0);
                vx2.resize(b + 1, 0.0);
                vz2.resize(b + 1, 0.0);
            }
            count[b] += 1.0;
            vx2[b] += vx * vx;
            vz2[b] += vz * vz;
        });
        const SystemSample s = engine.sample();
        sums["K"] += s.K;
        sums["Z"] += s.Z;
        sums["Vz2"] += s.Vz * s.Vz;
    }
    Expected e;
    const double n = static_cast<double>(times.size());
    for (auto& [name, sum] : sums) e.means[name] = sum / n;
    for (std::size_t b = 0; b < count.size(); ++b) {
        const double density = count[b] / (bin * scene.width * n);
        const double mx = count[b] > 0 ? vx2[b] / count[b] : 0.0;
        const double mz = count[b] > 0 ? vz2[b] / count[b] : 0.0;
        e.profile.push_back({(static_cast<double>(b) + 0.5) * bin, density, 0.0, 0.5 * (mx + mz),
                             mx, mz, count[b]});
    }
    return e;
}

nlohmann::json summary_of(const Scene& scene, const RunResult& run, const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("gfdr_continuation_" + name);
    fs::remove_all(dir);
    write_run_directory(dir.string(), scene, run);
    nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
    fs::remove_all(dir);
    return summary;
}

void expect_relative(double measured, double expected, const std::string& what) {
    EXPECT_LE(std::fabs(measured - expected), 1e-12 * std::max(1.0, std::fabs(expected)))
        << what << ": " << measured << " vs " << expected;
}

// One continuation of the parent with `overrides`, checked in full.
void check_continuation(const std::vector<SceneOverride>& overrides, const std::string& name) {
    SCOPED_TRACE(name);
    const Checkpoint& parent = parent_checkpoint();
    const Scene parent_scene_parsed = test::scene_from(parent_scene);
    const double restart = 20.3, parent_last = 20.0;
    Continuation next = continue_from(parent, "<parent>", overrides);
    const Scene scene = next.scene;
    const RunResult run = run_simulation(next.engine, next.first_sample, true);
    const double end = restart + scene.equilibration + scene.duration;

    // The trajectory: the uninterrupted run's state, byte for byte (at the end, or at the last
    // grid point when it lies a rounding error past the end).
    EXPECT_NEAR(run.end_time, end, 1e-12 * end);
    EXPECT_EQ(state_bytes(run.final_checkpoint.state),
              state_bytes(uninterrupted_state(run.end_time)));

    // The sample times: the documented grid, strictly increasing.
    const std::vector<double> times = documented_times(parent_last, restart, scene);
    ASSERT_FALSE(times.empty());
    const auto& rows = run.timeseries.rows();
    ASSERT_EQ(rows.size(), times.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
        EXPECT_EQ(rows[k].time, times[k]) << "sample " << k;
        if (k > 0) {
            EXPECT_GT(rows[k].time, rows[k - 1].time);
        }
    }

    // The profile and the means, against the same samples computed here.
    const Expected expected = independent_observables(scene, parent.state, times);
    const auto profile = run.profile.rows();
    ASSERT_EQ(profile.size(), expected.profile.size());
    for (std::size_t b = 0; b < profile.size(); ++b) {
        expect_relative(profile[b].z, expected.profile[b].z, "z of bin " + std::to_string(b));
        expect_relative(profile[b].count, expected.profile[b].count, "count");
        expect_relative(profile[b].number_density, expected.profile[b].number_density, "density");
        expect_relative(profile[b].m_vx2, expected.profile[b].m_vx2, "m_vx2");
        expect_relative(profile[b].m_vz2, expected.profile[b].m_vz2, "m_vz2");
    }
    const nlohmann::json summary = summary_of(scene, run, name);
    EXPECT_EQ(summary.at("samples").get<std::size_t>(), times.size());
    for (const char* mean : {"K", "Z", "Vz2"})
        expect_relative(summary.at("means").at(mean), expected.means.at(mean), mean);

    // The totals: since time 0 equal the uninterrupted run's, this run's are the difference.
    const EngineState& whole = uninterrupted_state(run.end_time);
    EXPECT_EQ(summary.at("since_start").at("counts").at("events").get<std::uint64_t>(),
              whole.counts.events);
    EXPECT_EQ(summary.at("this_run").at("counts").at("events").get<std::uint64_t>(),
              whole.counts.events - parent.state.counts.events);
    EXPECT_EQ(summary.at("this_run").at("counts").at("bottom_wall_collisions").get<std::uint64_t>(),
              whole.counts.bottom_wall_collisions - parent.state.counts.bottom_wall_collisions);
    expect_relative(summary.at("this_run").at("totals").at("gravity_impulse"),
                    -static_cast<double>(parent_scene_parsed.particles) *
                        parent_scene_parsed.gravity * (end - restart),
                    "this run's gravity impulse");
}

TEST(Continuation, EveryOverrideAloneAndTogether) {
    // A finer and a coarser sample interval than the parent's 0.5.
    for (const char* interval : {"0.2", "0.7"}) {
        const std::vector<SceneOverride> fields{{"run.duration", "7.3"},
                                                {"run.sample_interval", interval},
                                                {"run.profile_bin_width", "0.25"},
                                                {"run.equilibration", "2.1"}};
        // Every subset, the empty one included: 16 continuations.
        for (unsigned mask = 0; mask < (1u << fields.size()); ++mask) {
            std::vector<SceneOverride> overrides;
            std::string name = std::string("set_") + interval;
            for (std::size_t f = 0; f < fields.size(); ++f)
                if (mask & (1u << f)) {
                    overrides.push_back(fields[f]);
                    name.append("_").append(fields[f].key, 4); // the key without "run."
                }
            check_continuation(overrides, name);
        }
    }
}

TEST(Continuation, AnIntervalThatDoesNotDivideTheOldOne) {
    check_continuation({{"run.sample_interval", "0.3"}}, "interval_0.3");
    check_continuation({{"run.sample_interval", "0.7"}, {"run.duration", "9.9"}}, "interval_0.7");
}

TEST(Continuation, OnlyRunFieldsMayChange) {
    for (const char* key : {"system.gravity", "system.restitution", "numerics.cell_size",
                            "run.seed", "collapse.tc_model_time"}) {
        try {
            continue_from(parent_checkpoint(), "<parent>", {{key, "0.5"}});
            ADD_FAILURE() << key << " was accepted";
        } catch (const ConfigError& error) {
            EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
            EXPECT_NE(std::string(error.what()).find("run.duration"), std::string::npos);
        }
    }
}

// Runs `scene` (continuing `from` when given) with an in-progress checkpoint at every grid
// point; returns the uninterrupted result and the checkpoints.
struct WithCheckpoints {
    RunResult run;
    std::vector<Checkpoint> saved;
};
WithCheckpoints run_saving(Engine& engine, std::uint64_t first_sample) {
    WithCheckpoints out;
    RunControl control;
    control.checkpoint_every = 1e-12;
    control.save = [&](const Checkpoint& c) {
        out.saved.push_back(deserialize_checkpoint(serialize_checkpoint(c), "<saved>"));
    };
    out.run = run_simulation(engine, first_sample, true, control);
    return out;
}

void expect_same_outputs(const Scene& scene, const RunResult& a, const RunResult& b,
                         const std::string& name) {
    ASSERT_EQ(a.timeseries.rows().size(), b.timeseries.rows().size());
    for (std::size_t k = 0; k < a.timeseries.rows().size(); ++k)
        EXPECT_EQ(a.timeseries.rows()[k].time, b.timeseries.rows()[k].time);
    EXPECT_EQ(serialize_checkpoint(a.final_checkpoint), serialize_checkpoint(b.final_checkpoint));
    nlohmann::json sa = summary_of(scene, a, name + "_a"), sb = summary_of(scene, b, name + "_b");
    for (const char* key : {"means", "samples", "since_start", "this_run", "start_time", "end_time",
                            "first_sample_time", "last_sample_time"})
        EXPECT_EQ(sa.at(key), sb.at(key)) << key;
    EXPECT_EQ(a.profile.rows().size(), b.profile.rows().size());
}

TEST(Continuation, ResumeOfAContinuationWithOverridesEqualsTheUninterruptedOne) {
    const std::vector<SceneOverride> overrides{{"run.duration", "6.0"},
                                               {"run.sample_interval", "0.2"},
                                               {"run.equilibration", "1.5"},
                                               {"run.profile_bin_width", "0.5"}};
    Continuation next = continue_from(parent_checkpoint(), "<parent>", overrides);
    const WithCheckpoints whole = run_saving(next.engine, next.first_sample);
    ASSERT_GT(whole.saved.size(), 20u);
    // One checkpoint in the equilibration (before 20.3 + 1.5), one in the recording.
    for (const std::size_t pick : {std::size_t{3}, whole.saved.size() / 2}) {
        const Checkpoint& c = whole.saved[pick];
        const Scene scene = parse_scene(c.scene_toml, "<in progress>");
        Engine engine(scene, c.state);
        RunControl control;
        control.resume = &c;
        const RunResult resumed = run_simulation(engine, c.next_sample, true, control);
        expect_same_outputs(next.scene, whole.run, resumed, "resume_" + std::to_string(pick));
    }
    EXPECT_LT(whole.saved[3].state.now + whole.saved[3].state.time_offset, 20.3 + 1.5);
}

TEST(Continuation, AStoppedRunFinishedByTheRestartItNamesIsTheUninterruptedRun) {
    Scene scene = test::scene_from(parent_scene);
    scene.equilibration = 4.0;
    scene.duration = 6.0;
    const RunResult whole = run_fresh(scene);
    // Stops in the equilibration and in the recording.
    for (const int stop_after : {3, 15}) {
        SCOPED_TRACE(stop_after);
        volatile std::sig_atomic_t stop = 0;
        int saves = 0;
        RunControl control;
        control.stop = &stop;
        control.checkpoint_every = 1e-12;
        control.save = [&](const Checkpoint&) {
            if (++saves == stop_after) stop = 1;
        };
        const RunResult first = run_fresh(scene, control);
        ASSERT_TRUE(first.stopped);
        Continuation rest =
            continue_from(first.final_checkpoint, "<stopped>", overrides_to_finish(first, scene));
        const RunResult second = run_simulation(rest.engine, rest.first_sample, true);
        std::vector<double> joined;
        for (const auto* part : {&first, &second})
            for (const SystemSample& s : part->timeseries.rows()) joined.push_back(s.time);
        ASSERT_EQ(joined.size(), whole.timeseries.rows().size());
        for (std::size_t k = 0; k < joined.size(); ++k)
            EXPECT_EQ(joined[k], whole.timeseries.rows()[k].time);
        EXPECT_EQ(second.end_time, whole.end_time);
        EXPECT_EQ(state_bytes(second.final_checkpoint.state),
                  state_bytes(whole.final_checkpoint.state));
    }
}

TEST(Equilibration, NoSampleBeforeItAndTheSameTrajectory) {
    Scene scene = test::scene_from(parent_scene);
    scene.equilibration = 7.0;
    scene.duration = 5.0;
    scene.sample_interval = 0.2;
    const RunResult run = run_fresh(scene);
    const auto& rows = run.timeseries.rows();
    // 7.0, 7.2, ..., 12.0: 26 samples.
    ASSERT_EQ(rows.size(), 26u);
    EXPECT_EQ(rows.front().time, 35 * 0.2);
    EXPECT_EQ(rows.back().time, 60 * 0.2);
    EXPECT_EQ(run.end_time, 12.0);
    EXPECT_EQ(run.profile.samples(), rows.size());
    EXPECT_EQ(state_bytes(run.final_checkpoint.state), state_bytes(uninterrupted_state(12.0)));
}

TEST(Equilibration, ValidatedLikeEveryField) {
    const std::string base = parent_scene;
    EXPECT_THROW(parse_scene(base, "<s>", {{"run.equilibration", "-1"}}), ConfigError);
    EXPECT_THROW(parse_scene(base, "<s>", {{"run.equilibration", "nan"}}), ConfigError);
    EXPECT_THROW(parse_scene(base, "<s>", {{"run.equilibration", "\"long\""}}), ConfigError);
    EXPECT_EQ(parse_scene(base, "<s>", {{"run.equilibration", "3"}}).equilibration, 3.0);
    // A gravity step may fall anywhere in equilibration + duration.
    const std::string step = base + "[gravity_step]\ntime = 25.0\ndelta = 0.1\n";
    EXPECT_THROW(parse_scene(step, "<s>"), ConfigError);
    EXPECT_NO_THROW(parse_scene(step, "<s>", {{"run.equilibration", "5"}}));
    // Written back only when set, so scenes without it keep their checkpoint bytes.
    EXPECT_EQ(scene_to_toml(test::scene_from(parent_scene)).find("equilibration"),
              std::string::npos);
    const Scene with = parse_scene(base, "<s>", {{"run.equilibration", "3"}});
    EXPECT_EQ(parse_scene(scene_to_toml(with), "<s>").equilibration, 3.0);
}

TEST(SampleGrid, FirstPointsByTheRule) {
    EXPECT_EQ(first_grid_point_at_or_after(0.0, 0.2), 0u);
    EXPECT_EQ(first_grid_point_at_or_after(6000.0, 0.2), 30000u);
    EXPECT_EQ(first_grid_point_at_or_after(6000.05, 0.2), 30001u);
    for (const double from : {0.3, 0.7, 1.1, 20.3, 1e6 + 0.1}) {
        const std::uint64_t k = first_grid_point_at_or_after(from, 0.1);
        EXPECT_GE(static_cast<double>(k) * 0.1, from);
        EXPECT_LT(static_cast<double>(k - 1) * 0.1, from);
    }
    EXPECT_EQ(first_grid_point_after(40, 0.5, 0.5), 41u);
    EXPECT_EQ(first_grid_point_after(60000, 0.1, 0.2), 30001u); // after t = 6000
    EXPECT_EQ(first_grid_point_after(3, 0.1, 0.3), 2u);         // after t = 0.3 (roundoff)
}

TEST(AdvanceTo, ATargetInThePastIsAnError) {
    Engine engine(test::scene_from(parent_scene));
    engine.advance_to(2.0);
    EXPECT_NO_THROW(engine.advance_to(2.0));
    try {
        engine.advance_to(1.5);
        ADD_FAILURE() << "no error";
    } catch (const std::logic_error& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find("1.5"), std::string::npos) << what;
        EXPECT_NE(what.find("already at t = 2"), std::string::npos) << what;
    }
    EXPECT_EQ(engine.time(), 2.0);
}

} // namespace
} // namespace gfdr
