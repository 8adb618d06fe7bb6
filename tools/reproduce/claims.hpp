// A claim of the paper next to ours, with how agreement was decided, and the ways the figures
// decide it.
#pragma once

#include "analysis/fdr.hpp"
#include "analysis/langevin_fit.hpp"
#include "analysis/statistics.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gfdr::reproduce {

struct Claim {
    int figure = 0;
    std::string claim; // what the paper says
    std::string paper; // the paper's value
    double ours = 0.0, error = 0.0;
    bool agree = false;
    std::string criterion; // how agreement was decided
};

nlohmann::json to_json(const Claim& claim);
Claim claim_from_json(const nlohmann::json& json); // as to_json wrote it (a NaN as null)
double number_or_nan(const nlohmann::json& json);

inline constexpr double agree_z = 3.0;  // |ours - paper| / error below this: agree
inline constexpr double agree_p = 1e-3; // a chi^2 p-value above this: consistent

// Ours against the paper's value by |z| < agree_z. `paper_digits`: the precision of the paper's
// quoted value (half a unit of its last digit), added in quadrature to our statistical error.
Claim z_claim(int figure, const std::string& claim, double paper, double ours, double error,
              double paper_digits = 0.0);
// A fitted parameter against the paper's, with the fit's reduced chi^2 (model adequacy).
Claim fit_claim(int figure, const std::string& claim, double paper, double ours, double error,
                double paper_digits, const analysis::LangevinFit& fit);
// "holds" by a chi^2 p-value above agree_p.
Claim p_claim(int figure, const std::string& claim, const analysis::ChiSquareSummary& s);
// "holds" by a Hotelling T^2 p-value above agree_p.
Claim joint_claim(int figure, const std::string& claim, const analysis::JointTest& t);

} // namespace gfdr::reproduce
