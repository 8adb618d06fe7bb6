// scaling_collapse_g: at fixed N_z and r the centre-of-mass dynamics has the time scale c/g
// (c = (2K/m)^1/2) and the length scale c^2/g, so the scaled spectrum
//   S_hat(omega_hat) = S(omega_hat g/c) / [4 (c/g)^3 K_COMz/M],  omega_hat = omega c/g
// (the paper's Eq. scps) is the same for every g, up to finite-density corrections of order
// N_z m g sigma / k_B T (kept small here); and Z_bar = K_bar/(m g) + const (the paper's Fig. 3),
// with a constant that is the same for every g to the same order.
#include "column_scenes.hpp"
#include "fdr_measurement.hpp"

#include <utility>

#include <cmath>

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

struct Scaled {
    double gravity = 0.0, c = 0.0;
    std::vector<double> response_omega_hat, chi_real, chi_real_error, chi_imag, chi_imag_error,
        chi_raw, chi_raw_error;
    std::vector<double> omega_hat, s_hat, s_hat_error, s_raw, s_raw_error;
    MeanError kinetic, height, com;
};

} // namespace

CaseResult scaling_collapse_g(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;
    // r = 1 and N_z = 2: area fraction at the wall ~ N_z (pi/4) m g sigma / k_B T0 <= 0.03.
    const std::vector<double> gravities = {0.005, 0.01, 0.02};
    const int realizations = full ? 160 : 24;
    const int segments = full ? 8 : 4;
    std::vector<Scaled> scaled;
    for (const double g : gravities) {
        Scene scene = column_scene("scaling_collapse_g", 200, 100.0, g, 1.0, options.seed + 11);
        const double c_over_g_nominal = std::sqrt(2.0) / g;
        scene.sample_interval = c_over_g_nominal / 28.0; // the same grid in omega_hat for every g
        scene.profile_bin_width = 1.0;
        const EngineState start = equilibrate(scene, 40.0 * c_over_g_nominal);
        const StationaryMeasurement m =
            measure_stationary(scene, start, realizations, 10.0 * c_over_g_nominal, 1024, segments,
                               options, "g = " + std::to_string(g));
        result.events += m.events;
        Scaled s;
        s.gravity = g;
        s.kinetic = m.kinetic;
        s.height = m.height;
        s.com = m.temperature;
        s.c = std::sqrt(2.0 * m.kinetic.mean);
        const double c_over_g = s.c / g;
        const double k_com = 0.5 * m.temperature.mean; // K_COMz / M... K_COMz = M <V^2>/2; /M below
        const double normalisation = 4.0 * c_over_g * c_over_g * c_over_g * k_com / scene.particles;
        // Reference normalisation for the power check: the g = 0.01 time scale for every g.
        const double fixed = 4.0 * std::pow(std::sqrt(2.0) / 0.01, 3) * 0.5 / scene.particles;
        // The response from gravity steps dg/g = +-0.2 (averaged: no first-order term), scaled
        // as chi_hat = chi M g^2/c^2 at omega_hat = omega c/g (the paper's Eqs. scaledchi).
        analysis::FrequencyGrid grid{m.spectrum.frequency_resolution(),
                                     m.spectrum.first_reliable_bin, 0};
        while (grid.omega(grid.count) * c_over_g_nominal <= 6.0) ++grid.count;
        const ResponseMeasurement response = measure_response(
            scene, start, 0.2, full ? 800 : 200, 10.0 * c_over_g_nominal, 12.0 * c_over_g_nominal,
            8.0 * c_over_g_nominal, grid, m.height.mean, options, "g = " + std::to_string(g));
        result.events += response.events;
        const double chi_scale = scene.particles * g * g / (s.c * s.c);
        const double chi_fixed =
            scene.particles * 0.01 * 0.01 / 2.0; // g = 0.01, c^2 = 2: power check
        for (std::size_t j = 0; j < grid.count; ++j) {
            s.response_omega_hat.push_back(grid.omega(j) * c_over_g);
            s.chi_real.push_back(response.response.real_part[j] * chi_scale);
            s.chi_real_error.push_back(response.response.real_error[j] * chi_scale);
            s.chi_imag.push_back(response.response.imag_part[j] * chi_scale);
            s.chi_imag_error.push_back(response.response.imag_error[j] * chi_scale);
            s.chi_raw.push_back(response.response.imag_part[j] * chi_fixed);
            s.chi_raw_error.push_back(response.response.imag_error[j] * chi_fixed);
        }
        for (std::size_t k = m.spectrum.first_reliable_bin; k < m.spectrum.power.size(); ++k) {
            s.omega_hat.push_back(m.spectrum.angular_frequency[k] * c_over_g);
            s.s_hat.push_back(m.spectrum.power[k] / normalisation);
            s.s_hat_error.push_back(m.spectrum.standard_error[k] / normalisation);
            s.s_raw.push_back(m.spectrum.power[k] / fixed);
            s.s_raw_error.push_back(m.spectrum.standard_error[k] / fixed);
        }
        scaled.push_back(std::move(s));
    }

    // Compare every g with the middle one on omega_hat bins (every second Hann bin: nearly
    // independent) in [0.4, 8], interpolating the other spectrum onto the middle one's bins.
    const Scaled& reference = scaled[1];
    std::vector<double> z_collapse, z_unscaled;
    Table table{
        "scaled_spectra", {"omega_hat"}, {}, "S_hat(omega_hat) for each g (the paper's Eq. scps)"};
    for (const Scaled& s : scaled) {
        table.columns.push_back("S_hat_g" + std::to_string(s.gravity));
        table.columns.push_back("S_hat_g" + std::to_string(s.gravity) + "_error");
    }
    for (std::size_t k = 0; k < reference.omega_hat.size(); ++k) {
        const double w = reference.omega_hat[k];
        if (w > 12.0) break;
        std::vector<double> row{w};
        for (const Scaled& s : scaled) {
            row.push_back(interpolate(s.omega_hat, s.s_hat, w));
            row.push_back(interpolate(s.omega_hat, s.s_hat_error, w));
        }
        table.rows.push_back(row);
        if (w < 0.4 || w > 8.0 || k % 2) continue;
        for (const std::size_t other : {0u, 2u}) {
            const Scaled& s = scaled[other];
            if (!covers(s.omega_hat, w)) continue;
            const double a = interpolate(s.omega_hat, s.s_hat, w),
                         ea = interpolate(s.omega_hat, s.s_hat_error, w);
            z_collapse.push_back((a - reference.s_hat[k]) /
                                 std::hypot(ea, reference.s_hat_error[k]));
            const double b = interpolate(s.omega_hat, s.s_raw, w),
                         eb = interpolate(s.omega_hat, s.s_raw_error, w);
            // Unscaled: S on the same omega_hat bins but normalised with the g = 0.01 scales.
            z_unscaled.push_back((b - reference.s_raw[k]) /
                                 std::hypot(eb, reference.s_raw_error[k]));
        }
    }
    result.tables.push_back(table);
    // chi_hat', chi_hat'' of each g against the middle g on its bins (every third: the response
    // resolution 2 pi / T_int spans ~3 bins), omega_hat in [0.4, 6].
    std::vector<double> z_chi, z_chi_unscaled;
    Table chi_table{"scaled_response",
                    {"omega_hat"},
                    {},
                    "chi_hat', chi_hat'' (the paper's Eqs. scaledchi) per g"};
    for (const Scaled& s : scaled)
        for (const char* part : {"chi_hat_real_g", "chi_hat_imag_g"}) {
            chi_table.columns.push_back(part + std::to_string(s.gravity));
            chi_table.columns.push_back(part + std::to_string(s.gravity) + "_error");
        }
    for (std::size_t k = 0; k < reference.response_omega_hat.size(); ++k) {
        const double w = reference.response_omega_hat[k];
        std::vector<double> row{w};
        for (const Scaled& s : scaled) {
            row.push_back(interpolate(s.response_omega_hat, s.chi_real, w));
            row.push_back(interpolate(s.response_omega_hat, s.chi_real_error, w));
            row.push_back(interpolate(s.response_omega_hat, s.chi_imag, w));
            row.push_back(interpolate(s.response_omega_hat, s.chi_imag_error, w));
        }
        chi_table.rows.push_back(row);
        if (w < 0.4 || k % 3) continue;
        for (const std::size_t other : {0u, 2u}) {
            const Scaled& s = scaled[other];
            if (!covers(s.response_omega_hat, w)) continue;
            for (const auto& [value, error] :
                 {std::pair{&Scaled::chi_real, &Scaled::chi_real_error},
                  std::pair{&Scaled::chi_imag, &Scaled::chi_imag_error}}) {
                const double a = interpolate(s.response_omega_hat, s.*value, w);
                const double ea = interpolate(s.response_omega_hat, s.*error, w);
                z_chi.push_back((a - (reference.*value)[k]) /
                                std::hypot(ea, (reference.*error)[k]));
            }
            const double b = interpolate(s.response_omega_hat, s.chi_raw, w);
            const double eb = interpolate(s.response_omega_hat, s.chi_raw_error, w);
            z_chi_unscaled.push_back((b - reference.chi_raw[k]) /
                                     std::hypot(eb, reference.chi_raw_error[k]));
        }
    }
    result.tables.push_back(chi_table);

    const double rate = case_false_failure_rate / 3;
    const int dof = realizations - 1;
    result.checks.push_back(worst_z_check("S_hat(omega_hat) collapses for g = 0.005, 0.01, 0.02",
                                          z_collapse, dof, rate, false));
    result.checks.push_back(worst_z_check("POWER without the (c/g)^3 K_COMz/M scaling of S",
                                          z_unscaled, dof, rate, true));
    result.checks.push_back(worst_z_check("chi_hat', chi_hat''(omega_hat) collapse for the three g",
                                          z_chi, full ? 799 : 199, rate, false));
    result.checks.push_back(worst_z_check("POWER without the M g^2/c^2 scaling of chi''",
                                          z_chi_unscaled, full ? 799 : 199, rate, true));

    // Z_bar - K_bar/(m g): the same constant for the three g (pairs with the middle g).
    Table heights{
        "height_vs_kinetic",
        {"g", "K_bar", "K_bar_error", "Z_bar", "Z_bar_error", "Z_minus_K_over_mg"},
        {},
        "mean height [sigma] and kinetic energy per disk [k_B T0] for each g (the paper's Fig. 3)"};
    std::vector<double> z_offset, z_offset_power;
    auto offset = [](const Scaled& s, double slope) {
        return s.height.mean - slope * s.kinetic.mean / s.gravity;
    };
    auto offset_error = [](const Scaled& s, double slope) {
        return std::hypot(s.height.error, slope * s.kinetic.error / s.gravity);
    };
    for (const Scaled& s : scaled)
        heights.rows.push_back({s.gravity, s.kinetic.mean, s.kinetic.error, s.height.mean,
                                s.height.error, offset(s, 1.0)});
    for (const std::size_t other : {0u, 2u}) {
        const Scaled& s = scaled[other];
        z_offset.push_back((offset(s, 1.0) - offset(reference, 1.0)) /
                           std::hypot(offset_error(s, 1.0), offset_error(reference, 1.0)));
        z_offset_power.push_back((offset(s, 0.95) - offset(reference, 0.95)) /
                                 std::hypot(offset_error(s, 0.95), offset_error(reference, 0.95)));
    }
    result.tables.push_back(heights);
    result.checks.push_back(worst_z_check("Z_bar = K_bar/(m g) + const, same const for the three g",
                                          z_offset, dof, rate, false));
    result.checks.push_back(
        worst_z_check("POWER Z_bar = 0.95 K_bar/(m g) + const", z_offset_power, dof, rate, true));
    result.notes.push_back(
        "r = 1, N_z = 2 (N = 200, L = 100); sample interval (c/g)/28 for every g, Hann segments "
        "of 1024 samples per realization; chi from dg/g = +-0.2 steps (200 per sign and g); the "
        "const's finite-density correction, ~N_z pi/4 sigma "
        "to first order, does not depend on g; its g dependence is of order N_z^2 m g sigma/k_B T");
    return result;
}

} // namespace gfdr::verify
