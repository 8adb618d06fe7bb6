// Figs. 10-11: the FDR panels, their claims (as plotted, window-matched, T_FDR / T_eff, the
// +-dg remainder, the sum rule, the FDR in time, the ratio) and the Fig. 11 result per restitution.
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
using verify::WindowedPrediction;
using verify::WindowedPredictions;

namespace {

// The FDR's chi'' through each step ensemble's window (fdr_reduction.hpp). None when the
// stationary records are shorter than the stretched step records (tiny test campaigns).
std::optional<WindowedPredictions> windowed_predictions(CampaignReader& campaign, SceneData& d,
                                                        const analysis::FrequencyGrid& grid,
                                                        StepSize size) {
    const double dt = d.scene.sample_interval, step = step_of(campaign.sizes(), size);
    const double window = campaign.sizes().integration * d.base.time_scale;
    const double record =
        static_cast<double>(campaign.runs(d, step_kind(size, true)).front().samples.size()) * dt;
    try {
        return verify::windowed_predictions(
            verify::sample_series(campaign.runs(d, RealizationKind::stationary), &SystemSample::Z),
            d.stationary, dt, step, window, record, grid);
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

// From the step ensemble of `size` (main or large), with or without the remainder bound in the
// errors of chi'' (response_of).
FdrPanel fdr_panel(CampaignReader& campaign, SceneData& d, const std::string& title, double low_hat,
                   double high_hat, StepSize size = StepSize::main, bool bound_remainder = true) {
    const auto m = response_of(campaign, d, size, bound_remainder);
    const auto grid = response_grid(d);
    const double time_scale = d.c / d.scene.gravity;
    const std::size_t stride = verify::fdr_band_stride(
        grid, d.stationary.spectrum, campaign.sizes().integration * d.base.time_scale);
    auto cached = d.predictions.find(size);
    if (cached == d.predictions.end())
        cached = d.predictions.emplace(size, windowed_predictions(campaign, d, grid, size)).first;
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

} // namespace

FigureOutput figure10(CampaignReader& campaign) {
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

namespace {

// T_FDR / T_eff from the dg/g = large_step ensemble beside the relative_step one: the +-dg
// average leaves a remainder of order dg^2, so with k = (large / relative)^2 the two give the
// dg -> 0 value (k T(relative) - T(large)) / (k - 1) (Richardson), from fits without the
// remainder's bound in the errors of chi'' (the extrapolation removes the remainder itself). Its
// error adds the two in quadrature as if independent; the stationary records they share enter
// both with the same sign, so the true error is smaller.
// Returns false if an interim report found the large-step ensemble incomplete (the test is then
// left out: pending) rather than holding back the whole scene.
bool remainder_claims(CampaignReader& campaign, SceneData& d, FdrPanel& p, FigureOutput& f) {
    const ScaleSizes& s = campaign.sizes();
    const double r = d.needs.restitution;
    try {
        campaign.runs(d, RealizationKind::large_plus);
        campaign.runs(d, RealizationKind::large_minus);
    } catch (const NotComputedYet&) {
        if (!campaign.options().report_only) throw;
        p.panel["t_fdr_over_t_eff_large_step"] = "pending";
        return false;
    }
    const FdrPanel large = fdr_panel(campaign, d, label_r(r), 1.0, 4.0, StepSize::large);
    const FdrPanel relative_free =
        fdr_panel(campaign, d, label_r(r), 1.0, 4.0, StepSize::main, false);
    const FdrPanel large_free =
        fdr_panel(campaign, d, label_r(r), 1.0, 4.0, StepSize::large, false);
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
void fdr_diagnostics(CampaignReader& campaign, SceneData& d, FigureOutput& f, json& panel) {
    const double r = d.needs.restitution, step = campaign.sizes().relative_step;
    const double time_scale = d.c / d.scene.gravity;
    const auto m = response_of(campaign, d, StepSize::main, false);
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
        const verify::TimeDomainReduction t = verify::fdr_in_time(
            d.scene, campaign.runs(d, RealizationKind::stationary),
            campaign.runs(d, RealizationKind::plus), campaign.runs(d, RealizationKind::minus),
            d.stationary, time_scale, step, static_cast<std::size_t>(campaign.groups()), 1.0);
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
Claim ratio_claim(CampaignReader& campaign, const SceneData& d, const FdrPanel& p) {
    const double time_scale = d.c / d.scene.gravity;
    const verify::RatioDepartures r =
        verify::ratio_departures(p.ratio, 0.5 / time_scale, 8.0 / time_scale, p.stride, agree_p,
                                 static_cast<int>(campaign.groups()) - 1);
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

Fig11Result fig11_result(CampaignReader& campaign, SceneData& d) {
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
            events += static_cast<double>(
                campaign.runs(d, realization_kind(kind.key())).at(i).counts_end.events);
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

} // namespace

FigureOutput figure11(CampaignReader& campaign) {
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

} // namespace gfdr::reproduce
