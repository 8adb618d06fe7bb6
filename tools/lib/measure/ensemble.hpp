// Ensembles of independent realizations: one stationary state is reached once per scene, and
// realizations branch from it (different thermal-wall streams), each decorrelating before it
// records. Realizations run on threads, but each writes only its own slot and draws only from
// its own streams, so results do not depend on the thread count.
#pragma once

#include "reference_engine/engine.hpp"
#include "reference_engine/observers.hpp"
#include "reference_engine/scene.hpp"

#include <functional>
#include <vector>

namespace gfdr::verify {

struct Realization {
    std::vector<SystemSample> samples; // every sample_interval of the record
    std::vector<ProfileRow> profile;   // time-averaged over the record
    Bookkeeping books_start, books_end;
    EventCounts counts_start, counts_end;
    double record_start = 0.0, record_end = 0.0;
    double gravity_impulse_start = 0.0, gravity_impulse_end = 0.0;
    // Disk velocities at the sample times, binned (bins of velocity_bin_width centred on 0).
    std::vector<double> vx_histogram, vz_histogram;
    std::vector<double> snapshot_x, snapshot_z; // disk positions at the end (if asked for)
};

struct EnsemblePlan {
    Scene scene; // realization index is set per realization
    int realizations = 2;
    double decorrelation = 0.0; // simulated time after branching, before recording
    double record = 0.0;        // recorded time (samples at scene.sample_interval)
    bool record_profile = false;
    int velocity_bins = 0;            // 0: no velocity histograms
    double velocity_bin_width = 0.25; // in (k_B T0 / m)^(1/2)
    int threads = 1;
    bool record_snapshot = false; // keep the disk positions at the end of the record
    // false: keep no time series (a case that samples densely only for its profile would
    // otherwise hold every sample of every realization).
    bool record_samples = true;
};

// One field of every sample of each realization (times `scale`), realization by realization.
std::vector<std::vector<double>> sample_series(const std::vector<Realization>& runs,
                                               double SystemSample::*field, double scale = 1.0);

// Runs the base scene from its random initial state for `time` and returns the final raw
// state (the stationary state the realizations branch from).
EngineState equilibrate(const Scene& scene, double time);

// `count` branch states along one trajectory of the base scene: the first is equilibrate(scene,
// time), each next one `spacing` later. Realizations branching from one state share what the
// state's slow fluctuations leave after their decorrelation; states further apart than the
// column's memory make groups of realizations (one group per state) independent.
std::vector<EngineState> branch_states(const Scene& scene, double time, int count, double spacing);

// Realization `index` of the plan: branches from `start` with its own wall streams, decorrelates,
// records. Depends only on (plan, start, index), never on which thread or process runs it.
Realization run_realization(const EnsemblePlan& plan, const EngineState& start, int index);

// Calls progress(done, total) from a reporting thread while realizations run.
std::vector<Realization> run_ensemble(const EnsemblePlan& plan, const EngineState& start,
                                      const std::function<void(int, int)>& progress = {});
// The same with realization `index` branching from starts[index % starts.size()].
std::vector<Realization> run_ensemble(const EnsemblePlan& plan,
                                      const std::vector<EngineState>& starts,
                                      const std::function<void(int, int)>& progress = {});

} // namespace gfdr::verify
