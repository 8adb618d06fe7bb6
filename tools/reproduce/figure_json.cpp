#include "figure_json.hpp"

#include <cstdio>

namespace gfdr::reproduce {

using nlohmann::json;

json series(const std::string& label, const std::string& style, const std::vector<double>& x,
            const std::vector<double>& y, const std::vector<double>& yerr) {
    json s{{"label", label}, {"style", style}, {"x", x}, {"y", y}};
    if (!yerr.empty()) s["yerr"] = yerr;
    return s;
}

json panel(const std::string& title, const std::string& xlabel, const std::string& ylabel,
           json list, const std::string& xscale, const std::string& yscale) {
    return {{"title", title},   {"xlabel", xlabel}, {"ylabel", ylabel},
            {"xscale", xscale}, {"yscale", yscale}, {"series", std::move(list)}};
}

std::string label_r(double r) {
    char text[32];
    std::snprintf(text, sizeof text, "r = %g", r);
    return text;
}

} // namespace gfdr::reproduce
