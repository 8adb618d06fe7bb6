// All realizations of one scene, split into stationary runs (no gravity step: S, T_eff, P(C),
// profiles) and step runs of either sign (a gravity step g -> g + dg: chi). Consistency rules:
//  - all runs share the physical scene: "scene" minus seed, realization, equilibration,
//    duration, sample_interval and gravity_step (so stationary and step runs of one system
//    combine);
//  - within each group (stationary, +dg, -dg) the scenes are equal minus seed and realization
//    (same duration, sampling and step);
//  - the +dg and -dg groups are one protocol: their scenes are equal minus seed, realization and
//    the sign of gravity_step.delta (same |dg|, step time, duration and sampling);
//  - each non-empty group has >= 2 runs (an error bar needs two realizations);
//  - no directory is given twice, and no two runs of a group share (seed, realization).
// Each group is in realization order: by scene.realization, then seed, then path (realization r
// of a group is its r-th run, whatever order the directories were given in).
#pragma once

#include "run_directory.hpp"

#include <vector>

namespace gfdr::analysis {

struct RunSet {
    std::vector<RunDirectory> stationary;
    std::vector<RunDirectory> plus, minus; // gravity steps dg > 0 and dg < 0
    bool has_steps() const { return !plus.empty() || !minus.empty(); }
    // The step runs: the +dg ones, then the -dg ones.
    std::vector<const RunDirectory*> steps() const;
    const RunDirectory& any() const;
};

// Throws ConfigError naming the two runs and the first differing key.
RunSet group_runs(std::vector<RunDirectory> runs);

// The scene with the per-realization and per-protocol keys removed (see above).
nlohmann::json physical_scene(const nlohmann::json& scene);

} // namespace gfdr::analysis
