// analyze's command line, and what it writes (computed before anything is written).
#pragma once

#include "program/program.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gfdr::analyze {

struct AnalyzeOptions {
    std::vector<std::string> run_directories;
    std::string out;
    std::optional<double> band_low, band_high; // [1/tau]
    bool quiet = false;
    std::string window = "hann";
    std::size_t segments = 1;
    // 0: as many as the runs allow (reduction.hpp); realization r of every kind in group r % G.
    std::size_t groups = 0;
    double integration_fraction = 0.75;
    std::optional<double> integration_time; // [tau]; overrides integration_fraction
    double omega_hat_max = 10.0;
    double skip_time = 0.0; // dropped from the start of every stationary run (transients)
    bool step_scaling = true;
    bool plots = true;
    std::string python = "/usr/bin/python3";
    std::string plot_script = (gfdr::program::folder() / "plot_analysis.py").string();
};

// Every file analyze writes (name, content), its summary and its warnings.
struct AnalysisOutput {
    std::vector<std::pair<std::string, std::string>> files;
    nlohmann::json summary;
    std::vector<std::string> warnings;
};

} // namespace gfdr::analyze
