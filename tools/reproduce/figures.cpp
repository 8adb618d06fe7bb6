// reduce_figures: each requested figure from the campaign's files; and what the figure
// families share.
#include "figures.hpp"

#include "campaign_reader.hpp"
#include "figure_families.hpp"

#include <cmath>
#include <cstdio>

namespace gfdr::reproduce {

std::array<double, 4> line_fit(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& error) {
    double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double w = 1.0 / (error[i] * error[i]);
        s += w;
        sx += w * x[i];
        sy += w * y[i];
        sxx += w * x[i] * x[i];
        sxy += w * x[i] * y[i];
    }
    const double det = s * sxx - sx * sx;
    return {(sxx * sy - sx * sxy) / det, (s * sxy - sx * sy) / det, std::sqrt(sxx / det),
            std::sqrt(s / det)};
}

analysis::FrequencyGrid response_grid(const SceneData& d) {
    return verify::response_grid(d.stationary.spectrum, d.c / d.scene.gravity);
}

verify::ResponseMeasurement response_of(CampaignReader& campaign, SceneData& d, StepSize size,
                                        bool bound_remainder) {
    const ScaleSizes& s = campaign.sizes();
    const bool small = size == StepSize::small;
    const double step = step_of(s, size);
    auto m = verify::reduce_response(d.scene, step, campaign.runs(d, step_kind(size, true)),
                                     campaign.runs(d, step_kind(size, false)),
                                     s.integration * d.base.time_scale, response_grid(d),
                                     d.stationary.height_groups, campaign.groups(), !small);
    if (bound_remainder) verify::bound_step_remainder(m, step);
    return m;
}

std::vector<FigureOutput> reduce_figures(const CampaignOptions& options) {
    CampaignReader campaign(options);
    using Reduction = FigureOutput (*)(CampaignReader&);
    const Reduction reductions[] = {figure1, figure2, figure3, figure4,  figure5, figure6,
                                    figure7, figure8, figure9, figure10, figure11};
    std::vector<FigureOutput> out;
    for (int figure = 1; figure <= 11; ++figure) {
        if (!wants_figure(options.figures, figure)) continue;
        FigureOutput f;
        try {
            f = reductions[figure - 1](campaign);
        } catch (const NotComputedYet& e) {
            if (!options.report_only) throw;
            if (!options.quiet)
                std::fprintf(stderr, "[reproduce] figure %d not reduced: %s\n", figure, e.what());
            continue;
        }
        f.data["figure"] = figure;
        f.data["scale"] = to_string(options.scale);
        out.push_back(std::move(f));
    }
    return out;
}

} // namespace gfdr::reproduce
