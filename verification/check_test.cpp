#include "cases/statistics_helpers.hpp"
#include "check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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

} // namespace
} // namespace gfdr::verify
