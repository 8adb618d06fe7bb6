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
#include <string>
#include <vector>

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

// Bin edges 0, width, ..., bins * width.
std::vector<double> bin_edges(std::size_t bins, double width) {
    std::vector<double> edges;
    for (std::size_t b = 0; b <= bins; ++b) edges.push_back(b * width);
    return edges;
}

// Bin b's mean density over realizations, with its error.
MeanAndError bin_mean(const std::vector<std::vector<double>>& rows, std::size_t b) {
    std::vector<double> column;
    column.reserve(rows.size());
    for (const auto& row : rows) column.push_back(row[b]);
    return mean_error(column);
}

std::vector<Realization> run_profile_ensemble(const EnsemblePlan& plan, double equilibration,
                                              const std::string& stage,
                                              const CaseOptions& options) {
    const EngineState start = equilibrate(plan.scene, equilibration);
    return run_ensemble(plan, start, [&](int d, int t) { report_progress(options, stage, d, t); });
}

// (a) Dilute column: N_z = 0.25, area fraction at the wall ~ N_z (pi/4) m g / k_B T0 = 0.01.
constexpr double dilute_gravity = 0.05, dilute_scale_height = 1.0 / dilute_gravity;

struct DiluteColumn {
    Scene scene;
    int realizations = 0;
    std::vector<Realization> runs;
    std::size_t bins = 0;                       // up to 6 scale heights
    std::vector<std::vector<double>> densities; // [realization][bin]
    std::vector<double> edges;
};

DiluteColumn run_dilute_column(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    DiluteColumn column;
    column.scene = profile_scene(25, 100.0, dilute_gravity, options.seed);
    column.realizations = full ? 256 : 128;
    const EnsemblePlan plan{
        column.scene, column.realizations, 400.0, full ? 20000.0 : 5000.0, true, 0,
        0.25,         options.threads};
    column.runs = run_profile_ensemble(plan, 2000.0, "dilute column", options);
    column.bins =
        static_cast<std::size_t>(6 * dilute_scale_height / column.scene.profile_bin_width);
    column.densities = bin_densities(column.runs, column.bins);
    column.edges = bin_edges(column.bins, column.scene.profile_bin_width);
    return column;
}

// The decay rate m g / k_B T0 is measured between 1 and 5 scale heights (phi < 0.004) from the
// mean height there of a profile (barometric_rate.hpp: linear in the counts, so no bias from
// taking logarithms of noisy bins).
double dilute_rate(const std::vector<double>& density, double bin_width) {
    const double window_low = 0.5 + dilute_scale_height,
                 window_high = 0.5 + 5 * dilute_scale_height;
    return barometric_rate(density, bin_width, window_low, window_high);
}

// The same estimator applied to the hydrostatic profile of the dilute column at `temperature`.
double hydrostatic_rate(const DiluteColumn& column, double temperature, bool ideal) {
    const Scene& scene = column.scene;
    return dilute_rate(hydrostatic_bin_density(scene.particles / scene.width, temperature,
                                               dilute_gravity, column.edges, ideal),
                       scene.profile_bin_width);
}

// The rate of the ensemble-mean profile, with a delete-one-realization jackknife error. The
// expectation is the rate of the hydrostatic hard-disk profile: its non-ideal correction
// (~2 phi) is part of the prediction, and the systematic allows 10% of that correction for the
// equation of state's own error.
struct DiluteRate {
    double measured = 0.0, error = 0.0, expected = 0.0, systematic = 0.0;
};

DiluteRate measure_dilute_rate(const DiluteColumn& column) {
    const double bin_width = column.scene.profile_bin_width;
    const auto& rows = column.densities;
    std::vector<double> replicates;
    for (std::size_t left_out = 0; left_out < rows.size(); ++left_out)
        replicates.push_back(dilute_rate(mean_profile(rows, left_out), bin_width));
    DiluteRate rate;
    rate.measured = dilute_rate(mean_profile(rows, rows.size()), bin_width);
    rate.error = std::sqrt(analysis::jackknife_variance(replicates));
    rate.expected = hydrostatic_rate(column, 1.0, false);
    rate.systematic = 0.1 * std::fabs(rate.expected - hydrostatic_rate(column, 1.0, true));
    return rate;
}

void add_dilute_checks(CaseResult& result, const DiluteColumn& column, const DiluteRate& rate) {
    const int dof = column.realizations - 1;
    const double threshold = z_threshold(case_false_failure_rate / 2, 1, dof);
    result.checks.push_back({"dilute: barometric m g / k_B T0 from the mean height [1/sigma]",
                             rate.measured, rate.error, rate.expected, rate.systematic, threshold,
                             false,
                             "1 to 5 scale heights; expectation: the same estimator on the "
                             "hydrostatic hard-disk profile; jackknife over " +
                                 std::to_string(column.realizations) + " realizations"});
    result.checks.push_back({"POWER dilute: same rate against T = 0.95 T0", rate.measured,
                             rate.error, hydrostatic_rate(column, 0.95, false), rate.systematic,
                             threshold, true, "a 5% wrong temperature must fail"});
}

Table dilute_profile_table(const DiluteColumn& column) {
    Table table{"dilute_profile",
                {"z_sigma", "density_measured", "density_error", "density_barometric"},
                {},
                "number density [1/sigma^2] of the N_z = 0.25 column at g = 0.05, r = 1"};
    const Scene& scene = column.scene;
    const auto ideal = hydrostatic_bin_density(scene.particles / scene.width, 1.0, dilute_gravity,
                                               column.edges, true);
    for (std::size_t b = 0; b < column.bins; ++b) {
        const MeanAndError m = bin_mean(column.densities, b);
        table.rows.push_back({(b + 0.5) * scene.profile_bin_width, m.mean, m.error, ideal[b]});
    }
    return table;
}

// (b) Denser column: N_z = 20 at g = 0.02: area fraction ~0.3 at the wall.
constexpr double dense_gravity = 0.02;

struct DenseColumn {
    Scene scene;
    int realizations = 0;
    std::vector<Realization> runs;
};

DenseColumn run_dense_column(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    DenseColumn column;
    column.scene = profile_scene(400, 20.0, dense_gravity, options.seed + 1);
    column.realizations = full ? 96 : 24;
    const EnsemblePlan plan{
        column.scene, column.realizations, 1500.0, full ? 8000.0 : 2000.0, true, 0,
        0.25,         options.threads};
    column.runs = run_profile_ensemble(plan, 4000.0, "dense column", options);
    return column;
}

// The measured profile against the hydrostatic ones, and the z-scores of the bins compared.
struct DenseComparison {
    Table table;
    std::vector<double> z_henderson, z_cold, z_ideal;
};

// Bins from 4 sigma up to where the density has fallen to 2% of its wall value: near the wall
// the fluid is layered (the contact theorem makes the contact density p/k_B T, not the bulk
// one) and the local-density approximation does not apply.
DenseComparison compare_dense_profile(const DenseColumn& column) {
    const Scene& scene = column.scene;
    const std::size_t bins =
        static_cast<std::size_t>(5.0 / dense_gravity / scene.profile_bin_width);
    const auto densities = bin_densities(column.runs, bins);
    const std::vector<double> edges = bin_edges(bins, scene.profile_bin_width);
    const double disks_per_width = scene.particles / scene.width;
    const auto predicted = hydrostatic_bin_density(disks_per_width, 1.0, dense_gravity, edges);
    const auto predicted_cold =
        hydrostatic_bin_density(disks_per_width, 0.95, dense_gravity, edges);
    const auto predicted_ideal =
        hydrostatic_bin_density(disks_per_width, 1.0, dense_gravity, edges, true);
    DenseComparison out{{"dense_profile",
                         {"z_sigma", "density_measured", "density_error",
                          "density_hydrostatic_henderson", "density_ideal_barometric", "z_score"},
                         {},
                         "number density [1/sigma^2] of the N_z = 20 column at g = 0.02, r = 1; " +
                             std::to_string(column.realizations) + " realizations"},
                        {},
                        {},
                        {}};
    for (std::size_t b = 0; b < bins; ++b) {
        const MeanAndError m = bin_mean(densities, b);
        const double z = (b + 0.5) * scene.profile_bin_width;
        const double zscore = (m.mean - predicted[b]) / m.error;
        out.table.rows.push_back({z, m.mean, m.error, predicted[b], predicted_ideal[b], zscore});
        if (z < 4.0 || predicted[b] < 0.02 * predicted[0] || m.error <= 0) continue;
        out.z_henderson.push_back(zscore);
        out.z_cold.push_back((m.mean - predicted_cold[b]) / m.error);
        out.z_ideal.push_back((m.mean - predicted_ideal[b]) / m.error);
    }
    return out;
}

void add_dense_checks(CaseResult& result, const DenseComparison& comparison, int realizations) {
    // The case's false-failure budget is split between the dilute and the dense comparison.
    const double rate = case_false_failure_rate / 2;
    const int dof = realizations - 1;
    result.checks.push_back(
        worst_z_check("dense: n(z) vs hydrostatic (Henderson EOS), z >= 4 sigma",
                      comparison.z_henderson, dof, rate, false));
    result.checks.push_back(worst_z_check("POWER dense: n(z) vs ideal-gas barometric",
                                          comparison.z_ideal, dof, rate, true));
    result.checks.push_back(worst_z_check("POWER dense: n(z) vs hydrostatic at T = 0.95 T0",
                                          comparison.z_cold, dof, rate, true));
}

void add_notes(CaseResult& result, const DiluteRate& rate) {
    result.notes.push_back("dilute rate: hard-disk hydrostatic expectation " +
                           std::to_string(rate.expected) +
                           " / sigma (ideal gas: " + std::to_string(dilute_gravity) +
                           "); systematic " + std::to_string(rate.systematic) + " / sigma");
    result.notes.emplace_back(
        "dense column: bins below 4 sigma (wall layering) and above the 2% density level excluded; "
        "Henderson EOS accurate to a few 0.1% at phi < 0.35 (its effect on the profile is below "
        "the statistical error)");
}

} // namespace

CaseResult boltzmann_profile(const CaseOptions& options) {
    CaseResult result;
    const DiluteColumn dilute = run_dilute_column(options);
    const DiluteRate rate = measure_dilute_rate(dilute);
    add_dilute_checks(result, dilute, rate);
    const DenseColumn dense = run_dense_column(options);
    const DenseComparison dense_profile = compare_dense_profile(dense);
    result.tables.push_back(dense_profile.table);
    add_dense_checks(result, dense_profile, dense.realizations);
    result.tables.push_back(dilute_profile_table(dilute));
    add_notes(result, rate);
    for (const auto* runs : {&dilute.runs, &dense.runs})
        for (const Realization& r : *runs)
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
