// stability: where methods fail. (a) An inelastic column (r = 0.3, N_z = 5) collapses
// without the TC guard: the stall watchdog must stop it with one clear error; with the guard it
// runs, and its mean kinetic energy does not depend on t_c over a decade. (b) The response to
// a gravity step at dg/g = 0.01, 0.1, 0.3 through the scaling relation: where the linear-
// response estimate breaks (the paper's nonlinearity caveat); see response_linearity().
#include "measure/column_scenes.hpp"
#include "measure/ensemble.hpp"
#include "measure/statistics_helpers.hpp"
#include "reference_engine/errors.hpp"
#include "verification/cases.hpp"

#include <cmath>

namespace gfdr::verify {

void response_linearity(const CaseOptions& options, CaseResult& result);

namespace {

struct WatchdogOutcome {
    bool stopped = false;
    std::string message;
    double events = 0;
};

WatchdogOutcome run_without_tc(Scene scene, double duration) {
    scene.tc_model_time = 0.0;
    scene.watchdog_collisions = 10000;
    Engine engine(scene);
    WatchdogOutcome outcome;
    try {
        engine.advance_to(duration);
    } catch (const SimulationError& error) {
        outcome.stopped = true;
        outcome.message = error.what();
    }
    outcome.events = static_cast<double>(engine.counts().events);
    return outcome;
}

bool names_everything(const std::string& message) {
    return message.find("stalled clock") != std::string::npos &&
           message.find("at t = ") != std::string::npos &&
           message.find(" events") != std::string::npos &&
           message.find("disk ") != std::string::npos;
}

} // namespace

CaseResult stability(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;
    const Scene collapsing =
        column_scene("stability: r = 0.3", 50, 10.0, 0.05, 0.3, options.seed + 3);

    const WatchdogOutcome caught = run_without_tc(collapsing, 1000.0);
    result.events += caught.events;
    result.checks.push_back({"no TC, r = 0.3: watchdog stops the run, naming t, events, disks",
                             caught.stopped && names_everything(caught.message) ? 1.0 : 0.0, 0.0,
                             1.0, 0.0, 0.5, false, caught.message});
    Scene gentle = collapsing;
    gentle.restitution = 0.99;
    const WatchdogOutcome quiet_run = run_without_tc(gentle, 200.0);
    result.events += quiet_run.events;
    result.checks.push_back({"POWER no TC, r = 0.99: 'watchdog stops the run'",
                             quiet_run.stopped ? 1.0 : 0.0, 0.0, 1.0, 0.0, 0.5, true,
                             "a scene that does not collapse must run to the end"});

    // With the TC guard: K for t_c = 1e-6 and 1e-5 (default), from independent realizations.
    const int realizations = full ? 512 : 128;
    std::vector<MeanAndError> kinetic;
    for (const double tc : {1e-6, 1e-5}) {
        Scene scene = collapsing;
        scene.tc_model_time = tc;
        EnsemblePlan plan{scene, realizations, 50.0, 400.0, false, 0, 0.25, options.threads};
        const auto runs = run_ensemble(plan, equilibrate(scene, 200.0), [&](int d, int t) {
            report_progress(options, "r = 0.3 with t_c = " + std::to_string(tc), d, t);
        });
        std::vector<double> k;
        for (const Realization& r : runs) {
            double sum = 0;
            for (const SystemSample& s : r.samples) sum += s.K;
            k.push_back(sum / r.samples.size());
            result.events += static_cast<double>(r.counts_end.events);
        }
        kinetic.push_back(mean_error(k));
    }
    // The TC model itself changes K: over the calibration seeds K(1e-5) - K(1e-6) = +1.27% +-
    // 0.09% of K, about 2 sigma of one seed's difference. So the difference carries a declared
    // systematic of 1.5% of K (the measured t_c dependence per decade, rounded up); the power
    // check asks that a 15% dependence be resolved.
    const double difference = kinetic[1].mean - kinetic[0].mean;
    const double error = std::hypot(kinetic[0].error, kinetic[1].error);
    const double systematic = 0.015 * kinetic[0].mean;
    const double threshold = z_threshold(case_false_failure_rate / 4, 1, realizations - 1);
    result.checks.push_back(
        {"TC: K(t_c = 1e-5) - K(t_c = 1e-6) = 0 up to a 1.5% systematic [k_B T0]", difference,
         error, 0.0, systematic, threshold, false,
         "K(1e-6) = " + std::to_string(kinetic[0].mean) + " +- " +
             std::to_string(kinetic[0].error) +
             "; systematic: 1.5% of K, the t_c dependence per decade"});
    result.checks.push_back({"POWER TC: the same difference against 15% of K", difference, error,
                             0.15 * kinetic[0].mean, systematic, threshold, true,
                             "the comparison resolves a 15% dependence on t_c"});
    result.notes.emplace_back(
        "measured once at quick scale (seed 1): t_c = 1e-4 raises K by 7.1e-4 +- 1.0e-4 (4.4%, 7 "
        "sigma) against t_c = 1e-5; the decade below the default changes K by about 1.3%");
    response_linearity(options, result);
    return result;
}

CaseInfo stability_case() {
    return {
        "stability",
        "collapse caught by the watchdog without TC; with it K moves by ~1% over a decade of t_c; "
        "at "
        "r = 1 the +-0.1 step average matches the FDR, one sign of a 0.3 step does not",
        "4x the TC realizations, 1200 step realizations per sign at dg/g = 0.01, 0.1, 0.3: ~3e9 "
        "events, ~15 CPU minutes",
        stability};
}

} // namespace gfdr::verify
