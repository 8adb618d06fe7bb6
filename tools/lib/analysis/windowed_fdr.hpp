// The FDR seen through the step-response estimator's window. The estimator integrates the mean
// relaxation u(t) = <Z>_t − Z_∞ over a finite window W with a cos² taper over its last third
// (verification's taper_window), so what it measures is not χ''(ω) but χ'' smoothed by that
// window. Where the response has a sharp peak (r = 1 at paper scale: quality factor ~6, decay
// ~ the window) the smoothing is larger than the errors, and ω S/(2 T) at the spectrum's finer
// resolution cannot be compared with it bin by bin.
//
// In equilibrium the FDR in time reads χ(t) = −C'(t)/T for t > 0, C(t) = <δZ(0) δZ(t)>, so a
// step Δg relaxes as u(t) = M Δg (C(t) − C(∞))/T, and the estimator, given that u, returns
//   χ''_W(ω) = (ω/T) ∫_0^W w(t/W) (C(t) − C_W) cos(ωt) dt,
// C_W the mean of C over the tail window [W, W + tail] (the estimator's Z_∞). This is the FDR's
// prediction for the measured χ'', at any resolution: the comparison it allows is exact.
// Through the scaling relation (χ(ω; g) = λ² χ(λω; g, g+Δg), λ = 1 + Δg/g) the stepped
// system's window W_s becomes W = λ W_s in the unperturbed system's time.
#pragma once

#include "step_response.hpp"

#include <span>
#include <vector>

namespace gfdr::analysis {

// The taper of the response window at x = t/W: 1 up to 2/3, then cos²(π/2 (x − 2/3)/(1/3)), 0
// from 1 on (the continuous form of verification's taper_window).
double response_window_taper(double x);

// <δZ(0) δZ(kΔ)> for k < lags, δZ = Z − mean, averaged over the records (each record's lag-k
// sum divided by its n − k pairs, then the records' mean). Records need ≥ lags samples.
std::vector<double> mean_autocovariance(const std::vector<std::vector<double>>& records,
                                        double mean, std::size_t lags);

// χ''_W(ω) above on `grid`, from C(kΔ) (k = 0, 1, ...: it must reach W + tail) and T; the
// samples kΔ < W are integrated and W <= kΔ < W + tail averaged, as the estimator does with
// integration_samples = W/Δ and a record of (W + tail)/Δ samples.
// The piecewise-linear integral and the (1 + θ²/12) bias correction are the estimator's own
// (step_response_spectrum), so for W a whole number of samples it is its result for that u.
std::vector<double> windowed_fdr_prediction(std::span<const double> autocovariance,
                                            double sample_interval, double temperature,
                                            double window, double tail, const FrequencyGrid& grid);

} // namespace gfdr::analysis
