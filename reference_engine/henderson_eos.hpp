// Henderson's equation of state of the hard-disk fluid, Mol. Phys. 30, 971 (1975):
// Z = p/(n k_B T) = (1 + phi^2/8)/(1 - phi)^2, phi the area fraction. Within a few tenths of a
// percent of the molecular-dynamics equation of state (Erpenbeck & Luban, Phys. Rev. A 32, 2920
// (1985)) in the fluid up to phi ~ 0.6. The engine uses it to guess a column's density (the
// automatic cell size), the verification cases for the hydrostatic profile.
#pragma once

namespace gfdr {

inline double henderson_compressibility(double area_fraction) {
    const double phi = area_fraction;
    return (1.0 + phi * phi / 8.0) / ((1.0 - phi) * (1.0 - phi));
}

} // namespace gfdr
