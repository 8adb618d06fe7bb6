#include "figures.hpp"

#include "analysis/fdr.hpp"
#include "analysis/langevin_closed_form.hpp"
#include "analysis/langevin_fit.hpp"
#include "analysis/scaling.hpp"
#include "analysis/statistics.hpp"
#include "analysis/velocity_distribution.hpp"
#include "analysis/windowed_fdr.hpp"
#include "measure/fdr_measurement.hpp"
#include "measure/fdr_reduction.hpp"
#include "measure/fdr_sum_rule.hpp"
#include "measure/fdr_time_domain.hpp"
#include "realization_file.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

namespace gfdr::reproduce {
namespace {

using nlohmann::json;
using verify::MeanError;
using verify::Realization;

constexpr double paper_mu_hat = 0.50, paper_omega_hat = 1.7;
// Half a unit of the last digit the paper quotes: its numbers are known no better than this.
constexpr double paper_mu_hat_digits = 0.005, paper_omega_hat_digits = 0.05;
constexpr double paper_power_law_digits = 0.005; // 1.04 Lambda^-1.48
// The paper's main results cover r = 0.99 - 0.999 at g = 1e-3: 1.98 <= Lambda < 6.25 (Sec. IV).
constexpr double paper_main_lambda_low = 1.98, paper_main_lambda_high = 6.26;
constexpr double agree_z = 3.0;  // |ours - paper| / error below this: agree
constexpr double agree_p = 1e-3; // a chi^2 p-value above this: consistent
constexpr double lambda_density_inversion =
    1.06569; // Lambda_c of Bromberg et al. (paper, Sec. IV A)

using verify::WindowedPrediction;
using verify::WindowedPredictions;

struct SceneData {
    SceneNeeds needs;
    BaseState base;
    Scene scene; // stationary scene with the campaign's sample interval
    std::map<std::string, std::vector<Realization>> runs; // by kind, "rung" for the master's
    // Long-time averages over the rungs of the master trajectory (blocks of ladder_spacing c/g).
    MeanError block_kinetic, block_com_kinetic, block_height;
    // From the stationary realizations (if the figures need them).
    verify::StationaryMeasurement stationary;
    double c = 0.0;        // thermal velocity
    MeanError com_kinetic; // K_COMz = T_eff / 2
    bool ensembles_loaded = false;
    // The FDR's chi'' through each step ensemble's window (by kind prefix), computed once.
    std::map<std::string, std::optional<WindowedPredictions>> predictions;
};

class Campaign {
  public:
    explicit Campaign(const CampaignOptions& options)
        : options_(options), sizes_(sizes_for(options.scale)) {
        for (const SceneNeeds& n : campaign_needs(options.scale, options.figures))
            needs_[n.name] = n;
    }
    const ScaleSizes& sizes() const { return sizes_; }
    const CampaignOptions& options() const { return options_; }

    // The scene's master trajectory only (base state and rungs): what Figs. 2-4 need, so that
    // they reduce while a later figure's realizations of the same scene are still running.
    SceneData& master(double r, double g) {
        const std::string name = scene_name(r, g);
        auto it = data_.find(name);
        if (it != data_.end()) return it->second;
        SceneData d;
        d.needs = needs_.at(name);
        d.base = read_base_state(options_.out, name);
        d.scene =
            realization_scene(d.needs, sizes_, options_.seed, "stationary", d.base.time_scale);
        auto& rungs = d.runs["rung"];
        for (int j = 1; j < sizes_.groups; ++j) {
            auto rung = read_realization(realization_path(options_.out, name, "rung", j));
            if (!rung)
                throw NotComputedYet(realization_path(options_.out, name, "rung", j) + ": missing");
            rungs.push_back(std::move(*rung));
        }
        std::vector<double> k, kc, z;
        for (const Realization& rung : rungs) {
            double sk = 0, sv = 0, sz = 0;
            for (const SystemSample& sample : rung.samples) {
                sk += sample.K;
                sv += sample.Vz * sample.Vz;
                sz += sample.Z;
            }
            const double n = static_cast<double>(rung.samples.size());
            k.push_back(sk / n);
            kc.push_back(0.5 * d.scene.particles * sv / n);
            z.push_back(sz / n);
        }
        d.block_kinetic = verify::mean_error(k);
        d.block_com_kinetic = verify::mean_error(kc);
        d.block_height = verify::mean_error(z);
        return data_.emplace(name, std::move(d)).first->second;
    }
    // The master and the stationary realizations, reduced (the step ensembles load on demand:
    // runs()).
    SceneData& scene(double r, double g) {
        SceneData& d = master(r, g);
        if (d.ensembles_loaded) return d;
        if (d.needs.stationary > 0) {
            d.stationary = verify::reduce_stationary(d.scene, runs(d, "stationary"),
                                                     sizes_.segment_samples, groups());
            d.c = analysis::thermal_velocity(d.stationary.kinetic.mean);
            d.com_kinetic = {0.5 * d.stationary.temperature.mean,
                             0.5 * d.stationary.temperature.error};
        }
        d.ensembles_loaded = true;
        return d;
    }
    // The scene's realizations of `kind`, read when a figure first asks for them; throws
    // NotComputedYet if one is missing (an interim report then leaves out what needed them).
    const std::vector<Realization>& runs(SceneData& d, const std::string& kind) {
        auto found = d.runs.find(kind);
        if (found != d.runs.end()) return found->second;
        int count = 0;
        for (const auto& [k, n] : realization_counts(d.needs))
            if (k == kind) count = n;
        std::vector<Realization> list;
        for (int i = 0; i < count; ++i) {
            const std::string path = realization_path(options_.out, d.needs.name, kind, i);
            auto run = read_realization(path);
            if (!run) throw NotComputedYet(path + ": missing");
            list.push_back(std::move(*run));
        }
        return d.runs.emplace(kind, std::move(list)).first->second;
    }
    // The Fig. 11 result kept in the scene's folder (campaign.hpp), if any.
    std::optional<nlohmann::json> kept_fig11_result(double r, double g) const {
        return read_fig11_result(options_, scene_name(r, g));
    }
    std::size_t groups() const { return static_cast<std::size_t>(sizes_.groups); }
    double monolayers() const { return sizes_.particles / sizes_.width; }

  private:
    CampaignOptions options_;
    ScaleSizes sizes_;
    std::map<std::string, SceneNeeds> needs_;
    std::map<std::string, SceneData> data_;
};

json series(const std::string& label, const std::string& style, const std::vector<double>& x,
            const std::vector<double>& y, const std::vector<double>& yerr = {}) {
    json s{{"label", label}, {"style", style}, {"x", x}, {"y", y}};
    if (!yerr.empty()) s["yerr"] = yerr;
    return s;
}

json panel(const std::string& title, const std::string& xlabel, const std::string& ylabel,
           json list, const std::string& xscale = "linear", const std::string& yscale = "linear") {
    return {{"title", title},   {"xlabel", xlabel}, {"ylabel", ylabel},
            {"xscale", xscale}, {"yscale", yscale}, {"series", std::move(list)}};
}

std::string label_r(double r) {
    char text[32];
    std::snprintf(text, sizeof text, "r = %g", r);
    return text;
}

// `paper_digits`: the precision of the paper's quoted value (half a unit of its last digit),
// added in quadrature to our statistical error.
Claim z_claim(int figure, const std::string& claim, double paper, double ours, double error,
              double paper_digits = 0.0) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", paper);
    const double z = std::fabs(ours - paper) / std::hypot(error, paper_digits);
    const bool agree = z < agree_z;
    char criterion[160];
    if (paper_digits > 0.0)
        std::snprintf(criterion, sizeof criterion,
                      "|ours - paper| / error = %.2f %s %.0f (error with +-%g for the paper's "
                      "quoted digits)",
                      z, agree ? "<" : ">=", agree_z, paper_digits);
    else
        std::snprintf(criterion, sizeof criterion, "|ours - paper| / error = %.2f %s %.0f", z,
                      agree ? "<" : ">=", agree_z);
    return {figure, claim, text, ours, error, agree, criterion};
}

// A fitted parameter against the paper's, with the fit's reduced chi^2 (model adequacy).
Claim fit_claim(int figure, const std::string& claim, double paper, double ours, double error,
                double paper_digits, const analysis::LangevinFit& fit) {
    Claim c = z_claim(figure, claim, paper, ours, error, paper_digits);
    char text[64];
    std::snprintf(text, sizeof text, "; fit reduced chi2 = %.2f over %zu points",
                  fit.reduced_chi_square, fit.points);
    c.criterion += text;
    return c;
}

Claim p_claim(int figure, const std::string& claim, const analysis::ChiSquareSummary& s) {
    char criterion[128];
    const bool agree = s.p_value > agree_p;
    std::snprintf(criterion, sizeof criterion, "chi2 = %.1f over %zu points, p = %.3g %s %.0e",
                  s.chi_square, s.points, s.p_value, agree ? ">" : "<=", agree_p);
    return {figure, claim, "holds", s.p_value, 0.0, agree, criterion};
}

Claim joint_claim(int figure, const std::string& claim, const analysis::JointTest& t) {
    char criterion[160];
    const bool agree = t.p_value > agree_p;
    std::snprintf(criterion, sizeof criterion,
                  "Hotelling T2 = %.1f over %zu points from %zu groups, p = %.3g (F(%zu, %zu)) %s "
                  "%.0e",
                  t.t_square, t.points, t.groups, t.p_value, t.points, t.groups - t.points,
                  agree ? ">" : "<=", agree_p);
    return {figure, claim, "holds", t.p_value, 0.0, agree, criterion};
}

// Weighted least squares y = a + b x; returns {a, b, error a, error b}.
std::array<double, 4> line_fit(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& error) {
    double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double w = 1.0 / (error[i] * error[i]);
        s += w;
        sx += w * x[i];
        sy += w * y[i];
        sxx += w * x[i] * x[i];
        sxy += w * x[i] * y[i];
    }
    const double det = s * sxx - sx * sx;
    return {(sxx * sy - sx * sxy) / det, (s * sxy - sx * sy) / det, std::sqrt(sxx / det),
            std::sqrt(s / det)};
}

// The response grid: the spectrum's bins from its first reliable one up to omega_hat = 8.
analysis::FrequencyGrid response_grid(const SceneData& d) {
    return verify::response_grid(d.stationary.spectrum, d.c / d.scene.gravity);
}

// chi from the step ensemble whose kinds start with `prefix` ("", "large_"; "small_": Fig. 8's,
// without the scaling relation). `bound_remainder`: add the bound on what the +-dg average leaves
// to the errors (not where the remainder is removed otherwise, as by remainder_claims).
verify::ResponseMeasurement response_of(Campaign& campaign, SceneData& d,
                                        const std::string& prefix = "",
                                        bool bound_remainder = true) {
    const ScaleSizes& s = campaign.sizes();
    const bool small = prefix == "small_";
    const double step = step_of(s, prefix);
    auto m = verify::reduce_response(d.scene, step, campaign.runs(d, prefix + "plus"),
                                     campaign.runs(d, prefix + "minus"),
                                     s.integration * d.base.time_scale, response_grid(d),
                                     d.stationary.height_groups, campaign.groups(), !small);
    if (bound_remainder) verify::bound_step_remainder(m, step);
    return m;
}

FigureOutput figure1(Campaign& campaign) {
    FigureOutput f{1, {}, {}, {}};
    json panels = json::array();
    for (double r : {0.999, 0.992}) {
        SceneData& d = campaign.master(r, 1e-3);
        const Realization& last = d.runs["rung"].back();
        // The engine keeps x unwrapped between cell crossings: fold it into the periodic strip.
        std::vector<double> x;
        for (double xi : last.snapshot_x)
            x.push_back(xi - d.scene.width * std::floor(xi / d.scene.width));
        panels.push_back(panel("snapshot, " + label_r(r), "x [sigma]", "z [sigma]",
                               json::array({series("disks", "disks", x, last.snapshot_z)})));
    }
    json profiles = json::array();
    for (double r : {0.999, 0.992}) {
        SceneData& d = campaign.master(r, 1e-3);
        std::vector<double> z, phi;
        const auto& runs = d.runs["rung"];
        for (std::size_t b = 0; b < runs.front().profile.size(); ++b) {
            double sum = 0;
            for (const Realization& run : runs)
                sum += b < run.profile.size() ? run.profile[b].area_fraction : 0.0;
            z.push_back(runs.front().profile[b].z);
            phi.push_back(sum / static_cast<double>(runs.size()));
        }
        const auto peak =
            static_cast<std::size_t>(std::max_element(phi.begin(), phi.end()) - phi.begin());
        if (r == 0.999) {
            f.claims.push_back({1, "r = 0.999: one dilute peak (area fraction < 0.06)", "< 0.06",
                                phi[peak], 0.0, phi[peak] < 0.06,
                                "maximum of the time-averaged area fraction"});
            f.claims.push_back({1, "r = 0.999: profile peak near z = 350", "350", z[peak],
                                d.scene.profile_bin_width, std::fabs(z[peak] - 350.0) < 100.0,
                                "peak height within 100 sigma"});
        } else {
            f.claims.push_back(
                {1, "r = 0.992: density inversion (peak above a dilute layer at the wall)",
                 "peak/wall > 1", phi[peak] / std::max(phi.front(), 1e-12), 0.0,
                 phi[peak] > 1.5 * phi.front() && peak > 0, "peak / lowest bin > 1.5"});
        }
        profiles.push_back(series(label_r(r), "line", z, phi));
    }
    panels.push_back(panel("area-fraction profiles", "z [sigma]", "area fraction", profiles));
    f.data = {{"title", "Snapshots and area-fraction profiles (g = 1e-3)"}, {"panels", panels}};
    return f;
}

FigureOutput figure2(Campaign& campaign) {
    FigureOutput f{2, {}, {}, {}};
    std::vector<double> lambda, k, ke, kc, kce;
    for (double r : paper_restitutions()) {
        SceneData& d = campaign.master(r, 1e-3);
        lambda.push_back(lambda_of(r, campaign.monolayers()));
        k.push_back(d.block_kinetic.mean);
        ke.push_back(d.block_kinetic.error);
        kc.push_back(d.block_com_kinetic.mean);
        kce.push_back(d.block_com_kinetic.error);
    }
    // The paper does not state the range of its fit. Two: its main range (r = 0.99 - 0.999),
    // and every inverted column (Lambda > Lambda_c = 1.066, Bromberg et al.: below it K -> T0
    // as Lambda -> 0, no power law).
    std::vector<double> fit_x;
    for (double l = 0.5; l <= 7.0; l *= 1.05) fit_x.push_back(l);
    auto power_law = [&](double low, double high, const std::string& range) {
        std::vector<double> log_l, log_k, log_e;
        for (std::size_t n = 0; n < lambda.size(); ++n)
            if (lambda[n] > low && lambda[n] < high) {
                log_l.push_back(std::log(lambda[n]));
                log_k.push_back(std::log(k[n]));
                log_e.push_back(ke[n] / k[n]);
            }
        const auto fit = line_fit(log_l, log_k, log_e);
        const double a = std::exp(fit[0]), a_error = a * fit[2], b = fit[1], b_error = fit[3];
        f.claims.push_back(z_claim(2, "K_bar = a Lambda^b (" + range + "): prefactor a", 1.04, a,
                                   a_error, paper_power_law_digits));
        f.claims.push_back(z_claim(2, "K_bar = a Lambda^b (" + range + "): exponent b", -1.48, b,
                                   b_error, paper_power_law_digits));
        std::vector<double> y;
        for (double l : fit_x) y.push_back(a * std::pow(l, b));
        return y;
    };
    const auto main_fit_y = power_law(paper_main_lambda_low, paper_main_lambda_high,
                                      "the paper's main range 1.98 <= Lambda < 6.25");
    const auto wide_fit_y = power_law(lambda_density_inversion, 1e9, "Lambda > 1.066");
    // Our points against the paper's line itself, where the paper's main results lie.
    double worst_z = 0.0, worst_deviation = 0.0;
    for (std::size_t n = 0; n < lambda.size(); ++n) {
        if (lambda[n] < paper_main_lambda_low || lambda[n] > paper_main_lambda_high) continue;
        const double line = 1.04 * std::pow(lambda[n], -1.48);
        const double digits = line * std::hypot(paper_power_law_digits / 1.04,
                                                paper_power_law_digits * std::log(lambda[n]));
        const double z = (k[n] - line) / std::hypot(ke[n], digits);
        if (std::fabs(z) > std::fabs(worst_z)) {
            worst_z = z;
            worst_deviation = k[n] / line - 1.0;
        }
    }
    char worst[160];
    std::snprintf(worst, sizeof worst,
                  "largest |K_bar / line - 1| = %.3f, z = %.2f (error with the line's quoted "
                  "digits) %s %.0f",
                  std::fabs(worst_deviation), worst_z,
                  std::fabs(worst_z) < agree_z ? "<" : ">=", agree_z);
    f.claims.push_back({2, "K_bar on the paper's line 1.04 Lambda^-1.48 (1.98 <= Lambda < 6.25)",
                        "on the line", worst_deviation, 0.0, std::fabs(worst_z) < agree_z, worst});
    std::vector<double> paper_y;
    for (double l : fit_x) paper_y.push_back(1.04 * std::pow(l, -1.48));
    const auto lowest =
        static_cast<std::size_t>(std::min_element(kc.begin(), kc.end()) - kc.begin());
    f.claims.push_back(
        {2, "K_COMz has its minimum near Lambda = 2 (r = 0.999)", "2", lambda[lowest], 0.0,
         lambda[lowest] > 1.2 && lambda[lowest] < 2.9,
         "Lambda of the smallest K_COMz among the eight r lies between the neighbours of 1.98"});
    // Equipartition 2 K_COMz = K_bar breaks for Lambda > 2: at r = 0.99.
    const double ratio = 2 * kc.back() / k.back();
    const double ratio_error = ratio * std::hypot(kce.back() / kc.back(), ke.back() / k.back());
    f.claims.push_back({2, "equipartition 2 K_COMz = K_bar broken for Lambda > 2 (r = 0.99)",
                        "!= 1", ratio, ratio_error, std::fabs(ratio - 1.0) > agree_z * ratio_error,
                        "|2 K_COMz / K_bar - 1| > 3 errors"});
    f.data = {
        {"title", "K_bar and K_COMz against Lambda (g = 1e-3)"},
        {"panels", json::array({panel(
                       "", "Lambda", "energy per disk / of the COM",
                       json::array({series("K_bar", "points", lambda, k, ke),
                                    series("K_COMz", "points", lambda, kc, kce),
                                    series("fit 1.98 <= Lambda < 6.25", "line", fit_x, main_fit_y),
                                    series("fit Lambda > 1.066", "dotted", fit_x, wide_fit_y),
                                    series("paper 1.04 Lambda^-1.48", "dashed", fit_x, paper_y)}),
                       "log", "log")})}};
    return f;
}

FigureOutput figure3(Campaign& campaign) {
    FigureOutput f{3, {}, {}, {}};
    std::vector<double> k, z, ze, kfit, zfit, zfit_err;
    for (double r : fdr_restitutions()) {
        SceneData& d = campaign.master(r, 1e-3);
        k.push_back(d.block_kinetic.mean);
        z.push_back(d.block_height.mean);
        ze.push_back(std::hypot(d.block_height.error, d.block_kinetic.error / 1e-3));
        if (k.back() > 0.1) {
            kfit.push_back(k.back());
            zfit.push_back(z.back());
            zfit_err.push_back(ze.back());
        }
    }
    std::vector<double> line_x, line_y;
    if (kfit.size() >= 3) {
        const auto fit = line_fit(kfit, zfit, zfit_err);
        f.claims.push_back(
            z_claim(3, "Z_bar = K_bar/(m g) + const for K_bar > 0.1: slope", 1e3, fit[1], fit[3]));
        for (double x : k) {
            line_x.push_back(x);
            line_y.push_back(fit[0] + fit[1] * x);
        }
    } else {
        f.claims.push_back({3, "Z_bar = K_bar/(m g) + const for K_bar > 0.1: slope", "1000", 0, 0,
                            false, "fewer than 3 points with K_bar > 0.1: not tested"});
    }
    f.data = {
        {"title", "Z_bar against K_bar (g = 1e-3)"},
        {"panels",
         json::array({panel("", "K_bar", "Z_bar [sigma]",
                            json::array({series("simulation", "points", k, z, ze),
                                         series("fit (K_bar > 0.1)", "line", line_x, line_y)}))})}};
    return f;
}

FigureOutput figure4(Campaign& campaign) {
    FigureOutput f{4, {}, {}, {}};
    std::vector<double> g, k, ke, log_g, log_k, log_e;
    for (double gravity : fig4_gravities()) {
        SceneData& d = campaign.master(fig4_restitution, gravity);
        g.push_back(gravity);
        k.push_back(d.block_kinetic.mean);
        ke.push_back(d.block_kinetic.error);
        log_g.push_back(std::log(gravity));
        log_k.push_back(std::log(k.back()));
        log_e.push_back(ke.back() / k.back());
    }
    const auto fit = line_fit(log_g, log_k, log_e);
    // c ~ K^1/2 ~ g^(b/2): the change of c when g grows by 10%.
    const double change = std::pow(1.1, fit[1] / 2) - 1.0;
    const double change_error = std::fabs(std::pow(1.1, fit[1] / 2) * std::log(1.1) / 2 * fit[3]);
    f.claims.push_back({4, "c(g) changes by a few percent when g grows by 10%", "a few %",
                        100 * change, 100 * change_error, std::fabs(change) < 0.1,
                        "|change| < 10% (from a power-law fit of K_bar(g))"});
    f.data = {{"title", "K_bar against g (r = 0.992)"},
              {"panels", json::array({panel("", "g", "K_bar",
                                            json::array({series("simulation", "points", g, k, ke)}),
                                            "log", "log")})}};
    return f;
}

FigureOutput figure5(Campaign& campaign) {
    FigureOutput f{5, {}, {}, {}};
    json list = json::array();
    std::vector<double> c, gauss;
    for (double r : fdr_restitutions()) {
        SceneData& d = campaign.scene(r, 1e-3);
        const auto velocities = verify::concatenate_groups(
            verify::sample_series(campaign.runs(d, "stationary"), &SystemSample::Vz),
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

FigureOutput figure6(Campaign& campaign) {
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

FigureOutput figure7(Campaign& campaign) {
    FigureOutput f{7, {}, {}, {}};
    json panels = json::array();
    for (double r : {0.999, 0.992}) {
        SceneData& d = campaign.scene(r, 1e-3);
        analysis::SpectrumOptions options;
        options.sample_interval = d.scene.sample_interval;
        options.segment_length = campaign.sizes().segment_samples;
        const auto kinetic = analysis::estimate_power_spectrum(
            verify::concatenate_groups(verify::sample_series(campaign.runs(d, "stationary"),
                                                             &SystemSample::K,
                                                             1.0 / d.scene.gravity),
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

FigureOutput figure8(Campaign& campaign) {
    FigureOutput f{8, {}, {}, {}};
    SceneData& d = campaign.scene(0.992, 1e-3);
    const auto big = response_of(campaign, d);
    const auto small = response_of(campaign, d, "small_");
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

FigureOutput figure9(Campaign& campaign) {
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

// The FDR's chi'' through each step ensemble's window (fdr_reduction.hpp). None when the
// stationary records are shorter than the stretched step records (tiny test campaigns).
std::optional<WindowedPredictions> windowed_predictions(Campaign& campaign, SceneData& d,
                                                        const analysis::FrequencyGrid& grid,
                                                        const std::string& prefix) {
    const double dt = d.scene.sample_interval, step = step_of(campaign.sizes(), prefix);
    const double window = campaign.sizes().integration * d.base.time_scale;
    const double record =
        static_cast<double>(campaign.runs(d, prefix + "plus").front().samples.size()) * dt;
    try {
        return verify::windowed_predictions(
            verify::sample_series(campaign.runs(d, "stationary"), &SystemSample::Z), d.stationary,
            dt, step, window, record, grid);
    } catch (const std::invalid_argument&) {
        throw ConfigError(d.scene.source + ": the FDR prediction needs >= 2 groups of records");
    }
}

// lhs = omega S / 2 T_eff and rhs = chi'' with the band statistic over [low, high] (omega_hat);
// `matched`: the same statistic with the FDR's prediction through the response window as lhs
// (none if the stationary records are too short for it).
// `scale`: T_FDR / T_eff from the matched comparison over the same band (fdr.hpp); `per_sign`:
// the same from the +dg and the -dg estimate alone, each against the prediction for its own
// window: their spread shows what the +-dg average leaves of the scaling relation's remainder.
struct FdrPanel {
    json panel;
    analysis::ChiSquareSummary band;
    std::optional<analysis::ChiSquareSummary> matched;
    std::optional<analysis::FdrScale> scale;
    std::vector<analysis::FdrScale> per_sign; // +dg, -dg
    std::optional<analysis::JointTest> joint; // the matched comparison's bins, jointly
    verify::BinRatio ratio; // kappa(omega) = prediction / chi'' per bin (matched comparison)
    std::size_t stride = 1; // the band statistic's, between nearly independent bins
};

// "; per sign: +dg a +- e, -dg b +- e" for a claim's criterion.
std::string per_sign_text(const std::vector<analysis::FdrScale>& per_sign) {
    if (per_sign.size() != 2) return "";
    char text[96];
    std::snprintf(text, sizeof text, "; per sign: +dg %.3f +- %.3f, -dg %.3f +- %.3f",
                  per_sign[0].ratio, per_sign[0].error, per_sign[1].ratio, per_sign[1].error);
    return text;
}
// From the step ensemble of `prefix` ("" or "large_"), with or without the remainder bound in
// the errors of chi'' (response_of).
FdrPanel fdr_panel(Campaign& campaign, SceneData& d, const std::string& title, double low_hat,
                   double high_hat, const std::string& prefix = "", bool bound_remainder = true) {
    const auto m = response_of(campaign, d, prefix, bound_remainder);
    const auto grid = response_grid(d);
    const double time_scale = d.c / d.scene.gravity;
    const std::size_t stride = verify::fdr_band_stride(
        grid, d.stationary.spectrum, campaign.sizes().integration * d.base.time_scale);
    auto cached = d.predictions.find(prefix);
    if (cached == d.predictions.end())
        cached =
            d.predictions.emplace(prefix, windowed_predictions(campaign, d, grid, prefix)).first;
    const verify::FdrTemperature t = verify::fdr_temperature(
        d.stationary, m, grid, cached->second, low_hat / time_scale, high_hat / time_scale, stride);
    const auto& fdr = t.fdr;
    FdrPanel out{panel(title, "omega", "omega S / 2 T_eff, chi''",
                       json::array({series("omega S / 2 T_eff", "points", fdr.angular_frequency,
                                           fdr.lhs, fdr.lhs_error),
                                    series("chi''", "points", fdr.angular_frequency, fdr.rhs,
                                           fdr.rhs_error)})),
                 t.band,
                 t.matched_band,
                 t.scale,
                 t.per_sign,
                 t.joint,
                 t.ratio,
                 stride};
    if (!t.matched) return out;
    std::vector<double> omega_hat;
    for (const double w : t.ratio.angular_frequency) omega_hat.push_back(w * time_scale);
    out.panel["ratio"] = {{"omega_hat", omega_hat},
                          {"kappa", t.ratio.value},
                          {"kappa_error", t.ratio.error},
                          {"z", t.ratio.z}};
    if (out.joint)
        out.panel["joint_test"] = {{"t_square", out.joint->t_square},
                                   {"points", out.joint->points},
                                   {"groups", out.joint->groups},
                                   {"p_value", out.joint->p_value}};
    // T_FDR / T_eff over [low_hat, high_hat], from the +-dg average and from each sign alone.
    out.panel["t_fdr_over_t_eff"] = {
        {"ratio", out.scale->ratio},
        {"error", out.scale->error},
        {"plus", {{"ratio", out.per_sign[0].ratio}, {"error", out.per_sign[0].error}}},
        {"minus", {{"ratio", out.per_sign[1].ratio}, {"error", out.per_sign[1].error}}}};
    out.panel["t_fdr_band"] = {low_hat, high_hat};
    out.panel["series"].push_back(series("FDR through the response window", "line",
                                         t.matched->angular_frequency, t.matched->lhs,
                                         t.matched->lhs_error));
    return out;
}

FigureOutput figure10(Campaign& campaign) {
    FigureOutput f{10, {}, {}, {}};
    SceneData& d = campaign.scene(1.0, 1e-2);
    const FdrPanel p = fdr_panel(campaign, d, "r = 1, g = 1e-2", 0.0, 8.0);
    if (p.matched)
        f.claims.push_back(
            p_claim(10,
                    "r = 1: the FDR holds at every omega (omega_hat <= 8), chi'' against the FDR's "
                    "prediction through the response window",
                    *p.matched));
    if (p.scale) {
        Claim c = z_claim(10,
                          "r = 1: the FDR's temperature is T_eff: T_FDR / T_eff over "
                          "omega_hat <= 8 (window-matched, fitted over the band)",
                          1.0, p.scale->ratio, p.scale->error);
        c.criterion += per_sign_text(p.per_sign);
        f.claims.push_back(c);
    }
    f.claims.push_back(p_claim(10,
                               "r = 1: as plotted, omega S / 2 T_eff (spectrum resolution) against "
                               "chi'' (response window): holds where the window resolves the peak",
                               p.band));
    f.claims.push_back(z_claim(10, "r = 1: T_eff = 2 K_COMz = T0", 1.0,
                               d.stationary.temperature.mean, d.stationary.temperature.error));
    f.data = {{"title", "FDR at r = 1 (equilibrium)"}, {"panels", json::array({p.panel})}};
    return f;
}

// T_FDR / T_eff from the dg/g = large_step ensemble beside the relative_step one: the +-dg
// average leaves a remainder of order dg^2, so with k = (large / relative)^2 the two give the
// dg -> 0 value (k T(relative) - T(large)) / (k - 1) (Richardson), from fits without the
// remainder's bound in the errors of chi'' (the extrapolation removes the remainder itself). Its
// error adds the two in quadrature as if independent; the stationary records they share enter
// both with the same sign, so the true error is smaller.
// Returns false if an interim report found the large-step ensemble incomplete (the test is then
// left out: pending) rather than holding back the whole scene.
bool remainder_claims(Campaign& campaign, SceneData& d, FdrPanel& p, FigureOutput& f) {
    const ScaleSizes& s = campaign.sizes();
    const double r = d.needs.restitution;
    try {
        campaign.runs(d, "large_plus");
        campaign.runs(d, "large_minus");
    } catch (const NotComputedYet&) {
        if (!campaign.options().report_only) throw;
        p.panel["t_fdr_over_t_eff_large_step"] = "pending";
        return false;
    }
    const FdrPanel large = fdr_panel(campaign, d, label_r(r), 1.0, 4.0, "large_");
    const FdrPanel relative_free = fdr_panel(campaign, d, label_r(r), 1.0, 4.0, "", false);
    const FdrPanel large_free = fdr_panel(campaign, d, label_r(r), 1.0, 4.0, "large_", false);
    if (!large.scale || !relative_free.scale || !large_free.scale) return true;
    char step[48];
    std::snprintf(step, sizeof step, "dg/g = %g", s.large_step);
    Claim at_large = z_claim(11,
                             "the FDR's temperature is T_eff at " + std::string(step) +
                                 ": T_FDR / T_eff near the peak (omega_hat in [1, 4], "
                                 "window-matched), " +
                                 label_r(r),
                             1.0, large.scale->ratio, large.scale->error);
    at_large.criterion += per_sign_text(large.per_sign);
    f.claims.push_back(at_large);
    const double k = (s.large_step / s.relative_step) * (s.large_step / s.relative_step);
    const double extrapolated =
        (k * relative_free.scale->ratio - large_free.scale->ratio) / (k - 1.0);
    const double error =
        std::hypot(k * relative_free.scale->error, large_free.scale->error) / (k - 1.0);
    char name[160];
    std::snprintf(name, sizeof name,
                  "T_FDR / T_eff at dg -> 0 from dg/g = %g and %g (a remainder of order dg^2 "
                  "removed), ",
                  s.relative_step, s.large_step);
    f.claims.push_back(z_claim(11, name + label_r(r), 1.0, extrapolated, error));
    p.panel["t_fdr_over_t_eff_large_step"] = {
        {"step", s.large_step},
        {"ratio", large.scale->ratio},
        {"error", large.scale->error},
        {"plus", {{"ratio", large.per_sign[0].ratio}, {"error", large.per_sign[0].error}}},
        {"minus", {{"ratio", large.per_sign[1].ratio}, {"error", large.per_sign[1].error}}},
        {"extrapolated", {{"ratio", extrapolated}, {"error", error}}}};
    return true;
}

// The FDR without the band fit (docs/fdr_sum_rule.md): the first moments of both sides below
// omega_hat = 2, 4, 8 (the sum rule: their difference is the weight a violation moves across
// the cutoff; a claim at 4) and the FDR in time, R(t) against (C(0) - C(t)) / T_eff at lags
// every c/g up to the records' end (a joint claim, and the first lag where they part by 3
// errors). Into the panel and the claims; nothing when the records are too short (tiny).
void fdr_diagnostics(Campaign& campaign, SceneData& d, FigureOutput& f, json& panel) {
    const double r = d.needs.restitution, step = campaign.sizes().relative_step;
    const double time_scale = d.c / d.scene.gravity;
    const auto m = response_of(campaign, d, "", false);
    const verify::SumRule rule =
        verify::sum_rule(d.stationary, m, response_grid(d), time_scale,
                         static_cast<double>(d.scene.particles), step, {2.0, 4.0, 8.0});
    json rows = json::array();
    for (const verify::SumRuleRow& row : rule.rows)
        rows.push_back({{"cutoff_hat", row.cutoff_hat},
                        {"response", row.response.value / rule.value},
                        {"response_error", row.response.total_error() / rule.value},
                        {"fluctuation", row.fluctuation.value / rule.value},
                        {"fluctuation_error", row.fluctuation.error / rule.value},
                        {"difference", row.difference / rule.value},
                        {"difference_error", row.difference_error / rule.value}});
    panel["sum_rule"] = rows;
    const verify::SumRuleRow& at4 = rule.rows.at(1);
    f.claims.push_back(z_claim(11,
                               "the FDR's first moment: int omega chi'' = int omega (omega S / 2 "
                               "T_eff) below omega_hat = 4 [pi / 2M], " +
                                   label_r(r),
                               0.0, at4.difference / rule.value,
                               at4.difference_error / rule.value));
    try {
        const verify::TimeDomainReduction t =
            verify::fdr_in_time(d.scene, campaign.runs(d, "stationary"), campaign.runs(d, "plus"),
                                campaign.runs(d, "minus"), d.stationary, time_scale, step,
                                static_cast<std::size_t>(campaign.groups()), 1.0);
        const verify::TimeDomainFdr& c = t.fdr;
        panel["fdr_in_time"] = {{"lag_hat", c.lag_hat},
                                {"response", c.response},
                                {"response_error", c.response_error},
                                {"fluctuation", c.fluctuation},
                                {"fluctuation_error", c.fluctuation_error}};
        std::vector<std::size_t> lags(c.difference.size());
        for (std::size_t i = 0; i < lags.size(); ++i) lags[i] = i;
        const auto joint =
            verify::joint_time_test(c, lags, std::vector<double>(c.difference.size(), 0.0));
        if (!joint) return;
        Claim claim = joint_claim(
            11, "the FDR in time: R(t) = (C(0) - C(t)) / T_eff at every lag, " + label_r(r),
            *joint);
        const auto parting = verify::parting_lag(c, 3.0);
        char text[80];
        if (parting)
            std::snprintf(text, sizeof text, "; the two part by 3 errors from t = %.1f c/g",
                          c.lag_hat[*parting]);
        else
            std::snprintf(text, sizeof text, "; within 3 errors up to t = %.1f c/g",
                          c.lag_hat.back());
        claim.criterion += text;
        f.claims.push_back(claim);
    } catch (const std::invalid_argument&) {
        panel["fdr_in_time"] = "records too short";
    }
}

// Where kappa(omega) = prediction / chi'' departs from 1 over omega_hat in [0.5, 8]
// (ratio_departures: every stride-th bin, Bonferroni at 1e-3 in all): the bins that depart, each
// marked below or above 1.
Claim ratio_claim(Campaign& campaign, const SceneData& d, const FdrPanel& p) {
    const double time_scale = d.c / d.scene.gravity;
    const verify::RatioDepartures r = verify::ratio_departures(
        p.ratio, 0.5 / time_scale, 8.0 / time_scale, p.stride, agree_p, campaign.groups() - 1);
    std::string where;
    for (const std::size_t j : r.departed) {
        char text[48];
        std::snprintf(text, sizeof text, "%s%.2f (%s)", where.empty() ? "" : ", ",
                      p.ratio.angular_frequency[j] * time_scale,
                      p.ratio.value[j] < 1.0 ? "below 1" : "above 1");
        where += text;
    }
    char criterion[96];
    std::snprintf(criterion, sizeof criterion, "%zu of %zu bins beyond |z| = %.2f%s",
                  r.departed.size(), r.tested.size(), r.threshold, where.empty() ? "" : ": ");
    return {11,
            "kappa(omega) = prediction / chi'' = 1 at every bin (omega_hat in [0.5, 8]), " +
                label_r(d.needs.restitution),
            "1",
            static_cast<double>(r.departed.size()),
            0.0,
            r.departed.empty(),
            criterion + where};
}

// Fig. 11's result for one restitution (what the figure and the report take from its scene) and
// what it was reduced from; written to fig11_result_path only if `complete` (an interim report
// may leave out the remainder test).
struct Fig11Result {
    json result;
    bool complete = true;
};
Fig11Result fig11_result(Campaign& campaign, SceneData& d) {
    const double r = d.needs.restitution;
    FigureOutput f{11, {}, {}, {}};
    // Near the main peak: omega_hat from 1 to 4 (the peak sits near Omega_hat = 1.7).
    FdrPanel p = fdr_panel(campaign, d, label_r(r), 1.0, 4.0);
    if (p.matched)
        f.claims.push_back(p_claim(11,
                                   "FDR holds near the peak (omega_hat in [1, 4]), " + label_r(r) +
                                       ", chi'' against the FDR through the response window",
                                   *p.matched));
    if (p.joint)
        f.claims.push_back(joint_claim(11,
                                       "FDR holds near the peak (omega_hat in [1, 4]), jointly "
                                       "over the groups (every correlation between bins and "
                                       "sides; statistical errors only), " +
                                           label_r(r),
                                       *p.joint));
    const double t = d.stationary.kinetic.mean, te = d.stationary.temperature.mean;
    if (p.scale) {
        // The same fit read with the granular temperature T = K instead of T_eff: the FDR the
        // paper rejects would need T_FDR / T = 1.
        Claim c = z_claim(11,
                          "the FDR's temperature is T_eff: T_FDR / T_eff near the peak "
                          "(omega_hat in [1, 4], window-matched), " +
                              label_r(r),
                          1.0, p.scale->ratio, p.scale->error);
        char text[96];
        std::snprintf(text, sizeof text, "; with T = K instead: T_FDR / T = %.3g +- %.2g",
                      p.scale->ratio * te / t, p.scale->error * te / t);
        c.criterion += text + per_sign_text(p.per_sign);
        f.claims.push_back(c);
    }
    f.claims.push_back(p_claim(
        11, "as plotted, omega S / 2 T_eff against chi'' (omega_hat in [1, 4]), " + label_r(r),
        p.band));
    const bool complete = d.needs.large_steps == 0 || remainder_claims(campaign, d, p, f);
    const double ratio = te / t;
    const double ratio_error =
        ratio * std::hypot(d.stationary.temperature.error / te, d.stationary.kinetic.error / t);
    if (r <= 0.996)
        f.claims.push_back({11, "T_eff > 3 T for r <= 0.996, " + label_r(r), "> 3", ratio,
                            ratio_error, ratio > 3.0, "T_eff / T above 3"});
    fdr_diagnostics(campaign, d, f, p.panel);
    if (p.matched) f.claims.push_back(ratio_claim(campaign, d, p));
    json claims = json::array();
    for (const Claim& c : f.claims) claims.push_back(to_json(c));
    const json counts = fig11_counts_json(campaign.options().scale, d.needs.name);
    double events = 0.0; // of the realizations read here
    for (auto kind = counts.begin(); complete && kind != counts.end(); ++kind)
        for (int i = 0; i < kind.value().get<int>(); ++i)
            events += static_cast<double>(campaign.runs(d, kind.key()).at(i).counts_end.events);
    json result{{"scene", d.needs.name},
                {"scale", to_string(campaign.options().scale)},
                {"seed", campaign.options().seed},
                {"version", version_string()},
                {"format", fig11_result_format},
                {"realizations", counts},
                {"events", events},
                {"restitution", r},
                {"panel", p.panel},
                {"claims", claims},
                {"t_eff_over_t", {{"ratio", ratio}, {"error", ratio_error}}}};
    return {std::move(result), complete};
}

// Fig. 11 from one result per restitution (fig11_result's "restitution", "panel", "claims" and
// "t_eff_over_t"), in the order given, and the restitutions left out (`pending`).
FigureOutput fig11_from_results(const std::vector<json>& results,
                                const std::vector<double>& pending) {
    FigureOutput f{11, {}, {}, {}};
    json panels = json::array();
    std::vector<double> r_list, ratio, ratio_error;
    for (const json& result : results) {
        for (const json& c : result.at("claims")) f.claims.push_back(claim_from_json(c));
        panels.push_back(result.at("panel"));
        r_list.push_back(result.at("restitution").get<double>());
        ratio.push_back(number_or_nan(result.at("t_eff_over_t").at("ratio")));
        ratio_error.push_back(number_or_nan(result.at("t_eff_over_t").at("error")));
    }
    panels.push_back(
        panel("T_eff / T", "r", "T_eff / T",
              json::array({series("T_eff / T", "points", r_list, ratio, ratio_error)})));
    if (r_list.empty()) throw NotComputedYet("figure 11: no restitution has complete ensembles");
    f.data = {{"title", "FDR for r = 0.999 ... 0.99 (g = 1e-3)"}, {"panels", panels}};
    if (!pending.empty()) {
        std::string list;
        for (double r : pending) list += (list.empty() ? "" : ", ") + label_r(r);
        f.data["pending"] = pending;
        f.data["title"] = "FDR for r = 0.999 ... 0.99 (g = 1e-3); ensembles incomplete: " + list;
    }
    return f;
}

FigureOutput figure11(Campaign& campaign) {
    std::vector<json> results;
    std::vector<double> pending;
    json from_kept = json::array(); // restitutions taken from kept results, with their versions
    std::vector<std::pair<std::string, json>> kept_files;
    for (double r : fdr_restitutions()) {
        // From the realizations if they are all there, else from the result kept in the
        // scene's folder (the same data and claims: the file is this function's output, by the
        // build named in it).
        // An interim reduction (the remainder test pending) gives way to a complete kept one.
        std::optional<json> result;
        bool from_file = false;
        try {
            SceneData& d = campaign.scene(r, 1e-3);
            auto reduced = fig11_result(campaign, d);
            if (reduced.complete)
                kept_files.emplace_back(fig11_result_path(campaign.options().out, d.needs.name),
                                        reduced.result);
            else if (auto kept = campaign.kept_fig11_result(r, 1e-3)) {
                reduced.result = std::move(*kept);
                from_file = true;
            }
            result = std::move(reduced.result);
        } catch (const NotComputedYet&) {
            result = campaign.kept_fig11_result(r, 1e-3);
            if (!result && !campaign.options().report_only) throw;
            from_file = result.has_value();
        }
        if (from_file)
            from_kept.push_back({{"restitution", r}, {"version", result->at("version")}});
        if (!result) {
            pending.push_back(r);
            continue;
        }
        (*result)["restitution"] = r; // a kept result's is not checked by read_fig11_result
        results.push_back(std::move(*result));
    }
    FigureOutput f = fig11_from_results(results, pending);
    f.kept_files = std::move(kept_files);
    if (!from_kept.empty()) f.data["from_kept_results"] = from_kept;
    return f;
}

// Whether `claim` is about restitution `label` ("r = 0.99"): it names it after a comma, at its
// end or before the next comma (so "r = 0.99" is not read into "r = 0.999").
bool claim_names(const std::string& claim, const std::string& label) {
    const std::string token = ", " + label;
    for (auto at = claim.find(token); at != std::string::npos; at = claim.find(token, at + 1)) {
        const auto after = at + token.size();
        if (after == claim.size() || claim[after] == ',') return true;
    }
    return false;
}

// Fig. 11 split back into one result per restitution (the inverse of fig11_from_results): the
// T_eff / T panel, last, lists the restitutions in the order of the panels before it; each
// claim names its restitution.
std::vector<json> fig11_results(const FigureOutput& f) {
    const json& panels = f.data.at("panels");
    if (!panels.is_array() || panels.empty()) throw ConfigError("fig11.json: no panels");
    const json& points = panels.back().at("series").at(0);
    if (panels.size() != points.at("x").size() + 1)
        throw ConfigError("fig11.json: " + std::to_string(panels.size()) + " panels for " +
                          std::to_string(points.at("x").size()) + " restitutions");
    std::vector<json> results;
    std::vector<int> owners(f.claims.size(), 0);
    for (std::size_t i = 0; i + 1 < panels.size(); ++i) {
        const double r = points.at("x").at(i).get<double>();
        json claims = json::array();
        for (std::size_t c = 0; c < f.claims.size(); ++c)
            if (claim_names(f.claims[c].claim, label_r(r))) {
                claims.push_back(to_json(f.claims[c]));
                ++owners[c];
            }
        // fig11_result always writes the "as plotted" claim: none means they were lost.
        if (claims.empty()) throw ConfigError("fig11.json: no claim names " + label_r(r));
        results.push_back(
            {{"restitution", r},
             {"panel", panels.at(i)},
             {"claims", claims},
             {"t_eff_over_t",
              {{"ratio", points.at("y").at(i)}, {"error", points.at("yerr").at(i)}}}});
    }
    for (std::size_t c = 0; c < f.claims.size(); ++c)
        if (owners[c] != 1)
            throw ConfigError("fig11.json: the claim '" + f.claims[c].claim + "' names " +
                              std::to_string(owners[c]) + " of its restitutions, not one");
    return results;
}

} // namespace

nlohmann::json to_json(const Claim& c) {
    return {{"figure", c.figure}, {"claim", c.claim}, {"paper", c.paper},        {"ours", c.ours},
            {"error", c.error},   {"agree", c.agree}, {"criterion", c.criterion}};
}

double number_or_nan(const nlohmann::json& j) {
    return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

Claim claim_from_json(const nlohmann::json& j) {
    return {j.at("figure"),
            j.at("claim"),
            j.at("paper"),
            number_or_nan(j.at("ours")),
            number_or_nan(j.at("error")),
            j.at("agree"),
            j.at("criterion")};
}

namespace {

// The build that reduced restitution `r` of an earlier Fig. 11: the one named for it there if it
// was itself taken from a kept result or an earlier reduction, else the earlier reduction's.
std::string reducing_build(const FigureOutput& earlier, double r) {
    for (const char* key : {"from_kept_results", "from_earlier_reduction"})
        for (const json& entry : earlier.data.value(key, json::array()))
            if (entry.at("restitution").get<double>() == r)
                return entry.at("version").get<std::string>();
    return earlier.data.value("provenance", json::object()).value("version", std::string("?"));
}

// Results in the order of fdr_restitutions(), as figure11 lays them out.
void sort_by_restitution(std::vector<json>& results) {
    const auto& order = fdr_restitutions();
    auto rank = [&](const json& result) {
        return std::find(order.begin(), order.end(), result.at("restitution").get<double>()) -
               order.begin();
    };
    std::stable_sort(results.begin(), results.end(),
                     [&](const json& a, const json& b) { return rank(a) < rank(b); });
}

} // namespace

void carry_earlier_fig11(FigureOutput& reduced, const FigureOutput& earlier) {
    if (reduced.figure != 11 || earlier.figure != 11 || !reduced.data.contains("pending")) return;
    std::vector<json> results = fig11_results(reduced);
    json carried = json::array();
    std::vector<double> pending;
    try {
        const std::vector<json> earlier_results = fig11_results(earlier);
        for (const json& entry : reduced.data.at("pending")) {
            const double r = entry.get<double>();
            const auto found =
                std::find_if(earlier_results.begin(), earlier_results.end(),
                             [&](const json& e) { return e.at("restitution").get<double>() == r; });
            if (found == earlier_results.end()) {
                pending.push_back(r);
                continue;
            }
            results.push_back(*found);
            carried.push_back({{"restitution", r}, {"version", reducing_build(earlier, r)}});
        }
    } catch (const json::exception& e) {
        throw ConfigError("figures/fig11.json: not as reproduce wrote it (" +
                          std::string(e.what()) + ")");
    }
    if (carried.empty()) return;
    sort_by_restitution(results);
    FigureOutput merged = fig11_from_results(results, pending);
    // What the reduction adds besides the figure itself (figure, scale, from_kept_results).
    for (const auto& [key, value] : reduced.data.items())
        if (key != "title" && key != "panels" && key != "pending") merged.data[key] = value;
    merged.data["from_earlier_reduction"] = carried;
    merged.kept_files = std::move(reduced.kept_files);
    reduced = std::move(merged);
}

std::vector<FigureOutput> reduce_figures(const CampaignOptions& options) {
    Campaign campaign(options);
    using Reduction = FigureOutput (*)(Campaign&);
    const Reduction reductions[] = {figure1, figure2, figure3, figure4,  figure5, figure6,
                                    figure7, figure8, figure9, figure10, figure11};
    std::vector<FigureOutput> out;
    for (int figure = 1; figure <= 11; ++figure) {
        if (!wants_figure(options.figures, figure)) continue;
        FigureOutput f;
        try {
            f = reductions[figure - 1](campaign);
        } catch (const NotComputedYet& e) {
            if (!options.report_only) throw;
            if (!options.quiet)
                std::fprintf(stderr, "[reproduce] figure %d not reduced: %s\n", figure, e.what());
            continue;
        }
        f.data["figure"] = figure;
        f.data["scale"] = to_string(options.scale);
        out.push_back(std::move(f));
    }
    return out;
}

} // namespace gfdr::reproduce
