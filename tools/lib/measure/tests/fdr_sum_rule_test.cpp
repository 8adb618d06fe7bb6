// Known answers of the sum rule's estimators (fdr_sum_rule.hpp) on synthetic two-bath campaigns at
// the paper's scale (fdr_known_answers.hpp; the chain's grid up to omega_hat = 16): below
// omega_hat = 4, 8 and 16 each side's first moment against the model's truncated integral in
// closed form, and their difference, in equilibrium (where the two sides are equal) and with two
// temperatures (where the violation moves weight across the cutoff); the truncated integrals tend
// to pi / (2M) through the omega^-3 tails. Power: a response 0.7 times Newton's, and a total mass
// 25% off, are rejected.
//
// Thresholds: the errors are delete-one-group jackknives over 16 groups (15 dofs); each test's
// comparisons share a false-failure rate of 1e-3 (Bonferroni, Student t). A power check must be
// expected (from the known values and the measured errors) at |z| >= threshold + 3.
#include "fdr_known_answers.hpp"
#include "measure/fdr_sum_rule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

namespace gfdr::verify {
namespace {

using test::paper_like_model;
using test::RecordsRun;
using test::run_records;

constexpr int dof = 15;
const std::vector<double> cutoffs{4.0, 8.0, 16.0};

using test::campaign;

using test::z_within;

SumRule sum_rule_of(const RecordsRun& run) {
    const FdrReduction& r = run.reduction;
    return sum_rule(r.stationary, r.response, r.grid, r.time_scale, run.campaign.particles,
                    run.campaign.relative_step, cutoffs);
}

std::vector<double> grid_omegas(const analysis::FrequencyGrid& grid) {
    std::vector<double> omega;
    for (std::size_t j = 0; j < grid.count; ++j) omega.push_back(grid.omega(j));
    return omega;
}

// What the estimators converge to below `upper`: the rule applied to the chain's chi'' through
// its windows and to omega E[P] / 2 T_eff of the Hann periodogram (KnownAnswer, closed forms).
KnownMoments expected_moments(const RecordsRun& run, double upper) {
    const auto omega = grid_omegas(run.reduction.grid);
    return {analysis::first_moment(omega, run.known.response, upper).value,
            analysis::first_moment(omega, run.known.fdr_lhs, upper).value};
}

// Each side and their difference against the closed forms at every cutoff (9 comparisons): against
// what each estimator converges to, the rule applied to the chain's chi'' through its windows and
// to the Hann periodogram's expectation (both from the closed forms: KnownAnswer). These differ
// from the unwindowed integrals (known_moments) by little: the response window moves 0.03, 0.007
// and 0.002 of the errors across omega_hat = 4, 8 and 16 (checked: under 0.05); the Hann window
// spreads each bin's power over +-Delta omega, which adds Delta omega^2 / 3 to <omega^2> and so
// at most (Delta omega^2 / 3) pi C(0) / (2 T_eff) to the moment (less: part of C(0) is the slow
// mode's power below the first reliable bin), 8e-4 of pi / (2M) here, 0.1 of the error.
void expect_closed_form_moments(const RecordsRun& run, const SumRule& rule) {
    const double limit = z_threshold(1e-3, 3 * static_cast<int>(rule.rows.size()), dof);
    const analysis::TwoBathModel model = physical_model(run.campaign);
    const double spacing = run.reduction.grid.spacing;
    const double leakage = spacing * spacing / 3.0 * M_PI *
                           analysis::two_bath_autocovariance(model, 1.0, 1)[0] /
                           (2.0 * analysis::two_bath_effective_temperature(model));
    for (const SumRuleRow& row : rule.rows) {
        const KnownMoments unwindowed = known_moments(run.campaign, row.response.upper);
        const std::string at = " below omega_hat " + std::to_string(row.cutoff_hat);
        const auto [response, fluctuation] = expected_moments(run, row.response.upper);
        EXPECT_LE(std::fabs(response - unwindowed.response), 0.05 * row.response.total_error())
            << at;
        EXPECT_GT(fluctuation - unwindowed.fluctuation, 0.0) << at;
        EXPECT_LE(fluctuation - unwindowed.fluctuation, leakage) << at;
        EXPECT_TRUE(z_within(row.response.value, response, row.response.total_error(), limit,
                             "response" + at));
        EXPECT_TRUE(z_within(row.fluctuation.value, fluctuation, row.fluctuation.error, limit,
                             "fluctuation" + at));
        EXPECT_TRUE(z_within(row.difference, response - fluctuation, row.difference_error, limit,
                             "difference" + at));
    }
}

TEST(SumRuleKnownAnswer, TheTruncatedMomentsTendToPiOverTwoM) {
    // The closed forms: below omega_c each side falls short of pi / (2M) by its omega^-3 tail,
    // gamma_x / (M^2 omega_c) (times T_x / T_eff on the fluctuation side) up to O(omega_c^-3):
    // within 2% of it from omega_hat = 16 on, so the shortfall falls as 1 / omega_c.
    for (const double hot : {1.0, 6.0}) {
        const SyntheticCampaign c = campaign(hot, hot == 1.0 ? 1.0 : 0.3, 1);
        const analysis::TwoBathModel m = physical_model(c);
        const double value = analysis::sum_rule_value(c.particles);
        const double t_eff = analysis::two_bath_effective_temperature(m);
        for (const double hat : {16.0, 32.0, 64.0}) {
            const double omega = hat / c.time_scale;
            const KnownMoments k = known_moments(c, omega);
            const double tail = m.friction / (m.mass * m.mass * omega);
            EXPECT_NEAR((value - k.response) / tail, 1.0, 0.02) << hot << " " << hat;
            EXPECT_NEAR((value - k.fluctuation) / (tail * m.temperature / t_eff), 1.0, 0.02)
                << hot << " " << hat;
        }
    }
}

TEST(SumRuleKnownAnswer, EquilibriumBothSidesGiveTheTruncatedMoment) {
    // One temperature: the two sides have the same truncated moment (the FDR holds bin by bin),
    // 0.90, 0.96 and 0.98 of pi / (2M) below omega_hat = 4, 8 and 16.
    const RecordsRun run = run_records(campaign(1.0, 1.0, 11), 16.0);
    const SumRule rule = sum_rule_of(run);
    for (const SumRuleRow& row : rule.rows) {
        const KnownMoments k = known_moments(run.campaign, row.response.upper);
        EXPECT_NEAR(k.response, k.fluctuation, 1e-9 * rule.value);
    }
    expect_closed_form_moments(run, rule);
    // Power: a total mass 25% too large (pi / (2M) and the closed forms 0.8 times theirs, or
    // T_eff = M <V_z^2> 1.25 times too large) below omega_hat = 4, where both sides are most
    // precise.
    const SumRuleRow& row = rule.rows.front();
    const KnownMoments k = expected_moments(run, row.response.upper);
    const double limit = z_threshold(1e-3, 2, dof);
    EXPECT_GE(0.2 * k.response / row.response.total_error(), limit + 3.0);
    EXPECT_GE(0.2 * k.fluctuation / row.fluctuation.error, limit + 3.0);
    EXPECT_FALSE(z_within(row.response.value, 0.8 * k.response, row.response.total_error(), limit,
                          "response against M 1.25 times too large"));
    EXPECT_FALSE(z_within(row.fluctuation.value, 0.8 * k.fluctuation, row.fluctuation.error, limit,
                          "fluctuation against M 1.25 times too large"));
}

TEST(SumRuleKnownAnswer, TwoTemperaturesEachSideGivesItsTruncatedMoment) {
    // The hidden mode at 6 T_x, the slow one at 0.3 T_x: the fluctuation side carries more weight
    // at high frequency than chi'' does (kappa -> T_x / T_eff = 0.40 there), less at low: below
    // omega_hat = 4 it is 0.96 of pi / (2M) against the response's 0.90. Both tend to pi / (2M).
    const RecordsRun run = run_records(campaign(6.0, 0.3, 12), 16.0);
    const SumRule rule = sum_rule_of(run);
    expect_closed_form_moments(run, rule);
    const KnownMoments k = known_moments(run.campaign, rule.rows.front().response.upper);
    EXPECT_GT(k.fluctuation - k.response, 0.05 * rule.value);
}

TEST(SumRuleKnownAnswer, AResponseWeakerThanNewtonsIsRejected) {
    // Power for the response side: the step's force 0.7 times the model's (a Delta g
    // normalisation 30% off). The estimator finds 0.7 times the truncated moment, and not the
    // moment itself, at every cutoff.
    SyntheticCampaign c = campaign(1.0, 1.0, 13);
    c.response_scale = 0.7;
    const RecordsRun run = run_records(c, 16.0);
    const SumRule rule = sum_rule_of(run);
    const double limit = z_threshold(1e-3, 2 * static_cast<int>(rule.rows.size()), dof);
    for (const SumRuleRow& row : rule.rows) {
        const KnownMoments k = expected_moments(run, row.response.upper);
        const double newton = k.response / 0.7, error = row.response.total_error();
        EXPECT_TRUE(z_within(row.response.value, k.response, error, limit, "response"));
        EXPECT_GE((newton - k.response) / error, limit + 3.0);
        EXPECT_FALSE(z_within(row.response.value, newton, error, limit, "response against 1"));
    }
}

} // namespace
} // namespace gfdr::verify
