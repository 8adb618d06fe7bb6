// steady_state_balance: what the bottom wall does to a stationary column, measured from the
// disks' positions and velocities at the sample times and from the number of wall collisions,
// never from the engine's momentum and energy totals.
//
// The totals obey M dV_z = J_wall - M g dt and dE = injected - dissipated exactly (engine_test),
// so over a record the wall force is M g and the injected power the dissipated one for any
// dynamics that keeps V_z and E bounded: whatever the wall temperature, restitution or collision
// rule. They are reported in the notes as bookkeeping, not checked.
//
// What is checked (sigma = m = 1, contact when a centre is at z = sigma/2; n(z) the number of
// centres per unit area, time-averaged; F the mean wall force, M g in a stationary state):
// (a) any r: the z-momentum crossing the line z = sigma/2 + e is carried by disks crossing it,
//     n <m v_z^2> per unit length and time, plus pair collisions across it, which need a centre in
//     [sigma/2, sigma/2 + e), plus gravity on that strip: both vanish as e -> 0, so
//     F / L = lim n(z) <m v_z^2>(z) at z -> sigma/2+, the kinetic stress at contact.
// (b) r = 1: equilibrium at the wall temperature T0 (the thermal wall draws the outgoing v_z from
//     the flux-weighted Maxwellian at T0, so it is in detailed balance with the canonical state):
//     velocities are Maxwellian at T0 at every height, <m v_z^2> = k_B T0, and (a) becomes the
//     hard-wall contact theorem n_c = lim n(z) = N m g / (L k_B T0), no geometric factor since n
//     counts centres and none lies below sigma/2.
// (c) r = 1: disks reach the wall at L n_c times the integral of |v_z| f(v_z) over v_z < 0, f
//     the Maxwellian at T0: L n_c (k_B T0 / 2 pi m)^1/2 per unit time, so by (b) the wall
//     collision rate is N g (m / 2 pi k_B T0)^1/2; each collision gives m (<|v_in|> + <v_out>) =
//     (2 pi m k_B T0)^1/2 on average (both flux-weighted Maxwellians at T0). Its energy analogue
//     is an identity: at r = 1 the injected energy is dE exactly, zero per collision on average.
// The contact values are extrapolated from bins of sigma/32 (sigma/2 is a bin edge, exactly).
#include "measure/column_scenes.hpp"
#include "measure/ensemble.hpp"
#include "measure/statistics_helpers.hpp"
#include "verification/cases.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace gfdr::verify {
namespace {

constexpr double bin_width = 1.0 / 32;
constexpr std::size_t contact_bin = 16; // [sigma/2, sigma/2 + bin_width)
// The profile is smooth from contact up to z = 3 sigma/2, where a disk touches one at contact
// (the density has a kink there): the measurement is a cubic over the first 3/4 sigma, its bias
// estimated by a quartic over 29 bins (up to 1.406 sigma).
constexpr int fit_bins = 24, fit_degree = 3, check_bins = 29, check_degree = 4;
// A wall this much colder than T0 must fail (b) and (c); a 2% heavier column must fail (a):
// the kinetic stress changes by 2% within 0.02 sigma of the wall, so (a) places the contact too.
constexpr double wrong_temperature = 0.97, wrong_weight = 1.02;

struct ContactMeasurement {
    MeanAndError density, density_bias, stress, stress_bias, wall_rate;
};

// Per realization: profile[b] over the bins used, for density (true) or kinetic stress.
std::vector<std::vector<double>> near_wall(const std::vector<Realization>& runs, bool density) {
    std::vector<std::vector<double>> out;
    for (const Realization& r : runs) {
        std::vector<double> row;
        for (std::size_t b = contact_bin; b < contact_bin + check_bins; ++b) {
            const ProfileRow& p = r.profile.at(b);
            row.push_back(density ? p.number_density : p.number_density * p.m_vz2);
        }
        out.push_back(row);
    }
    return out;
}

// The contact value of each realization's profile, and the quartic's minus the cubic's.
std::pair<MeanAndError, MeanAndError> contact_value(const std::vector<std::vector<double>>& rows) {
    const auto fit = extrapolation_weights(fit_bins, fit_degree);
    const auto check = extrapolation_weights(check_bins, check_degree);
    std::vector<double> values, biases;
    for (const auto& row : rows) {
        double value = 0.0, other = 0.0;
        for (int b = 0; b < check_bins; ++b) {
            if (b < fit_bins) value += fit[b] * row[b];
            other += check[b] * row[b];
        }
        values.push_back(value);
        biases.push_back(other - value);
    }
    return {mean_error(values), mean_error(biases)};
}

ContactMeasurement measure_contact(const std::vector<Realization>& runs) {
    ContactMeasurement m;
    std::tie(m.density, m.density_bias) = contact_value(near_wall(runs, true));
    std::tie(m.stress, m.stress_bias) = contact_value(near_wall(runs, false));
    std::vector<double> rates;
    rates.reserve(runs.size());
    for (const Realization& r : runs)
        rates.push_back(
            double(r.counts_end.bottom_wall_collisions - r.counts_start.bottom_wall_collisions) /
            (r.record_end - r.record_start));
    m.wall_rate = mean_error(rates);
    return m;
}

// Systematic of an extrapolation: its estimated bias and that estimate's error.
double systematic(const MeanAndError& bias) {
    return std::fabs(bias.mean) + bias.error;
}

Table near_wall_table(const std::vector<Realization>& runs, const std::string& label,
                      const std::string& suffix) {
    Table table{"near_wall_" + suffix,
                {"z_sigma", "density_measured", "density_error", "kinetic_stress_measured",
                 "kinetic_stress_error"},
                {},
                label +
                    ": number density n [1/sigma^2] and kinetic stress n <m v_z^2> [k_B T0 / "
                    "sigma^2] in the bins the contact values are extrapolated from, over " +
                    std::to_string(runs.size()) + " realizations"};
    const auto density = near_wall(runs, true), stress = near_wall(runs, false);
    for (int b = 0; b < check_bins; ++b) {
        std::vector<double> n, s;
        for (std::size_t k = 0; k < runs.size(); ++k) {
            n.push_back(density[k][b]);
            s.push_back(stress[k][b]);
        }
        const MeanAndError mn = mean_error(n), ms = mean_error(s);
        table.rows.push_back({0.5 + (b + 0.5) * bin_width, mn.mean, mn.error, ms.mean, ms.error});
    }
    return table;
}

std::string bookkeeping_note(const std::vector<Realization>& runs, const std::string& label,
                             double weight) {
    std::vector<double> force, injected, dissipated;
    for (const Realization& r : runs) {
        const double span = r.record_end - r.record_start;
        force.push_back((r.books_end.bottom_wall_momentum - r.books_start.bottom_wall_momentum) /
                        span);
        injected.push_back((r.books_end.bottom_wall_energy - r.books_start.bottom_wall_energy) /
                           span);
        dissipated.push_back((r.books_end.dissipated_energy - r.books_start.dissipated_energy) /
                             span);
    }
    auto text = [](const MeanAndError& m) {
        return std::to_string(m.mean) + " +- " + std::to_string(m.error);
    };
    return label + " bookkeeping (identities, not claims): wall force " + text(mean_error(force)) +
           " (M g = " + std::to_string(weight) + "), injected power " + text(mean_error(injected)) +
           ", dissipated power " + text(mean_error(dissipated));
}

// What the checks need of a scene and its ensemble.
struct Claims {
    std::string label, extrapolation;
    double stress = 0.0, t0 = 0.0, weight = 0.0, threshold = 0.0;
};

void add_stress_checks(CaseResult& result, const ContactMeasurement& m, const Claims& c) {
    const double sys = systematic(m.stress_bias);
    result.checks.push_back({c.label + ": n <m v_z^2> at contact = M g / L [k_B T0/sigma^2]",
                             m.stress.mean, m.stress.error, c.stress, sys, c.threshold, false,
                             "momentum flux at the wall, any r; " + c.extrapolation});
    result.checks.push_back({"POWER " + c.label + ": n <m v_z^2> at contact = 1.02 M g / L",
                             m.stress.mean, m.stress.error, wrong_weight * c.stress, sys,
                             c.threshold, true, "a 2% heavier column must fail"});
}

// (b) and (c): the wall temperature, seen by the fluid at the wall.
void add_equilibrium_checks(CaseResult& result, const ContactMeasurement& m, const Claims& c) {
    const double sys = systematic(m.density_bias);
    result.checks.push_back({c.label + ": n at contact = N m g / (L k_B T0) [1/sigma^2]",
                             m.density.mean, m.density.error, c.stress / c.t0, sys, c.threshold,
                             false, "contact theorem at T0; " + c.extrapolation});
    result.checks.push_back({"POWER " + c.label + ": n at contact for a wall at 0.97 T0",
                             m.density.mean, m.density.error, c.stress / (wrong_temperature * c.t0),
                             sys, c.threshold, true, "a 3% colder wall must fail"});
    const double collisions = c.weight / std::sqrt(2.0 * std::numbers::pi * c.t0);
    result.checks.push_back({c.label + ": wall collisions per unit time = N g (m / 2 pi k_B "
                                       "T0)^1/2",
                             m.wall_rate.mean, m.wall_rate.error, collisions, 0.0, c.threshold,
                             false,
                             "momentum per collision (2 pi m k_B T0)^1/2; counted per "
                             "realization"});
    result.checks.push_back({"POWER " + c.label + ": wall collision rate for a wall at 0.97 T0",
                             m.wall_rate.mean, m.wall_rate.error,
                             collisions / std::sqrt(wrong_temperature), 0.0, c.threshold, true,
                             "a 3% colder wall must fail"});
}

// At r < 1 the equilibrium contact theorem must fail: it sees the dissipation.
void add_dissipation_check(CaseResult& result, const ContactMeasurement& m, const Claims& c) {
    result.checks.push_back({"POWER " + c.label + ": n at contact = N m g / (L k_B T0) as at r = 1",
                             m.density.mean, m.density.error, c.stress / c.t0,
                             systematic(m.density_bias), c.threshold, true,
                             "the fluid at the wall is colder than the wall: must fail"});
}

std::vector<double> contact_row(double restitution, const ContactMeasurement& m) {
    return {restitution,          m.density.mean,   m.density.error,  m.density_bias.mean,
            m.density_bias.error, m.stress.mean,    m.stress.error,   m.stress_bias.mean,
            m.stress_bias.error,  m.wall_rate.mean, m.wall_rate.error};
}

Table contact_table() {
    return {"contact",
            {"restitution", "density_contact_measured", "density_contact_error",
             "density_bias_measured", "density_bias_error", "stress_contact_measured",
             "stress_contact_error", "stress_bias_measured", "stress_bias_error",
             "wall_rate_measured", "wall_rate_error"},
            {},
            "n at contact [1/sigma^2], n <m v_z^2> at contact [k_B T0/sigma^2], the bias "
            "estimates of both (quartic over 29 bins minus cubic over 24) and the wall "
            "collisions per unit time"};
}

} // namespace

CaseResult steady_state_balance(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;
    // Budget: 4 comparisons ((a), (b), (c) at r = 1, (a) at r = 0.99).
    const double rate = case_false_failure_rate / 4;
    Table contact = contact_table();
    for (const double restitution : {1.0, 0.99}) {
        // N_z = 5 at g = 0.1: Lambda = (sqrt(pi)/2) N_z (1 - r^2)^1/2 = 0.62 at r = 0.99.
        Scene scene =
            column_scene("steady_state_balance", 100, 20.0, 0.1, restitution, options.seed + 7);
        scene.profile_bin_width = bin_width;
        // Dense sampling: the kinetic stress in bins of sigma/32 comes from short wall visits,
        // whose sampling noise falls with the interval (the density's, mostly slow, does not).
        scene.sample_interval = 0.1;
        const int realizations = full ? 96 : 24;
        EnsemblePlan plan{scene, realizations, 500.0,          full ? 20000.0 : 5000.0, true,
                          0,     0.25,         options.threads};
        plan.record_samples = false;
        const bool elastic = restitution == 1.0;
        const std::string label = elastic ? "r = 1" : "r = 0.99";
        const auto runs = run_ensemble(plan, equilibrate(scene, 3000.0), [&](int d, int t) {
            report_progress(options, label, d, t);
        });
        for (const Realization& r : runs) result.events += static_cast<double>(r.counts_end.events);
        const ContactMeasurement m = measure_contact(runs);
        Claims claims{label,
                      "cubic over 3/4 sigma, systematic |quartic - cubic| + its error; " +
                          std::to_string(realizations) + " realizations",
                      scene.particles * scene.gravity / scene.width,
                      scene.wall_temperature,
                      scene.particles * scene.gravity,
                      z_threshold(rate, 1, realizations - 1)};
        if (elastic) add_equilibrium_checks(result, m, claims);
        add_stress_checks(result, m, claims);
        if (!elastic) add_dissipation_check(result, m, claims);
        contact.rows.push_back(contact_row(restitution, m));
        result.tables.push_back(near_wall_table(runs, label, elastic ? "r1" : "r0.99"));
        result.notes.push_back(bookkeeping_note(runs, label, claims.weight));
    }
    result.tables.push_back(contact);
    result.notes.emplace_back(
        "stationarity: realizations branch from a state equilibrated for 3000 time units and "
        "decorrelate for 500 (tau_therm ~ N_z c/g ~ 70 here)");
    result.notes.emplace_back(
        "r = 0.99 claims (a) only: the wall's momentum against the disks' sampled positions and "
        "velocities, the contact height included; it does not see the wall temperature or the "
        "restitution (no closed form ties them to the profile away from equilibrium). Its power "
        "check on n at contact shows that (b) at r = 1 sees a dissipative collision rule");
    return result;
}

CaseInfo steady_state_balance_case() {
    return {
        "steady_state_balance",
        "the wall seen from the disks: n <m vz^2> at contact = M g / L (r = 1 and 0.99); "
        "r = 1: contact density N m g / (L k_B T0), wall collision rate N g (m/2 pi k_B T0)^1/2",
        "4x the realizations and 4x the record of quick: ~8e8 events, ~3 CPU minutes",
        steady_state_balance};
}

} // namespace gfdr::verify
