// The reductions of the eleven figures (figures_master.cpp: 1-4, figures_spectra.cpp: 5-9,
// figures_fdr.cpp: 10-11) and what they share.
#pragma once

#include "campaign_reader.hpp"
#include "figures.hpp"

#include <array>
#include <string>
#include <vector>

namespace gfdr::reproduce {

FigureOutput figure1(CampaignReader& campaign);
FigureOutput figure2(CampaignReader& campaign);
FigureOutput figure3(CampaignReader& campaign);
FigureOutput figure4(CampaignReader& campaign);
FigureOutput figure5(CampaignReader& campaign);
FigureOutput figure6(CampaignReader& campaign);
FigureOutput figure7(CampaignReader& campaign);
FigureOutput figure8(CampaignReader& campaign);
FigureOutput figure9(CampaignReader& campaign);
FigureOutput figure10(CampaignReader& campaign);
FigureOutput figure11(CampaignReader& campaign);

// Fig. 11 from one result per restitution (fig11_results.cpp), `pending` naming the
// restitutions without one.
FigureOutput fig11_from_results(const std::vector<nlohmann::json>& results,
                                const std::vector<double>& pending);

// Weighted least squares y = a + b x; returns {a, b, error a, error b}.
std::array<double, 4> line_fit(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& error);
// The response grid: the spectrum's bins from its first reliable one up to omega_hat = 8.
analysis::FrequencyGrid response_grid(const SceneData& d);
// chi from the step ensemble of `size` (the small one, Fig. 8's, without the scaling relation).
// `bound_remainder`: add the bound on what the +-dg average leaves to the errors (not where the
// remainder is removed otherwise, as by remainder_claims).
verify::ResponseMeasurement response_of(CampaignReader& campaign, SceneData& d,
                                        StepSize size = StepSize::main,
                                        bool bound_remainder = true);

} // namespace gfdr::reproduce
