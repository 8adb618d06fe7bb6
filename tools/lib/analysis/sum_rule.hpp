// The first-moment sum rule of the FDR (docs/fdr_sum_rule.md). For the response of the centre of
// mass Z to a force on it (a gravity step: F = −M Δg),
//   ∫_0^∞ ω χ''(ω) dω = (π/2) dχ/dt(0+) = π / (2M),
// because just after an impulse Newton's law gives χ(t) = t/M; and with S the two-sided spectrum
// of spectrum.hpp, ∫_0^∞ ω² S dω = π <V_z²>, so the FDR's side ω S / (2 T) has the same first
// moment identically when T = M <V_z²>. A violation of the FDR with that T can only move weight
// between frequencies. Measured over a finite band, each side's moment is the part of π / (2M)
// below the cutoff: these are the pieces that compute it.
#pragma once

#include <cstddef>
#include <span>

namespace gfdr::analysis {

// π / (2M).
double sum_rule_value(double total_mass);

// ∫_0^upper ω f(ω) dω by the trapezoid rule through (0, 0) and the nodes (ω_j, ω_j f_j) with
// ω_j <= cutoff, upper the last of them (ω ascending, > 0). An odd f vanishes at ω = 0, and ω f
// like ω² there, which the first interval's trapezoid overestimates by a third of its (small)
// area. Throws std::invalid_argument when the sizes differ, ω is not ascending and positive, or
// no node lies at or below the cutoff.
struct TruncatedMoment {
    double value = 0.0;
    double upper = 0.0;    // the integral's upper limit: the last node taken
    std::size_t nodes = 0; // how many were taken (the first `nodes` of the grid)
};
TruncatedMoment first_moment(std::span<const double> omega, std::span<const double> f,
                             double cutoff);

} // namespace gfdr::analysis
