// The truncated first moment (sum_rule.hpp): the trapezoid rule through the origin against a
// function with a known integral, its error bound, and its refusals.
#include "analysis/sum_rule.hpp"
#include "test_support.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace gfdr::analysis {
namespace {

using test::within;

TEST(SumRule, ValueIsPiOverTwoM) {
    EXPECT_TRUE(within(sum_rule_value(5000.0), std::numbers::pi / 10000.0, 1e-18));
}

// f = ω / (1 + ω²)² (odd, like χ''): ∫_0^b ω f dω = [atan b − b / (1 + b²)] / 2.
double known_f(double w) {
    return w / std::pow(1.0 + w * w, 2);
}
double known_moment(double b) {
    return 0.5 * (std::atan(b) - b / (1.0 + b * b));
}

// The rule's error on nodes 2h, 3h, ... (from the spectrum's first reliable Hann bin) up to 3.
double error_at_spacing(double h, TruncatedMoment* out = nullptr) {
    std::vector<double> omega, f;
    for (int k = 2; h * k <= 3.0 + 1e-12; ++k) {
        omega.push_back(h * k);
        f.push_back(known_f(omega.back()));
    }
    const TruncatedMoment m = first_moment(omega, f, 3.0 + 1e-12);
    if (out) *out = m;
    return m.value - known_moment(m.upper);
}

TEST(SumRule, TrapezoidThroughTheOriginOnAKnownIntegral) {
    // The trapezoid's error is below (h² / 12) b max |(ω f)''| plus the first interval's,
    // (2h)³ max |(ω f)''| / 12, with max |(ω f)''| = 2 (at ω = 0); and it falls at least as h²
    // (faster here: the first interval's h³ and the rest's h² partly cancel at h = 0.02).
    const double h = 0.01;
    TruncatedMoment m;
    const double error = error_at_spacing(h, &m);
    EXPECT_EQ(m.nodes, 299u);
    EXPECT_TRUE(within(m.upper, 3.0, 1e-12, "upper"));
    EXPECT_TRUE(
        within(error, 0.0, 2.0 * (h * h / 12.0 * 3.0 + std::pow(2.0 * h, 3) / 12.0), "moment"));
    EXPECT_GE(std::fabs(error_at_spacing(2.0 * h)), 4.0 * std::fabs(error));
}

TEST(SumRule, Refusals) {
    const std::vector<double> omega{1.0, 2.0}, f{1.0, 1.0};
    EXPECT_THROW(first_moment(omega, std::vector<double>{1.0}, 3.0), std::invalid_argument);
    EXPECT_THROW(first_moment(omega, f, 0.5), std::invalid_argument);
    EXPECT_THROW(first_moment(std::vector<double>{2.0, 1.0}, f, 3.0), std::invalid_argument);
    EXPECT_THROW(first_moment(std::vector<double>{0.0, 1.0}, f, 3.0), std::invalid_argument);
}

} // namespace
} // namespace gfdr::analysis
