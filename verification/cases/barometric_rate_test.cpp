#include "barometric_rate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace gfdr::verify {
namespace {

// Bin averages of exp(-lambda z) on bins of width h from z = 0.
std::vector<double> exponential_bins(double lambda, double h, int bins) {
    std::vector<double> out;
    out.reserve(bins);
    for (int b = 0; b < bins; ++b)
        out.push_back((std::exp(-lambda * b * h) - std::exp(-lambda * (b + 1) * h)) / (lambda * h));
    return out;
}

TEST(BarometricRate, TruncatedMeanHasItsLimitsAndInverts) {
    EXPECT_NEAR(truncated_exponential_mean(1e-9, 10.0), 5.0, 1e-7);
    // Both sides of the switch to the series at lambda w = 1e-6 (w / 2 - lambda w^2 / 12).
    for (const double lambda : {0.999e-7, 1.001e-7})
        EXPECT_NEAR(truncated_exponential_mean(lambda, 10.0), 5.0 - lambda * 100.0 / 12, 1e-8);
    // A wide window: the untruncated mean 1 / lambda.
    EXPECT_NEAR(truncated_exponential_mean(0.5, 200.0), 2.0, 1e-12);
    for (const double lambda : {0.01, 0.05, 0.3, 2.0})
        EXPECT_NEAR(truncated_exponential_rate(truncated_exponential_mean(lambda, 80.0), 80.0),
                    lambda, 1e-12 * lambda / 0.01);
    EXPECT_THROW(truncated_exponential_rate(41.0, 80.0), std::invalid_argument);
    EXPECT_THROW(truncated_exponential_rate(0.0, 80.0), std::invalid_argument);
}

// The case's window (1 to 5 scale heights above the wall at 0.5, bins of 0.25): the rate of an
// exact barometric profile comes back to the binning's O((lambda h)^2 / 12) per mean, for the
// expected rate and for the 5%-colder one the power check uses.
TEST(BarometricRate, RecoversTheRateOfAnExactProfile) {
    for (const double lambda : {0.05, 0.05 / 0.95, 0.04}) {
        const auto bins = exponential_bins(lambda, 0.25, 480);
        EXPECT_NEAR(barometric_rate(bins, 0.25, 20.5, 100.5) / lambda, 1.0, 2e-5) << lambda;
    }
    // The normalisation does not matter, the window does: a profile that bends (a second
    // exponential above 60) is not read as the first one's rate.
    auto bent = exponential_bins(0.05, 0.25, 480);
    for (double& v : bent) v *= 7.0;
    EXPECT_NEAR(barometric_rate(bent, 0.25, 20.5, 100.5), 0.05, 1e-6);
    for (std::size_t b = 240; b < bent.size(); ++b) bent[b] *= 2.0;
    EXPECT_GT(std::fabs(barometric_rate(bent, 0.25, 20.5, 100.5) - 0.05), 0.005);
}

TEST(BarometricRate, AnEmptyWindowIsNotANumber) {
    EXPECT_TRUE(std::isnan(barometric_rate(std::vector<double>(10, 0.0), 0.25, 0.5, 2.0)));
    EXPECT_TRUE(std::isnan(barometric_rate(std::vector<double>(10, 1.0), 0.25, 5.0, 9.0)));
}

} // namespace
} // namespace gfdr::verify
