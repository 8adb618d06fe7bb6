// scaling_collapse_g: at fixed N_z and r the centre-of-mass dynamics has the time scale c/g
// (c = (2K/m)^1/2) and the length scale c^2/g, so the scaled spectrum
//   S_hat(omega_hat) = S(omega_hat g/c) / [4 (c/g)^3 K_COMz/M],  omega_hat = omega c/g
// (the paper's Eq. scps) is the same for every g, up to finite-density corrections of order
// N_z m g sigma / k_B T (kept small here); and Z_bar = K_bar/(m g) + const (the paper's Fig. 3),
// with a constant that is the same for every g to the same order.
#include "analysis/statistics.hpp"
#include "measure/column_scenes.hpp"
#include "measure/fdr_measurement.hpp"
#include "verification/cases.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gfdr::verify {
namespace {

// Linear interpolation of y(x) (x increasing) at t; NaN outside.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double t) {
    if (x.empty() || t < x.front() || t > x.back()) return std::nan("");
    std::size_t k = 1;
    while (k < x.size() && x[k] < t) ++k;
    if (k == x.size()) return y.back();
    const double w = (t - x[k - 1]) / (x[k] - x[k - 1]);
    return (1 - w) * y[k - 1] + w * y[k];
}

// Whether interpolate(x, ., t) is inside the data. The comparisons skip bins outside only: a
// NaN inside is a broken measurement and must reach the checks (which then fail).
bool covers(const std::vector<double>& x, double t) {
    return !x.empty() && t >= x.front() && t <= x.back();
}

// One g's stationary record per realization: the segment-averaged periodogram of Z on the
// reliable bins, K and M V_z^2, for the pooled amplitude ratios and their jackknife.
struct Ensemble {
    double gravity = 0.0, particles = 0.0;
    std::vector<double> omega;
    std::vector<std::vector<double>> power; // [realization][bin]
    std::vector<double> kinetic, temperature;
};

Ensemble ensemble_of(double gravity, int particles, const StationaryMeasurement& m) {
    Ensemble e;
    e.gravity = gravity;
    e.particles = particles;
    e.kinetic = m.kinetic_groups;
    e.temperature = m.effective_temperature;
    const auto first = static_cast<std::ptrdiff_t>(m.spectrum.first_reliable_bin);
    e.omega.assign(m.spectrum.angular_frequency.begin() + first,
                   m.spectrum.angular_frequency.end());
    for (const auto& periodogram : m.spectrum.per_realization)
        e.power.emplace_back(periodogram.begin() + first, periodogram.end());
    return e;
}

struct Curve {
    std::vector<double> omega_hat, s_hat;
};

// S_hat(omega_hat) of `e` from every realization but `excluded` (all if out of range), as the
// case scales it: means first, then c = (2 K)^1/2, omega_hat = omega c/g and
// S_hat = S / [4 (c/g)^exponent K_COMz/M] (the exponent is 3; 2 for the power check).
Curve scaled_spectrum(const Ensemble& e, std::size_t excluded, int exponent) {
    const std::size_t n = e.power.size();
    const auto count = static_cast<double>(n - (excluded < n ? 1 : 0));
    double kinetic = 0.0, temperature = 0.0;
    std::vector<double> power(e.omega.size(), 0.0);
    for (std::size_t r = 0; r < n; ++r) {
        if (r == excluded) continue;
        kinetic += e.kinetic[r] / count;
        temperature += e.temperature[r] / count;
        for (std::size_t k = 0; k < power.size(); ++k) power[k] += e.power[r][k] / count;
    }
    const double c_over_g = std::sqrt(2.0 * kinetic) / e.gravity;
    const double normalisation =
        4.0 * std::pow(c_over_g, exponent) * 0.5 * temperature / e.particles;
    Curve curve;
    for (std::size_t k = 0; k < power.size(); ++k) {
        curve.omega_hat.push_back(e.omega[k] * c_over_g);
        curve.s_hat.push_back(power[k] / normalisation);
    }
    return curve;
}

// The amplitude of `other` relative to `reference` on the reference's bins `bins`:
// sum a/(a + b) / sum b/(a + b) with a, b their S_hat there. The weights 1/(a + b) give each
// bin's ratio about the same weight (its relative error is about the same in every bin) and
// treat a and b alike, so that the noise in the weights does not bias a ratio of 1. NaN if a
// bin is outside `other` or holds a NaN: that must fail the check.
double pooled_ratio(const Curve& other, const Curve& reference,
                    const std::vector<std::size_t>& bins) {
    double numerator = 0.0, denominator = 0.0;
    for (const std::size_t k : bins) {
        const double a = interpolate(other.omega_hat, other.s_hat, reference.omega_hat[k]);
        const double b = reference.s_hat[k];
        numerator += a / (a + b);
        denominator += b / (a + b);
    }
    return numerator / denominator;
}

// The pooled ratio with its error: the two ensembles are independent, each one's jackknife
// over its realizations carries the correlations between its bins (every bin of a realization
// shares its record) and with its own K and K_COMz in the normalisation.
MeanAndError ratio_with_error(const Ensemble& other, const Ensemble& reference,
                              const std::vector<std::size_t>& bins, int exponent) {
    const std::size_t all = other.power.size() + reference.power.size();
    const Curve a = scaled_spectrum(other, all, exponent),
                b = scaled_spectrum(reference, all, exponent);
    std::vector<double> without_other, without_reference;
    for (std::size_t r = 0; r < other.power.size(); ++r)
        without_other.push_back(pooled_ratio(scaled_spectrum(other, r, exponent), b, bins));
    for (std::size_t r = 0; r < reference.power.size(); ++r)
        without_reference.push_back(pooled_ratio(a, scaled_spectrum(reference, r, exponent), bins));
    return {pooled_ratio(a, b, bins), std::sqrt(analysis::jackknife_variance(without_other) +
                                                analysis::jackknife_variance(without_reference))};
}

// The pooled amplitude of each outer g against the middle one on its bins omega_hat in
// [0.4, 8] (all of them: the jackknife carries their correlations), = 1 within its error; and
// the power checks, the same ratios with S normalised by (c/g)^2 K_COMz/M instead of
// (c/g)^3 K_COMz/M (one power of c/g short: expected 2 and 1/2). `rate` for the two ratios.
std::vector<Check> amplitude_checks(const std::vector<Ensemble>& ensembles, double rate) {
    const Ensemble& middle = ensembles[1];
    const Curve reference = scaled_spectrum(middle, middle.power.size(), 3);
    std::vector<std::size_t> bins;
    for (std::size_t k = 0; k < reference.omega_hat.size(); ++k)
        if (reference.omega_hat[k] >= 0.4 && reference.omega_hat[k] <= 8.0) bins.push_back(k);
    const int dof = static_cast<int>(middle.power.size()) - 1;
    const double threshold = z_threshold(rate, 2, dof);
    const std::string note = "sum a/(a+b) / sum b/(a+b) over " + std::to_string(bins.size()) +
                             " bins; error: delete-one-realization jackknife of each g";
    std::vector<Check> checks;
    for (const int exponent : {3, 2})
        for (const std::size_t other : {0u, 2u}) {
            const MeanAndError ratio = ratio_with_error(ensembles[other], middle, bins, exponent);
            const std::string pair = other == 0 ? "g = 0.005 / 0.01" : "g = 0.02 / 0.01";
            checks.push_back({exponent == 3
                                  ? "S_hat amplitude " + pair + " = 1 (pooled over omega_hat)"
                                  : "POWER S / (c/g)^2 K_COMz/M amplitude " + pair + " = 1",
                              ratio.mean, ratio.error, 1.0, 0.0, threshold, exponent != 3, note});
        }
    return checks;
}

// The case's sizes: stationary realizations and Hann segments per realization, and gravity-step
// realizations per sign, for each g.
struct Sizes {
    int realizations, segments, response_realizations;
};

// One g's measurement scaled as the paper does: S_hat(omega_hat) and chi_hat(omega_hat), and the
// power checks' versions of them normalised with the g = 0.01 scales instead (chi_raw, s_raw).
struct Scaled {
    double gravity = 0.0, c = 0.0;
    std::vector<double> response_omega_hat, chi_real, chi_real_error, chi_imag, chi_imag_error,
        chi_raw, chi_raw_error;
    std::vector<double> omega_hat, s_hat, s_hat_error, s_raw, s_raw_error;
    MeanAndError kinetic, height, com;
};

// c/g with c = (2 K/m)^1/2 at K = k_B T0, known before any measurement: it sets each g's
// sampling interval, records and response band.
double nominal_c_over_g(double gravity) {
    return std::sqrt(2.0) / gravity;
}

Scene gravity_scene(double gravity, std::uint64_t seed) {
    // r = 1 and N_z = 2: area fraction at the wall ~ N_z (pi/4) m g sigma / k_B T0 <= 0.03.
    Scene scene = column_scene("scaling_collapse_g", 200, 100.0, gravity, 1.0, seed + 11);
    // The same grid in omega_hat for every g.
    scene.sample_interval = nominal_c_over_g(gravity) / 28.0;
    scene.profile_bin_width = 1.0;
    return scene;
}

// S_hat = S / [4 (c/g)^3 K_COMz/M] at omega_hat = omega c/g on the reliable bins, with the
// measured c; s_raw normalised with the g = 0.01 scales for every g (the power check).
Scaled scaled_stationary(double gravity, int particles, const StationaryMeasurement& m) {
    Scaled s;
    s.gravity = gravity;
    s.kinetic = m.kinetic;
    s.height = m.height;
    s.com = m.temperature;
    s.c = std::sqrt(2.0 * m.kinetic.mean);
    const double c_over_g = s.c / gravity;
    const double k_com = 0.5 * m.temperature.mean; // K_COMz / M... K_COMz = M <V^2>/2; /M below
    const double normalisation = 4.0 * c_over_g * c_over_g * c_over_g * k_com / particles;
    const double fixed = 4.0 * std::pow(std::sqrt(2.0) / 0.01, 3) * 0.5 / particles;
    for (std::size_t k = m.spectrum.first_reliable_bin; k < m.spectrum.power.size(); ++k) {
        s.omega_hat.push_back(m.spectrum.angular_frequency[k] * c_over_g);
        s.s_hat.push_back(m.spectrum.power[k] / normalisation);
        s.s_hat_error.push_back(m.spectrum.standard_error[k] / normalisation);
        s.s_raw.push_back(m.spectrum.power[k] / fixed);
        s.s_raw_error.push_back(m.spectrum.standard_error[k] / fixed);
    }
    return s;
}

// The response's frequencies: the spectrum's reliable bins up to omega_hat = 6 (nominal c/g).
analysis::FrequencyGrid response_grid(const StationaryMeasurement& m, double c_over_g_nominal) {
    analysis::FrequencyGrid grid{m.spectrum.frequency_resolution(), m.spectrum.first_reliable_bin,
                                 0};
    while (grid.omega(grid.count) * c_over_g_nominal <= 6.0) ++grid.count;
    return grid;
}

// chi_hat = chi M g^2/c^2 at omega_hat = omega c/g (the paper's Eqs. scaledchi); chi_raw scaled
// with g = 0.01, c^2 = 2 for every g (the power check).
void add_scaled_response(Scaled& s, const analysis::FrequencyGrid& grid,
                         const ResponseMeasurement& measured, int particles) {
    const double c_over_g = s.c / s.gravity;
    const double chi_scale = particles * s.gravity * s.gravity / (s.c * s.c);
    const double chi_fixed = particles * 0.01 * 0.01 / 2.0;
    const auto& chi = measured.response;
    for (std::size_t j = 0; j < grid.count; ++j) {
        s.response_omega_hat.push_back(grid.omega(j) * c_over_g);
        s.chi_real.push_back(chi.real_part[j] * chi_scale);
        s.chi_real_error.push_back(chi.real_error[j] * chi_scale);
        s.chi_imag.push_back(chi.imag_part[j] * chi_scale);
        s.chi_imag_error.push_back(chi.imag_error[j] * chi_scale);
        s.chi_raw.push_back(chi.imag_part[j] * chi_fixed);
        s.chi_raw_error.push_back(chi.imag_error[j] * chi_fixed);
    }
}

struct Measurements {
    std::vector<Ensemble> ensembles;
    std::vector<Scaled> scaled;
};

// Each g in turn: the stationary record, then the response from gravity steps dg/g = +-0.2
// (averaged: no first-order term), from the same equilibrated state. Adds their events.
Measurements measure_gravities(const std::vector<double>& gravities, const Sizes& sizes,
                               const CaseOptions& options, double& events) {
    Measurements out;
    for (const double g : gravities) {
        const Scene scene = gravity_scene(g, options.seed);
        const double c_over_g_nominal = nominal_c_over_g(g);
        const std::string label = "g = " + std::to_string(g);
        const EngineState start = equilibrate(scene, 40.0 * c_over_g_nominal);
        const StationaryMeasurement m =
            measure_stationary(scene, start, sizes.realizations, 10.0 * c_over_g_nominal, 1024,
                               sizes.segments, options, label);
        events += m.events;
        out.ensembles.push_back(ensemble_of(g, scene.particles, m));
        Scaled s = scaled_stationary(g, scene.particles, m);
        const analysis::FrequencyGrid grid = response_grid(m, c_over_g_nominal);
        const ResponseMeasurement response = measure_response(
            scene, start, 0.2, sizes.response_realizations, 10.0 * c_over_g_nominal,
            12.0 * c_over_g_nominal, 8.0 * c_over_g_nominal, grid, m.height.mean, options, label);
        events += response.events;
        add_scaled_response(s, grid, response, scene.particles);
        out.scaled.push_back(std::move(s));
    }
    return out;
}

// The table of S_hat for every g on the middle g's bins, and the z-scores of the outer g
// against the middle one: the collapse, and the two power checks.
struct SpectrumComparison {
    Table table;
    std::vector<double> collapse, unscaled, stretched;
};

// The power check's frequencies mapped with (c/g)^2 instead of c/g (made equal at the middle
// g): each g's omega_hat stretched by its (c/g) / (c/g)_middle, 2 or 1/2.
std::vector<std::vector<double>> stretched_frequencies(const std::vector<Scaled>& scaled) {
    const Scaled& reference = scaled[1];
    std::vector<std::vector<double>> stretched;
    for (const Scaled& s : scaled) {
        stretched.push_back(s.omega_hat);
        for (double& x : stretched.back())
            x *= (s.c / s.gravity) / (reference.c / reference.gravity);
    }
    return stretched;
}

Table spectrum_table(const std::vector<Scaled>& scaled) {
    Table table{
        "scaled_spectra", {"omega_hat"}, {}, "S_hat(omega_hat) for each g (the paper's Eq. scps)"};
    for (const Scaled& s : scaled) {
        table.columns.push_back("S_hat_g" + std::to_string(s.gravity));
        table.columns.push_back("S_hat_g" + std::to_string(s.gravity) + "_error");
    }
    return table;
}

// The z-scores of the outer g at the middle g's bin k, each the other spectrum interpolated
// onto it.
void add_spectrum_z_scores(SpectrumComparison& out, const std::vector<Scaled>& scaled,
                           const std::vector<std::vector<double>>& stretched, std::size_t k) {
    const Scaled& reference = scaled[1];
    const double w = reference.omega_hat[k];
    for (const std::size_t other : {0u, 2u}) {
        const Scaled& s = scaled[other];
        if (!covers(s.omega_hat, w)) continue;
        const double a = interpolate(s.omega_hat, s.s_hat, w),
                     ea = interpolate(s.omega_hat, s.s_hat_error, w);
        out.collapse.push_back((a - reference.s_hat[k]) / std::hypot(ea, reference.s_hat_error[k]));
        const double b = interpolate(s.omega_hat, s.s_raw, w),
                     eb = interpolate(s.omega_hat, s.s_raw_error, w);
        // Unscaled: S on the same omega_hat bins but normalised with the g = 0.01 scales.
        out.unscaled.push_back((b - reference.s_raw[k]) / std::hypot(eb, reference.s_raw_error[k]));
        if (!covers(stretched[other], w)) continue;
        const double d = interpolate(stretched[other], s.s_hat, w),
                     ed = interpolate(stretched[other], s.s_hat_error, w);
        out.stretched.push_back((d - reference.s_hat[k]) /
                                std::hypot(ed, reference.s_hat_error[k]));
    }
}

// Compare every g with the middle one on omega_hat bins (every second Hann bin: nearly
// independent) in [0.4, 8], interpolating the other spectrum onto the middle one's bins.
SpectrumComparison compare_spectra(const std::vector<Scaled>& scaled) {
    const Scaled& reference = scaled[1];
    const std::vector<std::vector<double>> stretched = stretched_frequencies(scaled);
    SpectrumComparison out{spectrum_table(scaled), {}, {}, {}};
    for (std::size_t k = 0; k < reference.omega_hat.size(); ++k) {
        const double w = reference.omega_hat[k];
        // Cut by the nominal c/g = 2^1/2/g: omega_hat = 12 falls next to a bin, and the measured
        // c would make the table's length depend on the trajectory.
        if (w * std::sqrt(2.0) / reference.c > 12.0) break;
        std::vector<double> row{w};
        for (const Scaled& s : scaled) {
            row.push_back(interpolate(s.omega_hat, s.s_hat, w));
            row.push_back(interpolate(s.omega_hat, s.s_hat_error, w));
        }
        out.table.rows.push_back(row);
        if (w < 0.4 || w > 8.0 || k % 2) continue;
        add_spectrum_z_scores(out, scaled, stretched, k);
    }
    return out;
}

// The table of chi_hat', chi_hat'' for every g on the middle g's bins, and the z-scores of the
// outer g against the middle one: the collapse, and the power check without the scaling.
struct ResponseComparison {
    Table table;
    std::vector<double> collapse, unscaled;
};

Table response_table(const std::vector<Scaled>& scaled) {
    Table table{"scaled_response",
                {"omega_hat"},
                {},
                "chi_hat', chi_hat'' (the paper's Eqs. scaledchi) per g"};
    for (const Scaled& s : scaled)
        for (const char* part : {"chi_hat_real_g", "chi_hat_imag_g"}) {
            table.columns.push_back(part + std::to_string(s.gravity));
            table.columns.push_back(part + std::to_string(s.gravity) + "_error");
        }
    return table;
}

void add_response_z_scores(ResponseComparison& out, const std::vector<Scaled>& scaled,
                           std::size_t k) {
    const Scaled& reference = scaled[1];
    const double w = reference.response_omega_hat[k];
    for (const std::size_t other : {0u, 2u}) {
        const Scaled& s = scaled[other];
        if (!covers(s.response_omega_hat, w)) continue;
        for (const auto& [value, error] : {std::pair{&Scaled::chi_real, &Scaled::chi_real_error},
                                           std::pair{&Scaled::chi_imag, &Scaled::chi_imag_error}}) {
            const double a = interpolate(s.response_omega_hat, s.*value, w);
            const double ea = interpolate(s.response_omega_hat, s.*error, w);
            out.collapse.push_back((a - (reference.*value)[k]) /
                                   std::hypot(ea, (reference.*error)[k]));
        }
        const double b = interpolate(s.response_omega_hat, s.chi_raw, w);
        const double eb = interpolate(s.response_omega_hat, s.chi_raw_error, w);
        out.unscaled.push_back((b - reference.chi_raw[k]) /
                               std::hypot(eb, reference.chi_raw_error[k]));
    }
}

// chi_hat', chi_hat'' of each g against the middle g on its bins (every third: the response
// resolution 2 pi / T_int spans ~3 bins), omega_hat in [0.4, 6].
ResponseComparison compare_responses(const std::vector<Scaled>& scaled) {
    const Scaled& reference = scaled[1];
    ResponseComparison out{response_table(scaled), {}, {}};
    for (std::size_t k = 0; k < reference.response_omega_hat.size(); ++k) {
        const double w = reference.response_omega_hat[k];
        std::vector<double> row{w};
        for (const Scaled& s : scaled) {
            row.push_back(interpolate(s.response_omega_hat, s.chi_real, w));
            row.push_back(interpolate(s.response_omega_hat, s.chi_real_error, w));
            row.push_back(interpolate(s.response_omega_hat, s.chi_imag, w));
            row.push_back(interpolate(s.response_omega_hat, s.chi_imag_error, w));
        }
        out.table.rows.push_back(row);
        if (w < 0.4 || k % 3) continue;
        add_response_z_scores(out, scaled, k);
    }
    return out;
}

// Z_bar - slope K_bar/(m g), and its error.
double height_offset(const Scaled& s, double slope) {
    return s.height.mean - slope * s.kinetic.mean / s.gravity;
}

double height_offset_error(const Scaled& s, double slope) {
    return std::hypot(s.height.error, slope * s.kinetic.error / s.gravity);
}

// The z-score of the outer g's offset against the middle g's.
double offset_z(const Scaled& s, const Scaled& reference, double slope) {
    return (height_offset(s, slope) - height_offset(reference, slope)) /
           std::hypot(height_offset_error(s, slope), height_offset_error(reference, slope));
}

// Z_bar - K_bar/(m g): the same constant for the three g (pairs with the middle g).
struct HeightComparison {
    Table table;
    std::vector<double> offset, offset_power;
};

HeightComparison compare_heights(const std::vector<Scaled>& scaled) {
    HeightComparison out{
        {"height_vs_kinetic",
         {"g", "K_bar", "K_bar_error", "Z_bar", "Z_bar_error", "Z_minus_K_over_mg"},
         {},
         "mean height [sigma] and kinetic energy per disk [k_B T0] for each g (the paper's Fig. "
         "3)"},
        {},
        {}};
    for (const Scaled& s : scaled)
        out.table.rows.push_back({s.gravity, s.kinetic.mean, s.kinetic.error, s.height.mean,
                                  s.height.error, height_offset(s, 1.0)});
    // The power check's wrong slope: 0.95 moves the pair with g = 0.005 apart by 5 disk
    // diameters, only ~8 times the error of the difference (Z_bar's at g = 0.005 is 0.3 to 0.6
    // diameters by seed), too near the threshold + 3 at some seeds; 0.9 doubles it.
    const double wrong_slope = 0.9;
    for (const std::size_t other : {0u, 2u}) {
        out.offset.push_back(offset_z(scaled[other], scaled[1], 1.0));
        out.offset_power.push_back(offset_z(scaled[other], scaled[1], wrong_slope));
    }
    return out;
}

void add_spectrum_checks(CaseResult& result, const SpectrumComparison& spectra, int dof,
                         double rate) {
    result.checks.push_back(worst_z_check("S_hat(omega_hat) collapses for g = 0.005, 0.01, 0.02",
                                          spectra.collapse, dof, rate, false));
    result.checks.push_back(worst_z_check("POWER without the (c/g)^3 K_COMz/M scaling of S",
                                          spectra.unscaled, dof, rate, true));
    result.checks.push_back(worst_z_check("POWER omega_hat = omega (c/g)^2 instead of omega c/g",
                                          spectra.stretched, dof, rate, true));
}

void add_response_checks(CaseResult& result, const ResponseComparison& responses, int dof,
                         double rate) {
    result.checks.push_back(worst_z_check("chi_hat', chi_hat''(omega_hat) collapse for the three g",
                                          responses.collapse, dof, rate, false));
    result.checks.push_back(worst_z_check("POWER without the M g^2/c^2 scaling of chi''",
                                          responses.unscaled, dof, rate, true));
}

void add_height_checks(CaseResult& result, const HeightComparison& heights, int dof, double rate) {
    result.checks.push_back(worst_z_check("Z_bar = K_bar/(m g) + const, same const for the three g",
                                          heights.offset, dof, rate, false));
    result.checks.push_back(worst_z_check("POWER Z_bar = 0.9 K_bar/(m g) + const",
                                          heights.offset_power, dof, rate, true));
}

void add_notes(CaseResult& result) {
    result.notes.emplace_back(
        "S_hat's amplitude, each outer g against g = 0.01, pooled over its omega_hat bins in "
        "[0.4, 8] (sum a/(a+b) / sum b/(a+b)); its error from a delete-one-realization jackknife "
        "of each g, which carries the correlations of a realization's bins (one record, one K "
        "and K_COMz normalising them); the bin-by-bin comparison tests the shape");
    result.notes.emplace_back(
        "r = 1, N_z = 2 (N = 200, L = 100); sample interval (c/g)/28 for every g, Hann segments "
        "of 1024 samples per realization; chi from dg/g = +-0.2 steps (200 per sign and g); the "
        "const's finite-density correction, ~N_z pi/4 sigma "
        "to first order, does not depend on g; its g dependence is of order N_z^2 m g sigma/k_B T");
}

} // namespace

CaseResult scaling_collapse_g(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;
    const Sizes sizes{full ? 160 : 24, full ? 8 : 4, full ? 800 : 200};
    const Measurements measured =
        measure_gravities({0.005, 0.01, 0.02}, sizes, options, result.events);
    const SpectrumComparison spectra = compare_spectra(measured.scaled);
    result.tables.push_back(spectra.table);
    const ResponseComparison responses = compare_responses(measured.scaled);
    result.tables.push_back(responses.table);

    // The three claims share the case's rate; S_hat's half for its shape bin by bin, half for
    // its pooled amplitudes.
    const double rate = case_false_failure_rate / 3;
    const int dof = sizes.realizations - 1;
    add_spectrum_checks(result, spectra, dof, rate / 2);
    for (const Check& check : amplitude_checks(measured.ensembles, rate / 2))
        result.checks.push_back(check);
    add_response_checks(result, responses, sizes.response_realizations - 1, rate);
    const HeightComparison heights = compare_heights(measured.scaled);
    result.tables.push_back(heights.table);
    add_height_checks(result, heights, dof, rate);
    add_notes(result);
    return result;
}

CaseInfo scaling_collapse_g_case() {
    return {"scaling_collapse_g",
            "fixed N_z, r: scaled spectra for three g collapse; Z = K/(m g) + const",
            "160 realizations x 8 segments and 800 step realizations per sign and g: ~2e10 events, "
            "~1.5 CPU hours",
            scaling_collapse_g};
}

} // namespace gfdr::verify
