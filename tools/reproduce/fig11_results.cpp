// Fig. 11 from one result per restitution, and back: what is kept beside the realizations and
// what --keep-earlier carries over from an earlier reduction.
#include "claims.hpp"
#include "figure_families.hpp"
#include "figure_json.hpp"
#include "reference_engine/errors.hpp"

#include <algorithm>

namespace gfdr::reproduce {

using nlohmann::json;

// Fig. 11 from one result per restitution (fig11_result's "restitution", "panel", "claims" and
// "t_eff_over_t"), in the order given, and the restitutions left out (`pending`).
FigureOutput fig11_from_results(const std::vector<json>& results,
                                const std::vector<double>& pending) {
    FigureOutput f{11, {}, {}, {}};
    json panels = json::array();
    std::vector<double> r_list, ratio, ratio_error;
    for (const json& result : results) {
        for (const json& c : result.at("claims")) f.claims.push_back(claim_from_json(c));
        panels.push_back(result.at("panel"));
        r_list.push_back(result.at("restitution").get<double>());
        ratio.push_back(number_or_nan(result.at("t_eff_over_t").at("ratio")));
        ratio_error.push_back(number_or_nan(result.at("t_eff_over_t").at("error")));
    }
    panels.push_back(
        panel("T_eff / T", "r", "T_eff / T",
              json::array({series("T_eff / T", "points", r_list, ratio, ratio_error)})));
    if (r_list.empty()) throw NotComputedYet("figure 11: no restitution has complete ensembles");
    f.data = {{"title", "FDR for r = 0.999 ... 0.99 (g = 1e-3)"}, {"panels", panels}};
    if (!pending.empty()) {
        std::string list;
        for (double r : pending) list += (list.empty() ? "" : ", ") + label_r(r);
        f.data["pending"] = pending;
        f.data["title"] = "FDR for r = 0.999 ... 0.99 (g = 1e-3); ensembles incomplete: " + list;
    }
    return f;
}

namespace {

// Whether `claim` is about restitution `label` ("r = 0.99"): it names it after a comma, at its
// end or before the next comma (so "r = 0.99" is not read into "r = 0.999").
bool claim_names(const std::string& claim, const std::string& label) {
    const std::string token = ", " + label;
    for (auto at = claim.find(token); at != std::string::npos; at = claim.find(token, at + 1)) {
        const auto after = at + token.size();
        if (after == claim.size() || claim[after] == ',') return true;
    }
    return false;
}

// Fig. 11 split back into one result per restitution (the inverse of fig11_from_results): the
// T_eff / T panel, last, lists the restitutions in the order of the panels before it; each
// claim names its restitution.
std::vector<json> fig11_results(const FigureOutput& f) {
    const json& panels = f.data.at("panels");
    if (!panels.is_array() || panels.empty()) throw ConfigError("fig11.json: no panels");
    const json& points = panels.back().at("series").at(0);
    if (panels.size() != points.at("x").size() + 1)
        throw ConfigError("fig11.json: " + std::to_string(panels.size()) + " panels for " +
                          std::to_string(points.at("x").size()) + " restitutions");
    std::vector<json> results;
    std::vector<int> owners(f.claims.size(), 0);
    for (std::size_t i = 0; i + 1 < panels.size(); ++i) {
        const double r = points.at("x").at(i).get<double>();
        json claims = json::array();
        for (std::size_t c = 0; c < f.claims.size(); ++c)
            if (claim_names(f.claims[c].claim, label_r(r))) {
                claims.push_back(to_json(f.claims[c]));
                ++owners[c];
            }
        // fig11_result always writes the "as plotted" claim: none means they were lost.
        if (claims.empty()) throw ConfigError("fig11.json: no claim names " + label_r(r));
        results.push_back(
            {{"restitution", r},
             {"panel", panels.at(i)},
             {"claims", claims},
             {"t_eff_over_t",
              {{"ratio", points.at("y").at(i)}, {"error", points.at("yerr").at(i)}}}});
    }
    for (std::size_t c = 0; c < f.claims.size(); ++c)
        if (owners[c] != 1)
            throw ConfigError("fig11.json: the claim '" + f.claims[c].claim + "' names " +
                              std::to_string(owners[c]) + " of its restitutions, not one");
    return results;
}

// The build that reduced restitution `r` of an earlier Fig. 11: the one named for it there if it
// was itself taken from a kept result or an earlier reduction, else the earlier reduction's.
std::string reducing_build(const FigureOutput& earlier, double r) {
    for (const char* key : {"from_kept_results", "from_earlier_reduction"})
        for (const json& entry : earlier.data.value(key, json::array()))
            if (entry.at("restitution").get<double>() == r)
                return entry.at("version").get<std::string>();
    return earlier.data.value("provenance", json::object()).value("version", std::string("?"));
}

// Results in the order of fdr_restitutions(), as figure11 lays them out.
void sort_by_restitution(std::vector<json>& results) {
    const auto& order = fdr_restitutions();
    auto rank = [&](const json& result) {
        return std::find(order.begin(), order.end(), result.at("restitution").get<double>()) -
               order.begin();
    };
    std::stable_sort(results.begin(), results.end(),
                     [&](const json& a, const json& b) { return rank(a) < rank(b); });
}

} // namespace

void carry_earlier_fig11(FigureOutput& reduced, const FigureOutput& earlier) {
    if (reduced.figure != 11 || earlier.figure != 11 || !reduced.data.contains("pending")) return;
    std::vector<json> results = fig11_results(reduced);
    json carried = json::array();
    std::vector<double> pending;
    try {
        const std::vector<json> earlier_results = fig11_results(earlier);
        for (const json& entry : reduced.data.at("pending")) {
            const double r = entry.get<double>();
            const auto found =
                std::find_if(earlier_results.begin(), earlier_results.end(),
                             [&](const json& e) { return e.at("restitution").get<double>() == r; });
            if (found == earlier_results.end()) {
                pending.push_back(r);
                continue;
            }
            results.push_back(*found);
            carried.push_back({{"restitution", r}, {"version", reducing_build(earlier, r)}});
        }
    } catch (const json::exception& e) {
        throw ConfigError("figures/fig11.json: not as reproduce wrote it (" +
                          std::string(e.what()) + ")");
    }
    if (carried.empty()) return;
    sort_by_restitution(results);
    FigureOutput merged = fig11_from_results(results, pending);
    // What the reduction adds besides the figure itself (figure, scale, from_kept_results).
    for (const auto& [key, value] : reduced.data.items())
        if (key != "title" && key != "panels" && key != "pending") merged.data[key] = value;
    merged.data["from_earlier_reduction"] = carried;
    merged.kept_files = std::move(reduced.kept_files);
    reduced = std::move(merged);
}

} // namespace gfdr::reproduce
