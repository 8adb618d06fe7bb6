// The figure JSON that plot_figures.py draws: panels of labelled series.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gfdr::reproduce {

// One series: x, y and (if given) y errors, drawn in `style` ("points", "line", ...).
nlohmann::json series(const std::string& label, const std::string& style,
                      const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& yerr = {});
nlohmann::json panel(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     nlohmann::json list, const std::string& xscale = "linear",
                     const std::string& yscale = "linear");
std::string label_r(double r); // "r = 0.99"

} // namespace gfdr::reproduce
