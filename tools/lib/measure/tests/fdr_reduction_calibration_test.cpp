// The bias of the FDR chain (reduce_fdr) over many synthetic seeds at the paper's scale, and
// whether its errors are the spread it shows (fdr_reduction_test.cpp runs one seed of each;
// the models are the same). Label `calibration`: minutes, not run by default. Prints what it
// measures.
#include "fdr_known_answers.hpp"

#include "analysis/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace gfdr::verify {
namespace {

using test::paper_like_model;
using test::run_chain;

using test::campaign;

struct Spread {
    analysis::MeanAndError value; // over seeds
    double z_rms = 0.0;           // of (value - known) / the chain's error
};
Spread spread(const std::vector<double>& values, const std::vector<double>& z) {
    double sum = 0.0;
    for (double v : z) sum += v * v;
    return {analysis::mean_and_standard_error(values),
            std::sqrt(sum / static_cast<double>(z.size()))};
}

// The rms z of N seeds: sqrt(chi^2_N / N) for calibrated errors; with t_15 z-scores E[z^2] =
// 15/13, so the rms is ~1.07. Beyond [0.8, 1.35] the errors are off by 20-35% (N = 200: the
// band is +-4 sigma of the rms's spread for t_15).
// The kappa of the +-dg average is the exception: its error is ~2x the spread (rms z 0.5 in
// (a), 0.4 in (b)): fdr_scale_error takes the error of chi'' per bin as the two signs' in
// quadrature and the prediction's and chi'' 's as independent, while the records of one group
// share their branch state, whose residual relaxation (the slow mode the control variates do
// not see) enters chi'' of +dg and of -dg with opposite signs, and the prediction and chi''
// alike. The per-bin ratio's jackknife carries both and is calibrated. Only the upper bound is
// checked for it: a conservative error passes, an optimistic one fails.
constexpr double rms_low = 0.8, rms_high = 1.35;

TEST(FdrChainCalibration, EquilibriumKappaIsUnbiased) {
    // (a) 200 seeds of the equilibrium model: the bias of kappa must be below 0.5%, measured
    // with a standard error that resolves it (power: 0.5% at >= 3 of them).
    constexpr int seeds = 200;
    std::vector<double> kappa, plus, minus, z, z_plus, z_minus;
    for (int s = 0; s < seeds; ++s) {
        const auto run = run_chain(campaign(1.0, 1.0, 1000 + static_cast<std::uint64_t>(s)));
        const FdrTemperature& t = run.reduction.temperature;
        kappa.push_back(t.scale->ratio);
        plus.push_back(t.per_sign[0].ratio);
        minus.push_back(t.per_sign[1].ratio);
        z.push_back((t.scale->ratio - 1.0) / t.scale->error);
        z_plus.push_back((t.per_sign[0].ratio - 1.0) / t.per_sign[0].error);
        z_minus.push_back((t.per_sign[1].ratio - 1.0) / t.per_sign[1].error);
    }
    const Spread average = spread(kappa, z), p = spread(plus, z_plus), m = spread(minus, z_minus);
    std::printf("(a) %d seeds: kappa - 1 = %.5f +- %.5f (spread %.4f), rms z %.3f; +dg %.5f +- "
                "%.5f, rms z %.3f; -dg %.5f +- %.5f, rms z %.3f\n",
                seeds, average.value.mean - 1.0, average.value.error,
                average.value.error * std::sqrt(seeds), average.z_rms, p.value.mean - 1.0,
                p.value.error, p.z_rms, m.value.mean - 1.0, m.value.error, m.z_rms);
    EXPECT_LT(std::fabs(average.value.mean - 1.0), 0.005);
    EXPECT_LE(3.0 * average.value.error, 0.005);
    EXPECT_LT(average.z_rms, rms_high); // conservative: see rms_low
    for (const Spread& s : {p, m}) {
        EXPECT_GT(s.z_rms, rms_low);
        EXPECT_LT(s.z_rms, rms_high);
    }
}

TEST(FdrChainCalibration, TwoTemperatureKappaIsRecoveredBinByBin) {
    // (b) 100 seeds of the two-temperature model: per bin of the band, the mean of the chain's
    // ratio against the closed form through the windows (relative bias), and kappa against the
    // fit of the closed form.
    constexpr int seeds = 100;
    std::vector<std::vector<double>> ratio, z;
    std::vector<double> known, omega_hat, kappa, kappa_z;
    for (int s = 0; s < seeds; ++s) {
        const auto run = run_chain(campaign(6.0, 0.3, 2000 + static_cast<std::uint64_t>(s)));
        const FdrTemperature& t = run.reduction.temperature;
        std::size_t b = 0;
        for (std::size_t j = 0; j < t.used.size(); ++j) {
            if (!t.used[j]) continue;
            if (ratio.size() <= b) {
                ratio.emplace_back();
                z.emplace_back();
                known.push_back(run.known.ratio[j]);
                omega_hat.push_back(t.ratio.angular_frequency[j] * run.reduction.time_scale);
            }
            ratio[b].push_back(t.ratio.value[j]);
            z[b].push_back((t.ratio.value[j] - run.known.ratio[j]) / t.ratio.error[j]);
            ++b;
        }
        kappa.push_back(t.scale->ratio - run.expected_scale);
        kappa_z.push_back((t.scale->ratio - run.expected_scale) / t.scale->error);
    }
    for (std::size_t b = 0; b < ratio.size(); ++b) {
        const Spread s = spread(ratio[b], z[b]);
        const double bias = s.value.mean / known[b] - 1.0;
        const double error = s.value.error / known[b];
        std::printf("(b) omega_hat %.3f: known %.4f, chain %.4f +- %.4f (bias %+.4f +- %.4f "
                    "relative), rms z %.3f\n",
                    omega_hat[b], known[b], s.value.mean, s.value.error, bias, error, s.z_rms);
        // The ratio of two noisy estimates is biased by O(relative error^2): at most ~2% on
        // the noisiest bins (relative error ~0.25); beyond 3.29 standard errors and 2% it fails.
        EXPECT_LT(std::fabs(bias), std::max(0.02, 3.29 * error)) << "bin " << b;
        EXPECT_GT(s.z_rms, rms_low);
        EXPECT_LT(s.z_rms, rms_high);
    }
    const Spread k = spread(kappa, kappa_z);
    std::printf("(b) %d seeds: kappa - fit of the closed form = %.5f +- %.5f, rms z %.3f\n", seeds,
                k.value.mean, k.value.error, k.z_rms);
    EXPECT_LT(std::fabs(k.value.mean), std::max(0.005, 3.29 * k.value.error));
    EXPECT_LT(k.z_rms, rms_high); // conservative: see rms_low
}

TEST(FdrChainCalibration, ThePlusMinusAverageCancelsTheNonlinearity) {
    // (c) 100 seeds with Z_bar proportional to 1/g at the paper's scale: the +-dg average's
    // kappa against 1, each sign's against 1/(1 +- 0.1) and against 1.
    constexpr int seeds = 100;
    std::vector<double> kappa, plus, minus;
    for (int s = 0; s < seeds; ++s) {
        SyntheticCampaign c = campaign(1.0, 1.0, 3000 + static_cast<std::uint64_t>(s));
        c.nonlinearity = 1.0;
        const auto t = run_chain(c).reduction.temperature;
        kappa.push_back(t.scale->ratio);
        plus.push_back(t.per_sign[0].ratio);
        minus.push_back(t.per_sign[1].ratio);
    }
    const auto a = analysis::mean_and_standard_error(kappa),
               p = analysis::mean_and_standard_error(plus),
               m = analysis::mean_and_standard_error(minus);
    std::printf("(c) %d seeds: +-dg kappa - 1 = %.5f +- %.5f; +dg %.4f +- %.4f (1/1.1 = %.4f); "
                "-dg %.4f +- %.4f (1/0.9 = %.4f); split %.4f\n",
                seeds, a.mean - 1.0, a.error, p.mean, p.error, 1.0 / 1.1, m.mean, m.error,
                1.0 / 0.9, m.mean - p.mean);
    EXPECT_LT(std::fabs(a.mean - 1.0), 0.005);
    EXPECT_LT(std::fabs(p.mean - 1.0 / 1.1), std::max(0.005, 3.29 * p.error));
    EXPECT_LT(std::fabs(m.mean - 1.0 / 0.9), std::max(0.005, 3.29 * m.error));
    EXPECT_GT(std::fabs(p.mean - 1.0), 6.29 * p.error); // power: +dg alone is not 1
}

} // namespace
} // namespace gfdr::verify
