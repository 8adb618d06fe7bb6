// The reductions: each figure's data as JSON (panels of series, plotted by plot_figures.py)
// and each quantitative claim of the paper next to ours with its error. Pure functions of the
// campaign's files: the same files give the same bytes.
#pragma once

#include "campaign.hpp"
#include "claims.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace gfdr::reproduce {

struct FigureOutput {
    int figure = 0;
    nlohmann::json data;
    std::vector<Claim> claims;
    // Per-scene results to keep beside the realizations (path, contents): Fig. 11's.
    std::vector<std::pair<std::string, nlohmann::json>> kept_files;
};

// Figures 1..11 (empty: all) from the campaign in options.out.
std::vector<FigureOutput> reduce_figures(const CampaignOptions& options);

// --keep-earlier for Fig. 11: the restitutions `reduced` leaves pending (their realizations
// incomplete, no result kept in their scene folders) that an earlier reduction of the folder
// (`earlier`, its figures/fig11.json) holds are taken from it, each with its panel, claims and
// T_eff / T point, and listed with the build that reduced them in data "from_earlier_reduction".
void carry_earlier_fig11(FigureOutput& reduced, const FigureOutput& earlier);

} // namespace gfdr::reproduce
