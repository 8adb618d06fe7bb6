#include "fdr_measurement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

ResponseMeasurement reduce(int per_sign, std::size_t groups) {
    Scene scene;
    scene.particles = 100;
    scene.gravity = 1e-2;
    scene.sample_interval = 0.5;
    const analysis::FrequencyGrid grid{2.0 * M_PI / 48.0, 1, 6};
    return reduce_response(scene, 0.1, step_records(per_sign, 1.0, 1),
                           step_records(per_sign, -1.0, 2), 32.0, grid, 10.0, groups);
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

TEST(ReduceResponse, DeleteOneGroupReplicatesOfTheAverageOfBothSigns) {
    // The estimator is linear in the group means, so the mean of its delete-one-group replicates
    // is the estimate itself; one sign alone would miss it by half the other's.
    const ResponseMeasurement m = reduce(12, 4);
    ASSERT_EQ(m.imag_replicates.size(), 4u);
    for (std::size_t k = 0; k < m.response.imag_part.size(); ++k) {
        double mean = 0.0;
        for (const auto& r : m.imag_replicates) mean += r.at(k) / 4.0;
        EXPECT_NEAR(mean, m.response.imag_part[k], 1e-12 * std::fabs(m.response.imag_part[k]));
        EXPECT_NE(m.imag_replicates[0][k], m.response.imag_part[k]);
    }
    EXPECT_TRUE(reduce(12, 0).imag_replicates.empty());
}

} // namespace
} // namespace gfdr::verify
