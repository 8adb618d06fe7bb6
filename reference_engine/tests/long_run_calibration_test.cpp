// The false-failure rate of Oracle.SameLongRunStatistics, measured: the fast engine against the
// oracle (each from its own initial state) over 200 seeds of the same column. Welch's t of K and of
// Z must spread as Student's t (mean 0, sd ~1.06 at ~18 dof) if the runs are independent and the
// engines agree; none may pass the unit test's threshold. Label calibration (~18 min on one core).
#include "long_run_statistics.hpp"
#include "test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace gfdr {
namespace {

TEST(LongRunCalibration, WelchTOfTheOracleComparisonSpreadsAsStudentT) {
    constexpr int seeds = 200;
    std::vector<double> t_k, t_z;
    double dof = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
        Scene scene = test::scene_from(test::inelastic_column);
        scene.seed = 1000 + 10 * static_cast<std::uint64_t>(seed);
        Scene other = scene;   // the oracle from its own initial state, as the unit test runs it
        other.seed += 1000000; // (each side takes 10 consecutive seeds)
        const auto [k, z] = test::long_run_scores(scene, false, other, true);
        t_k.push_back(k.t);
        t_z.push_back(z.t);
        dof += (k.dof + z.dof) / (2 * seeds);
    }
    for (const auto* t : {&t_k, &t_z}) {
        double mean = 0, var = 0, worst = 0;
        int beyond_3 = 0;
        for (const double v : *t) mean += v / seeds;
        for (const double v : *t) {
            var += (v - mean) * (v - mean) / (seeds - 1);
            worst = std::max(worst, std::fabs(v));
            beyond_3 += std::fabs(v) > 3 ? 1 : 0;
        }
        const double sd = std::sqrt(var), expected_sd = std::sqrt(dof / (dof - 2));
        std::printf("%s: mean %.3f +- %.3f, sd %.3f (Student t: %.3f +- %.3f), max |t| %.2f, "
                    "%d of %d beyond 3, mean dof %.1f\n",
                    t == &t_k ? "K" : "Z", mean, sd / std::sqrt(seeds), sd, expected_sd,
                    expected_sd / std::sqrt(2.0 * (seeds - 1)), worst, beyond_3, seeds, dof);
        EXPECT_LT(std::fabs(mean), 3 * sd / std::sqrt(seeds));
        EXPECT_LT(std::fabs(sd - expected_sd), 3 * expected_sd / std::sqrt(2.0 * (seeds - 1)));
        EXPECT_LT(worst, test::long_run_threshold);
    }
}

} // namespace
} // namespace gfdr
