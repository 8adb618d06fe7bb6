// Power spectrum of a stationary series in the paper's convention, Eq. (psdefinition):
//   S(ω) = ∫ dt e^{−iωt} <δZ(0) δZ(t)>   (two-sided, S(−ω) = S(ω)),
// estimated by averaging periodograms P_k = Δ |Σ_n w_n (x_n − x̄) e^{−iω_k nΔ}|² / Σ_n w_n²
// over non-overlapping segments of each realization and then over realizations, at
// ω_k = 2πk/(nΔ), k = 0 .. n/2. The standard error of each bin is the spread of the
// per-realization means over realizations (segments of one realization are not assumed
// independent).
//
// What the estimate converges to, and what the tests compare it with, is the exact expectation
//   E[P_k] = (Δ/Σw²) Σ_{|j|<n} C(jΔ) W_j e^{−iω_k jΔ},   W_j = Σ_m w_m w_{m+j},
// i.e. S aliased (folded at the Nyquist frequency π/Δ) and smeared by the window's kernel
// (leakage). For S ∝ ω^{−4} aliasing changes S(ω) by ≈ (ω/2ω_N)^4 relative; leakage biases the
// rectangular window by O(τ_corr/T) and the Hann window by O((τ_corr/T)²) relative, T = nΔ,
// which is why Hann is the default. Subtracting each segment's mean touches bin 0 only for the
// rectangular window and bins 0, 1 only for the periodic Hann window (its DFT vanishes beyond
// bin 1): bins from `first_reliable_bin` on are unaffected. Adjacent Hann bins are correlated
// (ρ ≈ 0.44 for white noise, 0.03 two bins apart): take every second bin for a χ² over bins.
//
// Thread safety: FFTW's planner is global, so the spectrum and step-response estimators (and
// the fits, which switch GSL's global error handler) must not run concurrently in one process.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace gfdr::analysis {

struct LangevinOscillator;

enum class SpectralWindow { rectangular, hann };
std::string_view to_string(SpectralWindow window);
// "rectangular" or "hann"; throws std::invalid_argument otherwise.
SpectralWindow parse_spectral_window(std::string_view name);

// w_n for n = 0 .. length−1; the Hann window is periodic: w_n = sin²(π n / length).
std::vector<double> window_weights(SpectralWindow window, std::size_t length);
// First bin not changed by subtracting the segment mean: 1 (rectangular), 2 (Hann).
std::size_t first_reliable_bin(SpectralWindow window);
// Stride at which bins are nearly uncorrelated: 1 (rectangular), 2 (Hann).
std::size_t independent_bin_stride(SpectralWindow window);

struct SpectrumOptions {
    double sample_interval = 1.0;   // Δ
    std::size_t segment_length = 0; // n; 0 means the whole (shortest) realization
    SpectralWindow window = SpectralWindow::hann;
    bool keep_per_realization = false;
};

struct SpectrumEstimate {
    std::vector<double> angular_frequency; // ω_k, k = 0 .. n/2
    std::vector<double> power;             // mean over realizations of S(ω_k)
    std::vector<double> standard_error;    // spread over realizations / √R
    // [realization][k]: each realization's segment-averaged periodogram (if kept).
    std::vector<std::vector<double>> per_realization;
    std::size_t first_reliable_bin = 1;
    std::size_t segment_length = 0;
    std::size_t segments_per_realization = 0;
    std::size_t realizations = 0;
    double sample_interval = 1.0;
    SpectralWindow window = SpectralWindow::hann;
    // Mean over all segments of Σ w²(x − x̄)² / Σ w²: what ∫ S dω/2π must equal (Parseval).
    double mean_windowed_variance = 0.0;
    double frequency_resolution() const;
};

// Requires ≥ 2 realizations (for an error bar) each at least one segment long; throws
// std::invalid_argument otherwise. Realizations may differ in length (extra samples beyond
// whole segments are dropped).
SpectrumEstimate estimate_power_spectrum(const std::vector<std::vector<double>>& realizations,
                                         const SpectrumOptions& options);

// One segment's periodogram of the two-sided S at bins 0 .. n/2 (mean subtracted, windowed).
std::vector<double> segment_periodogram(std::span<const double> segment, double sample_interval,
                                        SpectralWindow window);

// Σ over all n two-sided bins of S Δω/2π, from bins 0 .. n/2 (the Parseval partner of the
// windowed variance); `segment_length` = n distinguishes even and odd n.
double integrate_two_sided(std::span<const double> power_bins_0_to_half, std::size_t segment_length,
                           double sample_interval);

// Exact E[P_k] for k = 0 .. n/2 from the autocovariance C(jΔ), j = 0 .. n−1 (see top); valid
// for k ≥ first_reliable_bin(window). Computed with FFTs; the naive O(n²) twin is in the tests.
std::vector<double> expected_periodogram(std::span<const double> autocovariance,
                                         double sample_interval, SpectralWindow window);

// C(jΔ) of the Langevin oscillator for j = 0 .. length−1.
std::vector<double> langevin_autocovariance(const LangevinOscillator& oscillator,
                                            double sample_interval, std::size_t length);

} // namespace gfdr::analysis
