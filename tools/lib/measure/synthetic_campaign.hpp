// Synthetic campaigns for the known-answer tests of the FDR chain (fdr_reduction.hpp): the
// records a reproduce campaign gives one scene (stationary Z(t), V_z(t); +dg and -dg step
// records), drawn exactly from the two-bath model (two_bath_synthetic.hpp) at the paper's scale
// and with its structure: realization i of every kind branches from branch state i % groups
// (one stationary draw per group) and decorrelates before it records, so that a slow mode keeps
// the realizations of a group correlated; the model's rates scale with g (the scaling relation
// the estimator assumes holds), and the mean height is Z_bar(g) = g M chi'(0; g), which is
// proportional to 1/g. With the answers the chain must give, in closed form through its windows.
#pragma once

#include "analysis/step_response.hpp"
#include "analysis/two_bath_closed_form.hpp"
#include "ensemble.hpp"
#include "fdr_reduction.hpp"
#include "fdr_time_domain.hpp"

#include <cstdint>
#include <vector>

namespace gfdr::verify {

struct SyntheticCampaign {
    // At the scene's g, in units of c/g for time and of M for mass (temperatures as they are).
    analysis::TwoBathModel model;
    double gravity = 1e-3, time_scale = 500.0; // c/g
    int particles = 5000;                      // M
    std::size_t groups = 16;
    int stationary = 400, steps = 400; // realizations; steps per sign
    int samples_per_time_scale = 16;
    std::size_t segment_samples = 1024;
    int segments = 2;
    double decorrelation = 10.0, integration = 12.0, tail = 8.0; // c/g
    double relative_step = 0.1;
    // The step moves the mean height by (1 + nonlinearity dg/g) times the linear answer at
    // g + dg: 0 is the scaling relation exactly; 1 is Z_bar(g + dg) = Z_bar(g) / (1 + dg/g), the
    // static nonlinearity of Z_bar proportional to 1/g (the +-dg average cancels it).
    double nonlinearity = 0.0;
    // The step's force times this: a response the FDR does not predict (kappa = 1 / this).
    double response_scale = 1.0;
    std::uint64_t seed = 1;
};

// The model in the scene's units at gravity g (lambda = 1) or lambda g.
analysis::TwoBathModel physical_model(const SyntheticCampaign& campaign, double lambda = 1.0);

// The stationary scene the chain reads: sample interval (c/g)/16, M, g.
Scene synthetic_scene(const SyntheticCampaign& campaign);

struct SyntheticRecords {
    Scene scene;
    std::vector<Realization> stationary, plus, minus;
};
SyntheticRecords synthetic_records(const SyntheticCampaign& campaign);

// The options the chain needs for these records (as reproduce sets them for a scene).
FdrReductionOptions synthetic_reduction_options(const SyntheticCampaign& campaign);

// What the chain converges to on `grid`, bin by bin: the FDR's chi'' through each sign's window
// from the exact C(t) and T_eff, the estimator's chi'' from the exact mean relaxation of each
// sign (scaled as linear_response_by_scaling scales it), their +-dg averages, the ratio of
// those (the chain's per-bin kappa), and kappa(omega) = omega S / (2 T_eff chi'') itself.
struct KnownAnswer {
    std::vector<double> prediction, prediction_plus, prediction_minus;
    std::vector<double> response, response_plus, response_minus; // chi''
    std::vector<double> ratio, ratio_plus, ratio_minus;
    std::vector<double> fdr_ratio; // unwindowed, at the bins' omega
    // omega E[P] / 2 T_eff: the chain's omega S / 2 T_eff in expectation, E[P] the Hann
    // periodogram's (spectrum.hpp: leakage and aliasing included).
    std::vector<double> fdr_lhs;
    double effective_temperature = 0.0;
};
KnownAnswer known_answer(const SyntheticCampaign& campaign, const analysis::FrequencyGrid& grid);

// What the time-domain comparison (fdr_time_domain.hpp) converges to on `lags`: each sign's R(t)
// through the scaling relation, exact (lambda² times the stepped model's mean at t / lambda,
// with the campaign's force: its nonlinearity and response scale included), their average, and
// (C(0) - C(t)) / T_eff from the closed forms; difference = response - fluctuation.
struct KnownTimeAnswer {
    std::vector<double> response, response_plus, response_minus, fluctuation, difference;
};
KnownTimeAnswer known_in_time(const SyntheticCampaign& campaign, const LagGrid& lags);

// The sum rule's two sides below `cutoff` (angular frequency) in closed form, unwindowed:
// response_scale times the model's integral of omega chi'' (the linear answer: no
// nonlinearity), and the integral of omega (omega S / 2 T_eff).
struct KnownMoments {
    double response = 0.0, fluctuation = 0.0;
};
KnownMoments known_moments(const SyntheticCampaign& campaign, double cutoff);

} // namespace gfdr::verify
