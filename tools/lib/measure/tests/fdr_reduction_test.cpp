// Known answers of the whole FDR chain of Figs. 10-11 (reduce_fdr: group reduction, control
// variates, +-dg average with the scaling relation, window-matched prediction, kappa fit) on
// synthetic two-bath campaigns at the paper's scale (16 groups, 400 stationary realizations of
// two 64 c/g Hann segments, 400 steps per sign of dg/g = 0.1, 12 + 8 c/g records), each drawn
// exactly (synthetic_campaign.hpp) and compared with the closed-form answer through the chain's
// own windows, in z-scores of the errors the chain reports.
//
// Thresholds: the chain's errors are delete-one-group jackknives over 16 groups (15 dofs), so
// its z-scores are t-like. kappa: |z| <= 3 (the project's claims; P(|t_15| > 3) = 9e-3). Per
// bin, on the 6 bins of the band [1, 4]: |z| <= 4 each (P(|t_15| > 4) = 1.2e-3, 7e-3 for six)
// and their sum of squares against the t-matched chi^2 at p >= 1e-3. Each has a power check:
// a wrong answer whose expected |z| (from the known values and the chain's errors) is at least
// the threshold + 3 must be rejected.
#include "fdr_known_answers.hpp"

#include "analysis/statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace gfdr::verify {
namespace {

using test::bin_z_scores;
using test::ChainRun;
using test::paper_like_model;
using test::run_chain;

constexpr double kappa_z = 3.0, bin_z = 4.0, bin_p = 1e-3;
constexpr double jackknife_dof = 15.0; // 16 groups

using test::z_within;

// Every bin within bin_z and their chi^2 at p >= bin_p.
::testing::AssertionResult bins_consistent(const std::vector<double>& z, const std::string& what) {
    const std::vector<double> dofs(z.size(), jackknife_dof);
    const auto chi2 = analysis::chi_square_of_t_scores(z, dofs);
    std::ostringstream s;
    s << what << ": z =";
    double worst = 0.0;
    for (double v : z) {
        s << " " << v;
        worst = std::max(worst, std::fabs(v));
    }
    s << "; chi2 " << chi2.chi_square << " over " << chi2.points << ", p = " << chi2.p_value;
    if (!z.empty() && worst <= bin_z && chi2.p_value >= bin_p)
        return ::testing::AssertionSuccess() << s.str();
    return ::testing::AssertionFailure() << s.str();
}

// Where the per-bin ratio departs from 1 over the whole grid (omega_hat < 8, every band-stride-th
// bin: 16 bins), at 1e-3 for all of them; and each bin's z (prediction - chi'' over its error)
// against the closed forms' difference through the windows, e = (known prediction - known chi'')
// over the same error, at the same threshold.
struct Departures {
    RatioDepartures found;
    std::vector<double> expected; // e per tested bin
};
Departures departures(const ChainRun& run, const SyntheticCampaign& c) {
    const FdrReduction& r = run.reduction;
    const std::size_t stride = fdr_band_stride(r.grid, r.stationary.spectrum,
                                               synthetic_reduction_options(c).integration_time);
    const BinRatio& ratio = r.temperature.ratio;
    Departures out{ratio_departures(ratio, 0.0, r.grid.omega(r.grid.count - 1), stride, 1e-3,
                                    static_cast<int>(c.groups) - 1),
                   {}};
    for (const std::size_t j : out.found.tested)
        out.expected.push_back((run.known.prediction[j] - run.known.response[j]) /
                               ratio.difference_error[j]);
    return out;
}

::testing::AssertionResult departures_match(const Departures& d, const ChainRun& run) {
    std::ostringstream s;
    bool ok = true;
    s << "threshold " << d.found.threshold << "; omega_hat, ratio, known ratio, z, expected z:";
    for (std::size_t i = 0; i < d.found.tested.size(); ++i) {
        const std::size_t j = d.found.tested[i];
        s << "\n  " << run.reduction.grid.omega(j) * run.reduction.time_scale << " "
          << run.reduction.temperature.ratio.value[j] << " " << run.known.ratio[j] << " "
          << d.found.z[i] << " " << d.expected[i];
        ok = ok && std::fabs(d.found.z[i] - d.expected[i]) <= d.found.threshold;
    }
    if (ok) return ::testing::AssertionSuccess() << s.str();
    return ::testing::AssertionFailure() << s.str();
}

using test::campaign;

TEST(FdrKnownAnswer, EquilibriumGivesKappaOne) {
    // (a) One temperature: the FDR holds, kappa = 1, for the +-dg average and for each sign (the
    // scaling relation is exact here), and bin by bin.
    const ChainRun run = run_chain(campaign(1.0, 1.0, 1));
    const FdrTemperature& t = run.reduction.temperature;
    ASSERT_TRUE(t.scale && t.matched && t.per_sign.size() == 2);
    // The known answer is 1 through the windows too (the prediction and the estimator sample
    // the same integral at dt and lambda dt: 1e-4).
    for (std::size_t j = 0; j < t.used.size(); ++j)
        if (t.used[j]) {
            EXPECT_NEAR(run.known.ratio[j], 1.0, 1e-3) << "bin " << j;
        }
    EXPECT_NEAR(run.expected_scale, 1.0, 1e-3);
    EXPECT_TRUE(z_within(t.scale->ratio, 1.0, t.scale->error, kappa_z, "kappa"));
    EXPECT_TRUE(z_within(t.per_sign[0].ratio, 1.0, t.per_sign[0].error, kappa_z, "kappa +dg"));
    EXPECT_TRUE(z_within(t.per_sign[1].ratio, 1.0, t.per_sign[1].error, kappa_z, "kappa -dg"));
    EXPECT_TRUE(bins_consistent(bin_z_scores(run, run.known.ratio), "per-bin kappa"));
    // The chain's own tests of the FDR accept it.
    EXPECT_GE(t.matched_band->p_value, 1e-3);
    ASSERT_TRUE(t.joint);
    EXPECT_GE(t.joint->p_value, 1e-3);
    // T_eff = M <V_z^2> against the model's.
    const auto& temperature = run.reduction.stationary.temperature;
    EXPECT_TRUE(z_within(temperature.mean, run.known.effective_temperature, temperature.error,
                         kappa_z, "T_eff"));
    // Bin by bin over the whole grid: the ratio departs from 1 nowhere.
    const Departures d = departures(run, campaign(1.0, 1.0, 1));
    EXPECT_EQ(d.found.tested.size(), 16u);
    EXPECT_TRUE(d.found.departed.empty()) << departures_match(d, run).message();
    EXPECT_TRUE(departures_match(d, run));
}

TEST(FdrKnownAnswer, AResponseTheFdrDoesNotPredictIsSeen) {
    // Power for (a): the step's force 0.7 times the model's (a response 30% weaker than the FDR
    // predicts): kappa = 1 / 0.7, which the chain must find, and not 1.
    SyntheticCampaign c = campaign(1.0, 1.0, 2);
    c.response_scale = 0.7;
    const ChainRun run = run_chain(c);
    const FdrTemperature& t = run.reduction.temperature;
    ASSERT_TRUE(t.scale);
    EXPECT_NEAR(run.expected_scale, 1.0 / 0.7, 1e-3);
    EXPECT_GE(std::fabs(run.expected_scale - 1.0) / t.scale->error, kappa_z + 3.0);
    EXPECT_TRUE(z_within(t.scale->ratio, 1.0 / 0.7, t.scale->error, kappa_z, "kappa"));
    EXPECT_FALSE(z_within(t.scale->ratio, 1.0, t.scale->error, kappa_z, "kappa against 1"));
}

TEST(FdrKnownAnswer, TwoTemperaturesGiveTheClosedFormKappaBinByBin) {
    // (b) The hidden mode at 6 T_x, the slow one at 0.3 T_x: kappa(omega) = omega S / 2 T_eff
    // chi'' runs from 0.65 to 1.27 over the band. The chain's per-bin ratio must be the closed
    // form through its windows, its kappa the fit of those, and the FDR must be rejected.
    const ChainRun run = run_chain(campaign(6.0, 0.3, 3));
    const FdrTemperature& t = run.reduction.temperature;
    ASSERT_TRUE(t.scale && t.matched);
    EXPECT_TRUE(bins_consistent(bin_z_scores(run, run.known.ratio), "per-bin kappa"));
    // Through the windows or not, the closed form is the same within the chain's errors.
    EXPECT_TRUE(bins_consistent(bin_z_scores(run, run.known.fdr_ratio), "unwindowed kappa"));
    EXPECT_TRUE(z_within(t.scale->ratio, run.expected_scale, t.scale->error, kappa_z, "kappa"));
    // Power: not kappa = 1 over the bins (the expected z of the six, in quadrature, at least
    // bin_z + 3), and the chain's own test of the FDR rejects it.
    double expected = 0.0;
    for (std::size_t j = 0; j < t.used.size(); ++j)
        if (t.used[j]) expected += std::pow((run.known.ratio[j] - 1.0) / t.ratio.error[j], 2);
    EXPECT_GE(std::sqrt(expected), bin_z + 3.0);
    const std::vector<double> one(run.known.ratio.size(), 1.0);
    EXPECT_FALSE(bins_consistent(bin_z_scores(run, one), "per-bin kappa against 1"));
    EXPECT_LT(t.matched_band->p_value, 1e-3);
    // Over the whole grid each bin's z is the closed forms', and the ratio departs from 1 at
    // every bin where that is expected at |z| >= threshold + 3 (there must be one).
    const Departures d = departures(run, campaign(6.0, 0.3, 3));
    EXPECT_TRUE(departures_match(d, run));
    std::size_t sure = 0;
    for (std::size_t i = 0; i < d.found.tested.size(); ++i) {
        if (std::fabs(d.expected[i]) < d.found.threshold + 3.0) continue;
        ++sure;
        const std::size_t j = d.found.tested[i];
        EXPECT_NE(std::find(d.found.departed.begin(), d.found.departed.end(), j),
                  d.found.departed.end())
            << "bin " << j << " " << departures_match(d, run).message();
    }
    EXPECT_GE(sure, 1u) << departures_match(d, run).message();
}

TEST(FdrKnownAnswer, ThePlusMinusAverageCancelsTheNonlinearity) {
    // (c) The equilibrium model with Z_bar proportional to 1/g: each step moves the mean height
    // by (1 + dg/g) times the linear answer, which splits the per-sign kappa by ~0.15 (Fig. 11
    // measures 0.1 - 0.25). The +-dg average must give the linear answer (kappa = 1), +dg
    // alone must not. At the paper's scale +dg alone is 0.09 from the linear answer, ~2.3 of
    // its errors (as in Fig. 11); the errors come mostly from the groups (the slow mode a group
    // shares does not average out within it), so this runs 128 groups of 25 realizations, for
    // the +dg shift to 1/1.1 to be expected at |z| >= 6.
    SyntheticCampaign linear = campaign(1.0, 1.0, 4);
    linear.groups = 128;
    linear.stationary = linear.steps = 3200;
    SyntheticCampaign c = linear;
    c.nonlinearity = 1.0;
    const ChainRun run = run_chain(c, linear);
    const FdrTemperature& t = run.reduction.temperature;
    ASSERT_TRUE(t.scale && t.per_sign.size() == 2);
    EXPECT_TRUE(z_within(t.scale->ratio, 1.0, t.scale->error, kappa_z, "kappa +-dg"));
    EXPECT_TRUE(bins_consistent(bin_z_scores(run, run.known.ratio), "per-bin kappa +-dg"));
    // +dg alone: known kappa 1 / 1.1 (the estimator's window is the same), far from 1.
    EXPECT_GE(std::fabs(1.0 / 1.1 - 1.0) / t.per_sign[0].error, kappa_z + 3.0);
    EXPECT_FALSE(z_within(t.per_sign[0].ratio, 1.0, t.per_sign[0].error, kappa_z, "kappa +dg"));
    EXPECT_TRUE(
        z_within(t.per_sign[0].ratio, 1.0 / 1.1, t.per_sign[0].error, kappa_z, "kappa +dg"));
    EXPECT_TRUE(
        z_within(t.per_sign[1].ratio, 1.0 / 0.9, t.per_sign[1].error, kappa_z, "kappa -dg"));
}

} // namespace
} // namespace gfdr::verify
