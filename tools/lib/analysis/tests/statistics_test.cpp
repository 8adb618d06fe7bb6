// The statistics helpers, including the Satterthwaite-matched χ² of t-scores, and a check that
// the comparison helpers can fail.
#include "analysis/statistics.hpp"
#include "test_support.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>

namespace gfdr::analysis {
namespace {

using test::within;

TEST(Statistics, MeanAndStandardError) {
    const std::vector<double> v{1.0, 2.0, 3.0, 4.0};
    const MeanAndError m = mean_and_standard_error(v);
    EXPECT_DOUBLE_EQ(m.mean, 2.5);
    EXPECT_TRUE(within(m.error, std::sqrt(5.0 / 3.0 / 4.0), 1e-15, "σ/√n"));
    EXPECT_THROW(mean_and_standard_error(std::vector<double>{1.0}), std::invalid_argument);
}

// For the mean the jackknife is exact: the delete-one means (n x̄ − x_i)/(n − 1) spread so that
// (n − 1)/n Σ (x̄_(i) − x̄)² = s²/n, the squared standard error.
TEST(Statistics, JackknifeOfTheMeanIsItsStandardError) {
    const std::vector<double> v{1.0, 2.0, 4.0, 8.0, 16.0};
    double sum = 0.0;
    for (const double x : v) sum += x;
    std::vector<double> delete_one;
    delete_one.reserve(v.size());
    for (const double x : v) delete_one.push_back((sum - x) / (v.size() - 1.0));
    const double standard_error = mean_and_standard_error(v).error;
    EXPECT_TRUE(within(std::sqrt(jackknife_variance(delete_one)), standard_error, 1e-14,
                       "jackknife of the mean"));
    EXPECT_THROW(jackknife_variance(std::vector<double>{1.0}), std::invalid_argument);
}

TEST(Statistics, KnownErrorsReduceToPlainChiSquare) {
    const std::vector<double> z{1.0, -2.0, 0.5, 1.5};
    const std::vector<double> dofs(4, std::numeric_limits<double>::infinity());
    const ChiSquareSummary c = chi_square_of_t_scores(z, dofs);
    EXPECT_DOUBLE_EQ(c.chi_square, 7.5);
    EXPECT_DOUBLE_EQ(c.effective_dof, 4.0);
    EXPECT_TRUE(within(c.p_value, gsl_cdf_chisq_Q(7.5, 4.0), 1e-15, "p"));
    const ChiSquareSummary fitted = chi_square_of_t_scores(z, dofs, 1);
    EXPECT_DOUBLE_EQ(fitted.effective_dof, 3.0);
}

// Fractions of p < 0.01 over `trials` sets of 40 t-scores with ν dof: (matched, naive χ²_40).
std::pair<double, double> false_alarm_rates(double nu, int trials, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::chi_squared_distribution<double> chi2(nu);
    int matched = 0, naive = 0;
    for (int t = 0; t < trials; ++t) {
        std::vector<double> z(40), dofs(40, nu);
        for (double& x : z) x = normal(rng) / std::sqrt(chi2(rng) / nu);
        const ChiSquareSummary c = chi_square_of_t_scores(z, dofs);
        if (c.p_value < 0.01) ++matched;
        if (gsl_cdf_chisq_Q(c.chi_square, 40.0) < 0.01) ++naive;
    }
    return {matched / double(trials), naive / double(trials)};
}

TEST(Statistics, MatchedChiSquareIsCalibratedForTScores) {
    // ν = 30 (errors from 31 realizations): the false-alarm rate at p < 0.01 must be 0.01 within
    // its binomial error (4000 trials: ±3.29σ = ±0.0052), while reading p off χ²_40 rejects
    // more than twice as often. At ν = 9 the two-moment match is only approximate (measured
    // 0.015), still an order of magnitude better than the naive 0.18.
    const int trials = 4000;
    const double sigma = std::sqrt(0.01 * 0.99 / trials);
    const auto [matched_30, naive_30] = false_alarm_rates(30.0, trials, 17);
    const auto [matched_9, naive_9] = false_alarm_rates(9.0, trials, 18);
    std::printf("[ stats    ] false-alarm rate at p < 0.01: nu=30 matched %.4f naive %.4f; nu=9 "
                "matched %.4f naive %.4f\n",
                matched_30, naive_30, matched_9, naive_9);
    EXPECT_TRUE(
        within(matched_30, 0.01, test::kZThreshold * sigma, "matched false-alarm rate, ν = 30"));
    EXPECT_GT(naive_30, 0.02);
    EXPECT_LT(matched_9, 0.025);
    EXPECT_GT(naive_9, 0.1);
}

// Delete-one-group means of G group values of a k-vector: the jackknife replicates of their mean.
std::vector<std::vector<double>> delete_one_means(const std::vector<std::vector<double>>& groups) {
    const std::size_t n = groups.size(), k = groups[0].size();
    std::vector<double> sum(k, 0.0);
    for (const auto& g : groups)
        for (std::size_t i = 0; i < k; ++i) sum[i] += g[i];
    std::vector<std::vector<double>> replicates(n, std::vector<double>(k));
    for (std::size_t g = 0; g < n; ++g)
        for (std::size_t i = 0; i < k; ++i) replicates[g][i] = (sum[i] - groups[g][i]) / (n - 1.0);
    return replicates;
}

// Rejection rate at p < 0.05 of hotelling_jackknife on G = 16 groups of k = 6 strongly
// correlated Gaussian values (bin i = 0.8 bin i-1 + noise, as neighbouring frequencies) whose
// mean is shift_i = +-`shift` standard errors, alternating from bin to bin.
double hotelling_rejections(double shift, int trials, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    const std::size_t groups = 16, k = 6;
    const double standard_error = 1.0 / std::sqrt(double(groups)); // of the mean of unit values
    int rejected = 0;
    for (int t = 0; t < trials; ++t) {
        std::vector<std::vector<double>> values(groups, std::vector<double>(k));
        for (auto& g : values) {
            double previous = normal(rng);
            for (std::size_t i = 0; i < k; ++i) {
                g[i] = previous + (i % 2 ? -shift : shift) * standard_error; // unit variance
                previous = 0.8 * previous + 0.6 * normal(rng);
            }
        }
        const auto replicates = delete_one_means(values);
        std::vector<double> mean(k, 0.0);
        for (const auto& g : values)
            for (std::size_t i = 0; i < k; ++i) mean[i] += g[i] / groups;
        if (hotelling_jackknife(mean, replicates).p_value < 0.05) ++rejected;
    }
    return rejected / double(trials);
}

TEST(Statistics, HotellingJackknifeIsCalibratedAndHasPower) {
    // Under the null the rate is 0.05 within its binomial error (2000 trials: +-3.29 sigma =
    // +-0.016) although the bins are correlated 0.8. A shift of one standard error alternating
    // in sign runs against the correlation, which only a test that carries it sees so clearly.
    const int trials = 2000;
    const double null_rate = hotelling_rejections(0.0, trials, 21);
    const double shifted_rate = hotelling_rejections(1.0, trials, 22);
    std::printf("[ stats    ] Hotelling jackknife, p < 0.05: null %.4f, alternating shift of 1 "
                "s.e. %.4f\n",
                null_rate, shifted_rate);
    EXPECT_TRUE(within(null_rate, 0.05, test::kZThreshold * std::sqrt(0.05 * 0.95 / trials),
                       "null rejection rate"));
    EXPECT_GT(shifted_rate, 0.5);
}

TEST(Statistics, HotellingJackknifeOfOneValueIsTheTTest) {
    // k = 1: T^2 = t^2 with t the mean over its standard error, and F(1, G-1) is t^2 with G-1
    // dof: p = 2 P(t_{G-1} >= |t|).
    const std::vector<std::vector<double>> groups{{0.3}, {1.1}, {-0.2}, {0.9}, {0.5}, {1.4}};
    std::vector<double> values;
    values.reserve(groups.size());
    for (const auto& g : groups) values.push_back(g[0]);
    const MeanAndError m = mean_and_standard_error(values);
    const JointTest test =
        hotelling_jackknife(std::vector<double>{m.mean}, delete_one_means(groups));
    const double t = m.mean / m.error;
    EXPECT_TRUE(within(test.t_square, t * t, 1e-12, "T^2 = t^2"));
    EXPECT_TRUE(
        within(test.p_value, 2.0 * gsl_cdf_tdist_Q(std::fabs(t), 5.0), 1e-10, "p of the t-test"));
    // Fewer groups than points, a singular covariance (identical replicates) or a NaN is
    // refused.
    EXPECT_THROW(hotelling_jackknife(std::vector<double>{0.0, 0.0}, {{1.0, 2.0}, {2.0, 1.0}}),
                 std::invalid_argument);
    EXPECT_THROW(
        hotelling_jackknife(std::vector<double>{1.0, 1.0}, {{1.0, 2.0}, {1.0, 2.0}, {1.0, 2.0}}),
        std::invalid_argument);
    EXPECT_THROW(hotelling_jackknife(std::vector<double>{NAN}, {{1.0}, {2.0}, {3.0}}),
                 std::invalid_argument);
}

TEST(Statistics, HotellingJackknifeOfTwoValuesByHand) {
    // k = 2, G = 5: the covariance of the mean S / G from the group values, its inverse by hand,
    // and p = P(F(2, 3) >= (G - 2) / (2 (G - 1)) T^2).
    const std::vector<std::vector<double>> groups{
        {0.3, 1.0}, {1.1, 0.2}, {-0.2, 0.4}, {0.9, 1.5}, {0.5, -0.3}};
    const double g = 5.0;
    double mx = 0, my = 0;
    for (const auto& v : groups) {
        mx += v[0] / g;
        my += v[1] / g;
    }
    double sxx = 0, syy = 0, sxy = 0; // sample covariance of the group values
    for (const auto& v : groups) {
        sxx += (v[0] - mx) * (v[0] - mx) / (g - 1);
        syy += (v[1] - my) * (v[1] - my) / (g - 1);
        sxy += (v[0] - mx) * (v[1] - my) / (g - 1);
    }
    const double a = sxx / g, b = sxy / g, d = syy / g, det = a * d - b * b;
    const double t_square = (d * mx * mx - 2 * b * mx * my + a * my * my) / det;
    const JointTest test =
        hotelling_jackknife(std::vector<double>{mx, my}, delete_one_means(groups));
    EXPECT_TRUE(within(test.t_square, t_square, 1e-12, "T^2 by hand"));
    EXPECT_TRUE(within(test.p_value, gsl_cdf_fdist_Q((g - 2) / (2 * (g - 1)) * t_square, 2, g - 2),
                       1e-10, "p from F(2, 3)"));
    EXPECT_EQ(test.points, 2u);
    EXPECT_EQ(test.groups, 5u);
}

TEST(Statistics, WelchSatterthwaite) {
    EXPECT_DOUBLE_EQ(welch_satterthwaite_dof(1.0, 10.0, 1.0, 10.0), 20.0);
    EXPECT_TRUE(std::isinf(
        welch_satterthwaite_dof(1.0, std::numeric_limits<double>::infinity(), 0.0, 5.0)));
}

TEST(Statistics, CovarianceOfTheMean) {
    const std::vector<std::vector<double>> s{{1, 2}, {3, 2}, {2, 5}};
    const auto c = covariance_of_mean(s);
    EXPECT_TRUE(within(c[0], 1.0 / 3.0, 1e-15, "var x / n"));
    EXPECT_TRUE(within(c[1], (-1 * -1 + 1 * -1 + 0 * 2) / 2.0 / 3.0, 1e-15, "cov / n"));
    EXPECT_EQ(c[1], c[2]);
}

TEST(ComparisonHelpers, CanFail) {
    // The helpers every test relies on must be able to say no, and say why.
    EXPECT_FALSE(within(1.0, 1.1, 0.05, "x"));
    EXPECT_FALSE(test::z_within(1.0, 1.5, 0.1, 3.0, "x"));
    ChiSquareSummary bad;
    bad.p_value = 1e-6;
    EXPECT_FALSE(test::consistent(bad, "x"));
    EXPECT_FALSE(test::rejected(ChiSquareSummary{}, "x"));
    const ::testing::AssertionResult r = within(1.0, 1.1, 0.05, "quantity");
    EXPECT_NE(std::string(r.message()).find("tolerance"), std::string::npos);
}

TEST(Autocorrelation, ByHandOnFourPoints) {
    // Centred {-1.5, -0.5, 0.5, 1.5}: C(0) = 5, C(1) = 1.25, C(2) = -1.5 (sums over n - k pairs,
    // all divided by n).
    const std::vector<double> series{1.0, 2.0, 3.0, 4.0};
    const auto rho = autocorrelation(series, 2);
    ASSERT_EQ(rho.size(), 3u);
    EXPECT_EQ(rho[0], 1.0);
    EXPECT_TRUE(within(rho[1], 0.25, 1e-15, "rho(1)"));
    EXPECT_TRUE(within(rho[2], -0.3, 1e-15, "rho(2)"));
    // Bartlett at lag 2: sqrt((1 + 2 * 0.25^2) / 4).
    EXPECT_TRUE(within(bartlett_error(rho, 2, 4), std::sqrt(1.125 / 4.0), 1e-15, "error"));
    EXPECT_THROW(autocorrelation(series, 4), std::invalid_argument);
    EXPECT_THROW(autocorrelation(std::vector<double>(5, 2.0), 1), std::invalid_argument);
    EXPECT_THROW(bartlett_error(rho, 0, 4), std::invalid_argument);
    EXPECT_THROW(bartlett_error(rho, 4, 4), std::invalid_argument);
}

std::vector<double> autoregressive(double coefficient, std::size_t n, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<double> x(n);
    x[0] = noise(random) / std::sqrt(1.0 - coefficient * coefficient);
    for (std::size_t i = 1; i < n; ++i) x[i] = coefficient * x[i - 1] + noise(random);
    return x;
}

TEST(Autocorrelation, AnAutoregressiveSeriesDecaysAsItsCoefficientToTheLag) {
    // AR(1): rho(k) = a^k, with Bartlett's variance
    // ((1 + a^2)(1 - a^2k) / (1 - a^2) - 2 k a^2k) / n.
    const double a = 0.6;
    const std::size_t n = 200000;
    const auto rho = autocorrelation(autoregressive(a, n, 11), 40);
    for (std::size_t k = 1; k <= 4; ++k) {
        const double a2k = std::pow(a, 2.0 * static_cast<double>(k));
        const double variance =
            ((1 + a * a) * (1 - a2k) / (1 - a * a) - 2.0 * static_cast<double>(k) * a2k) /
            static_cast<double>(n);
        EXPECT_TRUE(test::z_within(rho[k], std::pow(a, static_cast<double>(k)), std::sqrt(variance),
                                   test::kZThreshold, "rho(k)"));
    }
    // Where a^k is gone (a^40 ~ 1e-9) Bartlett's error of the vanishing tail holds.
    EXPECT_TRUE(
        test::z_within(rho[40], 0.0, bartlett_error(rho, 40, n), test::kZThreshold, "rho(40)"));
}

TEST(Autocorrelation, BartlettErrorsCoverWhiteNoiseAtTheNominalRate) {
    // 400 lags of white noise: |rho| / error > 1.96 for 5% of them, 20 +- 4.4 (the estimates
    // at different lags are nearly independent); and the check has power: an AR(1) series of
    // coefficient 0.05 fails it at lag 1.
    const std::size_t n = 100000;
    const auto rho = autocorrelation(autoregressive(0.0, n, 12), 400);
    int outside = 0;
    for (std::size_t k = 1; k <= 400; ++k)
        outside += std::fabs(rho[k]) > 1.96 * bartlett_error(rho, k, n) ? 1 : 0;
    EXPECT_TRUE(test::z_within(outside, 20.0, std::sqrt(400 * 0.05 * 0.95), test::kZThreshold,
                               "lags outside 1.96 errors"));
    const auto correlated = autocorrelation(autoregressive(0.05, n, 13), 1);
    EXPECT_GT(std::fabs(correlated[1]) / bartlett_error(correlated, 1, n), test::kZThreshold);
}

} // namespace
} // namespace gfdr::analysis
