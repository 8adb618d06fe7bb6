#include "fdr.hpp"

#include "spectrum.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gfdr::analysis {

FdrComparison compare_fdr(const SpectrumEstimate& spectrum, std::span<const double> temperatures,
                          const FrequencyResponse& response, const FrequencyGrid& grid,
                          std::size_t step_realizations) {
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
        double mean_loo = 0.0;
        for (std::size_t i = 0; i < realizations; ++i) {
            const double s = (power_sum - spectrum.per_realization[i][k]) / (r - 1.0);
            const double t = (temperature_sum - temperatures[i]) / (r - 1.0);
            leave_one_out[i] = omega * s / (2.0 * t);
            mean_loo += leave_one_out[i] / r;
        }
        double spread = 0.0;
        for (double v : leave_one_out) spread += (v - mean_loo) * (v - mean_loo);
        out.lhs_error[j] = std::sqrt((r - 1.0) / r * spread);
    }
    score_fdr(out, r - 1.0, static_cast<double>(step_realizations) - 1.0);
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

} // namespace gfdr::analysis
