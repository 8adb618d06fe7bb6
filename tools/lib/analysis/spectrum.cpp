#include "spectrum.hpp"

#include "fftw_buffer.hpp"
#include "langevin_closed_form.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace gfdr::analysis {

using detail::FftwBuffer;
using detail::FftwPlan;

std::string_view to_string(SpectralWindow window) {
    return window == SpectralWindow::hann ? "hann" : "rectangular";
}

SpectralWindow parse_spectral_window(std::string_view name) {
    if (name == "hann") return SpectralWindow::hann;
    if (name == "rectangular") return SpectralWindow::rectangular;
    throw std::invalid_argument("unknown spectral window '" + std::string(name) +
                                "' (valid: hann, rectangular)");
}

std::vector<double> window_weights(SpectralWindow window, std::size_t length) {
    std::vector<double> w(length, 1.0);
    if (window == SpectralWindow::hann)
        for (std::size_t n = 0; n < length; ++n) {
            const double s =
                std::sin(std::numbers::pi * static_cast<double>(n) / static_cast<double>(length));
            w[n] = s * s;
        }
    return w;
}

std::size_t first_reliable_bin(SpectralWindow window) {
    return window == SpectralWindow::hann ? 2 : 1;
}

std::size_t independent_bin_stride(SpectralWindow window) {
    return window == SpectralWindow::hann ? 2 : 1;
}

double SpectrumEstimate::frequency_resolution() const {
    return 2.0 * std::numbers::pi / (static_cast<double>(segment_length) * sample_interval);
}

namespace {

// A real-to-complex FFT of one length, planned once, with the window applied on input.
class WindowedPeriodogram {
  public:
    WindowedPeriodogram(std::size_t length, double sample_interval, SpectralWindow window)
        : length_(length), weights_(window_weights(window, length)), input_(length),
          output_(length / 2 + 1),
          plan_(fftw_plan_dft_r2c_1d(static_cast<int>(length), input_.data(), output_.data(),
                                     FFTW_ESTIMATE)) {
        double sum_sq = 0.0;
        for (double w : weights_) sum_sq += w * w;
        weight_square_sum_ = sum_sq;
        scale_ = sample_interval / sum_sq;
    }

    // Adds this segment's periodogram to `sum` and returns its windowed variance.
    double accumulate(std::span<const double> segment, std::vector<double>& sum) {
        double mean = 0.0;
        for (double x : segment) mean += x;
        mean /= static_cast<double>(length_);
        double windowed_variance = 0.0;
        for (std::size_t n = 0; n < length_; ++n) {
            const double y = weights_[n] * (segment[n] - mean);
            input_[n] = y;
            windowed_variance += y * y;
        }
        plan_.execute();
        for (std::size_t k = 0; k < output_.size(); ++k)
            sum[k] += scale_ * (output_[k][0] * output_[k][0] + output_[k][1] * output_[k][1]);
        return windowed_variance / weight_square_sum_;
    }

  private:
    std::size_t length_;
    std::vector<double> weights_;
    double weight_square_sum_ = 0.0;
    double scale_ = 0.0;
    FftwBuffer<double> input_;
    FftwBuffer<fftw_complex> output_;
    FftwPlan plan_;
};

} // namespace

std::vector<double> segment_periodogram(std::span<const double> segment, double sample_interval,
                                        SpectralWindow window) {
    if (segment.size() < 2)
        throw std::invalid_argument("segment_periodogram: need at least 2 samples");
    WindowedPeriodogram periodogram(segment.size(), sample_interval, window);
    std::vector<double> out(segment.size() / 2 + 1, 0.0);
    periodogram.accumulate(segment, out);
    return out;
}

SpectrumEstimate estimate_power_spectrum(const std::vector<std::vector<double>>& realizations,
                                         const SpectrumOptions& options) {
    if (realizations.size() < 2)
        throw std::invalid_argument("estimate_power_spectrum: need at least 2 realizations for an "
                                    "error bar, got " +
                                    std::to_string(realizations.size()));
    if (!(std::isfinite(options.sample_interval) && options.sample_interval > 0.0))
        throw std::invalid_argument("estimate_power_spectrum: sample interval must be > 0");
    std::size_t shortest = realizations.front().size();
    for (const auto& r : realizations) shortest = std::min(shortest, r.size());
    const std::size_t n = options.segment_length == 0 ? shortest : options.segment_length;
    if (n < 4 || n > shortest)
        throw std::invalid_argument(
            "estimate_power_spectrum: segment length " + std::to_string(n) +
            " must be in [4, shortest realization = " + std::to_string(shortest) + "]");

    SpectrumEstimate est;
    est.segment_length = n;
    est.sample_interval = options.sample_interval;
    est.window = options.window;
    est.first_reliable_bin = first_reliable_bin(options.window);
    est.realizations = realizations.size();
    const std::size_t bins = n / 2 + 1;
    est.angular_frequency.resize(bins);
    for (std::size_t k = 0; k < bins; ++k)
        est.angular_frequency[k] = static_cast<double>(k) * est.frequency_resolution();

    WindowedPeriodogram periodogram(n, options.sample_interval, options.window);
    std::vector<std::vector<double>> per_realization(realizations.size(),
                                                     std::vector<double>(bins, 0.0));
    double variance_sum = 0.0;
    std::size_t total_segments = 0;
    std::size_t min_segments = shortest / n;
    for (std::size_t r = 0; r < realizations.size(); ++r) {
        const std::size_t segments = realizations[r].size() / n;
        min_segments = std::min(min_segments, segments);
        for (std::size_t s = 0; s < segments; ++s)
            variance_sum += periodogram.accumulate(
                std::span<const double>(realizations[r]).subspan(s * n, n), per_realization[r]);
        for (double& p : per_realization[r]) p /= static_cast<double>(segments);
        total_segments += segments;
    }
    est.segments_per_realization = min_segments;
    est.mean_windowed_variance = variance_sum / static_cast<double>(total_segments);

    // Mean and standard error over realizations, bin by bin (two passes: no cancellation).
    const double count = static_cast<double>(realizations.size());
    est.power.assign(bins, 0.0);
    est.standard_error.assign(bins, 0.0);
    for (const auto& p : per_realization)
        for (std::size_t k = 0; k < bins; ++k) est.power[k] += p[k] / count;
    for (const auto& p : per_realization)
        for (std::size_t k = 0; k < bins; ++k) {
            const double d = p[k] - est.power[k];
            est.standard_error[k] += d * d;
        }
    for (double& e : est.standard_error) e = std::sqrt(e / (count - 1.0) / count);
    if (options.keep_per_realization) est.per_realization = std::move(per_realization);
    return est;
}

double integrate_two_sided(std::span<const double> power, std::size_t n, double dt) {
    if (power.size() != n / 2 + 1)
        throw std::invalid_argument("integrate_two_sided: expected n/2+1 bins");
    double sum = power[0];
    const std::size_t last_doubled = (n % 2 == 0) ? n / 2 - 1 : n / 2;
    for (std::size_t k = 1; k <= last_doubled; ++k) sum += 2.0 * power[k];
    if (n % 2 == 0) sum += power[n / 2];
    return sum / (static_cast<double>(n) * dt); // Δω/2π = 1/(nΔ)
}

std::vector<double> expected_periodogram(std::span<const double> autocovariance, double dt,
                                         SpectralWindow window) {
    const std::size_t n = autocovariance.size();
    if (n < 2) throw std::invalid_argument("expected_periodogram: need at least 2 lags");
    const std::vector<double> w = window_weights(window, n);

    // W_j = Σ_m w_m w_{m+j} by the Wiener–Khinchin route on a 2n zero-padded FFT.
    const std::size_t padded = 2 * n;
    FftwBuffer<double> real_buffer(padded);
    FftwBuffer<fftw_complex> spectrum_buffer(padded / 2 + 1);
    const FftwPlan to_spectrum(fftw_plan_dft_r2c_1d(static_cast<int>(padded), real_buffer.data(),
                                                    spectrum_buffer.data(), FFTW_ESTIMATE));
    const FftwPlan to_real(fftw_plan_dft_c2r_1d(static_cast<int>(padded), spectrum_buffer.data(),
                                                real_buffer.data(), FFTW_ESTIMATE));
    for (std::size_t i = 0; i < padded; ++i) real_buffer[i] = i < n ? w[i] : 0.0;
    to_spectrum.execute();
    for (std::size_t k = 0; k <= padded / 2; ++k) {
        const double re = spectrum_buffer[k][0], im = spectrum_buffer[k][1];
        spectrum_buffer[k][0] = re * re + im * im;
        spectrum_buffer[k][1] = 0.0;
    }
    to_real.execute();
    std::vector<double> lag_weight(n);
    for (std::size_t j = 0; j < n; ++j)
        lag_weight[j] = real_buffer[j] / static_cast<double>(padded);
    const double weight_square_sum = lag_weight[0];

    // Fold lags j and j − n onto one DFT index: E_k = (Δ/Σw²) Re Σ_j b_j e^{−2πijk/n}.
    FftwBuffer<double> folded(n);
    FftwBuffer<fftw_complex> folded_spectrum(n / 2 + 1);
    const FftwPlan fold_transform(fftw_plan_dft_r2c_1d(static_cast<int>(n), folded.data(),
                                                       folded_spectrum.data(), FFTW_ESTIMATE));
    folded[0] = autocovariance[0] * lag_weight[0];
    for (std::size_t j = 1; j < n; ++j)
        folded[j] = autocovariance[j] * lag_weight[j] + autocovariance[n - j] * lag_weight[n - j];
    fold_transform.execute();
    std::vector<double> expected(n / 2 + 1);
    for (std::size_t k = 0; k <= n / 2; ++k)
        expected[k] = dt * folded_spectrum[k][0] / weight_square_sum;
    return expected;
}

std::vector<double> langevin_autocovariance(const LangevinOscillator& oscillator, double dt,
                                            std::size_t length) {
    validate(oscillator);
    std::vector<double> c(length);
    for (std::size_t j = 0; j < length; ++j)
        c[j] = height_autocovariance(oscillator, static_cast<double>(j) * dt);
    return c;
}

} // namespace gfdr::analysis
