#include "measure/check.hpp"
#include "measure/statistics_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

namespace gfdr::verify {
namespace {

const double nan = std::numeric_limits<double>::quiet_NaN();
const double inf = std::numeric_limits<double>::infinity();

// A z-score check at |z| <= 3 (error 1, expectation 0).
Check z_check(double z, bool power) {
    return Check{"z", z, 1.0, 0.0, 0.0, 3.0, power, ""};
}

// worst_z_check with known errors and a threshold near 3 for a few scores.
Check worst(const std::vector<double>& z_scores, bool power) {
    return worst_z_check("worst", z_scores, 0, 0.01, power);
}

TEST(Check, OrdinaryCheckPassesWithinTheThresholdOnly) {
    EXPECT_TRUE(z_check(2.0, false).passed());
    EXPECT_TRUE(z_check(-2.0, false).passed());
    EXPECT_FALSE(z_check(4.0, false).passed());
    EXPECT_FALSE(z_check(-4.0, false).passed());
}

TEST(Check, PowerCheckPassesBeyondTheThresholdOnly) {
    EXPECT_TRUE(z_check(4.0, true).passed());
    EXPECT_TRUE(z_check(-4.0, true).passed());
    EXPECT_FALSE(z_check(2.0, true).passed());
}

TEST(Check, ExactCheckComparesValues) {
    // Zero error: a yes/no check, z = 0 on equality and infinite otherwise.
    const Check equal{"exact", 1.0, 0.0, 1.0, 0.0, 0.5, false, ""};
    const Check differ{"exact", 0.0, 0.0, 1.0, 0.0, 0.5, false, ""};
    EXPECT_TRUE(equal.passed());
    EXPECT_FALSE(differ.passed());
    Check power_differ = differ;
    power_differ.power = true;
    EXPECT_TRUE(power_differ.passed());
}

TEST(Check, NonFiniteMeasurementFailsOrdinaryAndPowerChecks) {
    for (const bool power : {false, true}) {
        SCOPED_TRACE(power ? "power" : "ordinary");
        EXPECT_FALSE(z_check(nan, power).passed());
        EXPECT_FALSE(z_check(inf, power).passed());
        EXPECT_FALSE(z_check(-inf, power).passed());
        for (const double bad : {nan, inf}) {
            Check error = z_check(1.0, power), expected = error, systematic = error,
                  threshold = error;
            error.error = bad;
            expected.expected = bad;
            systematic.systematic = bad;
            threshold.threshold = bad;
            EXPECT_FALSE(error.passed());
            EXPECT_FALSE(expected.passed());
            EXPECT_FALSE(systematic.passed());
            EXPECT_FALSE(threshold.passed());
        }
    }
}

TEST(WorstZCheck, TakesTheLargestMagnitude) {
    const Check check = worst({1.0, -2.5, 0.3}, false);
    EXPECT_EQ(check.measured, -2.5);
    EXPECT_EQ(check.threshold, z_threshold(0.01, 3, 0));
    EXPECT_TRUE(check.passed());
    EXPECT_FALSE(worst({1.0, -2.5, 0.3}, true).passed());
    EXPECT_FALSE(worst({1.0, 10.0, 0.3}, false).passed());
    EXPECT_TRUE(worst({1.0, 10.0, 0.3}, true).passed());
}

TEST(WorstZCheck, NanIsNotReplacedByALaterFiniteScore) {
    for (const bool power : {false, true}) {
        SCOPED_TRACE(power ? "power" : "ordinary");
        const Check check = worst({10.0, nan, 1.0}, power);
        EXPECT_TRUE(std::isnan(check.measured)) << "worst " << check.measured;
        EXPECT_FALSE(check.passed());
        EXPECT_FALSE(worst({nan, 1.0}, power).passed());
        EXPECT_FALSE(worst({1.0, nan}, power).passed());
    }
}

TEST(WorstZCheck, InfiniteScoreFailsOrdinaryAndPowerChecks) {
    for (const bool power : {false, true}) {
        SCOPED_TRACE(power ? "power" : "ordinary");
        EXPECT_FALSE(worst({1.0, inf, 2.0}, power).passed());
        EXPECT_FALSE(worst({1.0, -inf, 2.0}, power).passed());
    }
}

TEST(WorstZCheck, NoScoresFailOrdinaryAndPowerChecks) {
    EXPECT_FALSE(worst({}, false).passed());
    EXPECT_FALSE(worst({}, true).passed());
}

// A polynomial's averages over bins [b h, (b + 1) h): the known answer for the extrapolation.
std::vector<double> bin_averages(const std::vector<double>& coefficients, int bins, double h) {
    std::vector<double> out;
    for (int b = 0; b < bins; ++b) {
        double sum = 0.0;
        for (std::size_t k = 0; k < coefficients.size(); ++k) {
            const double p = double(k + 1);
            sum += coefficients[k] * (std::pow((b + 1) * h, p) - std::pow(b * h, p)) / (p * h);
        }
        out.push_back(sum);
    }
    return out;
}

TEST(ExtrapolationWeights, ReproduceAPolynomialOfTheirDegreeFromItsBinAverages) {
    const std::vector<double> cubic{0.5, -0.49, 0.2, -0.07}, quartic{0.5, -0.49, 0.2, -0.07, 0.03};
    for (const auto& [bins, degree, polynomial] :
         {std::tuple{24, 3, cubic}, std::tuple{29, 4, quartic}, std::tuple{29, 4, cubic}}) {
        const auto weights = extrapolation_weights(bins, degree);
        const auto y = bin_averages(polynomial, bins, 1.0 / 32);
        double value = 0.0, sum = 0.0;
        for (int b = 0; b < bins; ++b) {
            value += weights[b] * y[b];
            sum += weights[b];
        }
        EXPECT_NEAR(value, 0.5, 1e-12) << bins << " bins, degree " << degree;
        EXPECT_NEAR(sum, 1.0, 1e-12);
    }
}

TEST(ExtrapolationWeights, ALowerDegreeMissesTheCurvature) {
    // Power test of the one above: a line through the bin averages of a parabola is biased.
    const auto weights = extrapolation_weights(16, 1);
    const auto y = bin_averages({0.5, 0.0, 1.0}, 16, 1.0 / 32);
    double value = 0.0;
    for (int b = 0; b < 16; ++b) value += weights[b] * y[b];
    EXPECT_GT(std::fabs(value - 0.5), 1e-3);
}

} // namespace
} // namespace gfdr::verify
