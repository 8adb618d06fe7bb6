#include "fdr.hpp"

#include "spectrum.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace gfdr::analysis {

FdrComparison compare_fdr(const SpectrumEstimate& spectrum, std::span<const double> temperatures,
                          const FrequencyResponse& response, const FrequencyGrid& grid,
                          double response_error_dof) {
    const std::size_t realizations = spectrum.per_realization.size();
    if (realizations < 2 || realizations != temperatures.size())
        throw std::invalid_argument(
            "compare_fdr: need ≥ 2 per-realization spectra, one T_eff each");
    if (response.angular_frequency.size() != grid.count)
        throw std::invalid_argument("compare_fdr: response is not on the given grid");
    if (grid.first_index + grid.count > spectrum.power.size())
        throw std::invalid_argument("compare_fdr: grid extends beyond the spectrum");
    if (std::abs(grid.spacing - spectrum.frequency_resolution()) >
        1e-9 * spectrum.frequency_resolution())
        throw std::invalid_argument("compare_fdr: grid spacing differs from spectrum resolution");

    const double r = static_cast<double>(realizations);
    double temperature_sum = 0.0;
    for (double t : temperatures) temperature_sum += t;

    FdrComparison out;
    out.effective_temperature = temperature_sum / r;
    const std::size_t n = grid.count;
    out.angular_frequency = response.angular_frequency;
    out.lhs.resize(n);
    out.lhs_error.resize(n);
    out.rhs = response.imag_part;
    out.rhs_error = response.imag_error;
    for (std::size_t j = 0; j < n; ++j) {
        const std::size_t k = grid.first_index + j;
        const double omega = spectrum.angular_frequency[k];
        double power_sum = 0.0;
        for (const auto& p : spectrum.per_realization) power_sum += p[k];
        out.lhs[j] = omega * (power_sum / r) / (2.0 * out.effective_temperature);
        // Jackknife: the ratio of means with realization i left out.
        std::vector<double> leave_one_out(realizations);
        for (std::size_t i = 0; i < realizations; ++i) {
            const double s = (power_sum - spectrum.per_realization[i][k]) / (r - 1.0);
            const double t = (temperature_sum - temperatures[i]) / (r - 1.0);
            leave_one_out[i] = omega * s / (2.0 * t);
        }
        out.lhs_error[j] = std::sqrt(jackknife_variance(leave_one_out));
    }
    score_fdr(out, r - 1.0, response_error_dof);
    return out;
}

void score_fdr(FdrComparison& fdr, double lhs_dof, double rhs_dof) {
    const std::size_t n = fdr.lhs.size();
    fdr.z_score.resize(n);
    fdr.dof.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        const double var_l = fdr.lhs_error[j] * fdr.lhs_error[j];
        const double var_r = fdr.rhs_error[j] * fdr.rhs_error[j];
        fdr.z_score[j] = (fdr.lhs[j] - fdr.rhs[j]) / std::sqrt(var_l + var_r);
        fdr.dof[j] = welch_satterthwaite_dof(var_l, lhs_dof, var_r, rhs_dof);
    }
}

std::size_t band_stride(double bin_spacing, std::size_t spectrum_stride,
                        double response_resolution) {
    if (!(bin_spacing > 0.0)) throw std::invalid_argument("band_stride: bin spacing must be > 0");
    const double ratio = response_resolution / bin_spacing;
    // 1e-9 slack: a resolution that equals the spacing up to roundoff needs no extra bin.
    std::size_t stride = static_cast<std::size_t>(std::ceil(ratio - 1e-9));
    if (stride < spectrum_stride) stride = spectrum_stride;
    return stride < 1 ? 1 : stride;
}

ChiSquareSummary fdr_band_statistic(const FdrComparison& fdr, double omega_low, double omega_high,
                                    std::size_t stride, std::vector<int>* used) {
    if (stride == 0) throw std::invalid_argument("fdr_band_statistic: stride must be ≥ 1");
    std::vector<double> z, dofs;
    if (used) used->assign(fdr.angular_frequency.size(), 0);
    std::size_t since_last = stride; // so that the first bin in the band is taken
    for (std::size_t j = 0; j < fdr.angular_frequency.size(); ++j) {
        const double omega = fdr.angular_frequency[j];
        if (omega < omega_low || omega > omega_high || !std::isfinite(fdr.z_score[j])) continue;
        if (since_last < stride) {
            ++since_last;
            continue;
        }
        since_last = 1;
        z.push_back(fdr.z_score[j]);
        dofs.push_back(fdr.dof[j]);
        if (used) (*used)[j] = 1;
    }
    return chi_square_of_t_scores(z, dofs, 0);
}

namespace {

// chi^2(kappa) = sum (l - kappa r)^2 / (s_l^2 + kappa^2 s_r^2) over the fit's bins, the errors
// fdr's, the values `lhs` and `rhs` (fdr's own, or a replicate's).
double scale_chi_square(const FdrComparison& fdr, const std::vector<std::size_t>& bins,
                        const std::vector<double>& lhs, const std::vector<double>& rhs,
                        double kappa) {
    double sum = 0.0;
    for (const std::size_t j : bins) {
        const double residual = lhs[j] - kappa * rhs[j];
        sum += residual * residual /
               (fdr.lhs_error[j] * fdr.lhs_error[j] +
                kappa * kappa * fdr.rhs_error[j] * fdr.rhs_error[j]);
    }
    return sum;
}

// The kappa of least chi^2: the global minimum on a log grid over 1e-3..1e3, then golden-section
// refinement between the grid's neighbours (chi^2 need not be convex far from the minimum).
double minimize_scale(const FdrComparison& fdr, const std::vector<std::size_t>& bins,
                      const std::vector<double>& lhs, const std::vector<double>& rhs) {
    constexpr int points = 2001;
    constexpr double low = -3.0, high = 3.0; // log10 kappa
    auto kappa_at = [&](int k) { return std::pow(10.0, low + (high - low) * k / (points - 1)); };
    int best = 0;
    double best_value = std::numeric_limits<double>::infinity();
    for (int k = 0; k < points; ++k) {
        const double value = scale_chi_square(fdr, bins, lhs, rhs, kappa_at(k));
        if (value < best_value) best_value = value, best = k;
    }
    double a = kappa_at(std::max(best - 1, 0)), b = kappa_at(std::min(best + 1, points - 1));
    const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - ratio * (b - a), d = a + ratio * (b - a);
    double fc = scale_chi_square(fdr, bins, lhs, rhs, c),
           fd = scale_chi_square(fdr, bins, lhs, rhs, d);
    for (int round = 0; round < 100 && b - a > 1e-14 * b; ++round) {
        if (fc < fd) {
            b = d, d = c, fd = fc;
            c = b - ratio * (b - a);
            fc = scale_chi_square(fdr, bins, lhs, rhs, c);
        } else {
            a = c, c = d, fc = fd;
            d = a + ratio * (b - a);
            fd = scale_chi_square(fdr, bins, lhs, rhs, d);
        }
    }
    return 0.5 * (a + b);
}

// The linearised variance of kappa, split into the left side's and the right side's parts:
// with w_j = 1 / (s_l^2 + kappa^2 s_r^2) and D = sum w r^2, var = sum w^2 r^2 (s_l^2 +
// kappa^2 s_r^2) / D^2 = 1 / D.
std::pair<double, double> scale_variance_parts(const FdrComparison& fdr,
                                               const std::vector<std::size_t>& bins, double kappa) {
    double denominator = 0.0, lhs_part = 0.0, rhs_part = 0.0;
    for (const std::size_t j : bins) {
        const double sl2 = fdr.lhs_error[j] * fdr.lhs_error[j];
        const double sr2 = kappa * kappa * fdr.rhs_error[j] * fdr.rhs_error[j];
        const double w = 1.0 / (sl2 + sr2);
        denominator += w * fdr.rhs[j] * fdr.rhs[j];
        lhs_part += w * w * fdr.rhs[j] * fdr.rhs[j] * sl2;
        rhs_part += w * w * fdr.rhs[j] * fdr.rhs[j] * sr2;
    }
    return {lhs_part / (denominator * denominator), rhs_part / (denominator * denominator)};
}

} // namespace

FdrScale fit_fdr_scale(const FdrComparison& fdr, double omega_low, double omega_high,
                       std::size_t stride) {
    std::vector<int> used;
    fdr_band_statistic(fdr, omega_low, omega_high, stride, &used);
    FdrScale fit;
    for (std::size_t j = 0; j < used.size(); ++j)
        if (used[j]) fit.bins.push_back(j);
    if (fit.bins.empty()) throw std::invalid_argument("fit_fdr_scale: no bin in the band");
    fit.ratio = minimize_scale(fdr, fit.bins, fdr.lhs, fdr.rhs);
    const auto [lhs_part, rhs_part] = scale_variance_parts(fdr, fit.bins, fit.ratio);
    fit.error = std::sqrt(lhs_part + rhs_part);
    return fit;
}

double fdr_scale_error(const FdrComparison& fdr, const FdrScale& fit,
                       const std::vector<std::vector<double>>& lhs_replicates) {
    const std::size_t groups = lhs_replicates.size();
    if (groups < 2) throw std::invalid_argument("fdr_scale_error: needs >= 2 replicates");
    std::vector<double> ratios;
    for (const auto& lhs : lhs_replicates) {
        if (lhs.size() != fdr.lhs.size())
            throw std::invalid_argument("fdr_scale_error: a replicate of the wrong length");
        ratios.push_back(minimize_scale(fdr, fit.bins, lhs, fdr.rhs));
    }
    return std::sqrt(jackknife_variance(ratios) +
                     scale_variance_parts(fdr, fit.bins, fit.ratio).second);
}

double fdr_scale_jackknife_error(const FdrComparison& fdr, const FdrScale& fit,
                                 const std::vector<std::vector<double>>& lhs_replicates,
                                 const std::vector<std::vector<double>>& rhs_replicates) {
    const std::size_t groups = lhs_replicates.size();
    if (groups < 2 || rhs_replicates.size() != groups)
        throw std::invalid_argument("fdr_scale_jackknife_error: needs as many (>= 2) replicates "
                                    "of each side");
    std::vector<double> ratios;
    for (std::size_t g = 0; g < groups; ++g) {
        if (lhs_replicates[g].size() != fdr.lhs.size() ||
            rhs_replicates[g].size() != fdr.rhs.size())
            throw std::invalid_argument(
                "fdr_scale_jackknife_error: a replicate of the wrong length");
        ratios.push_back(minimize_scale(fdr, fit.bins, lhs_replicates[g], rhs_replicates[g]));
    }
    return std::sqrt(jackknife_variance(ratios));
}

} // namespace gfdr::analysis
