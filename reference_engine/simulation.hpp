// A run: advance the engine from sample to sample, feed the observers, report progress, and
// write the run directory (timeseries.tsv, profile.tsv, summary.json, checkpoint.bin).
#pragma once

#include "checkpoint.hpp"
#include "engine.hpp"
#include "observers.hpp"
#include "scene.hpp"

#include <csignal>
#include <functional>
#include <string>

namespace gfdr {

struct RunResult {
    TimeSeriesRecorder timeseries;
    ProfileAccumulator profile{1.0, 1.0};
    Checkpoint final_checkpoint;
    double start_time = 0.0, end_time = 0.0;
    double wall_seconds = 0.0;
    std::uint64_t events_processed = 0; // by this process (a resumed run: since the resume)
    // The engine's totals since time 0 at the run's start and end: a run's own totals are
    // their difference (for a resumed run, from the start of the run it resumes).
    EngineTotals at_start, at_end;
    bool stopped = false; // ended early by a stop request
};

// How a run may be interrupted and resumed.
struct RunControl {
    // If it becomes nonzero (a signal handler sets it), the run ends at the next point of the
    // sample grid: the outputs and checkpoint then cover what was done, and `stopped` is set.
    const volatile std::sig_atomic_t* stop = nullptr;
    // Every this many wall seconds (0: never), `save` receives an in-progress checkpoint.
    double checkpoint_every = 0.0;
    std::function<void(const Checkpoint&)> save;
    // Continue a run from its in-progress checkpoint (observers restored, same end time).
    const Checkpoint* resume = nullptr;
};

// Where samples fall. Every run samples on one grid of absolute time, t_k = k * sample_interval.
// A run lasts run.equilibration + run.duration from its start and records the grid points from
// start + equilibration (not before) to its end (inclusive, roundoff-tolerant). A continuation
// (simulate --restart) records, in addition, only grid points after the last one its parent
// reached: the parent's time series followed by the continuation's has no time twice, whatever
// the new sample interval.
//
// The index of the first grid point k * interval at or after `from` (exact comparison).
std::uint64_t first_grid_point_at_or_after(double from, double interval);
// The index of the first grid point after point last_index of a grid of last_interval
// (roundoff-tolerant): last_index + 1 when the grids agree.
std::uint64_t first_grid_point_after(std::uint64_t last_index, double last_interval,
                                     double interval);

// Runs the engine from its time to the run's end, start + run.equilibration + run.duration
// (start: the engine's time, or with control.resume the start of the run it resumes), visiting
// the grid points k >= first_sample (and not before the engine's time) and recording those of
// the run's window (the rule above). `control` may stop it, save in-progress checkpoints or
// resume one. Progress (simulated time, events/s, ETA) goes to stderr unless quiet.
RunResult run_simulation(Engine& engine, std::uint64_t first_sample, bool quiet,
                         const RunControl& control = {});

// The fields a restart may change: how long, how often and what the run records. The state fits
// only the system, numerics and collapse policy it came from.
inline constexpr const char* restart_overridable_fields[] = {
    "run.duration", "run.equilibration", "run.sample_interval", "run.profile_bin_width"};

// A continuation of a finished or stopped run (simulate --restart): the checkpoint's scene with
// `overrides` (restart_overridable_fields only, else ConfigError), its engine, and the first
// sample index by the rule above.
struct Continuation {
    Scene scene;
    Engine engine;
    std::uint64_t first_sample;
};
Continuation continue_from(Checkpoint checkpoint, const std::string& source,
                           const std::vector<SceneOverride>& overrides);
// For a stopped run of `scene`: the overrides of the restart that finishes it (what is left of
// its equilibration and of its recording), so that the two together give the uninterrupted run.
std::vector<SceneOverride> overrides_to_finish(const RunResult& run, const Scene& scene);

// Engine for a scene: its random initial state, or its initial.checkpoint (state taken over,
// events predicted afresh under this scene's parameters).
Engine make_engine(const Scene& scene);
// Engine for `scene` starting from the disks of a raw state (synchronised to its clock), at
// time 0: branching realizations from one stationary state.
Engine branch_engine(const Scene& scene, const EngineState& state);

// Writes all outputs atomically: to temporary names first, renamed only when all are written.
// Throws ConfigError if the folder cannot be created or written.
void write_run_directory(const std::string& directory, const Scene& scene, const RunResult& run);

} // namespace gfdr
