// Hard-disk fluid equation of state and the hydrostatic (local-density) profile of a column.
//
// Z(phi) is Henderson's (reference_engine/henderson_eos.hpp); the verification cases use it
// only where phi < 0.35.
//
// Hydrostatic balance dp/dz = -n m g in the local-density approximation gives, with
// p = n k_B T Z(phi), mgz/k_B T + F(phi(z)) = const, where
//   F(phi) = ln phi + (9/8) phi/(1 - phi) - (7/8) ln(1 - phi) + Z(phi)
// (F' = (1/phi) d(phi Z)/d phi). The constant is fixed by the number of disks per unit width.
#pragma once

#include "reference_engine/henderson_eos.hpp"

#include <vector>

namespace gfdr::verify {

using gfdr::henderson_compressibility;
double hydrostatic_potential(double area_fraction); // F(phi)

// Number density n(z) (disks per sigma^2) of the hydrostatic profile of N/L disks per unit
// width above the wall (centres at z >= 1/2) at temperature T under gravity g (m = 1).
// Returns the density averaged over each bin [edges[k], edges[k+1]).
std::vector<double> hydrostatic_bin_density(double disks_per_width, double temperature,
                                            double gravity, const std::vector<double>& edges,
                                            bool ideal_gas = false);

} // namespace gfdr::verify
