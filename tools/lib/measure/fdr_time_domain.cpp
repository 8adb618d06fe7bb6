#include "fdr_time_domain.hpp"

#include "analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gfdr::verify {
namespace {

void with_jackknife_error(TimeCurve& curve) {
    curve.error.assign(curve.value.size(), 0.0);
    std::vector<double> bin(curve.replicates.size());
    for (std::size_t i = 0; i < curve.value.size(); ++i) {
        for (std::size_t g = 0; g < curve.replicates.size(); ++g) bin[g] = curve.replicates[g][i];
        curve.error[i] = std::sqrt(analysis::jackknife_variance(bin));
    }
}

// Each record's sum of lagged products at the grid's lags over its n − k pairs.
std::vector<double> autocovariance_at(const std::vector<double>& z, double mean,
                                      const LagGrid& lags) {
    std::vector<double> d(z.size());
    for (std::size_t t = 0; t < z.size(); ++t) d[t] = z[t] - mean;
    std::vector<double> out(lags.count + 1, 0.0); // lag 0, then the grid's
    for (std::size_t i = 0; i <= lags.count; ++i) {
        const std::size_t k = i == 0 ? 0 : lags.samples(i - 1);
        double sum = 0.0;
        for (std::size_t t = 0; t + k < d.size(); ++t) sum += d[t] * d[t + k];
        out[i] = sum / static_cast<double>(d.size() - k);
    }
    return out;
}

// The mean of `values` without entry `excluded` (all of them when it is none).
double mean_without(const std::vector<double>& values, std::size_t excluded) {
    const auto count = static_cast<double>(values.size() - (excluded < values.size() ? 1 : 0));
    double mean = 0.0;
    for (std::size_t g = 0; g < values.size(); ++g)
        if (g != excluded) mean += values[g] / count;
    return mean;
}

struct SignRecords {
    std::vector<std::vector<double>> heights;
    std::vector<double> velocity0;
};
SignRecords records_of(const std::vector<Realization>& runs) {
    SignRecords out;
    for (const Realization& r : runs) {
        std::vector<double> z;
        for (const SystemSample& s : r.samples) z.push_back(s.Z);
        out.heights.push_back(std::move(z));
        out.velocity0.push_back(r.samples.at(0).Vz);
    }
    return out;
}

// R on the lags from one sign's records without group `excluded` (none: all of them): the
// control variates about Z_bar, the mean of the group means, the scaling relation.
std::vector<double> sign_response(const SignRecords& records, const std::vector<double>& heights,
                                  std::size_t groups, std::size_t excluded, double mass_dg,
                                  double lambda, const LagGrid& lags) {
    const double z_bar = mean_without(heights, excluded);
    auto corrected = records.heights;
    remove_initial_fluctuation(corrected, records.velocity0, z_bar, groups, excluded);
    auto means = group_means(corrected, groups);
    if (excluded < means.size()) means.erase(means.begin() + static_cast<std::ptrdiff_t>(excluded));
    std::vector<double> mean(means.front().size(), 0.0);
    for (const auto& m : means)
        for (std::size_t t = 0; t < mean.size(); ++t)
            mean[t] += m[t] / static_cast<double>(means.size());
    for (double& v : mean) v = -(v - z_bar) / mass_dg;
    std::vector<double> out;
    for (std::size_t i = 0; i < lags.count; ++i)
        out.push_back(lambda * lambda *
                      interpolate_cubic(mean, static_cast<double>(lags.samples(i)) / lambda));
    return out;
}

} // namespace

LagGrid lag_grid(double dt, double time_scale, double spacing_hat, double max_lag_hat) {
    if (!(dt > 0.0 && time_scale > 0.0 && spacing_hat > 0.0 && max_lag_hat >= spacing_hat))
        throw std::invalid_argument("lag_grid: needs dt, c/g, spacing > 0 and max >= spacing");
    LagGrid grid{dt, 1, 0};
    grid.stride = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(spacing_hat * time_scale / dt)));
    while (grid.lag(grid.count) <= max_lag_hat * time_scale * (1.0 + 1e-12)) ++grid.count;
    return grid;
}

double longest_lag(std::size_t stationary_samples, std::size_t step_samples, double dt,
                   double relative_step, bool scaling) {
    const double lambda = scaling ? 1.0 - std::fabs(relative_step) : 1.0;
    const double step = step_samples >= 3 ? lambda * static_cast<double>(step_samples - 3) : 0.0;
    const double stationary =
        stationary_samples >= 1 ? static_cast<double>(stationary_samples - 1) : 0.0;
    return dt * std::min(step, stationary);
}

double interpolate_cubic(std::span<const double> y, double x) {
    const std::size_t n = y.size();
    if (n < 4 || !(x >= 0.0 && x <= static_cast<double>(n - 1)))
        throw std::invalid_argument("interpolate_cubic: x outside the samples, or fewer than 4");
    const auto below = static_cast<std::size_t>(std::floor(x));
    const std::size_t first = std::min(below > 0 ? below - 1 : 0, n - 4);
    double sum = 0.0;
    for (std::size_t a = first; a < first + 4; ++a) {
        double weight = 1.0;
        for (std::size_t b = first; b < first + 4; ++b)
            if (b != a)
                weight *= (x - static_cast<double>(b)) /
                          (static_cast<double>(a) - static_cast<double>(b));
        sum += weight * y[a];
    }
    return sum;
}

TimeCurve fluctuation_in_time(const std::vector<std::vector<double>>& records,
                              const StationaryMeasurement& stationary, const LagGrid& lags) {
    const auto& temperatures = stationary.effective_temperature;
    const std::size_t groups = temperatures.size();
    if (groups < 2 || groups > records.size())
        throw std::invalid_argument("fluctuation_in_time: needs 2 <= groups <= records");
    const std::size_t longest = lags.count > 0 ? lags.samples(lags.count - 1) : 0;
    std::vector<std::vector<double>> group_c(groups, std::vector<double>(lags.count + 1, 0.0));
    std::vector<double> group_n(groups, 0.0);
    for (std::size_t r = 0; r < records.size(); ++r) {
        if (records[r].size() <= longest)
            throw std::invalid_argument("fluctuation_in_time: a record is shorter than the lags");
        const auto c = autocovariance_at(records[r], stationary.height.mean, lags);
        for (std::size_t i = 0; i <= lags.count; ++i) group_c[r % groups][i] += c[i];
        group_n[r % groups] += 1.0;
    }
    // (C(0) − C(t)) / T from every group but `left_out` (none: all of them); T weighted by the
    // groups' records as C is.
    auto curve = [&](std::size_t left_out) {
        std::vector<double> c(lags.count + 1, 0.0);
        double t = 0.0;
        for (std::size_t g = 0; g < groups; ++g) {
            if (g == left_out) continue;
            for (std::size_t i = 0; i <= lags.count; ++i) c[i] += group_c[g][i];
            t += temperatures[g] * group_n[g];
        }
        std::vector<double> out;
        for (std::size_t i = 1; i <= lags.count; ++i) out.push_back((c[0] - c[i]) / t);
        return out;
    };
    TimeCurve out{curve(groups), {}, {}};
    for (std::size_t g = 0; g < groups; ++g) out.replicates.push_back(curve(g));
    with_jackknife_error(out);
    return out;
}

StepInTime response_in_time(const Scene& scene, double relative_step,
                            const std::vector<Realization>& plus,
                            const std::vector<Realization>& minus,
                            const std::vector<double>& heights, std::size_t groups,
                            const LagGrid& lags, bool scaling) {
    if (groups < 2 || groups >= std::min(plus.size(), minus.size()) || heights.size() != groups)
        throw std::invalid_argument("response_in_time: needs 2 <= groups < step records per "
                                    "sign and one stationary height per group");
    StepInTime out;
    for (const double sign : {1.0, -1.0}) {
        const SignRecords records = records_of(sign > 0 ? plus : minus);
        const double mass_dg = scene.particles * sign * relative_step * scene.gravity;
        const double lambda = scaling ? 1.0 + sign * relative_step : 1.0;
        TimeCurve curve{
            sign_response(records, heights, groups, groups, mass_dg, lambda, lags), {}, {}};
        for (std::size_t g = 0; g < groups; ++g)
            curve.replicates.push_back(
                sign_response(records, heights, groups, g, mass_dg, lambda, lags));
        with_jackknife_error(curve);
        (sign > 0 ? out.plus : out.minus) = std::move(curve);
    }
    auto half_sum = [](const std::vector<double>& a, const std::vector<double>& b) {
        std::vector<double> s(a.size());
        for (std::size_t i = 0; i < a.size(); ++i) s[i] = 0.5 * a[i] + 0.5 * b[i];
        return s;
    };
    out.average.value = half_sum(out.plus.value, out.minus.value);
    for (std::size_t g = 0; g < groups; ++g)
        out.average.replicates.push_back(half_sum(out.plus.replicates[g], out.minus.replicates[g]));
    with_jackknife_error(out.average);
    for (std::size_t i = 0; i < lags.count; ++i)
        out.remainder.push_back(relative_step * 0.5 *
                                std::fabs(out.plus.value[i] - out.minus.value[i]));
    return out;
}

TimeDomainFdr compare_in_time(const TimeCurve& fluctuation, const StepInTime& response,
                              const LagGrid& lags, double time_scale) {
    const TimeCurve& r = response.average;
    const std::size_t groups = r.replicates.size();
    if (fluctuation.replicates.size() != groups || groups < 2 ||
        fluctuation.value.size() != lags.count || r.value.size() != lags.count)
        throw std::invalid_argument("compare_in_time: the curves differ in lags or groups");
    TimeDomainFdr out;
    out.difference_replicates.assign(groups, std::vector<double>(lags.count, 0.0));
    std::vector<double> bin(groups);
    for (std::size_t i = 0; i < lags.count; ++i) {
        out.lag.push_back(lags.lag(i));
        out.lag_hat.push_back(lags.lag(i) / time_scale);
        out.response.push_back(r.value[i]);
        out.response_error.push_back(std::hypot(r.error[i], response.remainder[i]));
        out.fluctuation.push_back(fluctuation.value[i]);
        out.fluctuation_error.push_back(fluctuation.error[i]);
        out.difference.push_back(r.value[i] - fluctuation.value[i]);
        for (std::size_t g = 0; g < groups; ++g) {
            bin[g] = r.replicates[g][i] - fluctuation.replicates[g][i];
            out.difference_replicates[g][i] = bin[g];
        }
        out.difference_error.push_back(
            std::hypot(std::sqrt(analysis::jackknife_variance(bin)), response.remainder[i]));
        out.z.push_back(out.difference.back() / out.difference_error.back());
    }
    return out;
}

TimeDomainReduction fdr_in_time(const Scene& scene, const std::vector<Realization>& stationary,
                                const std::vector<Realization>& plus,
                                const std::vector<Realization>& minus,
                                const StationaryMeasurement& measured, double time_scale,
                                double relative_step, std::size_t groups, double spacing_hat) {
    if (stationary.empty() || plus.empty() || minus.empty())
        throw std::invalid_argument("fdr_in_time: needs records of every kind");
    std::vector<std::vector<double>> heights;
    std::size_t shortest = stationary.front().samples.size();
    for (const Realization& r : stationary) {
        std::vector<double> z;
        for (const SystemSample& s : r.samples) z.push_back(s.Z);
        heights.push_back(std::move(z));
        shortest = std::min(shortest, r.samples.size());
    }
    std::size_t step_samples = plus.front().samples.size();
    for (const auto* runs : {&plus, &minus})
        for (const Realization& r : *runs) step_samples = std::min(step_samples, r.samples.size());
    const double dt = scene.sample_interval;
    const double longest = longest_lag(shortest, step_samples, dt, relative_step);
    TimeDomainReduction out;
    out.lags = lag_grid(dt, time_scale, spacing_hat, longest / time_scale);
    out.fluctuation = fluctuation_in_time(heights, measured, out.lags);
    out.response = response_in_time(scene, relative_step, plus, minus, measured.height_groups,
                                    groups, out.lags);
    out.fdr = compare_in_time(out.fluctuation, out.response, out.lags, time_scale);
    return out;
}

std::optional<std::size_t> parting_lag(const TimeDomainFdr& c, double k) {
    for (std::size_t i = 0; i < c.z.size(); ++i)
        if (!(std::fabs(c.z[i]) <= k)) return i;
    return std::nullopt;
}

std::optional<analysis::JointTest> joint_time_test(const TimeDomainFdr& c,
                                                   const std::vector<std::size_t>& which,
                                                   const std::vector<double>& expected) {
    const std::size_t groups = c.difference_replicates.size();
    if (which.empty() || groups <= which.size() || expected.size() != c.difference.size())
        return std::nullopt;
    std::vector<double> estimate;
    std::vector<std::vector<double>> replicates(groups);
    for (const std::size_t i : which) {
        estimate.push_back(c.difference.at(i) - expected[i]);
        for (std::size_t g = 0; g < groups; ++g)
            replicates[g].push_back(c.difference_replicates[g][i] - expected[i]);
    }
    try {
        return analysis::hotelling_jackknife(estimate, replicates);
    } catch (const std::invalid_argument&) {
        return std::nullopt;
    }
}

} // namespace gfdr::verify
