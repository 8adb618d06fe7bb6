// boltzmann_profile: at r = 1 the column is in equilibrium at T0. Where it is dilute the density
// falls off barometrically, n ∝ exp(-m g z / k_B T0); in a denser column it follows hydrostatic
// balance dp/dz = -n m g with Henderson's hard-disk equation of state (hard_disk_eos.hpp).
#include "analysis/statistics.hpp"
#include "barometric_rate.hpp"
#include "measure/column_scenes.hpp"
#include "measure/ensemble.hpp"
#include "measure/statistics_helpers.hpp"
#include "verification/cases.hpp"
#include "verification/hard_disk_eos.hpp"

#include <cmath>

namespace gfdr::verify {
namespace {

Scene profile_scene(int particles, double width, double gravity, std::uint64_t seed) {
    Scene scene = column_scene("boltzmann_profile", particles, width, gravity, 1.0, seed);
    scene.sample_interval = 2.0;
    return scene;
}

// Per-realization bin densities (rows: realizations) for bins [0, bins * width).
std::vector<std::vector<double>> bin_densities(const std::vector<Realization>& ensemble,
                                               std::size_t bins) {
    std::vector<std::vector<double>> out;
    for (const Realization& r : ensemble) {
        std::vector<double> row(bins, 0.0);
        for (std::size_t b = 0; b < bins && b < r.profile.size(); ++b)
            row[b] = r.profile[b].number_density;
        out.push_back(row);
    }
    return out;
}

// The mean over realizations of bin densities, leaving out row `left_out` (none if it is out
// of range).
std::vector<double> mean_profile(const std::vector<std::vector<double>>& rows,
                                 std::size_t left_out) {
    std::vector<double> mean(rows.front().size(), 0.0);
    const double count = static_cast<double>(rows.size() - (left_out < rows.size() ? 1 : 0));
    for (std::size_t r = 0; r < rows.size(); ++r)
        if (r != left_out)
            for (std::size_t b = 0; b < mean.size(); ++b) mean[b] += rows[r][b] / count;
    return mean;
}

} // namespace

CaseResult boltzmann_profile(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;

    // (a) Dilute column: N_z = 0.25, area fraction at the wall ~ N_z (pi/4) m g / k_B T0 = 0.01.
    // The decay rate m g / k_B T0 is measured between 1 and 5 scale heights (phi < 0.004) from
    // the mean height there of the ensemble-mean profile (barometric_rate.hpp: linear in the
    // counts, so no bias from taking logarithms of noisy bins), with a delete-one-realization
    // jackknife error. The expectation is the same estimator applied to the hydrostatic hard-disk
    // profile: its non-ideal correction (~2 phi) is part of the prediction, and the systematic
    // allows 10% of that correction for the equation of state's own error.
    const double g_dilute = 0.05, scale_height = 1.0 / g_dilute;
    Scene dilute = profile_scene(25, 100.0, g_dilute, options.seed);
    const int dilute_realizations = full ? 256 : 128;
    EnsemblePlan plan{dilute, dilute_realizations, 400.0, full ? 20000.0 : 5000.0, true, 0,
                      0.25,   options.threads};
    const EngineState dilute_start = equilibrate(dilute, 2000.0);
    const auto dilute_runs = run_ensemble(
        plan, dilute_start, [&](int d, int t) { report_progress(options, "dilute column", d, t); });
    const double window_low = 0.5 + scale_height, window_high = 0.5 + 5 * scale_height;
    auto rate_of = [&](const std::vector<double>& density) {
        return barometric_rate(density, dilute.profile_bin_width, window_low, window_high);
    };
    const std::size_t dilute_bins =
        static_cast<std::size_t>(6 * scale_height / dilute.profile_bin_width);
    const auto dilute_rows = bin_densities(dilute_runs, dilute_bins);
    std::vector<double> replicates;
    for (std::size_t left_out = 0; left_out < dilute_rows.size(); ++left_out)
        replicates.push_back(rate_of(mean_profile(dilute_rows, left_out)));
    const double inverse_length = rate_of(mean_profile(dilute_rows, dilute_rows.size()));
    const double inverse_length_error = std::sqrt(analysis::jackknife_variance(replicates));
    std::vector<double> edges;
    for (std::size_t b = 0; b <= dilute_bins; ++b) edges.push_back(b * dilute.profile_bin_width);
    auto hydrostatic_rate = [&](double temperature, bool ideal) {
        return rate_of(hydrostatic_bin_density(dilute.particles / dilute.width, temperature,
                                               g_dilute, edges, ideal));
    };
    const double expected = hydrostatic_rate(1.0, false);
    const double systematic = 0.1 * std::fabs(expected - hydrostatic_rate(1.0, true));

    const int dof = dilute_realizations - 1;
    const double threshold = z_threshold(case_false_failure_rate / 2, 1, dof);
    result.checks.push_back({"dilute: barometric m g / k_B T0 from the mean height [1/sigma]",
                             inverse_length, inverse_length_error, expected, systematic, threshold,
                             false,
                             "1 to 5 scale heights; expectation: the same estimator on the "
                             "hydrostatic hard-disk profile; jackknife over " +
                                 std::to_string(dilute_realizations) + " realizations"});
    result.checks.push_back({"POWER dilute: same rate against T = 0.95 T0", inverse_length,
                             inverse_length_error, hydrostatic_rate(0.95, false), systematic,
                             threshold, true, "a 5% wrong temperature must fail"});

    // (b) Denser column: N_z = 20 at g = 0.02: area fraction ~0.3 at the wall.
    const double g_dense = 0.02;
    Scene dense = profile_scene(400, 20.0, g_dense, options.seed + 1);
    const int dense_realizations = full ? 96 : 24;
    EnsemblePlan dense_plan{dense, dense_realizations, 1500.0, full ? 8000.0 : 2000.0, true, 0,
                            0.25,  options.threads};
    const EngineState dense_start = equilibrate(dense, 4000.0);
    const auto dense_runs = run_ensemble(dense_plan, dense_start, [&](int d, int t) {
        report_progress(options, "dense column", d, t);
    });
    // Bins from 4 sigma up to where the density has fallen to 2% of its wall value: near the
    // wall the fluid is layered (the contact theorem makes the contact density p/k_B T, not the
    // bulk one) and the local-density approximation does not apply.
    const std::size_t dense_bins =
        static_cast<std::size_t>(5.0 / g_dense / dense.profile_bin_width);
    const auto densities = bin_densities(dense_runs, dense_bins);
    std::vector<double> dense_edges;
    for (std::size_t b = 0; b <= dense_bins; ++b)
        dense_edges.push_back(b * dense.profile_bin_width);
    const auto predicted =
        hydrostatic_bin_density(dense.particles / dense.width, 1.0, g_dense, dense_edges);
    const auto predicted_cold =
        hydrostatic_bin_density(dense.particles / dense.width, 0.95, g_dense, dense_edges);
    const auto predicted_ideal =
        hydrostatic_bin_density(dense.particles / dense.width, 1.0, g_dense, dense_edges, true);
    Table table{"dense_profile",
                {"z_sigma", "density_measured", "density_error", "density_hydrostatic_henderson",
                 "density_ideal_barometric", "z_score"},
                {},
                "number density [1/sigma^2] of the N_z = 20 column at g = 0.02, r = 1; " +
                    std::to_string(dense_realizations) + " realizations"};
    std::vector<double> z_scores, z_cold, z_ideal;
    for (std::size_t b = 0; b < dense_bins; ++b) {
        std::vector<double> column;
        for (const auto& row : densities) column.push_back(row[b]);
        const MeanError m = mean_error(column);
        const double z = (b + 0.5) * dense.profile_bin_width;
        const double zscore = (m.mean - predicted[b]) / m.error;
        table.rows.push_back({z, m.mean, m.error, predicted[b], predicted_ideal[b], zscore});
        if (z < 4.0 || predicted[b] < 0.02 * predicted[0] || m.error <= 0) continue;
        z_scores.push_back(zscore);
        z_cold.push_back((m.mean - predicted_cold[b]) / m.error);
        z_ideal.push_back((m.mean - predicted_ideal[b]) / m.error);
    }
    result.tables.push_back(table);
    // The case's false-failure budget is split between the dilute and the dense comparison.
    const double rate = case_false_failure_rate / 2;
    const int dense_dof = dense_realizations - 1;
    result.checks.push_back(
        worst_z_check("dense: n(z) vs hydrostatic (Henderson EOS), z >= 4 sigma", z_scores,
                      dense_dof, rate, false));
    result.checks.push_back(
        worst_z_check("POWER dense: n(z) vs ideal-gas barometric", z_ideal, dense_dof, rate, true));
    result.checks.push_back(worst_z_check("POWER dense: n(z) vs hydrostatic at T = 0.95 T0", z_cold,
                                          dense_dof, rate, true));

    Table dilute_table{"dilute_profile",
                       {"z_sigma", "density_measured", "density_error", "density_barometric"},
                       {},
                       "number density [1/sigma^2] of the N_z = 0.25 column at g = 0.05, r = 1"};
    const auto ideal =
        hydrostatic_bin_density(dilute.particles / dilute.width, 1.0, g_dilute, edges, true);
    for (std::size_t b = 0; b < dilute_bins; ++b) {
        std::vector<double> column;
        for (const auto& row : dilute_rows) column.push_back(row[b]);
        const MeanError m = mean_error(column);
        dilute_table.rows.push_back(
            {(b + 0.5) * dilute.profile_bin_width, m.mean, m.error, ideal[b]});
    }
    result.tables.push_back(dilute_table);
    result.notes.push_back("dilute rate: hard-disk hydrostatic expectation " +
                           std::to_string(expected) +
                           " / sigma (ideal gas: " + std::to_string(g_dilute) + "); systematic " +
                           std::to_string(systematic) + " / sigma");
    result.notes.push_back(
        "dense column: bins below 4 sigma (wall layering) and above the 2% density level excluded; "
        "Henderson EOS accurate to a few 0.1% at phi < 0.35 (its effect on the profile is below "
        "the statistical error)");
    for (const auto* ensemble : {&dilute_runs, &dense_runs})
        for (const Realization& r : *ensemble)
            result.events += static_cast<double>(r.counts_end.events);
    return result;
}

CaseInfo boltzmann_profile_case() {
    return {"boltzmann_profile",
            "r = 1: barometric n(z) where dilute, hydrostatic (Henderson EOS) where dense",
            "4x the realizations and 4x the record of quick: ~1.2e9 events, ~5 CPU minutes",
            boltzmann_profile};
}

} // namespace gfdr::verify
