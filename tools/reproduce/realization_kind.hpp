// The kinds of realization a campaign records: the rungs of a scene's master trajectory, the
// stationary records, and the step records of each step size and sign. A kind's name is the
// stem of its files ("small_plus_3.bin") and its key in the kept results.
#pragma once

#include <optional>
#include <string>

namespace gfdr::reproduce {

enum class RealizationKind {
    rung,
    stationary,
    plus,
    minus,
    small_plus,
    small_minus,
    large_plus,
    large_minus
};

// The step ensembles: the main +-dg one (Figs. 9-11), Fig. 8's small step (chi without the
// scaling relation) and the large step of the remainder test.
enum class StepSize { main, small, large };

std::string to_string(RealizationKind kind);
// The kind named `name` (as to_string writes it); ConfigError for any other.
RealizationKind realization_kind(const std::string& name);

// The step kind of `size` and sign (+dg when `plus`).
RealizationKind step_kind(StepSize size, bool plus);
// The step size of a step kind; none for rungs and stationary records.
std::optional<StepSize> step_size(RealizationKind kind);
bool is_plus(RealizationKind kind); // +dg steps

} // namespace gfdr::reproduce
