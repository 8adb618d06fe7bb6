#include "outputs.hpp"
#include "run_io/tsv_table.hpp"

namespace gfdr::analyze {
namespace {

using analysis::TableColumn;
using nlohmann::json;

std::vector<double> as_doubles(const std::vector<int>& flags) {
    return {flags.begin(), flags.end()};
}

// The window-matched comparison and kappa = prediction / chi'' (NaN without predictions).
void add_matched_columns(std::vector<TableColumn>& cols, const verify::FdrTemperature& t,
                         std::size_t bins) {
    const std::vector<double> nan(bins, kNaN);
    const bool matched = t.matched.has_value();
    std::vector<double> used = matched ? as_doubles(t.used) : std::vector<double>(bins, 0.0);
    cols.push_back({"lhs_window_matched[tau^2/m]", matched ? t.matched->lhs : nan});
    cols.push_back({"lhs_window_matched_err[tau^2/m]", matched ? t.matched->lhs_error : nan});
    cols.push_back({"z_window_matched[1]", matched ? t.matched->z_score : nan});
    cols.push_back({"dof_window_matched[1]", matched ? t.matched->dof : nan});
    cols.push_back({"used_in_window_matched_band[1]", std::move(used)});
    cols.push_back({"kappa[1]", matched ? t.ratio.value : nan});
    cols.push_back({"kappa_err[1]", matched ? t.ratio.error : nan});
    cols.push_back({"kappa_z[1]", matched ? t.ratio.z : nan});
}

std::string fdr_table(const Reduction& r, const FdrSide& f) {
    const analysis::FdrComparison& fdr = f.temperature.fdr;
    std::vector<TableColumn> cols{{"omega[1/tau]", fdr.angular_frequency},
                                  {"lhs_omega_S_over_2Teff[tau^2/m]", fdr.lhs},
                                  {"lhs_err[tau^2/m]", fdr.lhs_error},
                                  {"rhs_chi_im[tau^2/m]", fdr.rhs},
                                  {"rhs_err[tau^2/m]", fdr.rhs_error},
                                  {"z[1]", fdr.z_score},
                                  {"dof[1]", fdr.dof},
                                  {"used_in_band_statistic[1]", as_doubles(f.in_band)}};
    add_matched_columns(cols, f.temperature, fdr.angular_frequency.size());
    const std::vector<std::string> comments{
        "FDR, Eq. (fdt): lhs = w S(w)/(2 T_eff), T_eff = M <V_z^2> = " +
            format(fdr.effective_temperature, 6) + " (jackknife error over " +
            std::to_string(r.groups) + " groups of stationary runs), rhs = chi''(w) (response.tsv)",
        "z = (lhs - rhs)/sqrt(lhs_err^2 + rhs_err^2), dof = Welch-Satterthwaite; the band "
        "statistic sums z^2 over bins with used_in_band_statistic = 1 (every " +
            std::to_string(f.stride) + "th bin, both resolutions apart)",
        "*_window_matched: the FDR's chi'' through the response window (windowed_fdr.hpp) as lhs, "
        "its delete-one-group jackknife error; kappa = that lhs / chi'', kappa_z = their "
        "difference over its jackknife error (nan with step runs of one sign)"};
    return analysis::format_tsv_table(comments, cols);
}

json scale_json(const analysis::FdrScale& s) {
    return value_and_error(s.ratio, s.error);
}

json fdr_summary(const Reduction& r, const FdrSide& f) {
    const verify::FdrTemperature& t = f.temperature;
    json s = to_json(t.band);
    s["band"] = {f.omega_low, f.omega_high};
    s["stride_bins"] = f.stride;
    s["groups"] = r.groups;
    s["effective_temperature"] = t.fdr.effective_temperature;
    s["window_matched"] = t.matched_band ? to_json(*t.matched_band) : json(nullptr);
    s["t_fdr_over_t_eff"] = nullptr;
    if (t.scale) {
        s["t_fdr_over_t_eff"] = scale_json(*t.scale);
        s["t_fdr_over_t_eff"]["bins"] = t.scale->bins.size();
        s["t_fdr_over_t_eff"]["plus"] = scale_json(t.per_sign.at(0));
        s["t_fdr_over_t_eff"]["minus"] = scale_json(t.per_sign.at(1));
    }
    s["joint_test"] = nullptr;
    if (t.joint)
        s["joint_test"] = {{"t_square", t.joint->t_square},
                           {"points", t.joint->points},
                           {"groups", t.joint->groups},
                           {"p_value", t.joint->p_value}};
    return s;
}

} // namespace

void add_fdr_outputs(AnalysisOutput& out, const Reduction& r) {
    if (!r.fdr) {
        out.summary["fdr"] = nullptr;
        return;
    }
    out.files.emplace_back("fdr.tsv", fdr_table(r, *r.fdr));
    out.summary["fdr"] = fdr_summary(r, *r.fdr);
    if (r.step && r.step->both_signs && !r.fdr->predictions)
        out.warnings.emplace_back("stationary runs shorter than the stretched step records: no "
                                  "window-matched FDR, no T_FDR / T_eff");
}

} // namespace gfdr::analyze
