#include "plan.hpp"

#include "measure/column_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

namespace gfdr::reproduce {

ScaleSizes sizes_for(CampaignScale scale) {
    ScaleSizes s;
    if (scale == CampaignScale::paper) {
        // The paper's system and ensembles: N = 5000, L = 100, 400 realizations for S and 800
        // (2 x 400) for chi; records of 128 c/g (two 64 c/g Hann segments).
        s.particles = 5000;
        s.width = 100.0;
        s.groups = 16;
        s.ladder_spacing = 100.0;
        s.equilibration = 200.0;
        s.check_window = 50.0;
        s.segments = 2;
        s.decorrelation = 10.0;
        s.stationary_realizations = 400;
        s.step_realizations = 400;
        s.small_step_realizations = 400;
        s.large_step_realizations = 400;
    } else if (scale == CampaignScale::tiny) {
        s.particles = 200;
        s.width = 20.0;
        s.groups = 6;
        s.ladder_spacing = 5.0;
        s.equilibration = 40.0;
        s.check_window = 10.0;
        s.segment_samples = 256;
        s.decorrelation = 2.0;
        s.stationary_realizations = 12;
        s.step_realizations = 12;
        s.small_step_realizations = 6;
        s.large_step_realizations = 6;
    } else {
        // The same N_z = 50 (hence the same Lambda for each r) in a 10x narrower column, with
        // small ensembles and 32 c/g records: every figure and claim in about 30 minutes on
        // 2 cores.
        s.particles = 500;
        s.width = 10.0;
        s.groups = 8;
        s.ladder_spacing = 50.0;
        s.equilibration = 200.0;
        s.check_window = 50.0;
        s.segment_samples = 512;
        s.segments = 1;
        s.decorrelation = 5.0;
        s.stationary_realizations = 24;
        s.step_realizations = 24;
        s.small_step_realizations = 24;
        s.large_step_realizations = 24;
    }
    return s;
}

std::string to_string(CampaignScale scale) {
    return scale == CampaignScale::paper  ? "paper"
           : scale == CampaignScale::tiny ? "tiny"
                                          : "preview";
}

const std::vector<double>& paper_restitutions() {
    static const std::vector<double> r = {0.9999, 0.9996, 0.999, 0.998, 0.996, 0.994, 0.992, 0.99};
    return r;
}
const std::vector<double>& fdr_restitutions() {
    static const std::vector<double> r = {0.999, 0.998, 0.996, 0.994, 0.992, 0.99};
    return r;
}
const std::vector<double>& fig4_gravities() {
    static const std::vector<double> g = {5e-4, 1e-3, 2e-3, 4e-3};
    return g;
}

std::string scene_name(double restitution, double gravity) {
    char name[64];
    std::snprintf(name, sizeof name, "r%g_g%g", restitution, gravity);
    return name;
}

double lambda_of(double restitution, double monolayers) {
    return 0.5 * std::sqrt(std::numbers::pi) * monolayers *
           std::sqrt((1.0 - restitution) * (1.0 + restitution));
}

double guessed_kinetic_energy(double restitution, double monolayers) {
    const double lambda = lambda_of(restitution, monolayers);
    return lambda > 0.0 ? std::min(1.0, 1.04 * std::pow(lambda, -1.48)) : 1.0;
}

double guessed_events_per_time_scale(double restitution, double gravity, double monolayers) {
    return 1.1 * 2.0 * guessed_kinetic_energy(restitution, monolayers) / gravity + 80.0;
}

bool wants_figure(const std::vector<int>& figures, int figure) {
    return figures.empty() || std::find(figures.begin(), figures.end(), figure) != figures.end();
}

std::vector<SceneNeeds> campaign_needs(CampaignScale scale, const std::vector<int>& figures) {
    const ScaleSizes s = sizes_for(scale);
    std::map<std::string, SceneNeeds> needs;
    auto need = [&](double r, double g) -> SceneNeeds& {
        SceneNeeds& n = needs[scene_name(r, g)];
        n.name = scene_name(r, g);
        n.restitution = r;
        n.gravity = g;
        return n;
    };
    auto wants = [&](int figure) { return wants_figure(figures, figure); };
    auto at_least = [](int& count, int wanted) { count = std::max(count, wanted); };
    // Figs. 1-4 need only the master trajectory of their scenes (its rungs).
    if (wants(1))
        for (double r : {0.999, 0.992}) need(r, 1e-3);
    if (wants(2))
        for (double r : paper_restitutions()) need(r, 1e-3);
    if (wants(3))
        for (double r : fdr_restitutions()) need(r, 1e-3);
    if (wants(4))
        for (double g : fig4_gravities()) need(fig4_restitution, g);
    if (wants(5) || wants(6) || wants(11))
        for (double r : fdr_restitutions())
            at_least(need(r, 1e-3).stationary, s.stationary_realizations);
    if (wants(7))
        for (double r : {0.999, 0.992})
            at_least(need(r, 1e-3).stationary, s.stationary_realizations);
    if (wants(8)) {
        SceneNeeds& n = need(0.992, 1e-3);
        at_least(n.stationary, s.stationary_realizations);
        at_least(n.steps, s.step_realizations);
        at_least(n.small_steps, s.small_step_realizations);
    }
    if (wants(9) || wants(11))
        for (double r : fdr_restitutions()) {
            at_least(need(r, 1e-3).stationary, s.stationary_realizations);
            at_least(need(r, 1e-3).steps, s.step_realizations);
        }
    if (wants(11))
        at_least(need(remainder_restitution, 1e-3).large_steps, s.large_step_realizations);
    if (wants(10)) {
        at_least(need(1.0, 1e-2).stationary, s.stationary_realizations);
        at_least(need(1.0, 1e-2).steps, s.step_realizations);
    }
    std::vector<SceneNeeds> list;
    list.reserve(needs.size());
    for (auto& [name, n] : needs) list.push_back(n);
    return list;
}

Scene campaign_scene(const SceneNeeds& needs, const ScaleSizes& sizes, std::uint64_t seed) {
    Scene scene = verify::column_scene("reproduce " + needs.name, sizes.particles, sizes.width,
                                       needs.gravity, needs.restitution, seed);
    scene.profile_bin_width = 5.0;
    return scene;
}

} // namespace gfdr::reproduce
