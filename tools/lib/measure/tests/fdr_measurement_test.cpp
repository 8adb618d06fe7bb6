#include "measure/fdr_measurement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace gfdr::verify {
namespace {

// Step records of a damped relaxation towards the shifted height, with independent noise: what
// reduce_response reads of a realization (Z from the step on, V_z at the step).
std::vector<Realization> step_records(int count, double sign, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<Realization> runs(static_cast<std::size_t>(count));
    for (Realization& r : runs)
        for (int k = 0; k < 96; ++k) {
            const double t = 0.5 * k;
            const double z = 10.0 - sign * (1.0 - std::exp(-t / 6.0) * std::cos(t / 4.0));
            r.samples.push_back({t, z + noise(random), noise(random), 1.0, 0.5, 0.5});
        }
    return runs;
}

Scene step_scene() {
    Scene scene;
    scene.particles = 100;
    scene.gravity = 1e-2;
    scene.sample_interval = 0.5;
    return scene;
}

const analysis::FrequencyGrid step_grid{2.0 * M_PI / 48.0, 1, 6};

// The stationary side's mean height per group: unequal, so that a replicate's Z_bar shows.
std::vector<double> stationary_heights(std::size_t groups) {
    std::vector<double> heights;
    for (std::size_t g = 0; g < std::max<std::size_t>(groups, 1); ++g)
        heights.push_back(9.9 + 0.1 * static_cast<double>(g));
    return heights;
}

ResponseMeasurement reduce(int per_sign, std::size_t groups) {
    return reduce_response(step_scene(), 0.1, step_records(per_sign, 1.0, 1),
                           step_records(per_sign, -1.0, 2), 32.0, step_grid,
                           stationary_heights(groups), groups);
}

// Every realization outside group `excluded` of `groups`, in order.
std::vector<Realization> without_group(const std::vector<Realization>& runs, std::size_t groups,
                                       std::size_t excluded) {
    std::vector<Realization> kept;
    for (std::size_t r = 0; r < runs.size(); ++r)
        if (r % groups != excluded) kept.push_back(runs[r]);
    return kept;
}

TEST(ReduceResponse, TheAveragedErrorHasTheDofsOfBothSignsGroupMeans) {
    // G = 4 groups per sign: each sign's error has G - 1 = 3 dofs, the +-dg average 2 (G - 1).
    const ResponseMeasurement grouped = reduce(12, 4);
    EXPECT_EQ(grouped.realizations, 12);
    EXPECT_EQ(grouped.plus.realizations, 4u);
    EXPECT_EQ(grouped.minus.realizations, 4u);
    EXPECT_EQ(grouped.response_error_dof, 6.0);
    // Without groups every realization is its own: 2 (12 - 1).
    EXPECT_EQ(reduce(12, 0).response_error_dof, 22.0);
}

TEST(ReduceResponse, TheEstimateIsTheMeanOfBothSignsWithTheirErrorsInQuadrature) {
    const ResponseMeasurement m = reduce(12, 4);
    ASSERT_EQ(m.response.imag_part.size(), 6u);
    for (std::size_t k = 0; k < m.response.imag_part.size(); ++k) {
        EXPECT_EQ(m.response.imag_part[k], 0.5 * (m.plus.imag_part[k] + m.minus.imag_part[k]));
        EXPECT_EQ(m.response.real_part[k], 0.5 * (m.plus.real_part[k] + m.minus.real_part[k]));
        EXPECT_EQ(m.response.imag_error[k],
                  0.5 * std::hypot(m.plus.imag_error[k], m.minus.imag_error[k]));
        EXPECT_GT(m.response.imag_error[k], 0.0);
    }
}

TEST(ReduceResponse, EachReplicateIsTheWholeReductionWithoutItsGroup) {
    // Replicate g must be what the reduction gives from the realizations outside group g of
    // both signs, with the control variates refitted on them and Z_bar from the other
    // stationary groups (chi'' is linear in the mean record of equal groups, so ungrouped is
    // the same). Pairing +dg and -dg groups differently, or keeping the shared Z_bar or
    // coefficients, misses it.
    const std::size_t groups = 4;
    const auto plus = step_records(12, 1.0, 1), minus = step_records(12, -1.0, 2);
    const auto heights = stationary_heights(groups);
    const ResponseMeasurement m =
        reduce_response(step_scene(), 0.1, plus, minus, 32.0, step_grid, heights, groups);
    ASSERT_EQ(m.imag_replicates.size(), groups);
    ASSERT_EQ(m.plus_imag_replicates.size(), groups);
    ASSERT_EQ(m.minus_imag_replicates.size(), groups);
    for (std::size_t g = 0; g < groups; ++g) {
        auto others = heights;
        others.erase(others.begin() + static_cast<std::ptrdiff_t>(g));
        const ResponseMeasurement alone =
            reduce_response(step_scene(), 0.1, without_group(plus, groups, g),
                            without_group(minus, groups, g), 32.0, step_grid, others);
        ASSERT_EQ(m.imag_replicates[g].size(), alone.response.imag_part.size());
        for (std::size_t k = 0; k < alone.response.imag_part.size(); ++k) {
            EXPECT_NEAR(m.imag_replicates[g][k], alone.response.imag_part[k],
                        1e-12 * std::fabs(alone.response.imag_part[k]))
                << "group " << g << ", bin " << k;
            EXPECT_NE(m.imag_replicates[g][k], m.response.imag_part[k]);
            // Each sign's replicate is that sign's chi'' without the group.
            EXPECT_NEAR(m.plus_imag_replicates[g][k], alone.plus.imag_part[k],
                        1e-12 * std::fabs(alone.plus.imag_part[k]));
            EXPECT_NEAR(m.minus_imag_replicates[g][k], alone.minus.imag_part[k],
                        1e-12 * std::fabs(alone.minus.imag_part[k]));
        }
    }
    EXPECT_TRUE(reduce(12, 0).imag_replicates.empty());
    EXPECT_TRUE(reduce(12, 0).plus_imag_replicates.empty());
}

TEST(ReduceResponse, GroupedStepsNeedAStationaryHeightPerGroup) {
    const auto plus = step_records(12, 1.0, 1), minus = step_records(12, -1.0, 2);
    EXPECT_THROW(reduce_response(step_scene(), 0.1, plus, minus, 32.0, step_grid, {10.0}, 4),
                 std::invalid_argument);
    EXPECT_THROW(reduce_response(step_scene(), 0.1, plus, minus, 32.0, step_grid, {}, 0),
                 std::invalid_argument);
}

} // namespace
} // namespace gfdr::verify
