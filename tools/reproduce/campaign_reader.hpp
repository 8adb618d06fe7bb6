// The campaign's files as the reductions read them: each scene's master trajectory, its
// stationary realizations reduced, and its other realizations, each read once, when a figure
// first asks for it. A missing file is NotComputedYet (an interim report leaves out what needed
// it).
#pragma once

#include "campaign.hpp"
#include "realization_file.hpp"

#include "analysis/scaling.hpp"
#include "analysis/statistics.hpp"
#include "measure/fdr_measurement.hpp"
#include "measure/fdr_reduction.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gfdr::reproduce {

using verify::MeanAndError;
using verify::Realization;

struct SceneData {
    SceneNeeds needs;
    BaseState base;
    Scene scene; // stationary scene with the campaign's sample interval
    std::map<RealizationKind, std::vector<Realization>> runs; // by kind
    // Long-time averages over the rungs of the master trajectory (blocks of ladder_spacing c/g).
    MeanAndError block_kinetic, block_com_kinetic, block_height;
    // From the stationary realizations (if the figures need them).
    verify::StationaryMeasurement stationary;
    double c = 0.0;           // thermal velocity
    MeanAndError com_kinetic; // K_COMz = T_eff / 2
    bool ensembles_loaded = false;
    // The FDR's chi'' through each step ensemble's window (by step size), computed once.
    std::map<StepSize, std::optional<verify::WindowedPredictions>> predictions;
};

class CampaignReader {
  public:
    explicit CampaignReader(const CampaignOptions& options)
        : options_(options), sizes_(sizes_for(options.scale)) {
        for (const SceneNeeds& n : campaign_needs(options.scale, options.figures))
            needs_[n.name] = n;
    }
    const ScaleSizes& sizes() const { return sizes_; }
    const CampaignOptions& options() const { return options_; }

    // The scene's master trajectory only (base state and rungs): what Figs. 2-4 need, so that
    // they reduce while a later figure's realizations of the same scene are still running.
    SceneData& master(double r, double g) {
        const std::string name = scene_name(r, g);
        auto it = data_.find(name);
        if (it != data_.end()) return it->second;
        SceneData d;
        d.needs = needs_.at(name);
        d.base = read_base_state(options_.out, name);
        d.scene = realization_scene(d.needs, sizes_, options_.seed, RealizationKind::stationary,
                                    d.base.time_scale);
        auto& rungs = d.runs[RealizationKind::rung];
        for (int j = 1; j < sizes_.groups; ++j) {
            const std::string path = realization_path(options_.out, name, RealizationKind::rung, j);
            auto rung = read_realization(path);
            if (!rung) throw NotComputedYet(path + ": missing");
            rungs.push_back(std::move(*rung));
        }
        std::vector<double> k, kc, z;
        for (const Realization& rung : rungs) {
            double sk = 0, sv = 0, sz = 0;
            for (const SystemSample& sample : rung.samples) {
                sk += sample.K;
                sv += sample.Vz * sample.Vz;
                sz += sample.Z;
            }
            const double n = static_cast<double>(rung.samples.size());
            k.push_back(sk / n);
            kc.push_back(0.5 * d.scene.particles * sv / n);
            z.push_back(sz / n);
        }
        d.block_kinetic = verify::mean_error(k);
        d.block_com_kinetic = verify::mean_error(kc);
        d.block_height = verify::mean_error(z);
        return data_.emplace(name, std::move(d)).first->second;
    }
    // The master and the stationary realizations, reduced (the step ensembles load on demand:
    // runs()).
    SceneData& scene(double r, double g) {
        SceneData& d = master(r, g);
        if (d.ensembles_loaded) return d;
        if (d.needs.stationary > 0) {
            d.stationary = verify::reduce_stationary(d.scene, runs(d, RealizationKind::stationary),
                                                     sizes_.segment_samples, groups());
            d.c = analysis::thermal_velocity(d.stationary.kinetic.mean);
            d.com_kinetic = {0.5 * d.stationary.temperature.mean,
                             0.5 * d.stationary.temperature.error};
        }
        d.ensembles_loaded = true;
        return d;
    }
    // The scene's realizations of `kind`, read when a figure first asks for them; throws
    // NotComputedYet if one is missing (an interim report then leaves out what needed them).
    const std::vector<Realization>& runs(SceneData& d, RealizationKind kind) const {
        auto found = d.runs.find(kind);
        if (found != d.runs.end()) return found->second;
        int count = 0;
        for (const auto& [k, n] : realization_counts(d.needs))
            if (k == kind) count = n;
        std::vector<Realization> list;
        for (int i = 0; i < count; ++i) {
            const std::string path = realization_path(options_.out, d.needs.name, kind, i);
            auto run = read_realization(path);
            if (!run) throw NotComputedYet(path + ": missing");
            list.push_back(std::move(*run));
        }
        return d.runs.emplace(kind, std::move(list)).first->second;
    }
    // The Fig. 11 result kept in the scene's folder (campaign.hpp), if any.
    std::optional<nlohmann::json> kept_fig11_result(double r, double g) const {
        return read_fig11_result(options_, scene_name(r, g));
    }
    std::size_t groups() const { return static_cast<std::size_t>(sizes_.groups); }
    double monolayers() const { return sizes_.particles / sizes_.width; }

  private:
    CampaignOptions options_;
    ScaleSizes sizes_;
    std::map<std::string, SceneNeeds> needs_;
    std::map<std::string, SceneData> data_;
};

} // namespace gfdr::reproduce
