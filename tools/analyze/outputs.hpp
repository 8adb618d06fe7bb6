// analyze's files from a Reduction (reduction.hpp): the TSV tables, summary.json and the
// warnings, each part by its own function. Table formats: README.md.
#pragma once

#include "analysis/langevin_fit.hpp"
#include "analysis/scaling.hpp"
#include "analysis/statistics.hpp"
#include "analyze_options.hpp"
#include "reduction.hpp"
#include "run_io/run_set.hpp"

#include <nlohmann/json.hpp>

#include <limits>
#include <string>

namespace gfdr::analyze {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string format(double value, int significant_digits = 3);
nlohmann::json value_and_error(double value, double error);
nlohmann::json to_json(const analysis::ChiSquareSummary& c);

// A fit's parameter shifts when the scale factors (K̄_COMz, c) move by one standard error: these
// move every scaled point together, so they are not in the fit's own (statistical) errors.
struct NormalisationShift {
    double mu_hat = 0.0, omega_hat = 0.0;
};
nlohmann::json to_json(const analysis::LangevinFit& f, const std::string& method,
                       const NormalisationShift& shift = {});

// The scale factors of the scaled forms (c, g, K̄_COMz = T_eff / 2 or NaN, M).
analysis::ScaleFactors scale_factors(const Reduction& r);

// scene, inputs, K̄, dimensionless numbers and the wall rates.
void add_overview(AnalysisOutput& out, const analysis::RunSet& set, const Reduction& r);
// T_eff, K̄_COMz, Z̄; spectrum.tsv with the fit of Ŝ, spectrum_K.tsv, velocity_distribution.tsv;
// profile.tsv (from the step runs without stationary runs).
void add_stationary_outputs(AnalysisOutput& out, const analysis::RunSet& set, const Reduction& r);
// response.tsv with the fit of χ̂, response_time.tsv.
void add_response_outputs(AnalysisOutput& out, const Reduction& r);
// fdr.tsv.
void add_fdr_outputs(AnalysisOutput& out, const Reduction& r);

// Everything analyze writes for a checked run set.
AnalysisOutput analyze_runs(const analysis::RunSet& set, const AnalyzeOptions& options);

} // namespace gfdr::analyze
