// What a campaign runs: the paper's scenes (one per r, g), the ensembles each figure needs, and
// the sizes at each scale. Lengths are in units of c/g, the time scale of every macroscopic
// process in the column (Sec. II B), with c measured on the stationary state.
#pragma once

#include "reference_engine/scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace gfdr::reproduce {

// tiny: a seconds-long campaign for the tests (N_z = 10), not a physics result.
enum class CampaignScale { tiny, preview, paper };

struct ScaleSizes {
    int particles = 0;
    double width = 0.0;
    int groups = 0;              // branch states per scene (independent error groups)
    double ladder_spacing = 0.0; // c/g between branch states on the master trajectory; the
                                 // rungs between them are the blocks of the long-time
                                 // averages (Figs. 1-4)
    // The column fills its Boltzmann-like profile by heat conduction from the wall, on
    // tau_therm ~ N_z c/g (an r = 1, N_z = 10 column reached K = 0.90 T0 after 2 N_z c/g and
    // 0.99 T0 after 14): equilibrate 4 N_z c/g, then check with windows of N_z c/g.
    double equilibration = 0.0;      // c/g before the stationarity check
    double check_window = 0.0;       // c/g of each of the two check windows
    int samples_per_time_scale = 16; // samples per c/g
    std::size_t segment_samples = 1024;
    int segments = 1;                // spectrum segments per stationary realization
    double decorrelation = 0.0;      // c/g after branching, before recording
    int stationary_realizations = 0; // for spectra (Figs. 5-7, 10, 11)
    int step_realizations = 0;       // per sign, dg/g = relative_step (Figs. 8-11)
    double relative_step = 0.1;
    int small_step_realizations = 0; // per sign, dg/g = small_step (Fig. 8)
    double small_step = 0.01;
    // Per sign at dg/g = large_step, r = 0.992 only (Fig. 11): with the dg/g = relative_step
    // estimate it separates the second-order remainder of the +-dg average (4 times larger at
    // twice the step) from a genuine T_FDR != T_eff.
    int large_step_realizations = 0;
    double large_step = 0.2;
    double integration = 12.0, tail = 8.0; // c/g of the step-response window and its tail
};

ScaleSizes sizes_for(CampaignScale scale);
std::string to_string(CampaignScale scale);

struct SceneNeeds {
    std::string name;
    double restitution = 1.0, gravity = 1e-3;
    int stationary = 0;  // realizations (a prefix of the scene's stationary ensemble)
    int steps = 0;       // per sign at relative_step
    int small_steps = 0; // per sign at small_step
    int large_steps = 0; // per sign at large_step
};

// Whether `figure` is among the chosen figures (1..11; empty: all).
bool wants_figure(const std::vector<int>& figures, int figure);

// The scenes and ensemble sizes the chosen figures (1..11; empty: all) need.
std::vector<SceneNeeds> campaign_needs(CampaignScale scale, const std::vector<int>& figures);

// The column scene of these needs at this scale (the seed sets every stream).
Scene campaign_scene(const SceneNeeds& needs, const ScaleSizes& sizes, std::uint64_t seed);

// The paper's r series at g = 1e-3 (Fig. 2) and the six of Figs. 3, 6, 9, 11.
const std::vector<double>& paper_restitutions();
const std::vector<double>& fdr_restitutions();
inline constexpr double fig4_restitution = 0.992;
inline constexpr double remainder_restitution = 0.992; // the large-step ensemble's scene
const std::vector<double>& fig4_gravities();

std::string scene_name(double restitution, double gravity);

// Lambda = (sqrt(pi)/2) N_z (1 - r^2)^(1/2), Eq. (lambda).
double lambda_of(double restitution, double monolayers);

// A first guess of K_bar from the paper's fit K = 1.04 Lambda^-1.48 (at most T0 = 1), for
// planning only: the stationary state's own K replaces it.
double guessed_kinetic_energy(double restitution, double monolayers);

// Events of one disk per c/g: cell crossings over its flight l = 2K/g (1.1 per sigma, measured)
// plus ~80 collisions (measured on the N_z = 50 preview columns).
double guessed_events_per_time_scale(double restitution, double gravity, double monolayers);

} // namespace gfdr::reproduce
