#include "analysis/fdr.hpp"
#include "analysis/langevin_closed_form.hpp"
#include "outputs.hpp"
#include "run_io/tsv_table.hpp"

#include <cmath>
#include <numbers>
#include <optional>

namespace gfdr::analyze {
namespace {

using analysis::TableColumn;
using nlohmann::json;

struct ResponseFit {
    std::optional<analysis::LangevinFit> fit;
    std::vector<std::size_t> bins;
    std::size_t stride = 1;
};

// 2 pi over the (stretched) integration window.
double response_resolution(const StepReduction& s) {
    return 2.0 * std::numbers::pi / (s.lambda * s.integration_time);
}

// Every `stride`-th bin of the grid in the fits' band.
std::vector<std::size_t> bins_in_band(const Reduction& r, const StepReduction& s,
                                      std::size_t stride) {
    std::vector<std::size_t> bins;
    for (std::size_t j = 0; j < s.grid.count; j += stride) {
        const double omega = s.grid.omega(j);
        if (omega >= r.band_low && omega <= r.band_high) bins.push_back(j);
    }
    return bins;
}

// Fit points at the response's resolution within the band, thinned further when needed so that
// the samples determine their covariance well (2K ≤ (R − 3)/2, i.e. a Hartlap factor ≤ 2).
ResponseFit fit_points(const Reduction& r, const StepReduction& s) {
    ResponseFit f;
    f.stride = analysis::band_stride(s.grid.spacing, 1, response_resolution(s));
    f.bins = bins_in_band(r, s, f.stride);
    const std::size_t samples = s.fit_real.size();
    const std::size_t covariance_points = samples >= 3 ? (samples - 3) / 4 : 0;
    if (covariance_points >= 3 && f.bins.size() > covariance_points) {
        f.stride *= (f.bins.size() + covariance_points - 1) / covariance_points;
        f.bins = bins_in_band(r, s, f.stride);
    }
    return f;
}

// χ̂ fitted by generalised least squares with the covariance of chi from its samples (per run,
// or the delete-one-group replicates), or with independent points when they are too few.
ResponseFit fit_response(AnalysisOutput& out, const Reduction& r, const StepReduction& s) {
    ResponseFit f = fit_points(r, s);
    const std::size_t samples = s.fit_real.size();
    const bool correlated = samples >= 3 && (samples - 3) / 4 >= 3;
    const double chi_scale = analysis::response_scale(scale_factors(r));
    std::vector<double> w, re, im, re_err, im_err;
    std::vector<std::vector<double>> stacked(samples);
    for (const std::size_t j : f.bins) {
        w.push_back(s.grid.omega(j) * r.time_scale);
        re.push_back(s.response.real_part[j] * chi_scale);
        im.push_back(s.response.imag_part[j] * chi_scale);
        re_err.push_back(s.response.real_error[j] * chi_scale);
        im_err.push_back(s.response.imag_error[j] * chi_scale);
    }
    for (std::size_t k = 0; k < samples; ++k) {
        for (const std::size_t j : f.bins) stacked[k].push_back(s.fit_real[k][j] * chi_scale);
        for (const std::size_t j : f.bins) stacked[k].push_back(s.fit_imag[k][j] * chi_scale);
    }
    // χ̂ ∝ c^{-2} at ω̂ ∝ c: the refit with c moved by its error gives the normalisation part.
    const auto fit_with = [&](double c_factor) {
        std::vector<double> w2 = w, re2 = re, im2 = im, re_err2 = re_err, im_err2 = im_err;
        std::vector<double> covariance = analysis::covariance_of_mean(stacked);
        const double factor = 1.0 / (c_factor * c_factor);
        for (double& x : w2) x *= c_factor;
        for (auto* v : {&re2, &im2, &re_err2, &im_err2})
            for (double& x : *v) x *= factor;
        for (double& x : covariance) x *= factor * factor * s.covariance_factor;
        return correlated
                   ? analysis::fit_scaled_response_correlated(w2, re2, im2, covariance, samples)
                   : analysis::fit_scaled_response(w2, re2, re_err2, im2, im_err2);
    };
    try {
        f.fit = fit_with(1.0);
        const analysis::LangevinFit by_c = fit_with(1.0 + r.c_error / r.c);
        const NormalisationShift shift{std::abs(by_c.mu_hat - f.fit->mu_hat),
                                       std::abs(by_c.omega_hat - f.fit->omega_hat)};
        const std::string of = s.both_signs ? "the delete-one-group replicates" : "realizations";
        out.summary["fit_response"] =
            to_json(*f.fit,
                    correlated ? "generalised least squares with the covariance over " + of
                               : "weighted least squares, points treated as independent",
                    shift);
        if (!correlated)
            out.warnings.push_back("only " + std::to_string(samples) +
                                   (s.both_signs ? " groups" : " step runs") +
                                   " (< 15): the response fit treats chi' points as independent, "
                                   "so its errors are underestimated");
    } catch (const std::invalid_argument& e) {
        out.warnings.push_back(std::string("response fit skipped: ") + e.what());
        out.summary["fit_response"] = nullptr;
        f.fit.reset();
    }
    return f;
}

// chi of each sign alone: both signs' own, or the one sign's chi in its column.
std::pair<const analysis::FrequencyResponse*, const analysis::FrequencyResponse*>
per_sign(const StepReduction& s) {
    if (s.both_signs) return {&*s.plus, &*s.minus};
    if (s.delta_g > 0) return {&s.response, nullptr};
    return {nullptr, &s.response};
}

std::string response_comment(const StepReduction& s) {
    const std::string steps = std::to_string(s.realizations) +
                              (s.both_signs ? " runs per sign of the" : " runs of the") +
                              " gravity steps g -> g " + (s.both_signs ? "+- " : "+ ") +
                              format(s.both_signs ? std::fabs(s.delta_g) : s.delta_g, 6);
    if (s.both_signs)
        return "frequency response chi = chi' - i chi'' from " + steps +
               " (reduce_fdr): the scaling relation chi(w; g) = lambda^2 chi(lambda w; g, g+dg) "
               "on each sign after control variates, the two averaged; *_err from the spread "
               "over groups with the +-dg remainder bound in quadrature; chi_*_plus, "
               "chi_*_minus: each sign alone";
    return "frequency response chi = chi' - i chi'' from " + steps +
           (s.scaling ? ", mapped to dg -> 0 by the scaling relation chi(w; g) = lambda^2 "
                        "chi(lambda w; g, g+dg), lambda = " +
                            format(s.lambda, 6)
                      : ", unscaled chi(w; g, g+dg)") +
           ", one sign only: each run's chi, *_err from the spread over runs";
}

std::string response_table(const Reduction& r, const StepReduction& s, const ResponseFit& f) {
    const double chi_scale = analysis::response_scale(scale_factors(r));
    const analysis::FrequencyResponse& chi = s.response;
    std::vector<double> used(s.grid.count, 0.0), nan(s.grid.count, kNaN);
    for (const std::size_t j : f.bins) used[j] = 1.0;
    const auto [plus, minus] = per_sign(s);
    std::vector<TableColumn> cols{{"omega[1/tau]", chi.angular_frequency},
                                  {"chi_re[tau^2/m]", chi.real_part},
                                  {"chi_re_err[tau^2/m]", chi.real_error},
                                  {"chi_im[tau^2/m]", chi.imag_part},
                                  {"chi_im_err[tau^2/m]", chi.imag_error},
                                  {"omega_hat[1]", {}},
                                  {"chi_hat_re[1]", {}},
                                  {"chi_hat_re_err[1]", {}},
                                  {"chi_hat_im[1]", {}},
                                  {"chi_hat_im_err[1]", {}},
                                  {"chi_hat_re_fit[1]", {}},
                                  {"chi_hat_im_fit[1]", {}},
                                  {"used_in_fit[1]", used},
                                  {"chi_re_plus[tau^2/m]", plus ? plus->real_part : nan},
                                  {"chi_im_plus[tau^2/m]", plus ? plus->imag_part : nan},
                                  {"chi_re_minus[tau^2/m]", minus ? minus->real_part : nan},
                                  {"chi_im_minus[tau^2/m]", minus ? minus->imag_part : nan}};
    for (std::size_t j = 0; j < s.grid.count; ++j) {
        const double wh = s.grid.omega(j) * r.time_scale;
        cols[5].values.push_back(wh);
        cols[6].values.push_back(chi.real_part[j] * chi_scale);
        cols[7].values.push_back(chi.real_error[j] * chi_scale);
        cols[8].values.push_back(chi.imag_part[j] * chi_scale);
        cols[9].values.push_back(chi.imag_error[j] * chi_scale);
        const auto& fit = f.fit;
        cols[10].values.push_back(
            fit ? analysis::scaled_response_real(fit->mu_hat, fit->omega_hat, wh) : kNaN);
        cols[11].values.push_back(
            fit ? analysis::scaled_response_imag(fit->mu_hat, fit->omega_hat, wh) : kNaN);
    }
    const std::vector<std::string> comments{
        response_comment(s),
        "integration over T_int = " + format(s.integration_time, 6) +
            " tau after the step (tapered over its last third with both signs), Z_inf from the "
            "remaining " +
            std::to_string(s.post_samples - s.integration_samples) + " samples",
        "chi_hat = chi M g^2/c^2 at omega_hat = w c/g; *_fit: Eqs. (scaledchireal), "
        "(scaledchiimag) at the fitted mu_hat, Omega_hat"};
    return analysis::format_tsv_table(comments, cols);
}

std::string relaxation_table(const StepReduction& s) {
    const analysis::MeanRelaxation& u = s.relaxation;
    std::vector<TableColumn> cols{{"t_since_step[tau]", u.time},
                                  {"mean_Z_minus_Z_inf[sigma]", u.mean},
                                  {"mean_Z_minus_Z_inf_err[sigma]", u.standard_error}};
    if (s.relaxation_minus) {
        std::vector<double> mean = s.relaxation_minus->mean;
        std::vector<double> error = s.relaxation_minus->standard_error;
        mean.resize(u.time.size(), kNaN);
        error.resize(u.time.size(), kNaN);
        cols.push_back({"mean_Z_minus_Z_inf_minus_dg[sigma]", std::move(mean)});
        cols.push_back({"mean_Z_minus_Z_inf_minus_dg_err[sigma]", std::move(error)});
    }
    const std::vector<std::string> comments{
        s.both_signs
            ? "mean relaxation <Z>_t - Z_inf after the +dg step (mean_Z_minus_Z_inf) and the -dg "
              "step (*_minus_dg), after control variates, errors over groups (reduce_response)"
            : "ensemble-mean relaxation <Z>_t - Z_inf after the gravity step (Z_inf from each "
              "run's tail), errors over runs",
        "chi(t; g, g+dg) = -(d/dt of this)/(M dg)"};
    return analysis::format_tsv_table(comments, cols);
}

json response_summary(const Reduction& r, const StepReduction& s, const ResponseFit& f) {
    return {{"estimator", s.estimator},
            {"signs", s.both_signs ? json::array({"+dg", "-dg"})
                                   : json::array({s.delta_g > 0 ? "+dg" : "-dg"})},
            {"gravity_step_delta", s.delta_g},
            {"relative_step", s.delta_g / r.series.scene.gravity},
            {"scaling_relation_applied", s.scaling},
            {"lambda", s.both_signs ? 1.0 + s.relative_step : s.lambda},
            {"realizations", s.realizations},
            {"groups", s.both_signs ? json(r.groups) : json(nullptr)},
            {"control_variates", s.both_signs},
            {"remainder_bound_in_errors", s.both_signs},
            {"integration_time", s.integration_time},
            {"integration_samples", s.integration_samples},
            {"tail_samples", s.post_samples - s.integration_samples},
            {"resolution", response_resolution(s)},
            {"max_omega_dt", s.grid.omega(s.grid.count - 1) *
                                 (s.both_signs ? 1.0 + s.relative_step : s.lambda) *
                                 r.series.scene.sample_interval},
            {"fit_stride_bins", f.stride}};
}

} // namespace

void add_response_outputs(AnalysisOutput& out, const Reduction& r) {
    if (!r.step) {
        out.summary["response"] = nullptr;
        out.summary["fit_response"] = nullptr;
        return;
    }
    const StepReduction& s = *r.step;
    const ResponseFit f = fit_response(out, r, s);
    out.files.emplace_back("response.tsv", response_table(r, s, f));
    out.files.emplace_back("response_time.tsv", relaxation_table(s));
    out.summary["response"] = response_summary(r, s, f);
}

} // namespace gfdr::analyze
