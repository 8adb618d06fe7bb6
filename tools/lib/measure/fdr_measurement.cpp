#include "fdr_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace gfdr::verify {
namespace {

// Truncating the Fourier integral of u = Z - Z_inf at T_int turns the noise of u(T_int) into a
// white floor u(T_int) sin(omega T_int) in chi''. A cos^2 taper over the last third of the
// window removes it; it biases chi only by what is left of the relaxation there (the tail
// mean is reported with the relaxation table so that this can be checked).
void taper_window(std::vector<std::vector<double>>& heights, std::size_t integration_samples) {
    const std::size_t taper_start = 2 * integration_samples / 3;
    for (auto& z : heights) {
        double tail = 0.0;
        for (std::size_t t = integration_samples; t < z.size(); ++t) tail += z[t];
        tail /= static_cast<double>(z.size() - integration_samples);
        for (std::size_t t = taper_start; t < integration_samples; ++t) {
            const double phase = M_PI / 2 * static_cast<double>(t - taper_start) /
                                 static_cast<double>(integration_samples - taper_start);
            const double w = std::cos(phase) * std::cos(phase);
            z[t] = tail + w * (z[t] - tail);
        }
    }
}

} // namespace

void remove_initial_fluctuation(std::vector<std::vector<double>>& heights,
                                const std::vector<double>& velocity0, double stationary_height,
                                std::size_t groups, std::size_t excluded) {
    const std::size_t realizations = heights.size();
    std::size_t length = heights[0].size();
    for (const auto& h : heights) length = std::min(length, h.size());
    std::vector<double> x(realizations), v(realizations);
    std::vector<std::size_t> fitted;
    for (std::size_t r = 0; r < realizations; ++r) {
        x[r] = heights[r][0] - stationary_height;
        v[r] = velocity0[r];
        if (groups == 0 || r % groups != excluded) fitted.push_back(r);
    }
    const double n = static_cast<double>(fitted.size());
    double mx = 0, mv = 0;
    for (const std::size_t r : fitted) {
        mx += x[r] / n;
        mv += v[r] / n;
    }
    double sxx = 0, svv = 0, sxv = 0;
    for (const std::size_t r : fitted) {
        sxx += (x[r] - mx) * (x[r] - mx);
        svv += (v[r] - mv) * (v[r] - mv);
        sxv += (x[r] - mx) * (v[r] - mv);
    }
    const double det = sxx * svv - sxv * sxv;
    for (std::size_t t = 0; t < length; ++t) {
        double my = 0;
        for (const std::size_t r : fitted) my += heights[r][t] / n;
        double sxy = 0, svy = 0;
        for (const std::size_t r : fitted) {
            sxy += (x[r] - mx) * (heights[r][t] - my);
            svy += (v[r] - mv) * (heights[r][t] - my);
        }
        const double a = (svv * sxy - sxv * svy) / det, b = (sxx * svy - sxv * sxy) / det;
        for (std::size_t r = 0; r < realizations; ++r) heights[r][t] -= a * x[r] + b * v[r];
    }
}

std::vector<std::vector<double>> concatenate_groups(const std::vector<std::vector<double>>& series,
                                                    std::size_t groups) {
    if (groups == 0 || groups >= series.size()) return series;
    std::vector<std::vector<double>> grouped(groups);
    for (std::size_t r = 0; r < series.size(); ++r)
        grouped[r % groups].insert(grouped[r % groups].end(), series[r].begin(), series[r].end());
    return grouped;
}

std::vector<std::vector<double>> group_means(const std::vector<std::vector<double>>& series,
                                             std::size_t groups) {
    if (groups == 0 || groups >= series.size()) return series;
    std::size_t length = series[0].size();
    for (const auto& s : series) length = std::min(length, s.size());
    std::vector<std::vector<double>> means(groups, std::vector<double>(length, 0.0));
    std::vector<double> members(groups, 0.0);
    for (std::size_t r = 0; r < series.size(); ++r) members[r % groups] += 1.0;
    for (std::size_t r = 0; r < series.size(); ++r)
        for (std::size_t t = 0; t < length; ++t)
            means[r % groups][t] += series[r][t] / members[r % groups];
    return means;
}

std::vector<double> group_means(const std::vector<double>& values, std::size_t groups) {
    std::vector<std::vector<double>> as_series;
    as_series.reserve(values.size());
    for (double v : values) as_series.push_back({v});
    std::vector<double> means;
    for (const auto& m : group_means(as_series, groups)) means.push_back(m[0]);
    return means;
}

StationaryMeasurement reduce_stationary(const Scene& scene, const std::vector<Realization>& runs,
                                        std::size_t segment_length, std::size_t groups) {
    StationaryMeasurement m;
    std::vector<std::vector<double>> heights;
    std::vector<double> kinetic, height, temperature;
    for (const Realization& r : runs) {
        std::vector<double> z;
        double k = 0, v2 = 0, zsum = 0;
        for (const SystemSample& s : r.samples) {
            z.push_back(s.Z);
            k += s.K;
            v2 += s.Vz * s.Vz;
            zsum += s.Z;
        }
        const double n = static_cast<double>(r.samples.size());
        heights.push_back(std::move(z));
        kinetic.push_back(k / n);
        height.push_back(zsum / n);
        temperature.push_back(scene.particles * v2 / n);
        m.events += static_cast<double>(r.counts_end.events);
    }
    analysis::SpectrumOptions spectrum_options;
    spectrum_options.sample_interval = scene.sample_interval;
    spectrum_options.segment_length = segment_length;
    spectrum_options.window = analysis::SpectralWindow::hann;
    spectrum_options.keep_per_realization = true;
    m.spectrum =
        analysis::estimate_power_spectrum(concatenate_groups(heights, groups), spectrum_options);
    m.effective_temperature = group_means(temperature, groups);
    m.kinetic_groups = group_means(kinetic, groups);
    m.kinetic = mean_error(m.kinetic_groups);
    m.temperature = mean_error(m.effective_temperature);
    m.height_groups = group_means(height, groups);
    m.height = mean_error(m.height_groups);
    return m;
}

StationaryMeasurement measure_stationary(const Scene& scene, const EngineState& start,
                                         int realizations, double decorrelation,
                                         std::size_t segment_length, int segments,
                                         const RunOptions& options, const std::string& label) {
    const double record =
        scene.sample_interval * static_cast<double>(segment_length * segments - 1);
    EnsemblePlan plan{scene, realizations, decorrelation, record, false, 0, 0.25, options.threads};
    const auto runs = run_ensemble(
        plan, start, [&](int d, int t) { report_progress(options, label + " stationary", d, t); });
    return reduce_stationary(scene, runs, segment_length);
}

Scene stepped_scene(const Scene& scene, double relative_step, double sign) {
    Scene stepped = scene;
    stepped.gravity_step = GravityStep{0.0, sign * relative_step * scene.gravity};
    // Distinct realization streams for the two signs.
    stepped.seed = scene.seed * 2 + (sign > 0 ? 0 : 1);
    return stepped;
}

namespace {

// Z_bar (summed as mean_error does), and Z_bar without group `excluded` (a replicate's; all
// groups when `excluded` is out of range).
double mean_without(const std::vector<double>& heights, std::size_t excluded) {
    const std::size_t size = heights.size();
    const auto count = static_cast<double>(size - (excluded < size ? 1 : 0));
    double mean = 0.0;
    for (std::size_t g = 0; g < size; ++g)
        if (g != excluded) mean += heights[g] / count;
    return mean;
}

// What the reduction of either sign's records shares.
struct ResponseReduction {
    const Scene& scene;
    double relative_step;
    const analysis::FrequencyGrid& grid;
    const std::vector<double>& stationary_heights;
    std::size_t groups;
    bool scaling;
    bool replicated; // leave-one-group-out replicates are made
    std::size_t integration_samples;
};

// One sign's reduction into m: its relaxation, its chi, and its replicates.
void reduce_sign(const ResponseReduction& c, double sign, const std::vector<Realization>& runs,
                 ResponseMeasurement& m) {
    std::vector<std::vector<double>> heights;
    std::vector<double> velocity0;
    for (const Realization& r : runs) {
        std::vector<double> z;
        for (const SystemSample& s : r.samples) z.push_back(s.Z);
        heights.push_back(std::move(z));
        velocity0.push_back(r.samples[0].Vz);
        m.events += static_cast<double>(r.counts_end.events);
    }
    const std::size_t groups = c.groups;
    // Control variates and the taper act on each realization (both are linear in its record
    // given the fitted coefficients), the estimators on the group means.
    const auto uncorrected = c.replicated ? heights : std::vector<std::vector<double>>{};
    remove_initial_fluctuation(heights, velocity0,
                               mean_without(c.stationary_heights, c.stationary_heights.size()),
                               groups, groups);
    analysis::StepResponseOptions response_options;
    response_options.sample_interval = c.scene.sample_interval;
    response_options.total_mass = c.scene.particles;
    response_options.delta_g = sign * c.relative_step * c.scene.gravity;
    response_options.integration_samples = c.integration_samples;
    (sign > 0 ? m.relaxation_plus : m.relaxation_minus) =
        analysis::mean_relaxation(group_means(heights, groups), response_options);
    taper_window(heights, c.integration_samples);
    auto estimate = [&](const std::vector<std::vector<double>>& records) {
        return c.scaling ? analysis::linear_response_by_scaling(records, c.grid, response_options,
                                                                c.scene.gravity)
                         : analysis::step_response_spectrum(records, c.grid, response_options);
    };
    (sign > 0 ? m.plus : m.minus) = estimate(group_means(heights, groups));
    if (!c.replicated) return;
    // Each replicate is the whole reduction without group g: the control variates refitted and
    // Z_bar taken without it too (a shared Z_bar would be a common error no replicate varies,
    // shaped like the relaxation and so like chi'' itself).
    for (std::size_t g = 0; g < groups; ++g) {
        auto corrected = uncorrected;
        remove_initial_fluctuation(corrected, velocity0, mean_without(c.stationary_heights, g),
                                   groups, g);
        taper_window(corrected, c.integration_samples);
        auto others = group_means(corrected, groups);
        others.erase(others.begin() + static_cast<std::ptrdiff_t>(g));
        const auto imag = estimate(others).imag_part;
        if (m.imag_replicates.size() < groups) m.imag_replicates.emplace_back(imag.size());
        for (std::size_t k = 0; k < imag.size(); ++k) m.imag_replicates[g][k] += 0.5 * imag[k];
        (sign > 0 ? m.plus_imag_replicates : m.minus_imag_replicates).push_back(imag);
    }
}

} // namespace

ResponseMeasurement reduce_response(const Scene& scene, double relative_step,
                                    const std::vector<Realization>& plus,
                                    const std::vector<Realization>& minus, double integration_time,
                                    const analysis::FrequencyGrid& grid,
                                    const std::vector<double>& stationary_heights,
                                    std::size_t groups, bool scaling) {
    ResponseMeasurement m;
    m.realizations = static_cast<int>(plus.size());
    // Realization i is in group i % groups for every kind, so the replicates line up with the
    // stationary side's.
    const bool replicated = groups >= 2 && groups < std::min(plus.size(), minus.size());
    if (stationary_heights.empty() || (replicated && stationary_heights.size() != groups))
        throw std::invalid_argument("reduce_response: " + std::to_string(groups) +
                                    " groups need as many stationary heights, not " +
                                    std::to_string(stationary_heights.size()));
    const ResponseReduction reduction{
        scene,
        relative_step,
        grid,
        stationary_heights,
        groups,
        scaling,
        replicated,
        static_cast<std::size_t>(std::lround(integration_time / scene.sample_interval))};
    reduce_sign(reduction, +1.0, plus, m);
    reduce_sign(reduction, -1.0, minus, m);
    m.response = m.plus;
    for (std::size_t k = 0; k < grid.count; ++k) {
        m.response.real_part[k] = 0.5 * (m.plus.real_part[k] + m.minus.real_part[k]);
        m.response.imag_part[k] = 0.5 * (m.plus.imag_part[k] + m.minus.imag_part[k]);
        m.response.real_error[k] = 0.5 * std::hypot(m.plus.real_error[k], m.minus.real_error[k]);
        m.response.imag_error[k] = 0.5 * std::hypot(m.plus.imag_error[k], m.minus.imag_error[k]);
    }
    m.response.realizations = 2 * m.plus.realizations; // group means in all (not its dof)
    m.response_error_dof = static_cast<double>(m.plus.realizations - 1 + m.minus.realizations - 1);
    return m;
}

ResponseMeasurement measure_response(const Scene& scene, const EngineState& start,
                                     double relative_step, int realizations, double decorrelation,
                                     double integration_time, double tail_time,
                                     const analysis::FrequencyGrid& grid, double stationary_height,
                                     const RunOptions& options, const std::string& label) {
    std::vector<Realization> runs[2];
    for (const double sign : {+1.0, -1.0}) {
        EnsemblePlan plan{stepped_scene(scene, relative_step, sign),
                          realizations,
                          decorrelation,
                          integration_time + tail_time,
                          false,
                          0,
                          0.25,
                          options.threads};
        runs[sign > 0 ? 0 : 1] = run_ensemble(plan, start, [&](int d, int t) {
            report_progress(options, label + (sign > 0 ? " +dg steps" : " -dg steps"), d, t);
        });
    }
    ResponseMeasurement m = reduce_response(scene, relative_step, runs[0], runs[1],
                                            integration_time, grid, {stationary_height});
    m.realizations = realizations;
    return m;
}

} // namespace gfdr::verify
