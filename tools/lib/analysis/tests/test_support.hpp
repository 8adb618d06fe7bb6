// Shared helpers of the analysis tests: synthetic ensembles and comparison helpers that print
// actual, expected, error and tolerance when they fail.
//
// Statistical thresholds: every statistical assertion is allowed a false-failure probability of
// kFalseFailureRate = 1e-3 at its fixed seed (a χ² passes if p ≥ 1e-3; a single z-score passes
// if |z| ≤ 3.29, the two-sided normal quantile; the fits use |z| ≤ 3, i.e. 2.7e-3).
// Each such test is paired with a power check: the same statistic applied to a wrong hypothesis
// must give p < 1e-3 (or |z| beyond the threshold).
#pragma once

#include "analysis/langevin_synthetic.hpp"
#include "analysis/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace gfdr::analysis::test {

inline constexpr double kFalseFailureRate = 1e-3;
inline constexpr double kZThreshold = 3.2905267314919255; // two-sided normal, p = 1e-3
inline constexpr double kFitZThreshold = 3.0;

// |actual − expected| ≤ tolerance, printing the pieces (roundoff or deterministic comparisons).
inline ::testing::AssertionResult within(double actual, double expected, double tolerance,
                                         const std::string& what = "value") {
    const double error = actual - expected;
    std::ostringstream s;
    s.precision(17);
    s << what << ": actual " << actual << ", expected " << expected << ", error " << error
      << ", tolerance " << tolerance;
    if (std::abs(error) <= tolerance && std::isfinite(actual))
        return ::testing::AssertionSuccess() << s.str();
    return ::testing::AssertionFailure() << s.str();
}

// |actual − expected| / standard_error ≤ z_max.
inline ::testing::AssertionResult z_within(double actual, double expected, double standard_error,
                                           double z_max, const std::string& what = "value") {
    const double z = (actual - expected) / standard_error;
    std::ostringstream s;
    s.precision(10);
    s << what << ": actual " << actual << " ± " << standard_error << ", expected " << expected
      << ", z = " << z << ", |z| allowed " << z_max;
    if (std::abs(z) <= z_max) return ::testing::AssertionSuccess() << s.str();
    return ::testing::AssertionFailure() << s.str();
}

inline std::string describe(const ChiSquareSummary& c) {
    std::ostringstream s;
    s.precision(6);
    s << "chi2 = " << c.chi_square << " over " << c.points << " points (" << c.fitted_parameters
      << " fitted), matched dof " << c.effective_dof << " scale " << c.scale
      << ", p = " << c.p_value;
    return s.str();
}

// Passes if the χ² is consistent with the hypothesis at the stated false-failure rate.
inline ::testing::AssertionResult consistent(const ChiSquareSummary& c, const std::string& what) {
    const std::string d =
        what + ": " + describe(c) + ", need p >= " + std::to_string(kFalseFailureRate);
    if (c.p_value >= kFalseFailureRate) return ::testing::AssertionSuccess() << d;
    return ::testing::AssertionFailure() << d;
}

// Passes if the χ² rejects the (wrong) hypothesis: the power check.
inline ::testing::AssertionResult rejected(const ChiSquareSummary& c, const std::string& what) {
    const std::string d =
        what + ": " + describe(c) + ", need p < " + std::to_string(kFalseFailureRate);
    if (c.p_value < kFalseFailureRate) return ::testing::AssertionSuccess() << d;
    return ::testing::AssertionFailure() << d;
}

inline std::vector<std::vector<double>> stationary_heights(const LangevinOscillator& o, double dt,
                                                           std::size_t samples,
                                                           std::size_t realizations,
                                                           std::uint64_t seed) {
    std::vector<std::vector<double>> out;
    for (std::size_t r = 0; r < realizations; ++r)
        out.push_back(simulate_stationary(o, dt, samples, stream_seed(seed, r, 1)).height);
    return out;
}

// Heights from the step on (sample 0 = step time), no pre-step samples.
inline std::vector<std::vector<double>> step_heights(const GravityStepExperiment& e, double dt,
                                                     std::size_t post_step_samples,
                                                     std::size_t realizations, std::uint64_t seed) {
    std::vector<std::vector<double>> out;
    for (std::size_t r = 0; r < realizations; ++r)
        out.push_back(
            simulate_gravity_step(e, dt, 0, post_step_samples, stream_seed(seed, r, 2)).height);
    return out;
}

} // namespace gfdr::analysis::test
