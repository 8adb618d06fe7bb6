// steady_state_balance: in a stationary state the bottom wall delivers z-momentum at the rate
// M g (the weight of the column), and the energy it injects is what the collisions dissipate
// (zero at r = 1). Measured per realization over a stationary record as rates; the identities
// behind them (momentum: M dV_z/dt = F_wall - M g; energy: dE/dt = P_wall - P_diss) make the
// difference of the rates a boundary term that averages to zero only if the state is stationary.
#include "../cases.hpp"
#include "../ensemble.hpp"
#include "column_scenes.hpp"
#include "statistics_helpers.hpp"

namespace gfdr::verify {

CaseResult steady_state_balance(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;
    // Budget: 4 comparisons (2 per restitution) share the case's false-failure rate.
    const double rate = case_false_failure_rate / 4;
    for (const double restitution : {1.0, 0.99}) {
        // N_z = 5 at g = 0.1: Lambda = (sqrt(pi)/2) N_z (1 - r^2)^1/2 = 0.62 at r = 0.99.
        const Scene scene =
            column_scene("steady_state_balance", 100, 20.0, 0.1, restitution, options.seed + 7);
        const int realizations = full ? 96 : 24;
        EnsemblePlan plan{scene, realizations, 500.0,          full ? 20000.0 : 5000.0, false,
                          0,     0.25,         options.threads};
        const std::string label = "r = " + std::string(restitution == 1.0 ? "1" : "0.99");
        const auto runs = run_ensemble(plan, equilibrate(scene, 3000.0), [&](int d, int t) {
            report_progress(options, label, d, t);
        });
        std::vector<double> momentum_rate, injected, dissipated, net_power;
        for (const Realization& r : runs) {
            const double span = r.record_end - r.record_start;
            momentum_rate.push_back(
                (r.books_end.bottom_wall_momentum - r.books_start.bottom_wall_momentum) / span);
            const double in =
                (r.books_end.bottom_wall_energy - r.books_start.bottom_wall_energy) / span;
            const double out =
                (r.books_end.dissipated_energy - r.books_start.dissipated_energy) / span;
            injected.push_back(in);
            dissipated.push_back(out);
            net_power.push_back(in - out);
            result.events += static_cast<double>(r.counts_end.events);
        }
        const MeanError force = mean_error(momentum_rate), net = mean_error(net_power);
        const MeanError in = mean_error(injected), out = mean_error(dissipated);
        const double weight = scene.particles * scene.gravity;
        const double threshold = z_threshold(rate, 1, realizations - 1);
        result.checks.push_back({label + ": bottom-wall force = M g", force.mean, force.error,
                                 weight, 0.0, threshold, false,
                                 "wall impulse per unit time, per realization"});
        result.checks.push_back({label + ": injected - dissipated power = 0", net.mean, net.error,
                                 0.0, 0.0, threshold, false,
                                 "injected " + std::to_string(in.mean) + " +- " +
                                     std::to_string(in.error) + ", dissipated " +
                                     std::to_string(out.mean)});
        result.checks.push_back({"POWER " + label + ": bottom-wall force = 1.002 M g", force.mean,
                                 force.error, 1.002 * weight, 0.0, threshold, true,
                                 "a 0.2% heavier column must fail"});
        if (restitution < 1.0)
            result.checks.push_back({"POWER " + label + ": injected power = 0 (as if r = 1)",
                                     in.mean, in.error, 0.0, 0.0, threshold, true,
                                     "assuming no dissipation must fail"});
        result.tables.push_back(
            {"balance_r" + std::string(restitution == 1.0 ? "1" : "0.99"),
             {"realization", "wall_force", "injected_power", "dissipated_power"},
             {},
             label + ": per-realization rates (M g = " + std::to_string(weight) + ")"});
        for (std::size_t k = 0; k < runs.size(); ++k)
            result.tables.back().rows.push_back(
                {double(k), momentum_rate[k], injected[k], dissipated[k]});
    }
    result.notes.push_back(
        "stationarity: realizations branch from a state equilibrated for 3000 time units and "
        "decorrelate for 500 (tau_therm ~ N_z c/g ~ 70 here)");
    return result;
}

} // namespace gfdr::verify
