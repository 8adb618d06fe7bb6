// A realization branches from a saved state whatever scene fields the plan changes: its samples
// fall on its own grid (decorrelation + k * sample_interval from the branch at t = 0), and
// sampling does not change its trajectory.
#include "measure/ensemble.hpp"

#include "reference_engine/simulation.hpp"

#include <gtest/gtest.h>

namespace gfdr::verify {
namespace {

Scene column() {
    return parse_scene(R"(
[system]
particles = 100
width = 10.0
gravity = 0.5
restitution = 0.9
[run]
duration = 5.0
sample_interval = 0.5
seed = 31
)",
                       "<ensemble test>");
}

TEST(Ensemble, RealizationSamplesFallOnTheirGridWhateverTheSavedState) {
    const EngineState start = equilibrate(column(), 7.3); // a time off every grid below
    for (const double interval : {0.2, 0.5, 0.7}) {
        EnsemblePlan plan;
        plan.scene = column();
        plan.scene.sample_interval = interval;
        plan.decorrelation = 1.1;
        plan.record = 20 * interval;
        const Realization r = run_realization(plan, start, 3);
        ASSERT_EQ(r.samples.size(), 21u);
        for (std::size_t k = 0; k < r.samples.size(); ++k)
            EXPECT_EQ(r.samples[k].time, 1.1 + static_cast<double>(k) * interval) << k;
        EXPECT_EQ(r.record_start, 1.1);
        // The same realization advanced straight to its end: the same events.
        Scene scene = plan.scene;
        scene.realization = 3;
        Engine direct = branch_engine(scene, start);
        direct.advance_to(r.record_end);
        EXPECT_EQ(direct.counts().events, r.counts_end.events);
    }
}

TEST(Ensemble, WithoutSamplesTheProfileAndTrajectoryAreTheSame) {
    const EngineState start = equilibrate(column(), 7.3);
    EnsemblePlan plan;
    plan.scene = column();
    plan.scene.sample_interval = 0.1;
    plan.decorrelation = 1.1;
    plan.record = 4.0;
    plan.record_profile = true;
    const Realization with = run_realization(plan, start, 2);
    plan.record_samples = false;
    const Realization without = run_realization(plan, start, 2);
    EXPECT_EQ(with.samples.size(), 41u);
    EXPECT_TRUE(without.samples.empty());
    EXPECT_EQ(without.counts_end.events, with.counts_end.events);
    ASSERT_EQ(without.profile.size(), with.profile.size());
    for (std::size_t b = 0; b < with.profile.size(); ++b)
        EXPECT_EQ(without.profile[b].count, with.profile[b].count) << b;
}

TEST(Ensemble, BranchStatesLieOnOneTrajectory) {
    const auto states = branch_states(column(), 7.3, 3, 2.0);
    ASSERT_EQ(states.size(), 3u);
    EXPECT_EQ(states[0].x, equilibrate(column(), 7.3).x);
    // The third is the base trajectory at 7.3 + 2 * 2.0, reached in one go.
    EXPECT_EQ(states[2].x, equilibrate(column(), 11.3).x);
    EXPECT_NE(states[1].x, states[0].x);
}

TEST(Ensemble, RealizationsBranchFromTheirGroupsState) {
    const auto states = branch_states(column(), 7.3, 2, 2.0);
    EnsemblePlan plan;
    plan.scene = column();
    plan.realizations = 4;
    plan.decorrelation = 1.1;
    plan.record = 2.0;
    plan.threads = 2;
    const auto runs = run_ensemble(plan, states);
    ASSERT_EQ(runs.size(), 4u);
    for (int k = 0; k < 4; ++k) {
        const Realization alone = run_realization(plan, states[static_cast<std::size_t>(k) % 2], k);
        EXPECT_EQ(runs[static_cast<std::size_t>(k)].counts_end.events, alone.counts_end.events)
            << k;
        EXPECT_EQ(runs[static_cast<std::size_t>(k)].samples.back().Z, alone.samples.back().Z) << k;
    }
    EXPECT_THROW(run_ensemble(plan, std::vector<EngineState>{}), std::invalid_argument);
}

} // namespace
} // namespace gfdr::verify
