// P(C) against the unit Gaussian (velocity_distribution.hpp): Gaussian synthetic velocities
// pass, mildly non-Gaussian ones with the same variance fail.
#include "analysis/velocity_distribution.hpp"
#include "test_support.hpp"

#include <cmath>
#include <cstdio>

namespace gfdr::analysis {
namespace {

using test::consistent;
using test::rejected;
using test::within;

std::vector<std::vector<double>> velocities(std::size_t realizations, std::size_t n,
                                            std::uint64_t seed) {
    const LangevinOscillator o{1.7, 0.5, 50.0, 3.0};
    std::vector<std::vector<double>> v;
    for (std::size_t r = 0; r < realizations; ++r)
        v.push_back(simulate_stationary(o, 0.5, n, stream_seed(seed, r, 3)).velocity);
    return v;
}

TEST(VelocityDistribution, GaussianVelocitiesPassAndSkewedOnesFail) {
    // 32 realizations × 40000 samples (Δ = 0.5, velocity correlation time ~ 2/μ = 4): bins of
    // 0.25 within |C| ≤ 3 enter the χ² (24 bins, one fitted scale); p ≥ 1e-3 for Gaussian data.
    auto v = velocities(32, 40000, 9);
    const VelocityDistribution d = scaled_velocity_distribution(v);
    EXPECT_TRUE(consistent(d.gaussian_test, "Langevin V_z vs unit Gaussian"));
    EXPECT_EQ(d.gaussian_test.points, 24u);
    const double scale = std::sqrt(2.0 * 3.0 / 50.0);
    EXPECT_TRUE(within(d.velocity_scale, scale, 0.02 * scale, "(2K_COMz/M)^{1/2}"));

    // Power: the same samples made slightly skewed, V' = V + a (V²/σ² − 1) σ with a = 0.03
    // (skewness 6a + 8a³ ≈ 0.18 at unchanged mean), are rejected.
    for (auto& series : v)
        for (double& x : series) x += 0.03 * (x * x / (scale * scale) - 1.0) * scale;
    const VelocityDistribution skewed = scaled_velocity_distribution(v);
    EXPECT_TRUE(rejected(skewed.gaussian_test, "skewed V_z vs unit Gaussian"));
    std::printf("[ stats    ] P(C): Gaussian %s | skewed p = %.2e\n",
                test::describe(d.gaussian_test).c_str(), skewed.gaussian_test.p_value);
}

TEST(VelocityDistribution, HistogramIsNormalised) {
    // Σ P ΔC = 1 − fraction outside, to roundoff; the Gaussian bin averages sum to erf(5/√2).
    const auto v = velocities(4, 5000, 2);
    const VelocityDistribution d = scaled_velocity_distribution(v);
    double total = 0.0, gaussian = 0.0;
    for (std::size_t b = 0; b < d.density.size(); ++b) {
        total += d.density[b] * 0.25;
        gaussian += d.gaussian_density[b] * 0.25;
    }
    EXPECT_TRUE(within(total, 1.0 - d.fraction_outside, 1e-12, "Σ P ΔC"));
    EXPECT_TRUE(within(gaussian, std::erf(5.0 / std::sqrt(2.0)), 1e-12, "Σ Gaussian"));
    EXPECT_THROW(scaled_velocity_distribution({v.front()}), std::invalid_argument);
}

} // namespace
} // namespace gfdr::analysis
