// The order of a campaign's work: stages, each ended by a barrier. A stage runs the realizations
// of the next scene, once its master is done, beside the next master, so that a master's long
// single trajectory fills one thread while the others work; when the next scene's master is not
// done, that master and the following ones, as many as there are threads in all. Pure, so that
// the order is tested apart from any run (tests/staging_test.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace gfdr::reproduce {

struct SceneWork {
    bool master = false;          // its master trajectory is still to run
    std::size_t realizations = 0; // realizations still to run
    double cost = 0.0;            // expected events left
};

struct StageTask {
    std::size_t scene = 0;                  // index into the scenes given
    std::optional<std::size_t> realization; // none: the scene's master
};

// The stages for `scenes` on `threads` threads in all (every rank's): the cheapest scene first,
// so that a campaign spread over sittings completes (and keeps) whole scenes early. Masters
// alone (no scene has realizations left) run in one stage, the longest first, so that the last
// to finish is a short one. A scene with nothing left has no task.
std::vector<std::vector<StageTask>> plan_stages(const std::vector<SceneWork>& scenes,
                                                std::size_t threads);

} // namespace gfdr::reproduce
