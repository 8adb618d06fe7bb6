#include "fdr_reduction.hpp"

#include "analysis/scaling.hpp"
#include "analysis/statistics.hpp"
#include "analysis/windowed_fdr.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace gfdr::verify {
namespace {

// The jackknife error of each bin from the delete-one-group replicates.
WindowedPrediction with_jackknife_error(std::vector<double> value,
                                        std::vector<std::vector<double>> replicates) {
    std::vector<double> error(value.size(), 0.0), bin(replicates.size());
    for (std::size_t j = 0; j < value.size(); ++j) {
        for (std::size_t g = 0; g < replicates.size(); ++g) bin[g] = replicates[g][j];
        error[j] = std::sqrt(analysis::jackknife_variance(bin));
    }
    return WindowedPrediction{std::move(value), std::move(error), std::move(replicates)};
}

std::vector<double> half_sum(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> out(a.size());
    for (std::size_t j = 0; j < a.size(); ++j) out[j] = 0.5 * a[j] + 0.5 * b[j];
    return out;
}

// chi'' minus the window-matched prediction on the bins of the matched band statistic, tested
// jointly over the groups: the delete-one-group replicates of both sides (stationary and step
// realizations of one index branch from the same state: one group) give their covariance
// across bins and sides, which the band's sum of z^2 leaves out. Statistical errors only (the
// +-dg remainder bound is not in it). None with too few groups for the bins, or replicates that
// span fewer directions than bins.
std::optional<analysis::JointTest> joint_fdr_test(const analysis::FdrComparison& matched,
                                                  const ResponseMeasurement& m,
                                                  const WindowedPrediction& prediction,
                                                  const std::vector<int>& used) {
    const std::size_t groups = m.imag_replicates.size();
    if (groups == 0 || groups != prediction.replicates.size()) return std::nullopt;
    std::vector<double> difference;
    std::vector<std::vector<double>> replicates(groups);
    for (std::size_t j = 0; j < used.size(); ++j) {
        if (!used[j]) continue;
        difference.push_back(matched.rhs[j] - matched.lhs[j]);
        for (std::size_t g = 0; g < groups; ++g)
            replicates[g].push_back(m.imag_replicates[g][j] - prediction.replicates[g][j]);
    }
    if (difference.empty() || groups <= difference.size()) return std::nullopt;
    try {
        return analysis::hotelling_jackknife(difference, replicates);
    } catch (const std::invalid_argument&) {
        return std::nullopt;
    }
}

// `fdr` with the window-matched prediction as its left side and `response` (chi'' on the same
// grid) as its right side, scored.
analysis::FdrComparison matched_comparison(const analysis::FdrComparison& fdr,
                                           const analysis::FrequencyResponse& response,
                                           const WindowedPrediction& prediction, double lhs_dof,
                                           double rhs_dof) {
    analysis::FdrComparison matched = fdr;
    matched.lhs = prediction.value;
    matched.lhs_error = prediction.error;
    matched.rhs = response.imag_part;
    matched.rhs_error = response.imag_error;
    analysis::score_fdr(matched, lhs_dof, rhs_dof);
    return matched;
}

// T_FDR / T_eff over [low, high] (omega) with the jackknife error of the prediction.
analysis::FdrScale matched_scale(const analysis::FdrComparison& matched,
                                 const WindowedPrediction& prediction, double low, double high,
                                 std::size_t stride) {
    analysis::FdrScale scale = analysis::fit_fdr_scale(matched, low, high, stride);
    scale.error = analysis::fdr_scale_error(matched, scale, prediction.replicates);
    return scale;
}

// lhs / rhs per bin; the error from the replicates of both sides when both have one per group,
// else from the two errors as if independent.
BinRatio bin_ratio(const analysis::FdrComparison& matched, const ResponseMeasurement& m,
                   const WindowedPrediction& prediction) {
    BinRatio out{matched.angular_frequency, {}, {}, {}, {}};
    const std::size_t groups = m.imag_replicates.size();
    const bool replicated = groups >= 2 && groups == prediction.replicates.size();
    std::vector<double> replicates(groups), differences(groups);
    for (std::size_t j = 0; j < matched.lhs.size(); ++j) {
        const double ratio = matched.lhs[j] / matched.rhs[j];
        const double difference = matched.lhs[j] - matched.rhs[j];
        out.value.push_back(ratio);
        if (replicated) {
            for (std::size_t g = 0; g < groups; ++g) {
                replicates[g] = prediction.replicates[g][j] / m.imag_replicates[g][j];
                differences[g] = prediction.replicates[g][j] - m.imag_replicates[g][j];
            }
            out.error.push_back(std::sqrt(analysis::jackknife_variance(replicates)));
            out.difference_error.push_back(std::sqrt(analysis::jackknife_variance(differences)));
        } else {
            out.error.push_back(std::fabs(ratio) *
                                std::hypot(matched.lhs_error[j] / matched.lhs[j],
                                           matched.rhs_error[j] / matched.rhs[j]));
            out.difference_error.push_back(std::hypot(matched.lhs_error[j], matched.rhs_error[j]));
        }
        out.z.push_back(difference / out.difference_error.back());
    }
    return out;
}

} // namespace

analysis::FrequencyGrid response_grid(const analysis::SpectrumEstimate& spectrum, double time_scale,
                                      double omega_hat_high) {
    analysis::FrequencyGrid grid{spectrum.frequency_resolution(), spectrum.first_reliable_bin, 0};
    const double omega_high = omega_hat_high / time_scale;
    while (grid.omega(grid.count) <= omega_high) ++grid.count;
    return grid;
}

void bound_step_remainder(ResponseMeasurement& m, double relative_step) {
    for (std::size_t j = 0; j < m.response.imag_part.size(); ++j) {
        m.response.imag_error[j] =
            std::hypot(m.response.imag_error[j],
                       relative_step * 0.5 * std::fabs(m.plus.imag_part[j] - m.minus.imag_part[j]));
        m.response.real_error[j] =
            std::hypot(m.response.real_error[j],
                       relative_step * 0.5 * std::fabs(m.plus.real_part[j] - m.minus.real_part[j]));
    }
}

std::size_t fdr_band_stride(const analysis::FrequencyGrid& grid,
                            const analysis::SpectrumEstimate& spectrum, double integration_time) {
    return analysis::band_stride(grid.spacing, analysis::independent_bin_stride(spectrum.window),
                                 2.0 * M_PI / (1.1 * integration_time));
}

std::optional<WindowedPredictions>
windowed_predictions(const std::vector<std::vector<double>>& records,
                     const StationaryMeasurement& stationary, double dt, double step, double window,
                     double record, const analysis::FrequencyGrid& grid) {
    const double tail = record - window;
    const auto lags = static_cast<std::size_t>(std::ceil((1.0 + step) * record / dt)) + 1;
    for (const auto& z : records)
        if (z.size() < lags) return std::nullopt;
    const auto& temperatures = stationary.effective_temperature;
    const std::size_t groups = temperatures.size();
    if (groups < 2 || groups > records.size())
        throw std::invalid_argument("windowed_predictions: needs >= 2 groups of records");
    std::vector<std::vector<double>> group_c(groups, std::vector<double>(lags, 0.0));
    std::vector<double> group_t(groups, 0.0), group_n(groups, 0.0);
    for (std::size_t r = 0; r < records.size(); ++r) {
        const auto c = analysis::mean_autocovariance({records[r]}, stationary.height.mean, lags);
        for (std::size_t k = 0; k < lags; ++k) group_c[r % groups][k] += c[k];
        group_n[r % groups] += 1.0;
    }
    for (std::size_t g = 0; g < groups; ++g) group_t[g] = temperatures[g] * group_n[g];
    // The predictions for the windows of +dg and -dg from all groups but `left_out`.
    auto predict = [&](std::size_t left_out) {
        std::vector<double> c(lags, 0.0);
        double t = 0.0, n = 0.0;
        for (std::size_t g = 0; g < groups; ++g) {
            if (g == left_out) continue;
            for (std::size_t k = 0; k < lags; ++k) c[k] += group_c[g][k];
            t += group_t[g];
            n += group_n[g];
        }
        for (double& v : c) v /= n;
        auto for_sign = [&](double sign) {
            const double lambda = 1.0 + sign * step;
            return analysis::windowed_fdr_prediction(c, dt, t / n, lambda * window, lambda * tail,
                                                     grid);
        };
        return std::make_pair(for_sign(1.0), for_sign(-1.0));
    };
    std::vector<std::vector<double>> plus, minus, average;
    for (std::size_t g = 0; g < groups; ++g) {
        auto [p, m] = predict(g);
        average.push_back(half_sum(p, m));
        plus.push_back(std::move(p));
        minus.push_back(std::move(m));
    }
    auto [all_plus, all_minus] = predict(groups);
    return WindowedPredictions{with_jackknife_error(half_sum(all_plus, all_minus), average),
                               with_jackknife_error(all_plus, plus),
                               with_jackknife_error(all_minus, minus)};
}

FdrTemperature fdr_temperature(const StationaryMeasurement& stationary,
                               const ResponseMeasurement& m, const analysis::FrequencyGrid& grid,
                               const std::optional<WindowedPredictions>& predictions, double low,
                               double high, std::size_t stride) {
    FdrTemperature out;
    out.fdr = analysis::compare_fdr(stationary.spectrum, stationary.effective_temperature,
                                    m.response, grid, m.response_error_dof);
    out.band = analysis::fdr_band_statistic(out.fdr, low, high, stride);
    if (!predictions) return out;
    const double lhs_dof = static_cast<double>(stationary.effective_temperature.size()) - 1.0;
    out.matched = matched_comparison(out.fdr, m.response, predictions->average, lhs_dof,
                                     m.response_error_dof);
    out.matched_band = analysis::fdr_band_statistic(*out.matched, low, high, stride, &out.used);
    out.joint = joint_fdr_test(*out.matched, m, predictions->average, out.used);
    out.scale = matched_scale(*out.matched, predictions->average, low, high, stride);
    for (const double sign : {1.0, -1.0}) {
        const auto& own = sign > 0.0 ? predictions->plus : predictions->minus;
        const auto& response = sign > 0.0 ? m.plus : m.minus;
        const double own_rhs_dof = static_cast<double>(response.realizations) - 1.0;
        out.per_sign.push_back(
            matched_scale(matched_comparison(out.fdr, response, own, lhs_dof, own_rhs_dof), own,
                          low, high, stride));
    }
    out.ratio = bin_ratio(*out.matched, m, predictions->average);
    return out;
}

RatioDepartures ratio_departures(const BinRatio& ratio, double low, double high, std::size_t stride,
                                 double false_failure_rate, int dof) {
    if (stride == 0) throw std::invalid_argument("ratio_departures: stride must be >= 1");
    RatioDepartures out;
    std::size_t since_last = stride; // so that the first bin in the band is taken
    for (std::size_t j = 0; j < ratio.value.size(); ++j) {
        const double omega = ratio.angular_frequency[j];
        if (omega < low || omega > high) continue;
        if (since_last < stride) {
            ++since_last;
            continue;
        }
        since_last = 1;
        out.tested.push_back(j);
        out.z.push_back(ratio.z[j]);
    }
    out.threshold = z_threshold(false_failure_rate, static_cast<int>(out.tested.size()), dof);
    for (std::size_t i = 0; i < out.tested.size(); ++i)
        // A NaN z (a bin without an error) is reported as departing: it cannot be told to agree.
        if (!(std::fabs(out.z[i]) <= out.threshold)) out.departed.push_back(out.tested[i]);
    return out;
}

FdrReduction reduce_fdr(const Scene& scene, const std::vector<Realization>& stationary,
                        const std::vector<Realization>& plus, const std::vector<Realization>& minus,
                        const FdrReductionOptions& o) {
    FdrReduction out;
    out.stationary = reduce_stationary(scene, stationary, o.segment_samples, o.groups);
    out.time_scale = analysis::thermal_velocity(out.stationary.kinetic.mean) / scene.gravity;
    out.grid = response_grid(out.stationary.spectrum, out.time_scale, o.grid_high_hat);
    out.response = reduce_response(scene, o.relative_step, plus, minus, o.integration_time,
                                   out.grid, out.stationary.height_groups, o.groups);
    if (o.bound_remainder) bound_step_remainder(out.response, o.relative_step);
    const double record = static_cast<double>(plus.front().samples.size()) * scene.sample_interval;
    out.predictions = windowed_predictions(sample_series(stationary, &SystemSample::Z),
                                           out.stationary, scene.sample_interval, o.relative_step,
                                           o.integration_time, record, out.grid);
    const std::size_t stride =
        fdr_band_stride(out.grid, out.stationary.spectrum, o.integration_time);
    out.temperature =
        fdr_temperature(out.stationary, out.response, out.grid, out.predictions,
                        o.band_low_hat / out.time_scale, o.band_high_hat / out.time_scale, stride);
    return out;
}

} // namespace gfdr::verify
