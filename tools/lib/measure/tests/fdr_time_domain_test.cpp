// Known answers of the FDR in the time domain (fdr_time_domain.hpp) on synthetic two-bath
// campaigns at the paper's scale (fdr_known_answers.hpp): R(t) from the +-dg steps against
// (C(0) - C(t)) / T_eff from the stationary records, every c/g / 4 up to 17.75 c/g (71 lags: the
// -dg records of 20 c/g reach 0.9 x 20 c/g less two samples through the scaling relation). In
// equilibrium they agree at every lag; with two temperatures they part, and both curves and their
// difference are the closed forms' at every lag; a response 0.7 times the FDR's parts too. Also
// the pieces: the interpolation, the lag grid, and the known answers themselves.
//
// Thresholds: jackknife errors over the groups (16 at the paper's scale: 15 dofs). `k`, the parting
// threshold, is the Bonferroni |t| for the lags at 1e-3 (parting_lag's intended use); the
// known-answer comparisons of each test share another 1e-3 the same way; the joint (Hotelling)
// tests pass at p >= 1e-3. A power check must be expected at |z| >= its threshold + 3 from the
// known values and the measured errors.
#include "fdr_known_answers.hpp"
#include "measure/fdr_time_domain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace gfdr::verify {
namespace {

using test::paper_like_model;
using test::RecordsRun;
using test::run_records;

using test::campaign;

struct TimeRun;
int dof(const TimeRun& t);

struct TimeRun {
    RecordsRun run;
    TimeDomainReduction reduction;
    KnownTimeAnswer known;
    double k = 0.0; // parting threshold
};
// The jackknife's: groups - 1.
int dof(const TimeRun& t) {
    return static_cast<int>(t.run.campaign.groups) - 1;
}

TimeRun time_run(const SyntheticCampaign& c) {
    TimeRun t{run_records(c), {}, {}, 0.0};
    const FdrReduction& r = t.run.reduction;
    t.reduction = fdr_in_time(t.run.records.scene, t.run.records.stationary, t.run.records.plus,
                              t.run.records.minus, r.stationary, r.time_scale, c.relative_step,
                              c.groups, 0.25);
    t.known = known_in_time(c, t.reduction.lags);
    t.k = z_threshold(1e-3, static_cast<int>(t.reduction.lags.count), dof(t));
    return t;
}

// max over lags of |measured - known| / error, for one curve, within `limit`.
::testing::AssertionResult curve_matches(const std::vector<double>& measured,
                                         const std::vector<double>& error,
                                         const std::vector<double>& known, double limit,
                                         const std::string& what) {
    double worst = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < measured.size(); ++i) {
        const double z = (measured[i] - known[i]) / error[i];
        if (!(std::fabs(z) <= std::fabs(worst))) worst = z, at = i;
    }
    std::ostringstream s;
    s << what << ": worst z " << worst << " at lag " << at << " of " << measured.size()
      << ", |z| allowed " << limit;
    if (std::fabs(worst) <= limit) return ::testing::AssertionSuccess() << s.str();
    return ::testing::AssertionFailure() << s.str();
}

// Both curves and their difference against the closed forms at every lag (3 x 72 comparisons).
void expect_closed_forms(const TimeRun& t) {
    const TimeDomainFdr& f = t.reduction.fdr;
    const double limit = z_threshold(1e-3, 3 * static_cast<int>(f.lag.size()), dof(t));
    EXPECT_TRUE(curve_matches(f.response, f.response_error, t.known.response, limit, "R(t)"));
    EXPECT_TRUE(curve_matches(f.fluctuation, f.fluctuation_error, t.known.fluctuation, limit,
                              "(C(0) - C(t)) / T_eff"));
    EXPECT_TRUE(
        curve_matches(f.difference, f.difference_error, t.known.difference, limit, "difference"));
}

// Six lags 3 c/g apart from 2 c/g (G groups: F(6, G - 6)).
std::vector<std::size_t> joint_lags(const TimeDomainFdr& f) {
    std::vector<std::size_t> which;
    for (const double hat : {2.0, 5.0, 8.0, 11.0, 14.0, 17.0})
        for (std::size_t i = 0; i < f.lag_hat.size(); ++i)
            if (std::fabs(f.lag_hat[i] - hat) < 1e-9) which.push_back(i);
    return which;
}

// The first lag whose known difference is at least `z` measured errors (none: the count).
std::size_t first_expected(const TimeRun& t, double z) {
    const TimeDomainFdr& f = t.reduction.fdr;
    for (std::size_t i = 0; i < f.lag.size(); ++i)
        if (std::fabs(t.known.difference[i]) / f.difference_error[i] >= z) return i;
    return f.lag.size();
}

TEST(TimeDomainPieces, CubicInterpolationAndLagGrid) {
    // Exact for a cubic anywhere, ends included; refuses to extrapolate.
    std::vector<double> y;
    auto cubic = [](double x) { return 0.5 - 1.5 * x + 0.25 * x * x - 0.03 * x * x * x; };
    y.reserve(9);
    for (int k = 0; k < 9; ++k) y.push_back(cubic(k));
    for (const double x : {0.0, 0.3, 1.0, 3.7, 7.2, 8.0})
        EXPECT_NEAR(interpolate_cubic(y, x), cubic(x), 1e-12) << x;
    EXPECT_THROW(interpolate_cubic(y, 8.5), std::invalid_argument);
    EXPECT_THROW(interpolate_cubic(std::vector<double>{1.0, 2.0, 3.0}, 1.0), std::invalid_argument);
    // c/g = 500, dt = 31.25: a lag every 4 samples up to 18 c/g.
    const LagGrid g = lag_grid(31.25, 500.0, 0.25, 18.0);
    EXPECT_EQ(g.stride, 4u);
    EXPECT_EQ(g.count, 72u);
    EXPECT_DOUBLE_EQ(g.lag(71), 9000.0);
    // A 321-sample step record at lambda = 0.9 reaches 0.9 (321 - 3) samples.
    EXPECT_DOUBLE_EQ(longest_lag(2048, 321, 31.25, 0.1), 31.25 * 0.9 * 318.0);
}

TEST(TimeDomainPieces, KnownAnswersAndTheInterpolatedExactMean) {
    // In equilibrium the closed forms obey the FDT for a step to roundoff, and R starts as
    // t^2 / (2M) (Newton's law: at c/g / 4 the next orders are ~5%). The estimator's interpolation
    // of the exact stepped mean at t / lambda is the exact mean there within 1e-4 of R's range.
    const SyntheticCampaign c = campaign(1.0, 1.0, 1);
    const double dt = c.time_scale / c.samples_per_time_scale;
    const LagGrid lags = lag_grid(dt, c.time_scale, 0.25, 18.0);
    const KnownTimeAnswer k = known_in_time(c, lags);
    const double range = *std::max_element(k.response.begin(), k.response.end());
    for (std::size_t i = 0; i < lags.count; ++i)
        EXPECT_NEAR(k.difference[i], 0.0, 1e-9 * range) << i;
    const double t = lags.lag(0);
    EXPECT_NEAR(k.response[0] / (t * t / (2.0 * c.particles)), 1.0, 0.1);
    for (const double sign : {1.0, -1.0}) {
        const double lambda = 1.0 + sign * c.relative_step;
        const double m_dg = c.particles * sign * c.relative_step * c.gravity;
        const auto mean = analysis::two_bath_step_mean(physical_model(c, lambda), -m_dg, dt, 321);
        std::vector<double> r;
        r.reserve(mean.size());
        for (double u : mean) r.push_back(-u / m_dg);
        const auto& known = sign > 0 ? k.response_plus : k.response_minus;
        for (std::size_t i = 0; i < lags.count; ++i) {
            const double x = static_cast<double>(lags.samples(i)) / lambda;
            EXPECT_NEAR(lambda * lambda * interpolate_cubic(r, x), known[i], 1e-4 * range) << i;
        }
    }
}

TEST(TimeDomainKnownAnswer, EquilibriumCurvesAgreeAtEveryLag) {
    // One temperature: R(t) = (C(0) - C(t)) / T_eff at every lag, so they never part; each curve
    // is the closed form's; the difference passes the joint test at six lags.
    const TimeRun t = time_run(campaign(1.0, 1.0, 21));
    const TimeDomainFdr& f = t.reduction.fdr;
    ASSERT_EQ(f.lag.size(), 71u);
    const auto part = parting_lag(f, t.k);
    EXPECT_FALSE(part) << "parted at " << (part ? f.lag_hat[*part] : 0.0) << " c/g, k " << t.k;
    expect_closed_forms(t);
    const auto joint = joint_time_test(f, joint_lags(f), std::vector<double>(f.lag.size(), 0.0));
    ASSERT_TRUE(joint);
    EXPECT_GE(joint->p_value, 1e-3) << "T^2 " << joint->t_square;
}

TEST(TimeDomainKnownAnswer, TwoTemperaturesPartWhereTheClosedFormsDo) {
    // The hidden mode at 6 T_x, the slow one at 0.3 T_x: the curves agree as t^2 / (2M) at
    // first and part within a few c/g (R overshoots less, and settles ~10% higher). The curves
    // and their difference are the closed forms' at every lag (and jointly at six), and they
    // part no later than the first lag where the closed forms' difference is k + 3 errors. At
    // the paper's scale the largest expected |z| of the difference is ~8 (at 2.75 c/g), short of
    // k + 3 = 9.3: twice the realizations in 32 groups make it ~11.
    SyntheticCampaign c = campaign(6.0, 0.3, 22);
    c.groups = 32;
    c.stationary = c.steps = 800;
    const TimeRun t = time_run(c);
    const TimeDomainFdr& f = t.reduction.fdr;
    expect_closed_forms(t);
    const auto joint = joint_time_test(f, joint_lags(f), t.known.difference);
    ASSERT_TRUE(joint);
    EXPECT_GE(joint->p_value, 1e-3) << "T^2 " << joint->t_square;
    const std::size_t expected = first_expected(t, t.k), sure = first_expected(t, t.k + 3.0);
    ASSERT_LT(sure, f.lag.size()) << "no lag where parting is expected at |z| >= k + 3";
    const auto part = parting_lag(f, t.k);
    ASSERT_TRUE(part);
    EXPECT_LE(*part, sure) << "parted at " << f.lag_hat[*part] << " c/g; the closed forms part at "
                           << f.lag_hat[expected] << " (" << f.lag_hat[sure] << " at k + 3)";
    // Power: the FDR rejected jointly at the same six lags.
    const auto fdr = joint_time_test(f, joint_lags(f), std::vector<double>(f.lag.size(), 0.0));
    ASSERT_TRUE(fdr);
    EXPECT_LT(fdr->p_value, 1e-3);
}

TEST(TimeDomainKnownAnswer, AResponseTheFdrDoesNotPredictParts) {
    // Power for equilibrium: the step's force 0.7 times the model's, so R is 0.7 times the
    // FDT's: the curves must part (by the lag where that is expected at k + 3), and R must be
    // the closed form's 0.7 R.
    SyntheticCampaign c = campaign(1.0, 1.0, 23);
    c.response_scale = 0.7;
    const TimeRun t = time_run(c);
    const TimeDomainFdr& f = t.reduction.fdr;
    expect_closed_forms(t);
    const std::size_t sure = first_expected(t, t.k + 3.0);
    ASSERT_LT(sure, f.lag.size());
    const auto part = parting_lag(f, t.k);
    ASSERT_TRUE(part);
    EXPECT_LE(*part, sure);
}

} // namespace
} // namespace gfdr::verify
