// A realization branches from a saved state whatever scene fields the plan changes: its samples
// fall on its own grid (decorrelation + k * sample_interval from the branch at t = 0), and
// sampling does not change its trajectory.
#include "ensemble.hpp"

#include "simulation.hpp"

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

} // namespace
} // namespace gfdr::verify
