// Exact synthetic records of the two-bath model (two_bath_closed_form.hpp): the model is linear,
// so over one sample interval Δ the state s = (x, y_1.., ẋ, ẏ_1..) is a Gaussian AR process,
//   s_{n+1} = s_F + Φ (s_n − s_F) + L ξ_n,  Φ = e^{AΔ},  L Lᵀ = Q = C − Φ C Φᵀ,
// with s_F the equilibrium under the constant force and C the stationary covariance (Lyapunov).
// Q is the covariance of the noise accumulated over Δ whatever the force (the force only moves
// the mean), so the records are exact for any Δ: no integration error to tolerate.
#pragma once

#include "two_bath_closed_form.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gfdr::analysis {

// One interval Δ of the model under a constant force on x (row-major matrices, dimension 2n).
struct TwoBathUpdate {
    std::size_t dimension = 0;
    std::vector<double> transition;  // Φ
    std::vector<double> noise_root;  // L, L Lᵀ = Q (from Q's eigenvalues: exact if Q is singular)
    std::vector<double> equilibrium; // s_F
};
TwoBathUpdate two_bath_update(const TwoBathModel& model, double force, double sample_interval);

// A state drawn from the stationary distribution (force 0), seeded.
std::vector<double> draw_two_bath_state(const TwoBathModel& model, std::uint64_t seed);

// `samples` states from `start` (sample 0 is `start` itself), each one update after the last;
// row k is state k. Seeded GSL mt19937 + ziggurat.
std::vector<std::vector<double>> simulate_two_bath(const TwoBathUpdate& update,
                                                   const std::vector<double>& start,
                                                   std::size_t samples, std::uint64_t seed);

} // namespace gfdr::analysis
