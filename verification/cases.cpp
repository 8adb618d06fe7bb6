#include "cases.hpp"

namespace gfdr::verify {

const std::vector<CaseInfo>& all_cases() {
    static const std::vector<CaseInfo> cases = {
        {"r1_equilibrium",
         "r = 1: the equilibrium FDR omega S / 2 k_B T0 = chi'' over the measured band, T_eff = T0",
         "N = 5000, L = 100, g = 1e-2: 400 stationary + 2 x 400 step realizations, ~1.2e11 events, "
         "~9 CPU hours at 4e6 events/s",
         r1_equilibrium},
        {"boltzmann_profile",
         "r = 1: barometric n(z) where dilute, hydrostatic (Henderson EOS) where dense",
         "4x the realizations and 4x the record of quick: ~1.2e9 events, ~5 CPU minutes",
         boltzmann_profile},
        {"equipartition_r1",
         "r = 1: K = k_B T0, <m vx^2> = <m vz^2> = k_B T0 at every height, M <Vz^2> = k_B T0, "
         "Maxwellian velocities",
         "4x the realizations and 4x the record of quick: ~5.5e8 events, ~3 CPU minutes",
         equipartition_r1},
        {"scaling_collapse_g",
         "fixed N_z, r: scaled spectra for three g collapse; Z = K/(m g) + const",
         "160 realizations x 8 segments and 800 step realizations per sign and g: ~2e10 events, "
         "~1.5 CPU hours",
         scaling_collapse_g},
        {"steady_state_balance",
         "the wall seen from the disks: n <m vz^2> at contact = M g / L (r = 1 and 0.99); "
         "r = 1: contact density N m g / (L k_B T0), wall collision rate N g (m/2 pi k_B T0)^1/2",
         "4x the realizations and 4x the record of quick: ~8e8 events, ~3 CPU minutes",
         steady_state_balance},
        {"stability",
         "collapse caught by the watchdog without TC, insensitive to t_c with it; at r = 1 the "
         "+-0.1 step average matches the FDR, one sign of a 0.3 step does not",
         "4x the TC realizations, 1200 step realizations per sign at dg/g = 0.01, 0.1, 0.3: ~3e9 "
         "events, ~15 CPU minutes",
         stability},
    };
    return cases;
}

} // namespace gfdr::verify
