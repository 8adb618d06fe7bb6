// Shared by the known-answer tests of the FDR chain (fdr_reduction_test.cpp, and the many-seed
// calibration beside it): the synthetic models, one run of the chain with its known answers,
// and the statistics the tests compare.
#pragma once

#include "measure/fdr_reduction.hpp"
#include "measure/synthetic_campaign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace gfdr::verify::test {

// Paper-like (time in c/g, mass in M): x a damped oscillator whose peak, with the second mode's,
// falls in the band (omega_hat ~ 1.7 and 2.5, mu_hat ~ 0.5: the note's example with time 1.6x
// faster), at T_x = 0.5; a hidden mode at `hot` T_x; and a slow overdamped mode (relaxation time
// ~ 25 c/g, 19% of <x^2>) at `slow` T_x, which keeps the realizations of a group correlated
// through the 10 c/g of decorrelation. hot = slow = 1 is equilibrium.
inline analysis::TwoBathModel paper_like_model(double hot, double slow) {
    const double s = 1.6, t = 0.5;
    analysis::TwoBathModel m{1.0, s * s, 0.3 * s, t, {}};
    m.hidden.push_back({0.5, 0.7 * s * s, 0.4 * s * s, 0.2 * s, hot * t});
    m.hidden.push_back({0.2, 0.05, 1.2, 30.0, slow * t});
    return m;
}

struct ChainRun {
    FdrReduction reduction;
    KnownAnswer known;
    // kappa fitted to the known values over the band with the chain's own errors (its weights):
    // what its kappa converges to when kappa(omega) varies over the band. Average, +dg, -dg.
    double expected_scale = 0.0, expected_plus = 0.0, expected_minus = 0.0;
};

// A campaign of the paper-like model with the campaign's default sizes.
inline SyntheticCampaign campaign(double hot, double slow, std::uint64_t seed) {
    SyntheticCampaign c;
    c.model = paper_like_model(hot, slow);
    c.seed = seed;
    return c;
}

// value +- error against expected within `limit` errors, with the numbers in the message.
inline ::testing::AssertionResult z_within(double value, double expected, double error,
                                           double limit, const std::string& what) {
    const double z = (value - expected) / error;
    std::ostringstream s;
    s << what << ": " << value << " +- " << error << ", expected " << expected << ", z = " << z
      << ", |z| allowed " << limit;
    if (std::fabs(z) <= limit) return ::testing::AssertionSuccess() << s.str();
    return ::testing::AssertionFailure() << s.str();
}

inline double known_scale(const analysis::FdrComparison& matched, const std::vector<double>& lhs,
                          const std::vector<double>& rhs, const analysis::FdrScale& fit) {
    analysis::FdrComparison k = matched;
    k.lhs = lhs;
    k.rhs = rhs;
    const double low = k.angular_frequency[fit.bins.front()],
                 high = k.angular_frequency[fit.bins.back()];
    // The bins are the fit's: stride 1 between its first and last would take others.
    const std::size_t stride = fit.bins.size() > 1 ? fit.bins[1] - fit.bins[0] : 1;
    return analysis::fit_fdr_scale(k, low, high, stride).ratio;
}

// The chain on the campaign's records; `linear` gives the known answers (the campaign itself
// when it has no nonlinearity).
inline ChainRun run_chain(const SyntheticCampaign& campaign, const SyntheticCampaign& linear) {
    const SyntheticRecords records = synthetic_records(campaign);
    ChainRun run{reduce_fdr(records.scene, records.stationary, records.plus, records.minus,
                            synthetic_reduction_options(campaign)),
                 {},
                 0.0,
                 0.0,
                 0.0};
    run.known = known_answer(linear, run.reduction.grid);
    const FdrTemperature& t = run.reduction.temperature;
    run.expected_scale =
        known_scale(*t.matched, run.known.prediction, run.known.response, *t.scale);
    run.expected_plus =
        known_scale(*t.matched, run.known.prediction_plus, run.known.response_plus, t.per_sign[0]);
    run.expected_minus = known_scale(*t.matched, run.known.prediction_minus,
                                     run.known.response_minus, t.per_sign[1]);
    return run;
}
inline ChainRun run_chain(const SyntheticCampaign& campaign) {
    return run_chain(campaign, campaign);
}

// The chain on a campaign's records with the records kept (for the estimators that read them
// beside the chain's outputs: fdr_time_domain.hpp), its grid up to `grid_high_hat`.
struct RecordsRun {
    SyntheticCampaign campaign;
    SyntheticRecords records;
    FdrReduction reduction;
    KnownAnswer known;
};
inline RecordsRun run_records(const SyntheticCampaign& campaign, double grid_high_hat = 8.0) {
    RecordsRun run{campaign, synthetic_records(campaign), {}, {}};
    FdrReductionOptions options = synthetic_reduction_options(campaign);
    options.grid_high_hat = grid_high_hat;
    run.reduction = reduce_fdr(run.records.scene, run.records.stationary, run.records.plus,
                               run.records.minus, options);
    run.known = known_answer(campaign, run.reduction.grid);
    return run;
}

// (chain - known) / chain error on the bins the band took.
inline std::vector<double> bin_z_scores(const ChainRun& run, const std::vector<double>& known) {
    const FdrTemperature& t = run.reduction.temperature;
    std::vector<double> z;
    for (std::size_t j = 0; j < t.used.size(); ++j)
        if (t.used[j]) z.push_back((t.ratio.value[j] - known[j]) / t.ratio.error[j]);
    return z;
}

} // namespace gfdr::verify::test
