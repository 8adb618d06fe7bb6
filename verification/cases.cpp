// The registry of verify's cases, in the order --list prints them. Each case file defines its
// CaseInfo (name, claim, cost of --scale full, the function): adding a case is its file and one
// line here.
#include "verification/cases.hpp"

namespace gfdr::verify {

CaseInfo r1_equilibrium_case();
CaseInfo boltzmann_profile_case();
CaseInfo equipartition_r1_case();
CaseInfo scaling_collapse_g_case();
CaseInfo steady_state_balance_case();
CaseInfo stability_case();

const std::vector<CaseInfo>& all_cases() {
    static const std::vector<CaseInfo> cases = {
        r1_equilibrium_case(),     boltzmann_profile_case(),    equipartition_r1_case(),
        scaling_collapse_g_case(), steady_state_balance_case(), stability_case()};
    return cases;
}

} // namespace gfdr::verify
