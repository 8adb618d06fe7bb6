#include "synthetic_campaign.hpp"

#include "analysis/langevin_synthetic.hpp"
#include "analysis/spectrum.hpp"
#include "analysis/two_bath_synthetic.hpp"
#include "analysis/windowed_fdr.hpp"

#include <cmath>

namespace gfdr::verify {
namespace {

// Named streams of stream_seed (base seed, realization, stream).
enum Stream : std::uint64_t {
    branch_stream = 0,
    stationary_decorrelation = 1,
    stationary_record = 2,
    plus_decorrelation = 3,
    plus_record = 4,
    minus_decorrelation = 5,
    minus_record = 6,
};

double sample_interval(const SyntheticCampaign& c) {
    return c.time_scale / c.samples_per_time_scale;
}

std::size_t step_samples(const SyntheticCampaign& c) {
    return static_cast<std::size_t>((c.integration + c.tail) * c.samples_per_time_scale) + 1;
}

double mean_height(const SyntheticCampaign& c) {
    return c.gravity * c.particles * analysis::two_bath_response(physical_model(c), 0.0).real;
}

// The force of the step of `sign`: -M dg, times the nonlinearity and the response scale.
double step_force(const SyntheticCampaign& c, double sign) {
    const double delta = sign * c.relative_step;
    return -c.particles * delta * c.gravity * (1.0 + c.nonlinearity * delta) * c.response_scale;
}

// A record of `samples` states from `start` as the engine samples it: Z = Z_bar + x, V_z = x'.
Realization record_of(const std::vector<std::vector<double>>& states, double dt, double z_bar,
                      double kinetic, std::size_t modes) {
    Realization r;
    for (std::size_t k = 0; k < states.size(); ++k)
        r.samples.push_back({dt * static_cast<double>(k), z_bar + states[k][0], states[k][modes],
                             kinetic, 0.5 * kinetic, 0.5 * kinetic});
    return r;
}

} // namespace

analysis::TwoBathModel physical_model(const SyntheticCampaign& c, double lambda) {
    const double m = c.particles, tau = c.time_scale / lambda;
    analysis::TwoBathModel p = c.model;
    p.mass *= m;
    p.stiffness *= m / (tau * tau);
    p.friction *= m / tau;
    for (analysis::HiddenMode& h : p.hidden) {
        h.mass *= m;
        h.stiffness *= m / (tau * tau);
        h.coupling *= m / (tau * tau);
        h.friction *= m / tau;
    }
    return p;
}

Scene synthetic_scene(const SyntheticCampaign& c) {
    Scene scene;
    scene.particles = c.particles;
    scene.gravity = c.gravity;
    scene.sample_interval = sample_interval(c);
    scene.seed = c.seed;
    return scene;
}

SyntheticRecords synthetic_records(const SyntheticCampaign& c) {
    SyntheticRecords out{synthetic_scene(c), {}, {}, {}};
    const double dt = sample_interval(c), z_bar = mean_height(c);
    // K per disk with c = (2K)^(1/2) = g time_scale: the chain's c/g is the campaign's.
    const double velocity = c.gravity * c.time_scale, kinetic = 0.5 * velocity * velocity;
    const analysis::TwoBathModel model = physical_model(c);
    const std::size_t modes = model.hidden.size() + 1;
    std::vector<std::vector<double>> branch;
    for (std::size_t g = 0; g < c.groups; ++g)
        branch.push_back(
            analysis::draw_two_bath_state(model, analysis::stream_seed(c.seed, g, branch_stream)));
    const auto decorrelate = analysis::two_bath_update(model, 0.0, c.decorrelation * c.time_scale);
    auto start = [&](int i, std::uint64_t stream) {
        const auto& from = branch[static_cast<std::size_t>(i) % c.groups];
        return simulate_two_bath(
                   decorrelate, from, 2,
                   analysis::stream_seed(c.seed, static_cast<std::uint64_t>(i), stream))
            .back();
    };
    const auto stationary = analysis::two_bath_update(model, 0.0, dt);
    const std::size_t stationary_samples = c.segment_samples * static_cast<std::size_t>(c.segments);
    for (int i = 0; i < c.stationary; ++i) {
        const auto states = analysis::simulate_two_bath(
            stationary, start(i, stationary_decorrelation), stationary_samples,
            analysis::stream_seed(c.seed, static_cast<std::uint64_t>(i), stationary_record));
        out.stationary.push_back(record_of(states, dt, z_bar, kinetic, modes));
    }
    for (const double sign : {1.0, -1.0}) {
        const auto after = analysis::two_bath_update(
            physical_model(c, 1.0 + sign * c.relative_step), step_force(c, sign), dt);
        for (int i = 0; i < c.steps; ++i) {
            const auto states = analysis::simulate_two_bath(
                after, start(i, sign > 0 ? plus_decorrelation : minus_decorrelation),
                step_samples(c),
                analysis::stream_seed(c.seed, static_cast<std::uint64_t>(i),
                                      sign > 0 ? plus_record : minus_record));
            (sign > 0 ? out.plus : out.minus)
                .push_back(record_of(states, dt, z_bar, kinetic, modes));
        }
    }
    return out;
}

FdrReductionOptions synthetic_reduction_options(const SyntheticCampaign& c) {
    FdrReductionOptions o;
    o.segment_samples = c.segment_samples;
    o.groups = c.groups;
    o.relative_step = c.relative_step;
    o.integration_time = c.integration * c.time_scale;
    return o;
}

KnownAnswer known_answer(const SyntheticCampaign& c, const analysis::FrequencyGrid& grid) {
    KnownAnswer out;
    const analysis::TwoBathModel model = physical_model(c);
    const double dt = sample_interval(c), window = c.integration * c.time_scale;
    const std::size_t samples = step_samples(c);
    const double record = static_cast<double>(samples) * dt, tail = record - window;
    const auto lags =
        static_cast<std::size_t>(std::ceil((1.0 + c.relative_step) * record / dt)) + 1;
    const auto covariance = analysis::two_bath_autocovariance(model, dt, lags);
    out.effective_temperature = analysis::two_bath_effective_temperature(model);
    for (const double sign : {1.0, -1.0}) {
        const double lambda = 1.0 + sign * c.relative_step;
        (sign > 0 ? out.prediction_plus : out.prediction_minus) = analysis::windowed_fdr_prediction(
            covariance, dt, out.effective_temperature, lambda * window, lambda * tail, grid);
        // The estimator on the exact mean relaxation, in the unperturbed time (t lambda): its
        // chi''(omega) = lambda^2 (omega / M dg) int w (u - u_tail) cos(omega t) dt there, which
        // is windowed_fdr_prediction of c = lambda^2 u / (M dg) at T = 1 (windowed_fdr.hpp).
        auto u = analysis::two_bath_step_mean(physical_model(c, lambda), step_force(c, sign), dt,
                                              samples);
        const double m_dg = c.particles * sign * c.relative_step * c.gravity;
        for (double& v : u) v *= lambda * lambda / m_dg;
        (sign > 0 ? out.response_plus : out.response_minus) = analysis::windowed_fdr_prediction(
            u, lambda * dt, 1.0, lambda * window, lambda * tail, grid);
    }
    const auto periodogram = analysis::expected_periodogram(
        analysis::two_bath_autocovariance(model, dt, c.segment_samples), dt,
        analysis::SpectralWindow::hann);
    for (std::size_t j = 0; j < grid.count; ++j) {
        out.fdr_lhs.push_back(grid.omega(j) * periodogram.at(grid.first_index + j) /
                              (2.0 * out.effective_temperature));
        out.prediction.push_back(0.5 * out.prediction_plus[j] + 0.5 * out.prediction_minus[j]);
        out.response.push_back(0.5 * out.response_plus[j] + 0.5 * out.response_minus[j]);
        out.ratio.push_back(out.prediction[j] / out.response[j]);
        out.ratio_plus.push_back(out.prediction_plus[j] / out.response_plus[j]);
        out.ratio_minus.push_back(out.prediction_minus[j] / out.response_minus[j]);
        out.fdr_ratio.push_back(
            analysis::two_bath_fdr_ratio(model, grid.omega(j), out.effective_temperature));
    }
    return out;
}

} // namespace gfdr::verify

namespace gfdr::verify {

KnownTimeAnswer known_in_time(const SyntheticCampaign& c, const LagGrid& lags) {
    KnownTimeAnswer out;
    const analysis::TwoBathModel model = physical_model(c);
    const double spacing = lags.sample_interval * static_cast<double>(lags.stride);
    for (const double sign : {1.0, -1.0}) {
        const double lambda = 1.0 + sign * c.relative_step;
        // The mean at t_i / lambda = (i + 1) spacing / lambda, i.e. entry i + 1 on that grid.
        const auto u = analysis::two_bath_step_mean(physical_model(c, lambda), step_force(c, sign),
                                                    spacing / lambda, lags.count + 1);
        const double m_dg = c.particles * sign * c.relative_step * c.gravity;
        auto& r = sign > 0 ? out.response_plus : out.response_minus;
        for (std::size_t i = 0; i < lags.count; ++i)
            r.push_back(-lambda * lambda * u[i + 1] / m_dg);
    }
    const auto covariance = analysis::two_bath_autocovariance(model, spacing, lags.count + 1);
    const double t_eff = analysis::two_bath_effective_temperature(model);
    for (std::size_t i = 0; i < lags.count; ++i) {
        out.response.push_back(0.5 * out.response_plus[i] + 0.5 * out.response_minus[i]);
        out.fluctuation.push_back((covariance[0] - covariance[i + 1]) / t_eff);
        out.difference.push_back(out.response[i] - out.fluctuation[i]);
    }
    return out;
}

KnownMoments known_moments(const SyntheticCampaign& c, double cutoff) {
    const analysis::TwoBathModel model = physical_model(c);
    return {c.response_scale * analysis::two_bath_response_moment(model, cutoff),
            analysis::two_bath_fluctuation_moment(
                model, analysis::two_bath_effective_temperature(model), cutoff)};
}

} // namespace gfdr::verify
