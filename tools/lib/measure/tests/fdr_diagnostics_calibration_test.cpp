// The sum rule, the FDR in time and the per-bin departures (fdr_sum_rule.hpp,
// fdr_time_domain.hpp, ratio_departures) over many synthetic seeds: whether their errors are the
// spread they show, and, at five named seeds, every z of the unit tests' checks
// (fdr_sum_rule_test.cpp, fdr_time_domain_test.cpp, fdr_reduction_test.cpp) with its threshold
// and each power check's expected |z|. Label `calibration`: minutes, not run by default. Prints
// what it measures.
#include "fdr_known_answers.hpp"
#include "measure/fdr_sum_rule.hpp"
#include "measure/fdr_time_domain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace gfdr::verify {
namespace {

using test::paper_like_model;
using test::RecordsRun;
using test::run_records;

using test::campaign;

struct Zs {
    std::vector<double> response, fluctuation, difference; // sum rule, per cutoff
    std::vector<double> r, f, d;                           // time domain, per lag
    std::vector<double> bins;                              // per tested bin, z - e
    std::vector<double> power_newton; // expected |z| of Newton's moment against a scaled one
    double worst_time = 0.0, time_limit = 0.0, worst_bins = 0.0, bin_limit = 0.0;
    double power_response = 0.0, power_fluctuation = 0.0; // expected |z|, M 1.25x
    double sum_limit = 0.0, k = 0.0, part = -1.0, expected_part = -1.0, sure = -1.0;
    double joint_p = 0.0, joint_fdr_p = 0.0;
    std::size_t departed = 0, sure_bins = 0, sure_departed = 0;
};

std::vector<double> omegas(const analysis::FrequencyGrid& grid) {
    std::vector<double> omega;
    for (std::size_t j = 0; j < grid.count; ++j) omega.push_back(grid.omega(j));
    return omega;
}

void sum_rule_zs(const RecordsRun& run, Zs& z) {
    const FdrReduction& r = run.reduction;
    const SumRule rule =
        sum_rule(r.stationary, r.response, r.grid, r.time_scale, run.campaign.particles,
                 run.campaign.relative_step, {4.0, 8.0, 16.0});
    const auto omega = omegas(r.grid);
    z.sum_limit = z_threshold(1e-3, 9, static_cast<int>(run.campaign.groups) - 1);
    for (const SumRuleRow& row : rule.rows) {
        const double response =
            analysis::first_moment(omega, run.known.response, row.response.upper).value;
        const double fluctuation =
            analysis::first_moment(omega, run.known.fdr_lhs, row.fluctuation.upper).value;
        z.response.push_back((row.response.value - response) / row.response.total_error());
        z.fluctuation.push_back((row.fluctuation.value - fluctuation) / row.fluctuation.error);
        z.difference.push_back((row.difference - (response - fluctuation)) / row.difference_error);
        const double scale = run.campaign.response_scale;
        z.power_newton.push_back(std::fabs(response / scale - response) /
                                 row.response.total_error());
        if (z.power_response == 0.0) {
            z.power_response = 0.2 * response / row.response.total_error();
            z.power_fluctuation = 0.2 * fluctuation / row.fluctuation.error;
        }
    }
}

void time_zs(const RecordsRun& run, Zs& z) {
    const FdrReduction& r = run.reduction;
    const SyntheticCampaign& c = run.campaign;
    const TimeDomainReduction t =
        fdr_in_time(run.records.scene, run.records.stationary, run.records.plus, run.records.minus,
                    r.stationary, r.time_scale, c.relative_step, c.groups, 0.25);
    const KnownTimeAnswer k = known_in_time(c, t.lags);
    const TimeDomainFdr& f = t.fdr;
    const int dof = static_cast<int>(c.groups) - 1;
    z.k = z_threshold(1e-3, static_cast<int>(f.lag.size()), dof);
    z.time_limit = z_threshold(1e-3, 3 * static_cast<int>(f.lag.size()), dof);
    for (std::size_t i = 0; i < f.lag.size(); ++i) {
        z.r.push_back((f.response[i] - k.response[i]) / f.response_error[i]);
        z.f.push_back((f.fluctuation[i] - k.fluctuation[i]) / f.fluctuation_error[i]);
        z.d.push_back((f.difference[i] - k.difference[i]) / f.difference_error[i]);
        z.worst_time = std::max(
            {z.worst_time, std::fabs(z.r.back()), std::fabs(z.f.back()), std::fabs(z.d.back())});
        const double e = std::fabs(k.difference[i]) / f.difference_error[i];
        if (z.expected_part < 0.0 && e >= z.k) z.expected_part = f.lag_hat[i];
        if (z.sure < 0.0 && e >= z.k + 3.0) z.sure = f.lag_hat[i];
    }
    if (const auto part = parting_lag(f, z.k)) z.part = f.lag_hat[*part];
    std::vector<std::size_t> which;
    for (const double hat : {2.0, 5.0, 8.0, 11.0, 14.0, 17.0})
        for (std::size_t i = 0; i < f.lag_hat.size(); ++i)
            if (std::fabs(f.lag_hat[i] - hat) < 1e-9) which.push_back(i);
    if (const auto j = joint_time_test(f, which, k.difference)) z.joint_p = j->p_value;
    if (const auto j = joint_time_test(f, which, std::vector<double>(f.lag.size(), 0.0)))
        z.joint_fdr_p = j->p_value;
}

void bin_zs(const RecordsRun& run, Zs& z) {
    const FdrReduction& r = run.reduction;
    const std::size_t stride = fdr_band_stride(
        r.grid, r.stationary.spectrum, synthetic_reduction_options(run.campaign).integration_time);
    const BinRatio& ratio = r.temperature.ratio;
    const RatioDepartures d = ratio_departures(ratio, 0.0, 8.0 / r.time_scale, stride, 1e-3,
                                               static_cast<int>(run.campaign.groups) - 1);
    z.bin_limit = d.threshold;
    z.departed = d.departed.size();
    for (std::size_t i = 0; i < d.tested.size(); ++i) {
        const std::size_t j = d.tested[i];
        const double e =
            (run.known.prediction[j] - run.known.response[j]) / ratio.difference_error[j];
        z.bins.push_back(d.z[i] - e);
        z.worst_bins = std::max(z.worst_bins, std::fabs(z.bins.back()));
        if (std::fabs(e) >= d.threshold + 3.0) {
            ++z.sure_bins;
            if (std::find(d.departed.begin(), d.departed.end(), j) != d.departed.end())
                ++z.sure_departed;
        }
    }
}

Zs all_zs(const SyntheticCampaign& c) {
    Zs z;
    const RecordsRun grid16 = run_records(c, 16.0);
    sum_rule_zs(grid16, z);
    const RecordsRun grid8 = run_records(c);
    time_zs(grid8, z);
    bin_zs(grid8, z);
    return z;
}

std::string list(const std::vector<double>& v) {
    std::string s;
    char buffer[32];
    for (double x : v) {
        std::snprintf(buffer, sizeof buffer, " %.2f", x);
        s += buffer;
    }
    return s;
}

double worst(const std::vector<double>& v) {
    double w = 0.0;
    for (double x : v) w = std::max(w, std::fabs(x));
    return w;
}

TEST(FdrDiagnosticsCalibration, NamedSeeds) {
    struct Model {
        const char* name;
        double hot, slow, scale;
        std::size_t groups;
    };
    for (const Model& m :
         {Model{"equilibrium", 1.0, 1.0, 1.0, 16}, Model{"two temperatures", 6.0, 0.3, 1.0, 16},
          Model{"two temperatures, 32 groups", 6.0, 0.3, 1.0, 32},
          Model{"equilibrium, response 0.7", 1.0, 1.0, 0.7, 16}}) {
        for (const std::uint64_t seed : {1ull, 99ull, 31337ull, 424242ull, 1234567ull}) {
            SyntheticCampaign c = campaign(m.hot, m.slow, seed);
            c.response_scale = m.scale;
            c.groups = m.groups;
            c.stationary = c.steps = static_cast<int>(25 * m.groups);
            const Zs z = all_zs(c);
            std::printf("%s, seed %llu:\n  sum rule (limit %.2f) response%s fluctuation%s "
                        "difference%s; power (M 1.25x, omega_hat 4) expected |z| %.1f, %.1f; "
                        "Newton's against this response%s\n",
                        m.name, static_cast<unsigned long long>(seed), z.sum_limit,
                        list(z.response).c_str(), list(z.fluctuation).c_str(),
                        list(z.difference).c_str(), z.power_response, z.power_fluctuation,
                        list(z.power_newton).c_str());
            std::printf("  time: worst |z| R %.2f F %.2f D %.2f (limit %.2f); k %.2f, parted "
                        "at %.2f, expected %.2f, sure %.2f c/g; joint p %.3g, FDR joint p "
                        "%.3g\n",
                        worst(z.r), worst(z.f), worst(z.d), z.time_limit, z.k, z.part,
                        z.expected_part, z.sure, z.joint_p, z.joint_fdr_p);
            std::printf("  bins: worst |z - e| %.2f (limit %.2f), departed %zu, sure %zu of "
                        "which departed %zu\n",
                        z.worst_bins, z.bin_limit, z.departed, z.sure_bins, z.sure_departed);
            std::fflush(stdout);
        }
    }
}

// The rms z of N seeds: ~1.07 for calibrated t_15 scores; [0.8, 1.35] as the chain's calibration
// (fdr_reduction_calibration_test.cpp). And how often the unit tests' worst-of-many checks
// would fail.
TEST(FdrDiagnosticsCalibration, ErrorsAreTheSpread) {
    constexpr int seeds = 100;
    for (const double hot : {1.0, 6.0}) {
        std::vector<std::vector<double>> sums(9);
        std::vector<double> r, f, d, bins;
        int time_failures = 0, bin_failures = 0, joint_failures = 0;
        for (int s = 0; s < seeds; ++s) {
            const Zs z = all_zs(campaign(hot, hot == 1.0 ? 1.0 : 0.3, 7000 + s));
            for (std::size_t i = 0; i < 3; ++i) {
                sums[i].push_back(z.response[i]);
                sums[3 + i].push_back(z.fluctuation[i]);
                sums[6 + i].push_back(z.difference[i]);
            }
            r.insert(r.end(), z.r.begin(), z.r.end());
            f.insert(f.end(), z.f.begin(), z.f.end());
            d.insert(d.end(), z.d.begin(), z.d.end());
            bins.insert(bins.end(), z.bins.begin(), z.bins.end());
            time_failures += z.worst_time > z.time_limit;
            bin_failures += z.worst_bins > z.bin_limit;
            joint_failures += z.joint_p < 1e-3;
        }
        auto rms = [](const std::vector<double>& v) {
            double s = 0.0;
            for (double x : v) s += x * x;
            return std::sqrt(s / static_cast<double>(v.size()));
        };
        const char* names[] = {"response 4",    "response 8",    "response 16",
                               "fluctuation 4", "fluctuation 8", "fluctuation 16",
                               "difference 4",  "difference 8",  "difference 16"};
        std::printf("hot %g, %d seeds:\n", hot, seeds);
        for (std::size_t i = 0; i < 9; ++i) {
            std::printf("  sum rule %s: rms z %.3f, worst %.2f\n", names[i], rms(sums[i]),
                        worst(sums[i]));
            EXPECT_GT(rms(sums[i]), 0.8) << names[i];
            EXPECT_LT(rms(sums[i]), 1.35) << names[i];
        }
        std::printf("  time: rms z R %.3f F %.3f D %.3f (worst %.2f %.2f %.2f); unit-test "
                    "failures %d of %d; joint p < 1e-3 in %d\n",
                    rms(r), rms(f), rms(d), worst(r), worst(f), worst(d), time_failures, seeds,
                    joint_failures);
        std::printf("  bins: rms z - e %.3f (worst %.2f); unit-test failures %d of %d\n", rms(bins),
                    worst(bins), bin_failures, seeds);
        for (const auto* v : {&r, &f, &d, &bins}) {
            EXPECT_GT(rms(*v), 0.8);
            EXPECT_LT(rms(*v), 1.35);
        }
    }
}

} // namespace
} // namespace gfdr::verify
