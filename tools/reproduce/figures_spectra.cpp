// Figs. 5-9: P(C), the spectrum of Z with its Langevin fits, the spectrum of delta K / m g, and
// the response chi from the step ensembles.
#include "claims.hpp"
#include "figure_families.hpp"
#include "figure_json.hpp"

#include "analysis/fdr.hpp"
#include "analysis/langevin_closed_form.hpp"
#include "analysis/langevin_fit.hpp"
#include "analysis/scaling.hpp"
#include "analysis/statistics.hpp"
#include "analysis/velocity_distribution.hpp"
#include "analysis/windowed_fdr.hpp"
#include "campaign_reader.hpp"
#include "measure/fdr_measurement.hpp"
#include "measure/fdr_reduction.hpp"
#include "measure/fdr_sum_rule.hpp"
#include "measure/fdr_time_domain.hpp"
#include "realization_file.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"
#include <algorithm>
#include <cmath>
#include <gsl/gsl_cdf.h>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

namespace gfdr::reproduce {

using nlohmann::json;

constexpr double paper_mu_hat = 0.50, paper_omega_hat = 1.7;
// Half a unit of the last digit the paper quotes: its numbers are known no better than this.
constexpr double paper_mu_hat_digits = 0.005, paper_omega_hat_digits = 0.05;

FigureOutput figure5(CampaignReader& campaign) {
    FigureOutput f{5, {}, {}, {}};
    json list = json::array();
    std::vector<double> c, gauss;
    for (double r : fdr_restitutions()) {
        SceneData& d = campaign.scene(r, 1e-3);
        const auto velocities = verify::concatenate_groups(
            verify::sample_series(campaign.runs(d, RealizationKind::stationary), &SystemSample::Vz),
            campaign.groups());
        const auto p = analysis::scaled_velocity_distribution(velocities);
        std::vector<double> centre;
        for (std::size_t b = 0; b < p.bin_low.size(); ++b)
            centre.push_back(0.5 * (p.bin_low[b] + p.bin_high[b]));
        list.push_back(series(label_r(r), "points", centre, p.density, p.density_error));
        if (gauss.empty()) {
            c = centre;
            gauss = p.gaussian_density;
        }
        f.claims.push_back(p_claim(5, "P(C) is the unit Gaussian, " + label_r(r), p.gaussian_test));
    }
    list.push_back(series("unit Gaussian", "line", c, gauss));
    f.data = {{"title", "P(C), C = V_z / (2 K_COMz / M)^1/2"},
              {"panels", json::array({panel("", "C", "P(C)", list, "linear", "log")})}};
    return f;
}

namespace {

// The bins of `spectrum` (from its first reliable one) below omega_hat_max, scaled.
struct ScaledSpectrum {
    std::vector<double> omega, power, error, omega_hat, s_hat, s_hat_error;
};

ScaledSpectrum scaled_spectrum(const SceneData& d, double omega_hat_max) {
    ScaledSpectrum out;
    const auto& s = d.stationary.spectrum;
    const analysis::ScaleFactors factors{d.c, d.scene.gravity, d.com_kinetic.mean,
                                         static_cast<double>(d.scene.particles)};
    for (std::size_t k = s.first_reliable_bin; k < s.power.size(); ++k) {
        const double omega_hat = analysis::scaled_frequency(s.angular_frequency[k], factors);
        if (omega_hat > omega_hat_max) break;
        out.omega.push_back(s.angular_frequency[k]);
        out.power.push_back(s.power[k]);
        out.error.push_back(s.standard_error[k]);
        out.omega_hat.push_back(omega_hat);
        out.s_hat.push_back(analysis::scaled_power(s.power[k], factors));
        out.s_hat_error.push_back(analysis::scaled_power(s.standard_error[k], factors));
    }
    return out;
}

std::pair<std::vector<double>, std::vector<double>>
model_curve(double (*model)(double, double, double), double mu, double omega0, double top) {
    std::vector<double> x, y;
    for (double w = 0.02; w <= top; w += 0.02) {
        x.push_back(w);
        y.push_back(model(mu, omega0, w));
    }
    return {x, y};
}

bool fits_the_paper_band(double r) {
    return r <= 0.996;
}

} // namespace

FigureOutput figure6(CampaignReader& campaign) {
    FigureOutput f{6, {}, {}, {}};
    json raw = json::array(), scaled = json::array();
    std::vector<double> fit_w, fit_s, fit_e;
    for (double r : fdr_restitutions()) {
        const ScaledSpectrum s = scaled_spectrum(campaign.scene(r, 1e-3), 8.0);
        raw.push_back(series(label_r(r), "points", s.omega, s.power, s.error));
        scaled.push_back(series(label_r(r), "points", s.omega_hat, s.s_hat, s.s_hat_error));
        if (!fits_the_paper_band(r)) continue;
        for (std::size_t k = 0; k < s.omega_hat.size(); ++k)
            if (s.omega_hat[k] >= 1.0 && s.omega_hat[k] <= 4.0) {
                fit_w.push_back(s.omega_hat[k]);
                fit_s.push_back(s.s_hat[k]);
                fit_e.push_back(s.s_hat_error[k]);
            }
    }
    const auto fit = analysis::fit_scaled_spectrum(fit_w, fit_s, fit_e);
    f.claims.push_back(
        fit_claim(6, "scaled S fit (0.99 <= r <= 0.996, omega_hat in [1, 4]): mu_hat", paper_mu_hat,
                  fit.mu_hat, fit.mu_hat_error, paper_mu_hat_digits, fit));
    f.claims.push_back(fit_claim(
        6, "scaled S fit (0.99 <= r <= 0.996, omega_hat in [1, 4]): Omega_hat", paper_omega_hat,
        fit.omega_hat, fit.omega_hat_error, paper_omega_hat_digits, fit));
    const auto [px, py] =
        model_curve(analysis::scaled_power_spectrum, paper_mu_hat, paper_omega_hat, 8.0);
    const auto [ox, oy] =
        model_curve(analysis::scaled_power_spectrum, fit.mu_hat, fit.omega_hat, 8.0);
    scaled.push_back(series("paper mu_hat = 0.50, Omega_hat = 1.7", "line", px, py));
    scaled.push_back(series("our fit", "dashed", ox, oy));
    f.data = {{"title", "Power spectrum of Z and its scaled form (g = 1e-3)"},
              {"panels", json::array({panel("S(omega)", "omega", "S(omega)", raw, "log", "log"),
                                      panel("scaled", "omega_hat = omega c/g", "S_hat", scaled,
                                            "linear", "log")})}};
    return f;
}

FigureOutput figure7(CampaignReader& campaign) {
    FigureOutput f{7, {}, {}, {}};
    json panels = json::array();
    for (double r : {0.999, 0.992}) {
        SceneData& d = campaign.scene(r, 1e-3);
        analysis::SpectrumOptions options;
        options.sample_interval = d.scene.sample_interval;
        options.segment_length = campaign.sizes().segment_samples;
        const auto kinetic = analysis::estimate_power_spectrum(
            verify::concatenate_groups(
                verify::sample_series(campaign.runs(d, RealizationKind::stationary),
                                      &SystemSample::K, 1.0 / d.scene.gravity),
                campaign.groups()),
            options);
        const ScaledSpectrum z = scaled_spectrum(d, 8.0);
        std::vector<double> w, sk, ske;
        for (std::size_t k = kinetic.first_reliable_bin;
             k < kinetic.first_reliable_bin + z.omega.size(); ++k) {
            w.push_back(kinetic.angular_frequency[k]);
            sk.push_back(kinetic.power[k]);
            ske.push_back(kinetic.standard_error[k]);
        }
        // The lowest three reliable bins: S of delta K / m g against S of delta Z.
        double diff = 0, variance = 0;
        for (std::size_t k = 0; k < 3 && k < w.size(); ++k) {
            diff += sk[k] - z.power[k];
            variance += ske[k] * ske[k] + z.error[k] * z.error[k];
        }
        const double lowest = sk[0] + sk[1] + sk[2],
                     lowest_z = z.power[0] + z.power[1] + z.power[2];
        f.claims.push_back(
            {7, "near omega = 0 the spectrum of delta K / m g matches S(omega), " + label_r(r),
             "ratio 1", lowest / lowest_z, std::sqrt(variance) / lowest_z,
             std::fabs(diff) < agree_z * std::sqrt(variance),
             "sum of the three lowest reliable bins agree within 3 errors"});
        panels.push_back(
            panel(label_r(r), "omega", "power spectrum",
                  json::array({series("S(omega) of delta Z", "points", z.omega, z.power, z.error),
                               series("of delta K / m g", "points", w, sk, ske)}),
                  "log", "log"));
    }
    f.data = {{"title", "Spectrum of delta K / m g against S(omega)"}, {"panels", panels}};
    return f;
}

namespace {

json response_series(const std::string& label, const analysis::FrequencyResponse& m, bool imaginary,
                     double scale_w, double scale_chi) {
    std::vector<double> w, y, e;
    for (std::size_t k = 0; k < m.angular_frequency.size(); ++k) {
        w.push_back(m.angular_frequency[k] * scale_w);
        y.push_back((imaginary ? m.imag_part[k] : m.real_part[k]) * scale_chi);
        e.push_back((imaginary ? m.imag_error[k] : m.real_error[k]) * scale_chi);
    }
    return series(label, "points", w, y, e);
}

} // namespace

FigureOutput figure8(CampaignReader& campaign) {
    FigureOutput f{8, {}, {}, {}};
    SceneData& d = campaign.scene(0.992, 1e-3);
    const auto big = response_of(campaign, d);
    const auto small = response_of(campaign, d, StepSize::small);
    char big_label[64], small_label[64];
    std::snprintf(big_label, sizeof big_label, "dg/g = %g, scaling relation",
                  campaign.sizes().relative_step);
    std::snprintf(small_label, sizeof small_label, "dg/g = %g, no scaling",
                  campaign.sizes().small_step);
    std::vector<double> z;
    std::vector<double> dofs;
    for (std::size_t k = 0; k < big.response.imag_part.size(); k += 2) {
        for (bool imaginary : {false, true}) {
            const double a = imaginary ? big.response.imag_part[k] : big.response.real_part[k];
            const double b = imaginary ? small.response.imag_part[k] : small.response.real_part[k];
            const double ea = imaginary ? big.response.imag_error[k] : big.response.real_error[k];
            const double eb =
                imaginary ? small.response.imag_error[k] : small.response.real_error[k];
            z.push_back((a - b) / std::hypot(ea, eb));
            dofs.push_back(static_cast<double>(campaign.groups()) - 1.0);
        }
    }
    f.claims.push_back(
        p_claim(8, "chi from dg/g = 0.1 with the scaling relation matches dg/g = 0.01 without it",
                analysis::chi_square_of_t_scores(z, dofs)));
    f.data = {
        {"title", "chi', chi'' at r = 0.992 from two step sizes"},
        {"panels",
         json::array(
             {panel("chi'", "omega", "chi'",
                    json::array({response_series(big_label, big.response, false, 1, 1),
                                 response_series(small_label, small.response, false, 1, 1)})),
              panel("chi''", "omega", "chi''",
                    json::array({response_series(big_label, big.response, true, 1, 1),
                                 response_series(small_label, small.response, true, 1, 1)}))})}};
    return f;
}

FigureOutput figure9(CampaignReader& campaign) {
    FigureOutput f{9, {}, {}, {}};
    json real = json::array(), imag = json::array();
    std::vector<double> w, re, ree, im, ime;
    for (double r : fdr_restitutions()) {
        SceneData& d = campaign.scene(r, 1e-3);
        const auto m = response_of(campaign, d);
        const analysis::ScaleFactors factors{d.c, d.scene.gravity, d.com_kinetic.mean,
                                             static_cast<double>(d.scene.particles)};
        const double sw = factors.time_scale(), sc = analysis::response_scale(factors);
        real.push_back(response_series(label_r(r), m.response, false, sw, sc));
        imag.push_back(response_series(label_r(r), m.response, true, sw, sc));
        if (!fits_the_paper_band(r)) continue;
        for (std::size_t k = 0; k < m.response.angular_frequency.size(); k += 2) {
            const double omega_hat = m.response.angular_frequency[k] * sw;
            if (omega_hat < 0.5 || omega_hat > 4.0) continue;
            w.push_back(omega_hat);
            re.push_back(m.response.real_part[k] * sc);
            ree.push_back(m.response.real_error[k] * sc);
            im.push_back(m.response.imag_part[k] * sc);
            ime.push_back(m.response.imag_error[k] * sc);
        }
    }
    const auto fit = analysis::fit_scaled_response(w, re, ree, im, ime);
    f.claims.push_back(
        fit_claim(9, "scaled chi fit (0.99 <= r <= 0.996, omega_hat in [0.5, 4]): mu_hat",
                  paper_mu_hat, fit.mu_hat, fit.mu_hat_error, paper_mu_hat_digits, fit));
    f.claims.push_back(fit_claim(
        9, "scaled chi fit (0.99 <= r <= 0.996, omega_hat in [0.5, 4]): Omega_hat", paper_omega_hat,
        fit.omega_hat, fit.omega_hat_error, paper_omega_hat_digits, fit));
    const auto [rx, ry] =
        model_curve(analysis::scaled_response_real, paper_mu_hat, paper_omega_hat, 8.0);
    real.push_back(series("paper mu_hat = 0.50, Omega_hat = 1.7", "line", rx, ry));
    const auto [ix, iy] =
        model_curve(analysis::scaled_response_imag, paper_mu_hat, paper_omega_hat, 8.0);
    imag.push_back(series("paper mu_hat = 0.50, Omega_hat = 1.7", "line", ix, iy));
    f.data = {{"title", "Scaled response chi_hat', chi_hat'' (g = 1e-3)"},
              {"panels", json::array({panel("chi_hat'", "omega_hat", "chi_hat'", real),
                                      panel("chi_hat''", "omega_hat", "chi_hat''", imag)})}};
    return f;
}

} // namespace gfdr::reproduce
