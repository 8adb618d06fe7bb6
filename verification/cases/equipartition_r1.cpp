// equipartition_r1: at r = 1 the column is in canonical equilibrium at T0, except that the
// total x-momentum is exactly zero and conserved (the wall never changes v_x). Hence
//   <m v_x^2> = (1 - 1/N) k_B T0,  <m v_z^2> = k_B T0 at every height,
//   K = (1 - 1/(2N)) k_B T0 per disk,  M <V_z^2> = 2 K_COMz = k_B T0,
// and Maxwellian velocity distributions with those variances.
#include "measure/column_scenes.hpp"
#include "measure/ensemble.hpp"
#include "measure/statistics_helpers.hpp"
#include "verification/cases.hpp"
#include "verification/hard_disk_eos.hpp"

#include <cmath>
#include <stdexcept>

namespace gfdr::verify {
namespace {

struct Measured {
    MeanAndError kinetic, com;
    std::vector<double> vx2_z, vz2_z;         // worst-case inputs: z-scores per height bin
    std::vector<double> vx_hist_z, vz_hist_z; // z-scores per velocity bin
    Table heights{"equipartition_by_height",
                  {"z_sigma", "m_vx2_measured", "m_vx2_error", "m_vz2_measured", "m_vz2_error",
                   "m_vx2_expected", "m_vz2_expected"},
                  {},
                  "<m v^2> per component in height bins [k_B T0]"};
    Table velocities{
        "velocity_distribution",
        {"v", "p_vx_measured", "p_vx_error", "p_vz_measured", "p_vz_error", "p_maxwell"},
        {},
        "probability density of v_x, v_z [(k_B T0/m)^-1/2] vs the Maxwellian"};
};

double gaussian_bin_probability(double low, double high, double variance) {
    const double s = std::sqrt(2.0 * variance);
    return 0.5 * (std::erf(high / s) - std::erf(low / s));
}

// The height bins tested, fixed before any data are seen (so that the number of comparisons,
// hence the threshold, does not depend on the trajectory): those where the hydrostatic profile
// at T0 expects at least 1000 disk-samples per realization.
std::vector<std::size_t> tested_height_bins(const Scene& scene, std::size_t samples) {
    const double bin_width = scene.profile_bin_width;
    std::vector<double> edges;
    for (double z = 0.0; z <= 20.0 * scene.wall_temperature / scene.gravity; z += bin_width)
        edges.push_back(z);
    const std::vector<double> density = hydrostatic_bin_density(
        scene.particles / scene.width, scene.wall_temperature, scene.gravity, edges);
    std::vector<std::size_t> bins;
    for (std::size_t b = 0; b < density.size(); ++b)
        if (density[b] * bin_width * scene.width * static_cast<double>(samples) >= 1000.0)
            bins.push_back(b);
    return bins;
}

void measure_energies(Measured& m, const std::vector<Realization>& runs, int particles) {
    std::vector<double> kinetic, com;
    for (const Realization& r : runs) {
        double k = 0, v2 = 0;
        for (const SystemSample& s : r.samples) {
            k += s.K;
            v2 += s.Vz * s.Vz;
        }
        kinetic.push_back(k / r.samples.size());
        com.push_back(particles * v2 / r.samples.size());
    }
    m.kinetic = mean_error(kinetic);
    m.com = mean_error(com);
}

// Height bins without at least `min_count` disk-samples in every realization are left out.
void measure_heights(Measured& m, const std::vector<Realization>& runs, double expected_vx2,
                     double expected_vz2, double bin_width, const std::vector<std::size_t>& bins,
                     double min_count) {
    for (const std::size_t b : bins) {
        std::vector<double> vx2, vz2;
        bool enough = true;
        for (const Realization& r : runs) {
            if (b >= r.profile.size() || r.profile[b].count < min_count) enough = false;
            if (b < r.profile.size()) {
                vx2.push_back(r.profile[b].m_vx2);
                vz2.push_back(r.profile[b].m_vz2);
            }
        }
        if (!enough) continue;
        const MeanAndError x = mean_error(vx2), z = mean_error(vz2);
        m.vx2_z.push_back((x.mean - expected_vx2) / x.error);
        m.vz2_z.push_back((z.mean - expected_vz2) / z.error);
        m.heights.rows.push_back(
            {(b + 0.5) * bin_width, x.mean, x.error, z.mean, z.error, expected_vx2, expected_vz2});
    }
}

void measure_velocities(Measured& m, const std::vector<Realization>& runs, double expected_vx2,
                        double expected_vz2, int velocity_bins, double velocity_bin_width) {
    for (int b = 0; b < velocity_bins; ++b) {
        const double low = (b - 0.5 * velocity_bins) * velocity_bin_width,
                     high = low + velocity_bin_width;
        std::vector<double> px, pz;
        for (const Realization& r : runs) {
            double total_x = 0, total_z = 0;
            for (double c : r.vx_histogram) total_x += c;
            for (double c : r.vz_histogram) total_z += c;
            px.push_back(r.vx_histogram[b] / total_x);
            pz.push_back(r.vz_histogram[b] / total_z);
        }
        const MeanAndError x = mean_error(px), z = mean_error(pz);
        const double expected_x = gaussian_bin_probability(low, high, expected_vx2);
        const double expected_z = gaussian_bin_probability(low, high, expected_vz2);
        if (x.error > 0 && expected_x > 1e-4)
            m.vx_hist_z.push_back((x.mean - expected_x) / x.error);
        if (z.error > 0 && expected_z > 1e-4)
            m.vz_hist_z.push_back((z.mean - expected_z) / z.error);
        m.velocities.rows.push_back(
            {0.5 * (low + high), x.mean / velocity_bin_width, x.error / velocity_bin_width,
             z.mean / velocity_bin_width, z.error / velocity_bin_width,
             gaussian_bin_probability(low, high, 1.0) / velocity_bin_width});
    }
}

// The column's N, the r = 1 expectations of <m v^2> per component [k_B T0], and the velocity
// histograms' bins [(k_B T0/m)^1/2].
constexpr int column_disks = 200;
constexpr double r1_m_vx2 = 1.0 - 1.0 / column_disks, r1_m_vz2 = 1.0;
constexpr int histogram_bins = 40;
constexpr double histogram_bin_width = 0.25;

Measured measure(const std::vector<Realization>& runs, double bin_width,
                 const std::vector<std::size_t>& bins, double min_count) {
    Measured m;
    measure_energies(m, runs, column_disks);
    measure_heights(m, runs, r1_m_vx2, r1_m_vz2, bin_width, bins, min_count);
    measure_velocities(m, runs, r1_m_vx2, r1_m_vz2, histogram_bins, histogram_bin_width);
    return m;
}

std::vector<Realization> run_column(const EnsemblePlan& plan, const char* label,
                                    const CaseOptions& options) {
    return run_ensemble(plan, equilibrate(plan.scene, 3000.0),
                        [&](int d, int t) { report_progress(options, label, d, t); });
}

// The same column at r = 0.98, judged against the r = 1 expectations.
EnsemblePlan power_plan_of(const EnsemblePlan& plan, bool full) {
    Scene inelastic = plan.scene;
    inelastic.restitution = 0.98;
    inelastic.source = "<equipartition_r1 power: r = 0.98>";
    EnsemblePlan power_plan = plan;
    power_plan.scene = inelastic;
    power_plan.realizations = full ? 32 : 12;
    return power_plan;
}

std::vector<double> joined(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> both = a;
    both.insert(both.end(), b.begin(), b.end());
    return both;
}

// Budget: 5 comparisons share the case's false-failure rate.
constexpr double comparison_rate = case_false_failure_rate / 5;

void add_equilibrium_checks(CaseResult& result, const Measured& m, int dof) {
    const int n = column_disks;
    const double rate = comparison_rate, t1 = z_threshold(rate, 1, dof);
    result.checks.push_back({"K per disk [k_B T0] = 1 - 1/(2N)", m.kinetic.mean, m.kinetic.error,
                             1.0 - 0.5 / n, 0.0, t1, false,
                             "time average per realization; error over realizations"});
    result.checks.push_back({"2 K_COMz = M <Vz^2> [k_B T0]", m.com.mean, m.com.error, 1.0, 0.0, t1,
                             false, "time average of N Vz^2 per realization"});
    result.checks.push_back(worst_z_check("<m vx^2>(z) = (1 - 1/N) k_B T0, every height bin",
                                          m.vx2_z, dof, rate, false));
    result.checks.push_back(
        worst_z_check("<m vz^2>(z) = k_B T0, every height bin", m.vz2_z, dof, rate, false));
    result.checks.push_back(worst_z_check("Maxwellian P(vx), P(vz): every velocity bin",
                                          joined(m.vx_hist_z, m.vz_hist_z), dof, rate, false));
}

void add_power_checks(CaseResult& result, const Measured& m, int dof, const Measured& p,
                      int power_dof) {
    const int n = column_disks;
    const double rate = comparison_rate;
    const double t1 = z_threshold(rate, 1, dof), tp = z_threshold(rate, 1, power_dof);
    // The r = 1 data against a 2% colder column: the resolution of the K check itself.
    const double cold = 0.98;
    result.checks.push_back({"POWER K = 0.98 (1 - 1/(2N)) k_B T0 on the r = 1 data", m.kinetic.mean,
                             m.kinetic.error, cold * (1.0 - 0.5 / n), 0.0, t1, true,
                             "a 2% wrong temperature must fail"});
    result.checks.push_back({"POWER r = 0.98 column: K = 1 - 1/(2N)", p.kinetic.mean,
                             p.kinetic.error, 1.0 - 0.5 / n, 0.0, tp, true,
                             "the r = 1 expectation applied to r = 0.98 must fail"});
    result.checks.push_back(worst_z_check("POWER r = 0.98 column: <m vz^2>(z) = k_B T0", p.vz2_z,
                                          power_dof, rate, true));
    result.checks.push_back(worst_z_check("POWER r = 0.98 column: Maxwellian at T0",
                                          joined(p.vx_hist_z, p.vz_hist_z), power_dof, rate, true));
}

void add_notes(CaseResult& result, std::size_t tested_bins) {
    result.notes.push_back(
        "the exactly conserved total x-momentum (zero) lowers <m vx^2> by the factor 1 - 1/N = " +
        std::to_string(r1_m_vx2) + ": included in the expectation");
    result.notes.push_back(
        "height bins tested: those where the hydrostatic profile at T0 expects >= 1000 "
        "disk-samples per realization (fixed before the run: " +
        std::to_string(tested_bins) +
        " bins); the power runs' bins need >= 200 in every "
        "realization; velocity bins with Maxwellian probability > 1e-4");
}

} // namespace

CaseResult equipartition_r1(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;
    // N_z = 10 at g = 0.05: area fraction ~0.3 near the wall, scale height 20.
    const Scene scene =
        column_scene("equipartition_r1", column_disks, 20.0, 0.05, 1.0, options.seed);
    // Quick: enough realizations that K resolves a 2% error of the temperature (the power
    // check at 0.98 T0 below) with the design margin.
    const int realizations = full ? 96 : 64;
    const EnsemblePlan plan{
        scene,          realizations,        500.0,          full ? 16000.0 : 4000.0, true,
        histogram_bins, histogram_bin_width, options.threads};
    const auto runs = run_column(plan, "r = 1 column", options);
    // Every realization records the same number of samples, and the profile with each.
    const std::vector<std::size_t> bins = tested_height_bins(scene, runs[0].samples.size());
    const Measured m = measure(runs, scene.profile_bin_width, bins, 1.0);
    if (m.heights.rows.size() != bins.size())
        throw std::runtime_error("equipartition_r1: a tested height bin is empty in some "
                                 "realization (the hydrostatic expectation is >= 1000 samples)");

    const EnsemblePlan power_plan = power_plan_of(plan, full);
    const auto power_runs = run_column(power_plan, "r = 0.98 column", options);
    // The colder r = 0.98 column is lower: its bins with too few samples are left out.
    const Measured p = measure(power_runs, scene.profile_bin_width, bins, 200.0);

    const int dof = realizations - 1, power_dof = power_plan.realizations - 1;
    add_equilibrium_checks(result, m, dof);
    add_power_checks(result, m, dof, p, power_dof);
    result.tables.push_back(m.heights);
    result.tables.push_back(m.velocities);
    add_notes(result, bins.size());
    for (const auto* ensemble : {&runs, &power_runs})
        for (const Realization& r : *ensemble)
            result.events += static_cast<double>(r.counts_end.events);
    return result;
}

CaseInfo equipartition_r1_case() {
    return {"equipartition_r1",
            "r = 1: K = k_B T0, <m vx^2> = <m vz^2> = k_B T0 at every height, M <Vz^2> = k_B T0, "
            "Maxwellian velocities",
            "4x the realizations and 4x the record of quick: ~5.5e8 events, ~3 CPU minutes",
            equipartition_r1};
}

} // namespace gfdr::verify
