#include "claims.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace gfdr::reproduce {

using nlohmann::json;

Claim z_claim(int figure, const std::string& claim, double paper, double ours, double error,
              double paper_digits) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", paper);
    const double z = std::fabs(ours - paper) / std::hypot(error, paper_digits);
    const bool agree = z < agree_z;
    char criterion[160];
    if (paper_digits > 0.0)
        std::snprintf(criterion, sizeof criterion,
                      "|ours - paper| / error = %.2f %s %.0f (error with +-%g for the paper's "
                      "quoted digits)",
                      z, agree ? "<" : ">=", agree_z, paper_digits);
    else
        std::snprintf(criterion, sizeof criterion, "|ours - paper| / error = %.2f %s %.0f", z,
                      agree ? "<" : ">=", agree_z);
    return {figure, claim, text, ours, error, agree, criterion};
}

Claim fit_claim(int figure, const std::string& claim, double paper, double ours, double error,
                double paper_digits, const analysis::LangevinFit& fit) {
    Claim c = z_claim(figure, claim, paper, ours, error, paper_digits);
    char text[64];
    std::snprintf(text, sizeof text, "; fit reduced chi2 = %.2f over %zu points",
                  fit.reduced_chi_square, fit.points);
    c.criterion += text;
    return c;
}

Claim p_claim(int figure, const std::string& claim, const analysis::ChiSquareSummary& s) {
    char criterion[128];
    const bool agree = s.p_value > agree_p;
    std::snprintf(criterion, sizeof criterion, "chi2 = %.1f over %zu points, p = %.3g %s %.0e",
                  s.chi_square, s.points, s.p_value, agree ? ">" : "<=", agree_p);
    return {figure, claim, "holds", s.p_value, 0.0, agree, criterion};
}

Claim joint_claim(int figure, const std::string& claim, const analysis::JointTest& t) {
    char criterion[160];
    const bool agree = t.p_value > agree_p;
    std::snprintf(criterion, sizeof criterion,
                  "Hotelling T2 = %.1f over %zu points from %zu groups, p = %.3g (F(%zu, %zu)) %s "
                  "%.0e",
                  t.t_square, t.points, t.groups, t.p_value, t.points, t.groups - t.points,
                  agree ? ">" : "<=", agree_p);
    return {figure, claim, "holds", t.p_value, 0.0, agree, criterion};
}

nlohmann::json to_json(const Claim& c) {
    return {{"figure", c.figure}, {"claim", c.claim}, {"paper", c.paper},        {"ours", c.ours},
            {"error", c.error},   {"agree", c.agree}, {"criterion", c.criterion}};
}

double number_or_nan(const nlohmann::json& j) {
    return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

Claim claim_from_json(const nlohmann::json& j) {
    return {j.at("figure"),
            j.at("claim"),
            j.at("paper"),
            number_or_nan(j.at("ours")),
            number_or_nan(j.at("error")),
            j.at("agree"),
            j.at("criterion")};
}

} // namespace gfdr::reproduce
