// A checked run set (run_set.hpp) as the series the measurement layer reduces
// (measure/ensemble.hpp, measure/fdr_reduction.hpp): the scene the reductions take and one
// verify::Realization per run, so that `simulate` runs go through the same reducers as verify's
// and reproduce's ensembles.
#pragma once

#include "measure/ensemble.hpp"
#include "reference_engine/scene.hpp"
#include "run_set.hpp"

#include <cstddef>
#include <vector>

namespace gfdr::analysis {

// Each kind in the run set's order (realization r of a kind is its r-th run, in group r % groups
// of the reductions). A realization holds every sample of its run's time series (from the step
// on for a step run), the run's profile, and record_start / record_end (its first and last sample
// time); its event counts, bookkeeping and histograms are left empty (no reduction of the FDR
// uses them).
struct RunRealizations {
    // What the reductions read of a scene: particles (M = N), width, gravity, restitution, wall
    // temperature and sample interval of the runs; no gravity step. `source` names a run.
    Scene scene;
    double relative_step = 0.0; // |dg| / g of the step runs (0 without)
    std::vector<verify::Realization> stationary, plus, minus;
};

// Throws ConfigError if the stationary and step runs sample at different intervals (the
// reductions take one) or a step run has fewer than 4 samples from its step on.
RunRealizations to_realizations(const RunSet& set);

// Where the gravity step falls in a step run's series: the nearest sample (Z is continuous
// there). Throws ConfigError if fewer than 4 samples follow.
std::size_t step_index(const RunDirectory& run);

// One run's samples from `first` on, and its profile.
verify::Realization to_realization(const RunDirectory& run, std::size_t first = 0);

} // namespace gfdr::analysis
