// All realizations of one scene, split into stationary runs (no gravity step: S, T_eff, P(C),
// profiles) and step runs (a gravity step: χ). Consistency rules:
//  - all runs share the physical scene: "scene" minus seed, realization, duration,
//    sample_interval and gravity_step (so stationary and step runs of one system combine);
//  - within each group the scenes are equal minus seed and realization (same duration,
//    sampling and step);
//  - each non-empty group has ≥ 2 runs (an error bar needs two realizations);
//  - no directory is given twice, and no two runs of a group share (seed, realization).
#pragma once

#include "run_directory.hpp"

#include <vector>

namespace gfdr::analysis {

struct RunSet {
    std::vector<RunDirectory> stationary;
    std::vector<RunDirectory> step;
    const RunDirectory& any() const {
        return stationary.empty() ? step.front() : stationary.front();
    }
};

// Throws ConfigError naming the two runs and the first differing key.
RunSet group_runs(std::vector<RunDirectory> runs);

// The scene with the per-realization and per-protocol keys removed (see above).
nlohmann::json physical_scene(const nlohmann::json& scene);

} // namespace gfdr::analysis
