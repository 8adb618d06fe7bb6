// Figs. 1-4, from the scenes' master trajectories and stationary states: snapshots and area-
// fraction profiles, K_bar and K_COMz against Lambda, Z_bar against K_bar, K_bar against g.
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

constexpr double paper_power_law_digits = 0.005; // 1.04 Lambda^-1.48
// The paper's main results cover r = 0.99 - 0.999 at g = 1e-3: 1.98 <= Lambda < 6.25 (Sec. IV).
constexpr double paper_main_lambda_low = 1.98, paper_main_lambda_high = 6.26;
constexpr double lambda_density_inversion =
    1.06569; // Lambda_c of Bromberg et al. (paper, Sec. IV A)

FigureOutput figure1(CampaignReader& campaign) {
    FigureOutput f{1, {}, {}, {}};
    json panels = json::array();
    for (double r : {0.999, 0.992}) {
        SceneData& d = campaign.master(r, 1e-3);
        const Realization& last = d.runs[RealizationKind::rung].back();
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
        const auto& runs = d.runs[RealizationKind::rung];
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

FigureOutput figure2(CampaignReader& campaign) {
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
        y.reserve(fit_x.size());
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
    paper_y.reserve(fit_x.size());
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

FigureOutput figure3(CampaignReader& campaign) {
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

FigureOutput figure4(CampaignReader& campaign) {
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

} // namespace gfdr::reproduce
